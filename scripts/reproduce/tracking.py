"""Thesis figures 4.1-4.8: desired vs actual arm joint positions over time. As in the thesis, each
figure has its own random goal configuration, planned from home with RRT-Connect and executed;
here each plan is executed twice from the same start, with the thesis's PIDs alone
(arm_mode thesis) and with inverse-dynamics feedforward (arm_mode feedforward, the default).
Figures 4.1-4.7 show joints 1-7 of goals 1-7; figure 4.8 (the thesis's "elbow pitch with
irregularities") shows elbow_pitch of goal 8. Goal k is drawn until its figure's joint moves at
least FIGURE_MOVE rad (a figure of a joint that barely moves shows nothing).

An execution's trace ends when its job does: when the arm has settled, or 2 s after the
trajectory's end if it has not. The arm then holds the goal; the script steps TAIL seconds more
and polls the state every TAIL_STEPS steps, so the figures also show how the thesis's PIDs
settle (the thesis's plots run until the joint is at rest).

The server runs paused (empty scene, no OctoMap) and is stepped until each execution ends, so the
traces do not depend on the machine's load."""

import math
import random

from common import ARM_JOINTS, ApiError, Client, Server

MODES = ("thesis", "feedforward")
FIGURE_JOINTS = ARM_JOINTS + ["elbow_pitch"]  # fig 4.k shows FIGURE_JOINTS[k-1]
MOVING = 0.05  # rad: a joint moving less than this has no overshoot figure
FIGURE_MOVE = 0.3  # rad: the least move of the joint a figure shows
TAIL = 3.0  # s of simulated time recorded after each execution job has ended
TAIL_STEPS = 25  # 50 ms between state samples in the tail
SETTLED = 0.01  # rad: the execution's own settling tolerance


def joint_metrics(times, desired, actual, j, tail_times, tail):
    """Overshoot and errors of joint j over the trace and the tail after it (desired there is
    the goal the arm holds)."""
    d = [row[j] for row in desired]
    a = [row[j] for row in actual] + [row[j] for row in tail]
    start, goal = d[0], d[-1]
    d = d + [goal] * len(tail)
    t = list(times) + list(tail_times)
    move = goal - start
    errors = [abs(x - y) for x, y in zip(d, a)]
    # Settling: the time after which the joint stays within SETTLED of the goal.
    settle = None
    for k in range(len(a) - 1, -1, -1):
        if abs(a[k] - goal) > SETTLED:
            settle = t[k + 1] - t[0] if k + 1 < len(t) else None
            break
    else:
        settle = 0.0
    metrics = {"move": move, "max_error": max(errors), "final_error": abs(a[-1] - goal),
               "settled_at": settle}
    if abs(move) >= MOVING:
        # Past the goal in the direction of the move, beyond where the desired path itself went
        # past it (a planned path need not be monotonic in each joint).
        sign = math.copysign(1.0, move)
        past = max(sign * (x - goal) for x in a) - max(0.0, max(sign * (x - goal) for x in d))
        metrics["overshoot"] = max(0.0, past)
        metrics["overshoot_percent"] = 100.0 * max(0.0, past) / abs(move)
    else:
        metrics["overshoot"] = None
        metrics["overshoot_percent"] = None
    return metrics


def random_goal(rng, limits, joint, margin=0.9):
    """Uniform within `margin` of the limits, with `joint` at least FIGURE_MOVE from home (0)."""
    while True:
        goal = {name: rng.uniform(margin * lo, margin * hi) for name, (lo, hi) in limits.items()}
        if abs(goal[joint]) >= FIGURE_MOVE:
            return goal


def tracking(goals=8, seed=2014):
    rng = random.Random(seed)
    results = []
    with Server("empty", extra=("--no-octomap",)) as server:
        client = Client(server.port)
        limits = {j["name"]: (j["lower"], j["upper"]) for j in client.get("/v1/robot")["joints"]
                  if j["group"] == "arm"}
        refused = 0
        while len(results) < goals:
            client.post("/v1/sim/reset")
            goal = random_goal(rng, limits, FIGURE_JOINTS[len(results) % len(FIGURE_JOINTS)])
            try:
                plan = client.post("/v1/plan", {"goal": {"joints": goal}, "planner": "RRTConnect",
                                                "seed": len(results) + 1, "wait": True})
            except ApiError as error:  # a goal in (self-)collision: draw another, as a user would
                refused += 1
                if refused > 200:
                    raise RuntimeError(f"no plannable random goal: {error}")
                continue
            if plan["status"] != "succeeded":
                refused += 1
                continue
            entry = {"goal": goal, "planning_time": plan["result"]["planning_time"],
                     "trajectory_duration": plan["result"]["trajectory"]["duration"],
                     "modes": {}}
            for mode in MODES:
                client.post("/v1/sim/reset")
                client.put("/v1/control", {"arm_mode": mode})
                assert client.get("/v1/control")["arm_mode"] == mode
                job = client.post("/v1/execute", {"plan": plan["id"]})
                done = client.run_job_stepped(job["id"], chunk=250, max_sim_time=60)
                trace = client.trace(done["id"])
                assert trace["joints"] == ARM_JOINTS, trace["joints"]
                tail_times, tail = [], []
                for _ in range(int(TAIL / (TAIL_STEPS * 0.002))):
                    client.step(TAIL_STEPS)
                    state = client.state()
                    tail_times.append(state["sim_time"])
                    tail.append([state["joints"][n]["position"] for n in ARM_JOINTS])
                result = done.get("result") or {}
                entry["modes"][mode] = {
                    "status": done["status"], "error": done.get("error"),
                    "goal_error": result.get("goal_error"),
                    "max_tracking_error": result.get("max_tracking_error"),
                    "duration": result.get("duration"),
                    "goal_reached": result.get("goal_reached"),
                    "contacts": result.get("contacts"),
                    "time": trace["time"], "desired": trace["desired"], "actual": trace["actual"],
                    "tail_time": tail_times, "tail": tail,
                    "joints": {name: joint_metrics(trace["time"], trace["desired"],
                                                   trace["actual"], j, tail_times, tail)
                               for j, name in enumerate(ARM_JOINTS)},
                }
            results.append(entry)
        client.put("/v1/control", {"arm_mode": "feedforward"})
    return {"goals": results, "refused_goals": refused, "seed": seed}


