"""Runs every reproduction step against the built tree and writes docs/REPRODUCTION.md and
docs/figures/. Called by scripts/reproduce.sh (see there for the time bound)."""

import argparse
import json
import sys
import time
import traceback
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import base_experiments  # noqa: E402
import bench_tables  # noqa: E402
import report  # noqa: E402
import pick_place  # noqa: E402
import snapshots  # noqa: E402
import tracking  # noqa: E402
from common import BIN, REPO, SERVER, machine  # noqa: E402

# Names of the files this script writes into the figures directory (older ones are replaced).
OWN_PATTERNS = ("fig_4_*.png", "scene_*.png", "table_4_*.png", "experiment_2_*.png",
                "tracking_*.png", "pick_place_*.png", "reproduction.json")


def settings_for(quick):
    return {
        "quick": quick,
        "planner_runs": 3 if quick else 20,          # tables 4.1 and 4.2 (thesis: 20)
        "exp2_seeds": [3, 11] if quick else list(range(1, 11)),
        "exp2_main_seed": 3,                         # the seed of docs/BENCHMARKS.md and the tests
        "exp2_planner": "RRT",
        "tracking_goals": 8,                         # one random goal per thesis figure 4.1-4.8
        "tracking_seed": 2014,
        "narrow_passage_seed": 1,
        "pick_place_cycles": 3 if quick else 20,     # per scene (two_tables, table_pick)
        "base_bench_timeout": 600,                   # s, wall; the step fails beyond it
        "arm_bench_timeout": 600,
    }


def stale_sources():
    """Sources newer than the server binary (the build may not be what the commit says)."""
    built = SERVER.stat().st_mtime
    stale = []
    for folder in ("server", "planning", "api", "common", "bench", "mjcf"):
        for path in (REPO / folder).rglob("*"):
            if path.is_file() and path.stat().st_mtime > built:
                stale.append(str(path.relative_to(REPO)))
    return sorted(stale)


def strip_bulk(value):
    """The results without traces and per-run lists, for reproduction.json."""
    bulky = {"trace", "time", "desired", "actual", "per_run", "path", "trajectory", "dense",
             "plan_times", "ee_lengths", "render"}
    if isinstance(value, dict):
        return {k: strip_bulk(v) for k, v in value.items() if k not in bulky}
    if isinstance(value, list):
        return [strip_bulk(v) for v in value]
    return value


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="3 runs per planner, 2 seeds")
    parser.add_argument("--figures", default=str(REPO / "docs" / "figures"))
    parser.add_argument("--report", default=str(REPO / "docs" / "REPRODUCTION.md"))
    parser.add_argument("--raw", default=str(REPO / "build" / "reproduce"),
                        help="bench outputs and OMPL logs")
    parser.add_argument("--only", nargs="*", help="run only these steps (for development)")
    parser.add_argument("--note", default="", help="a sentence for the top of the report "
                        "(e.g. what else the machine was doing)")
    args = parser.parse_args()

    for binary in ("porthos-server", "porthos-snapshot", "porthos-bench-arm-planning",
                   "porthos-bench-base-planning"):
        if not (BIN / binary).exists():
            sys.exit(f"reproduce: {BIN / binary} is missing; build first (scripts/build.sh)")

    figures, raw = Path(args.figures), Path(args.raw)
    figures.mkdir(parents=True, exist_ok=True)
    raw.mkdir(parents=True, exist_ok=True)
    # The tree as it is before this run replaces its own figures (their deletion is no change).
    settings = settings_for(args.quick)
    results = {"machine": machine(), "settings": settings, "stale": stale_sources(),
               "note": args.note,
               "started": time.strftime("%Y-%m-%d %H:%M:%S %Z"), "steps": {}, "failed": {}}
    if not args.only:  # a whole run replaces every figure it made before
        for pattern in OWN_PATTERNS:
            for old in figures.glob(pattern):
                old.unlink()
    began = time.monotonic()
    began_wall = time.time()

    def step(name, work):
        if args.only and name not in args.only:
            return
        print(f"reproduce: {name} ...", flush=True)
        t0 = time.monotonic()
        try:
            results[name] = work()
        except Exception as error:  # the report says which step failed, the others still run
            results["failed"][name] = f"{type(error).__name__}: {error}"
            traceback.print_exc()
        results["steps"][name] = time.monotonic() - t0
        print(f"reproduce: {name} done in {results['steps'][name]:.1f} s", flush=True)

    # The timed benchmarks first, one at a time, while nothing else of ours runs.
    def arm():
        data = bench_tables.arm_planning(raw, settings["planner_runs"],
                                         settings["arm_bench_timeout"])
        data["figures"] = bench_tables.plot_arm_boxes(data, figures)
        return data

    def base():
        data = bench_tables.base_planning(raw, settings["planner_runs"],
                                          settings["base_bench_timeout"])
        data["figure"] = bench_tables.plot_base_states(data, figures)
        return data

    def experiment_2():
        data = base_experiments.experiment_2(settings["exp2_seeds"], settings["exp2_main_seed"],
                                             settings["exp2_planner"])
        data["figures"] = base_experiments.plot_experiment_2(data, figures)
        return data

    def narrow_passage():
        data = base_experiments.narrow_passage_paths(seed=settings["narrow_passage_seed"])
        data["figure"] = base_experiments.plot_narrow_passage(data, figures)
        return data

    def track():
        data = tracking.tracking(settings["tracking_goals"], settings["tracking_seed"])
        data["figures"] = tracking.plot_tracking(data, figures)
        data["summary"] = {f"{mode}/{joint}": v
                           for (mode, joint), v in tracking.summary(data).items()}
        return data

    step("table_4_2", arm)
    step("table_4_1", base)
    step("experiment_2", experiment_2)
    step("fig_4_11", narrow_passage)
    step("tracking", track)
    def pick_place_cycles():
        data = pick_place.pick_and_place(raw, settings["pick_place_cycles"], timeout=600)
        data["figure"] = pick_place.plot_first_cycle(data, figures)
        return data

    step("pick_and_place", pick_place_cycles)
    step("snapshots", lambda: snapshots.snapshots(figures))

    results["wall"] = time.monotonic() - began
    results["rebuilt_during_run"] = [
        b for b in ("porthos-server", "porthos-snapshot", "porthos-bench-arm-planning",
                    "porthos-bench-base-planning")
        if (BIN / b).stat().st_mtime > began_wall]
    results["finished"] = time.strftime("%Y-%m-%d %H:%M:%S %Z")
    results["load_after"] = list(__import__("os").getloadavg())
    report_path = Path(args.report)
    report_path.write_text(report.render(results, figures, report_path))
    (figures / "reproduction.json").write_text(json.dumps(strip_bulk(results), indent=1,
                                                          default=str) + "\n")
    print(f"reproduce: wrote {report_path} and {figures}/ in {results['wall'] / 60:.1f} min")
    if results["failed"]:
        print(f"reproduce: FAILED steps: {', '.join(results['failed'])}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
