#!/usr/bin/python3
"""The thesis's experiment 2 with the Python client: the base drives around a cylinder, from
home (0, 0, 0) to the far side, (1.8, 0.55, pi/2), printing the plan, the execution and how close
the base came to the cylinder.

    porthos-server --scene cylinder --no-octomap &
    /usr/bin/python3 clients/examples/drive_around.py --url http://127.0.0.1:8080 \\
        --planner RRT --seed 3 --controller smooth

The base is planned (POST /v1/plan, group base: OMPL's control planners over (v, omega), as the
thesis did), the plan is executed by the chosen base controller (POST /v1/execute; smooth
tracks the timed path, waypoint is the thesis's executor), and the execution's trace
(GET /v1/jobs/{id}/trace: desired and actual x, y, theta) gives the closest approach to the
cylinder. Exit status 0 when the base ended within --tolerance of the goal without touching
anything, 1 otherwise, 2 when the server refused a request."""

import argparse
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
from porthos_client import Porthos, PorthosError, UnreachableError  # noqa: E402

GOAL = (1.8, 0.55, math.pi / 2)  # the thesis's goal, behind the cylinder


def find_cylinder(client, name):
    """(x, y, radius) of the scene's cylinder obstacle."""
    for obj in client.scene()["objects"]:
        for shape in obj["shapes"]:
            if shape["type"] == "cylinder" and (name is None or obj["name"] == name):
                return shape["position"][0], shape["position"][1], shape["radius"]
    raise SystemExit(f"no cylinder {name or ''} in scene {client.scene()['scene']} "
                     "(start the server with --scene cylinder)")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--url", default="http://127.0.0.1:8080")
    parser.add_argument("--token")
    parser.add_argument("--goal", nargs=3, type=float, default=GOAL, metavar=("X", "Y", "THETA"))
    parser.add_argument("--planner", default="RRT")
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--controller", choices=("smooth", "waypoint"), default="smooth")
    parser.add_argument("--obstacle", default="cylinder_obstacle", help="the cylinder's object name")
    parser.add_argument("--tolerance", type=float, default=0.05, help="m from the goal")
    args = parser.parse_args(argv)
    client = Porthos(args.url, timeout=300, token=args.token)
    try:
        cx, cy, radius = find_cylinder(client, args.obstacle)
        print(f"cylinder: centre ({cx:.2f}, {cy:.2f}), radius {radius:.2f} m")
        client.reset()
        plan = client.plan_base(*args.goal, planner=args.planner, seed=args.seed, wait=True)
        if plan["status"] != "succeeded":
            print(f"planning {plan['status']}: {plan.get('error')}", file=sys.stderr)
            return 1
        result = plan["result"]
        print(f"plan {plan['id']}: {result['planner']} in {result['planning_time'] * 1000:.0f} ms, "
              f"{result['path_states']} states, {result['path_length']:.2f} m, "
              f"{result['trajectory']['duration']:.1f} s timed")
        job = client.execute(plan=plan["id"], controller=args.controller, wait=True)
        done = job.get("result") or {}
        trace = client.full_trace(job["id"])
    except UnreachableError as error:
        print(f"server unreachable: {error}", file=sys.stderr)
        return 4
    except PorthosError as error:
        print(f"refused: {error}", file=sys.stderr)
        return 2
    finally:
        client.close()
    closest = min(math.hypot(x - cx, y - cy) for x, y, _ in trace["actual"])
    print(f"execution {job['id']} ({args.controller}): {job['status']}" +
          (f", {job['error']}" if job.get("error") else ""))
    pose = done.get("final_pose")
    if pose is None:
        return 1
    error = math.hypot(pose["x"] - args.goal[0], pose["y"] - args.goal[1])
    print(f"  ended at ({pose['x']:.3f}, {pose['y']:.3f}, {pose['theta']:.3f}): {error * 1000:.1f} mm "
          f"and {done['yaw_error']:.3f} rad from the goal after {done['duration']:.1f} s (simulated)")
    print(f"  cross-track error max {done['max_cross_track_error']:.3f} m, "
          f"rms {done['rms_cross_track_error']:.3f} m")
    print(f"  closest approach: base centre {closest:.2f} m from the cylinder's axis "
          f"({closest - radius:.2f} m from its surface); contacts: {done['contacts'] or 'none'}")
    ok = job["status"] == "succeeded" and error <= args.tolerance and not done["contacts"]
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