def summary(track):
    """Per joint and mode, over all executions: worst overshoot and worst tracking error."""
    table = {}
    for mode in MODES:
        for name in ARM_JOINTS:
            metrics = [g["modes"][mode]["joints"][name] for g in track["goals"]]
            overshoots = [m["overshoot"] for m in metrics if m["overshoot"] is not None]
            percents = [m["overshoot_percent"] for m in metrics if m["overshoot"] is not None]
            table[(mode, name)] = {
                "max_error": max(m["max_error"] for m in metrics),
                "max_overshoot": max(overshoots) if overshoots else None,
                "max_overshoot_percent": max(percents) if percents else None,
                "moving": len(overshoots),
            }
    return table


def plot_tracking(track, figures):
    import matplotlib.pyplot as plt

    names = []
    for k, joint in enumerate(FIGURE_JOINTS, start=1):
        goal = track["goals"][k - 1]
        j = ARM_JOINTS.index(joint)
        fig, axes = plt.subplots(1, 2, figsize=(12, 4), sharey=True)
        for ax, mode in zip(axes, MODES):
            run = goal["modes"][mode]
            m = run["joints"][joint]
            t = run["time"]
            t0 = t[0]
            ax.plot([x - t0 for x in t], [row[j] for row in run["desired"]], "-", color="tab:red",
                    lw=1.5, label="desired")
            ax.plot([x - t0 for x in t], [row[j] for row in run["actual"]], "-", color="tab:blue",
                    lw=1.2, label="actual")
            if run["tail"]:
                tt = [run["time"][-1]] + run["tail_time"]
                ax.plot([x - t0 for x in tt], [run["desired"][-1][j]] * len(tt), "-",
                        color="tab:red", lw=1.5, alpha=0.45)
                ax.plot([x - t0 for x in tt], [run["actual"][-1][j]] + [row[j] for row in
                                                                      run["tail"]],
                        "-", color="tab:blue", lw=1.2, alpha=0.45,
                        label="after the job (holding the goal)")
            ax.axvline(goal["trajectory_duration"], color="0.6", ls=":", lw=1,
                       label="trajectory end")
            ax.axvline(t[-1] - t0, color="0.3", ls="--", lw=0.8, label=f"job {run['status']}")
            over = ("overshoot n/a (moves < 0.05 rad)" if m["overshoot"] is None else
                    f"overshoot {m['overshoot'] * 1000:.1f} mrad ({m['overshoot_percent']:.1f}%)")
            label = "thesis PIDs alone" if mode == "thesis" else "PIDs + feedforward"
            settle = ("not within the plot" if m["settled_at"] is None else
                      f"within 10 mrad from {m['settled_at']:.2f} s")
            ax.set_title(f"{label}: execution {run['status']}, {settle}\n{over}, max error "
                         f"{m['max_error'] * 1000:.1f} mrad", fontsize=10)
            ax.set_xlabel("time (s)")
            ax.grid(True, alpha=0.3)
        axes[0].set_ylabel(f"{joint} (rad)")
        axes[0].legend(loc="best", fontsize=8)
        fig.suptitle(f"Fig 4.{k}: {joint}, random goal {k} (RRT-Connect, move "
                     f"{goal['modes']['thesis']['joints'][joint]['move']:+.3f} rad)")
        fig.tight_layout(rect=(0, 0, 1, 0.93))
        path = figures / f"fig_4_{k}_{joint}.png"
        fig.savefig(path, dpi=100, bbox_inches="tight")
        plt.close(fig)
        names.append(path.name)

    # Every joint of every execution: the worst tracking error per joint, both modes.
    table = summary(track)
    fig, ax = plt.subplots(figsize=(10, 4))
    x = range(len(ARM_JOINTS))
    for offset, mode, colour in ((-0.2, "thesis", "tab:red"), (0.2, "feedforward", "tab:blue")):
        ax.bar([i + offset for i in x], [table[(mode, n)]["max_error"] * 1000 for n in ARM_JOINTS],
               0.4, color=colour,
               label="thesis PIDs alone" if mode == "thesis" else "PIDs + feedforward")
    ax.set_xticks(list(x))
    ax.set_xticklabels(ARM_JOINTS, rotation=20)
    ax.set_yscale("log")
    ax.set_ylabel("max |desired - actual| (mrad, log)")
    ax.set_title(f"Worst tracking error per joint over {len(track['goals'])} random RRT-Connect "
                 "plans")
    ax.grid(True, axis="y", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    path = figures / "tracking_errors.png"
    fig.savefig(path, dpi=100, bbox_inches="tight")
    plt.close(fig)
    names.append(path.name)
    return names
