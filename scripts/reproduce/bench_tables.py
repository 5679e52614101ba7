"""Thesis tables 4.1 and 4.2 from the project's own benchmarks (the programs docs/BENCHMARKS.md
and scripts/bench.sh run): porthos-bench-base-planning and porthos-bench-arm-planning. Their
per-run figures are read back from the OMPL benchmark logs they write; their printed tables are
kept beside the logs."""

import math
import re
import statistics

from common import BIN, run

# Thesis table 4.1: mean valid sampled states, mean states in the path.
THESIS_41 = {"RRT": (261809.3, 62.35), "EST": (56849.65, 80.9), "KPIECE1": (25271.9, 128.9)}
# Thesis table 4.2: mean gripper path (m), mean planning time (s); simplification time (s) from
# the thesis's results file (ROBOT.md section 8).
THESIS_42 = {"RRT": (1.07, 1.34, 0.09), "RRTConnect": (0.6968, 0.09, 0.07),
             "PRM": (1.0548, 0.25, 0.07), "KPIECE1": (1.2727, 0.36, 0.09),
             "EST": (1.5225, 0.58, 0.14)}


def parse_ompl_log(path):
    """{planner: [ {property: value} per run ]} from an OMPL benchmark log."""
    lines = path.read_text().splitlines()
    planners = {}
    i = next(k for k, line in enumerate(lines) if line.endswith(" planners")) + 1
    while i < len(lines):
        name = lines[i].split("_", 1)[1] if "_" in lines[i] else lines[i]
        i += 1
        common = int(lines[i].split()[0])
        i += 1 + common
        count = int(lines[i].split()[0])
        i += 1
        properties = [lines[i + k].rsplit(" ", 1)[0] for k in range(count)]
        i += count
        runs = int(lines[i].split()[0])
        i += 1
        rows = []
        for k in range(runs):
            values = [float(v) for v in lines[i + k].split(";") if v.strip()]
            rows.append(dict(zip(properties, values)))
        i += runs
        assert lines[i] == ".", (path, i, lines[i])
        i += 1
        planners[name] = rows
    return planners


def mean(values):
    return statistics.fmean(values) if values else math.nan


def median(values):
    return statistics.median(values) if values else math.nan


def base_planning(out_dir, runs, timeout):
    """Table 4.1: narrow_passage, `runs` seeded runs per planner, 30 s limit each."""
    prefix = out_dir / "base_benchmark"
    text, wall = run([BIN / "porthos-bench-base-planning", str(runs), str(prefix)],
                     timeout=timeout, log=out_dir / "bench_base_planning.txt")
    header = text.splitlines()[0]
    data = parse_ompl_log(out_dir / "base_benchmark_narrow_passage.log")
    rows = []
    for name, list_ in data.items():
        solved = [r for r in list_ if r["solved"]]
        thesis = THESIS_41.get(name)
        rows.append({
            "planner": name,
            "runs": len(list_),
            "solved": len(solved),
            "states_mean": mean([r["graph states"] for r in solved]),
            "path_states_mean": mean([r["solution segments"] for r in solved]),
            "time_mean": mean([r["time"] for r in solved]),
            "time_median": median([r["time"] for r in solved]),
            "time_max": max([r["time"] for r in solved], default=math.nan),
            "failed_seeds": [k + 1 for k, r in enumerate(list_) if not r["solved"]],
            "length_mean": mean([r["solution length"] for r in solved]),
            "duration_mean": mean([r["solution duration"] for r in solved]),
            "thesis_states": thesis[0] if thesis else None,
            "thesis_path_states": thesis[1] if thesis else None,
            "per_run": list_,
        })
    return {"header": header, "wall": wall, "runs": runs, "rows": rows}


