#!/usr/bin/python3
"""Pick-and-place figures (docs/BENCHMARKS.md): N cycles against a real server (--rtf max, objects
only: --no-octomap), each picking the can where the last cycle left it and placing it at a random
position (seeded). In two_tables (the default) the places alternate between the two tables, 2.9 m
apart, so every pick and every place drives the base first; in table_pick they are on the one
table, in reach. Prints one JSON object: success rate, simulated time per cycle, planning time
per stage (wall), drive errors, placement errors and tilt, and the targets refused before anything
moved.

    /usr/bin/python3 bench/bench_pick_place.py [--server build/bin/porthos-server] [--cycles 20]
        [--scene two_tables|table_pick]
"""

import argparse
import json
import pathlib
import random
import re
import statistics
import subprocess
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "clients"))
from porthos_client import Porthos, PorthosError  # noqa: E402

# Where targets are drawn, per scene: (x range, y range) of each table's near part, in turn; the
# can's centre at its height above the tops (all 0.38 m high).
TARGETS = {
    "table_pick": [((0.45, 0.52), (-0.30, -0.05))],
    "two_tables": [((-0.30, 0.30), (2.23, 2.33)),   # table_b, its edge at y = 2.125
                   ((1.73, 1.83), (-0.30, 0.30))],  # table_a, its edge at x = 1.625
}
CAN_Z = 0.44


def start_server(binary, scene):
    process = subprocess.Popen([binary, "--port", "0", "--scene", scene, "--rtf", "max",
                                "--no-octomap"], stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                               text=True)
    port = int(re.search(r":(\d+)$", process.stdout.readline().strip()).group(1))
    return process, port


def summary(values):
    if not values:
        return None
    return {"median": statistics.median(values), "max": max(values), "min": min(values)}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--server", default="build/bin/porthos-server")
    parser.add_argument("--cycles", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--scene", choices=sorted(TARGETS), default="two_tables")
    args = parser.parse_args(argv)
    rng = random.Random(args.seed)
    process, port = start_server(args.server, args.scene)
    client = Porthos(f"http://127.0.0.1:{port}", timeout=300)
    cycles, refused, failures = [], 0, []
    planning, drives, first_cycle = {}, [], []
    try:
        while len(cycles) + len(failures) < args.cycles:
            x_range, y_range = TARGETS[args.scene][len(cycles) % len(TARGETS[args.scene])]
            target = [rng.uniform(*x_range), rng.uniform(*y_range), CAN_Z]
            try:
                pick = client.pick("can", wait=True)
            except PorthosError as error:
                failures.append({"stage": "pick (refused)", "error": str(error)})
                break  # the last place left it where no grasp is reachable: stop
            if pick["status"] != "succeeded":
                failures.append({"stage": "pick", "error": pick.get("error")})
                break  # where the can is now is unknown: stop
            try:
                place = client.place("can", target, wait=True)
            except PorthosError as error:
                refused += 1  # out of reach: put it back where it was, draw another
                client.place("can", pick_origin(pick, client), wait=True)
                continue
            if place["status"] != "succeeded":
                failures.append({"stage": "place", "error": place.get("error"), "target": target,
                                 "stages": place["result"]["stages"]})
                break
            for job in (pick, place):
                for stage in job["result"]["stages"]:
                    if stage["planning_time"] > 0:
                        planning.setdefault(stage["name"], []).append(stage["planning_time"] * 1000)
                    if stage["name"] == "drive":
                        drives.append(stage["figures"]["position_error"])
                    if stage["name"] == "base placement":
                        planning.setdefault("base placement", []).append(stage["figures"]["search_time"] * 1000)
            if not first_cycle:
                first_cycle = [{"task": name, "stage": stage["name"], "status": stage["status"],
                                "planning_ms": stage["planning_time"] * 1000,
                                "moving_s": stage["execution_time"],
                                "sim_s": stage["sim_time_end"] - stage["sim_time_start"]}
                               for name, job in (("pick", pick), ("place", place))
                               for stage in job["result"]["stages"]]
            figures = place["result"]["figures"]
            cycles.append({"sim_time": pick["result"]["figures"]["sim_time"] + figures["sim_time"],
                           "error_xy": figures["placement_error_xy"],
                           "error_z": figures["placement_error_z"], "tilt": figures["tilt"]})
    finally:
        client.close()
        process.terminate()
        process.wait(timeout=10)
    attempted = len(cycles) + len(failures)
    print(json.dumps({
        "cycles": attempted,
        "succeeded": len(cycles),
        "success_rate": len(cycles) / attempted if attempted else 0.0,
        "failures": failures,
        "scene": args.scene,
        "targets_refused_out_of_reach": refused,
        "drives": len(drives),
        "drive_position_error_mm": summary([d * 1000 for d in drives]),
        "sim_time_per_cycle_s": summary([c["sim_time"] for c in cycles]),
        "placement_error_xy_mm": summary([c["error_xy"] * 1000 for c in cycles]),
        "placement_error_z_mm": summary([c["error_z"] * 1000 for c in cycles]),
        "tilt_rad": summary([c["tilt"] for c in cycles]),
        "planning_ms_per_stage": {name: summary(v) for name, v in sorted(planning.items())},
        "first_cycle": first_cycle,
    }, indent=1))
    return 0 if not failures else 1


def pick_origin(pick, client):
    """Where the can stood before the pick: its position now, lifted by the task's 5 cm."""
    can = next(o for o in client.scene()["objects"] if o["name"] == "can")
    x, y, _ = can["pose"]["position"]
    return [x, y, CAN_Z]


if __name__ == "__main__":
    sys.exit(main())
