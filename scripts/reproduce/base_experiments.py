"""Thesis experiment 2 (figs 4.9-4.10: the base around a 0.4 m cylinder at (1, 0), from (0, 0, 0)
to (1.8, 0.55, pi/2)) and the paths of fig 4.11 (narrow_passage), through a live server's API.

The server runs paused and the script steps it until each execution has finished, so the
executions do not depend on the machine's speed or load (stepped runs are bit-for-bit
reproducible); only the planning times do."""

import math

from common import Client, Server

GOAL = {"x": 1.8, "y": 0.55, "theta": math.pi / 2}
THESIS_PLAN_END = (1.77708, 0.54067, 1.56466)
THESIS_EXEC_END = (1.774180, 0.510048, 1.561688)


def angle_error(a, b):
    return abs(math.remainder(a - b, 2 * math.pi))


def thesis_errors():
    x, y, theta = THESIS_EXEC_END
    px, py, ptheta = THESIS_PLAN_END
    return {
        "position_error": math.hypot(x - GOAL["x"], y - GOAL["y"]),
        "yaw_error": angle_error(theta, GOAL["theta"]),
        "plan_end_error": math.hypot(px - GOAL["x"], py - GOAL["y"]),
        "plan_end_yaw_error": angle_error(ptheta, GOAL["theta"]),
    }


def experiment_2(seeds, main_seed, planner="RRT"):
    """Plans with each seed and executes the plan with both controllers from the home pose.
    Returns the runs; the main seed's runs keep their traces for the figure."""
    runs = []
    with Server("cylinder", extra=("--no-octomap",)) as server:
        client = Client(server.port)
        cylinder = next(s for o in client.get("/v1/scene")["objects"]
                        if o["name"] == "cylinder_obstacle" for s in o["shapes"])
        for seed in seeds:
            client.post("/v1/sim/reset")
            plan = client.post("/v1/plan", {"group": "base", "goal": {"pose2d": GOAL},
                                            "planner": planner, "seed": seed, "wait": True})
            entry = {"seed": seed, "plan_status": plan["status"], "plan_error": plan.get("error")}
            if plan["status"] != "succeeded":
                runs.append(entry)
                continue
            result = plan["result"]
            entry.update({
                "planning_time": result["planning_time"],
                "states_sampled": result["states_sampled"],
                "path_states": result["path_states"],
                "path_length": result["path_length"],
                "plan_end_error": result["goal_position_error"],
                "plan_end_yaw_error": result["goal_yaw_error"],
                "connected": result["connected"],
                "trajectory_duration": result["trajectory"]["duration"],
                "executions": {},
            })
            entry["path"] = result["path"]
            entry["trajectory"] = [(p["x"], p["y"]) for p in result["trajectory"]["points"]]
            for controller in ("smooth", "waypoint"):
                client.post("/v1/sim/reset")
                job = client.post("/v1/execute", {"plan": plan["id"], "controller": controller})
                done = client.run_job_stepped(job["id"], chunk=2500)
                outcome = dict(done.get("result") or {})
                outcome["status"] = done["status"]
                outcome["error"] = done.get("error")
                trace = client.trace(done["id"])
                outcome["trace"] = {"time": trace["time"], "desired": trace["desired"],
                                    "actual": trace["actual"]}
                entry["executions"][controller] = outcome
            if seed == main_seed:
                # The end of the smooth run, seen from above-behind (GET /v1/render).
                client.post("/v1/sim/reset")
                job = client.post("/v1/execute", {"plan": plan["id"], "controller": "smooth"})
                client.run_job_stepped(job["id"], chunk=2500)
                entry["render"] = client.get(
                    "/v1/render?camera=overview&lookat=1.0,0.25,0.2&distance=3.6&azimuth=200"
                    "&elevation=-55&width=800&height=600", raw=True)
            runs.append(entry)
    return {"cylinder": cylinder, "runs": runs, "main_seed": main_seed, "planner": planner,
            "thesis": thesis_errors()}


