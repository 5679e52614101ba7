#!/usr/bin/python3
"""Pick and place with the Python client (standard library only): pick an object, put it down
somewhere else, print each stage and the final placement error.

    /usr/bin/python3 clients/examples/pick_and_place.py --url http://127.0.0.1:8080 \\
        --object can --to 0.10 2.28 0.44

Against a server started with `--scene two_tables`: the can stands on a table 1.8 m ahead, out of
the arm's reach, so the pick drives there first; the default place is on the other table, 2.3 m
to the left, so the place drives again, carrying the can. The place position is where the
object's centre should end, upright on a table. With `--scene table_pick` (the lab's can on the
thesis table) try `--to 0.50 -0.08 0.44`: everything is in reach and the base stays put."""

import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
from porthos_client import Porthos, PorthosError  # noqa: E402


def print_stages(job):
    for stage in job["result"]["stages"]:
        figures = ", ".join(f"{k} {v:.3f}" for k, v in sorted(stage["figures"].items()))
        print(f"  {stage['name']:<14} {stage['status']:<9} planning {stage['planning_time'] * 1000:6.1f} ms"
              f"  moving {stage['execution_time']:5.2f} s  {figures}  {stage['error']}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--url", default="http://127.0.0.1:8080")
    parser.add_argument("--object", default="can")
    parser.add_argument("--to", nargs=3, type=float, default=[0.10, 2.28, 0.44], metavar=("X", "Y", "Z"))
    parser.add_argument("--timeout", type=float, default=60.0,
                        help="s of simulated time each task may take (default 60; at --rtf max the "
                             "time its checks take on a slow machine passes in the simulation too)")
    args = parser.parse_args(argv)
    client = Porthos(args.url)
    try:
        for name, run in (("pick", lambda: client.pick(args.object, timeout=args.timeout)),
                          ("place", lambda: client.place(args.object, args.to, timeout=args.timeout))):
            # Polled, not held open with "wait": the task's own timeout bounds how long it runs.
            job = client.wait_job(run()["id"], timeout=None)
            print(f"{name}: {job['status']} in {job['result']['figures']['sim_time']:.2f} s (simulated)")
            print_stages(job)
            if job["status"] != "succeeded":
                print(f"{name} failed: {job.get('error')}", file=sys.stderr)
                return 1
    except PorthosError as error:
        print(f"refused: {error}", file=sys.stderr)
        return 2
    figures = job["result"]["figures"]
    print(f"placed {args.object}: {figures['placement_error_xy'] * 1000:.1f} mm from the target in x, y; "
          f"tilt {figures['tilt']:.3f} rad")
    return 0


if __name__ == "__main__":
    sys.exit(main())