def arm_planning(out_dir, runs, timeout):
    """Table 4.2: table_can, OctoMap only, `runs` seeded runs per planner, free and with the
    thesis's orientation path constraint."""
    prefix = out_dir / "arm_benchmark"
    text, wall = run([BIN / "porthos-bench-arm-planning", str(runs), str(prefix)],
                     timeout=timeout, log=out_dir / "bench_arm_planning.txt")
    # "  NAME run N failed: reason" lines, per section (free first, then constrained).
    failures = {"free": [], "constrained": []}
    section = "free"
    for line in text.splitlines():
        if line.startswith("WITH the orientation path constraint"):
            section = "constrained"
        found = re.match(r"^\s+(\S+) run (\d+) failed: (.*)$", line)
        if found:
            failures[section].append({"planner": found.group(1), "run": int(found.group(2)),
                                      "reason": found.group(3)})
    octomap = next((line for line in text.splitlines() if line.startswith("OctoMap:")), "")
    refused = re.findall(r"^(\S+)\s+refused with a path constraint", text, re.M)
    tables = {}
    for kind in ("free", "constrained"):
        data = parse_ompl_log(out_dir / f"arm_benchmark_{kind}.log")
        rows = []
        for name, list_ in data.items():
            solved = [r for r in list_ if r["solved"]]
            thesis = THESIS_42.get(name)
            plan = [r["time"] for r in solved]
            simplify = [r["simplification time"] for r in solved]
            rows.append({
                "planner": name,
                "runs": len(list_),
                "solved": len(solved),
                "plan_mean": mean(plan),
                "plan_median": median(plan),
                "simplify_mean": mean(simplify),
                "total_mean": mean([a + b for a, b in zip(plan, simplify)]),
                "total_median": median([a + b for a, b in zip(plan, simplify)]),
                "ee_mean": mean([r["gripper path length"] for r in solved]),
                "ee_median": median([r["gripper path length"] for r in solved]),
                "checks_mean": mean([r["validity checks"] for r in solved]),
                "thesis_ee": thesis[0] if thesis else None,
                "thesis_time": thesis[1] if thesis else None,
                "thesis_simplify": thesis[2] if thesis else None,
                "failed_times": {k + 1: r["time"] for k, r in enumerate(list_)
                                 if not r["solved"]},
                "plan_times": plan,
                "ee_lengths": [r["gripper path length"] for r in solved],
            })
        for name in refused if kind == "constrained" else []:
            rows.append({"planner": name, "refused": True})
        tables[kind] = rows
    return {"octomap": octomap, "wall": wall, "runs": runs, "tables": tables,
            "failures": failures}


def plot_arm_boxes(arm, figures):
    """Box plots of planning time and gripper path length per planner, free and constrained,
    with the thesis's means as red diamonds."""
    import matplotlib.pyplot as plt

    outputs = {}
    for metric, label, key, thesis_key, log in (
            ("time", "planning time (ms, log scale)", "plan_times", "thesis_time", True),
            ("ee", "gripper (link7) path length (m)", "ee_lengths", "thesis_ee", False)):
        fig, axes = plt.subplots(1, 2, figsize=(13, 4.8), sharey=True)
        for ax, kind, title in zip(axes, ("free", "constrained"),
                                   ("free", "orientation path constraint (0.1 rad)")):
            rows = [r for r in arm["tables"][kind] if not r.get("refused") and r[key]]
            scale = 1e3 if metric == "time" else 1.0
            ax.boxplot([[v * scale for v in r[key]] for r in rows],
                       labels=[r["planner"] for r in rows], showmeans=True,
                       meanprops={"marker": "^", "markerfacecolor": "tab:green",
                                  "markeredgecolor": "tab:green"})
            for i, r in enumerate(rows, start=1):
                if r[thesis_key] is not None:
                    ax.plot(i, r[thesis_key] * scale, "D", color="tab:red", markersize=7,
                            label="thesis mean (2014)" if i == 1 else None)
            if log:
                ax.set_yscale("log")
            ax.set_title(f"table_can, OctoMap only, {title}, {arm['runs']} runs")
            ax.tick_params(axis="x", rotation=45)
            ax.grid(True, axis="y", alpha=0.3)
        axes[0].set_ylabel(label)
        handles = [plt.Line2D([], [], marker="D", color="tab:red", linestyle="", label="thesis mean"),
                   plt.Line2D([], [], marker="^", color="tab:green", linestyle="", label="our mean")]
        axes[1].legend(handles=handles, loc="upper right")
        fig.tight_layout()
        path = figures / f"table_4_2_{metric}.png"
        fig.savefig(path, dpi=110, bbox_inches="tight")
        plt.close(fig)
        outputs[metric] = path.name
    return outputs


def plot_base_states(base, figures):
    """Table 4.1 as bars: mean sampled states and mean path states, ours beside the thesis's."""
    import matplotlib.pyplot as plt

    rows = base["rows"]
    names = [r["planner"] for r in rows]
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2))
    for ax, key, thesis_key, title, log in (
            (axes[0], "states_mean", "thesis_states", "mean valid sampled states (log)", True),
            (axes[1], "path_states_mean", "thesis_path_states", "mean states in the path", False)):
        x = range(len(rows))
        ax.bar([i - 0.2 for i in x], [r[key] for r in rows], 0.4, label="ours")
        ax.bar([i + 0.2 for i in x], [r[thesis_key] or 0 for r in rows], 0.4, label="thesis (2014)",
               color="tab:red")
        ax.set_xticks(list(x))
        ax.set_xticklabels(names, rotation=30)
        if log:
            ax.set_yscale("log")
        ax.set_title(f"{title}, {base['runs']} runs")
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend()
    fig.tight_layout()
    path = figures / "table_4_1_states.png"
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path.name