def plot_runs(exp, entry, controllers, path, title):
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    c = exp["cylinder"]
    fig, axes = plt.subplots(1, len(controllers), figsize=(6.5 * len(controllers), 6.4),
                             sharey=True, squeeze=False)
    axes = axes[0]
    for ax, controller in zip(axes, controllers):
        run = entry["executions"][controller]
        ax.add_patch(Circle((c["position"][0], c["position"][1]), c["radius"], color="0.6",
                            label=f"cylinder (d = {2 * c['radius']:.2f} m)"))
        xs, ys = zip(*entry["trajectory"])
        ax.plot(xs, ys, "-", color="tab:blue", lw=1.5, label="planned path (dense)")
        px = [p["x"] for p in entry["path"]]
        py = [p["y"] for p in entry["path"]]
        ax.plot(px, py, "o", color="tab:blue", ms=3.5, label=f"plan states ({len(px)})")
        actual = run["trace"]["actual"]
        ax.plot([a[0] for a in actual], [a[1] for a in actual], "-", color="tab:orange", lw=1.5,
                label="executed (ground truth)")
        ax.plot(0, 0, "ks", ms=6, label="start (0, 0, 0)")
        ax.plot(GOAL["x"], GOAL["y"], "k*", ms=12, label="goal (1.8, 0.55, pi/2)")
        tx, ty, _ = THESIS_EXEC_END
        ax.plot(tx, ty, "x", color="tab:red", ms=9, mew=2, label="thesis's execution end")
        final = run["final_pose"]
        for pose, colour in ((GOAL, "k"), (final, "tab:orange")):
            ax.arrow(pose["x"], pose["y"], 0.15 * math.cos(pose["theta"]),
                     0.15 * math.sin(pose["theta"]), head_width=0.03, color=colour)
        touched = f", touched: {', '.join(run['contacts'])}" if run["contacts"] else ""
        ax.set_title(f"{controller}: final error {run['position_error'] * 1000:.1f} mm / "
                     f"{run['yaw_error']:.4f} rad, {run['duration']:.1f} s\n"
                     f"max cross-track {run['max_cross_track_error'] * 100:.1f} cm{touched}\n"
                     f"(thesis: {exp['thesis']['position_error'] * 100:.2f} cm / "
                     f"{exp['thesis']['yaw_error']:.4f} rad)", fontsize=10)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("y (m)")
    axes[0].legend(loc="upper left", fontsize=8)
    fig.suptitle(title)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)


def plot_experiment_2(exp, figures):
    """The main seed's runs, and every run of another seed that touched something."""
    main = next(r for r in exp["runs"] if r["seed"] == exp["main_seed"])
    path = figures / "experiment_2_paths.png"
    plot_runs(exp, main, ("smooth", "waypoint"), path,
              f"Experiment 2 (thesis figs 4.9-4.10): {exp['planner']} seed {exp['main_seed']}, "
              f"{main['path_states']} path states, planned in {main['planning_time']:.3f} s")
    names = {"paths": path.name, "contacts": []}
    for entry in exp["runs"]:
        touched = [c for c, e in entry.get("executions", {}).items() if e["contacts"]]
        if touched and entry["seed"] != exp["main_seed"]:
            extra = figures / f"experiment_2_seed_{entry['seed']}.png"
            plot_runs(exp, entry, tuple(entry["executions"]), extra,
                      f"Experiment 2, seed {entry['seed']}: a run that touched something")
            names["contacts"].append({"seed": entry["seed"], "file": extra.name})
    render = figures / "experiment_2_end.png"
    render.write_bytes(main.pop("render"))
    names["render"] = render.name
    return names


def narrow_passage_paths(planners=("RRT", "EST", "KPIECE1"), seed=1):
    """One plan per planner in narrow_passage (thesis fig 4.11), with the scene's walls."""
    with Server("narrow_passage", extra=("--no-octomap",)) as server:
        client = Client(server.port)
        walls = [s for o in client.get("/v1/scene")["objects"] for s in o["shapes"]
                 if s["type"] == "box"]
        paths = []
        for planner in planners:
            plan = client.post("/v1/plan", {"group": "base", "planner": planner, "seed": seed,
                                            "goal": {"pose2d": {"x": 17, "y": 17,
                                                                "theta": -math.pi}},
                                            "wait": True})
            entry = {"planner": planner, "status": plan["status"]}
            if plan["status"] == "succeeded":
                r = plan["result"]
                entry.update({"path": [(p["x"], p["y"]) for p in r["path"]],
                              "dense": [(p["x"], p["y"]) for p in r["trajectory"]["points"]],
                              "path_states": r["path_states"],
                              "states_sampled": r["states_sampled"],
                              "planning_time": r["planning_time"],
                              "path_length": r["path_length"]})
            paths.append(entry)
    return {"walls": walls, "paths": paths, "seed": seed}


def plot_narrow_passage(np_, figures):
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    fig, axes = plt.subplots(1, len(np_["paths"]), figsize=(5 * len(np_["paths"]), 5.2))
    for ax, entry in zip(axes, np_["paths"]):
        for w in np_["walls"]:
            (x, y, _), (sx, sy, _) = w["position"], w["size"]
            ax.add_patch(Rectangle((x - sx / 2, y - sy / 2), sx, sy, color="0.4"))
        if entry["status"] == "succeeded":
            xs, ys = zip(*entry["dense"])
            ax.plot(xs, ys, "-", color="tab:blue", lw=1.2)
            px, py = zip(*entry["path"])
            ax.plot(px, py, "o", color="tab:blue", ms=2.5)
            ax.set_title(f"{entry['planner']} (seed {np_['seed']}): {entry['path_states']} path "
                         f"states,\n{entry['states_sampled']} states sampled, "
                         f"{entry['path_length']:.1f} m")
        else:
            ax.set_title(f"{entry['planner']}: {entry['status']}")
        ax.plot(1, 1, "ks")
        ax.plot(17, 17, "k*", ms=10)
        ax.set_xlim(-1, 21)
        ax.set_ylim(-1, 21)
        ax.set_aspect("equal")
        ax.grid(True, alpha=0.3)
    fig.suptitle("narrow_passage, start (1, 1, 0), goal (17, 17, -pi) (thesis fig 4.11)")
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    path = figures / "fig_4_11_narrow_passage.png"
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
    return path.name
