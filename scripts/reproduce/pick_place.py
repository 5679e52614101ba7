"""The pick-and-place cycle (issue 14): bench/bench_pick_place.py against a real server in
two_tables (every place drives the base) and in table_pick (the arm alone), and a chart of the
first two_tables cycle's stages in simulated time."""

import json

from common import REPO, run

SCENES = ("two_tables", "table_pick")


def pick_and_place(raw, cycles, timeout):
    data = {}
    for scene in SCENES:
        log = raw / f"pick_place_{scene}.json"
        run(["/usr/bin/python3", REPO / "bench" / "bench_pick_place.py", "--scene", scene,
             "--cycles", str(cycles), "--server", REPO / "build" / "bin" / "porthos-server"],
            timeout=timeout, log=log)
        text = log.read_text()
        data[scene] = json.loads(text[text.index("{"):])
    return data


def plot_first_cycle(data, figures):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    stages = data["two_tables"].get("first_cycle") or []
    if not stages:
        return None
    fig, ax = plt.subplots(figsize=(9, 4.5))
    start = 0.0
    for k, stage in enumerate(stages):
        colour = "tab:blue" if stage["task"] == "pick" else "tab:orange"
        ax.barh(k, stage["sim_s"], left=start, color=colour)
        ax.text(start + stage["sim_s"] + 0.2, k, f"{stage['sim_s']:.1f} s", va="center",
                fontsize=8)
        start += stage["sim_s"]
    ax.set_yticks(range(len(stages)))
    ax.set_yticklabels([f"{s['task']}: {s['stage']}" for s in stages], fontsize=8)
    ax.invert_yaxis()
    ax.set_xlabel("simulated time (s)")
    ax.set_title("One pick-and-place cycle in two_tables: stages (pick blue, place orange)")
    fig.tight_layout()
    name = "pick_place_stages.png"
    fig.savefig(figures / name, dpi=110)
    plt.close(fig)
    return name
