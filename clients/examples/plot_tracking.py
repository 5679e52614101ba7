#!/usr/bin/python3
"""One tracking figure with the Python client: plan and execute an arm motion, fetch the
execution's trace and plot one joint's desired and actual positions over time to a PNG.

    /usr/bin/python3 clients/examples/plot_tracking.py tracking.png --url http://127.0.0.1:8080 \\
        --goal shoulder_pitch=0.8 elbow_pitch=-0.6 --joint shoulder_pitch --arm-mode thesis

Like the thesis's figures 4.1-4.8 (scripts/reproduce/tracking.py draws them all). The arm is
planned from where it stands (POST /v1/plan, wait), executed (POST /v1/execute, wait) with the
controllers' `arm_mode` (feedforward, the default, or thesis: its PIDs alone), and the trace
(GET /v1/jobs/{id}/trace, 50 Hz) is plotted with matplotlib (Agg: no display needed). Prints the
sample count and the joint's largest tracking error."""

import argparse
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1]))
from porthos_client import Porthos, PorthosError  # noqa: E402


def joint_targets(items):
    targets = {}
    for item in items:
        name, _, value = item.partition("=")
        targets[name] = float(value)
    return targets


def plot(path, trace, joint, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    j = trace["joints"].index(joint)
    t0 = trace["time"][0]
    times = [t - t0 for t in trace["time"]]
    figure, axes = plt.subplots(figsize=(8, 5), dpi=100)
    # Desired dashed over actual: both stay visible where they agree.
    axes.plot(times, [row[j] for row in trace["actual"]], color="C1", linewidth=2.5, label="actual")
    axes.plot(times, [row[j] for row in trace["desired"]], "--", color="C0", label="desired")
    axes.set_xlabel("time (s, simulated)")
    axes.set_ylabel(f"{joint} (rad)")
    axes.set_title(title)
    axes.grid(True, alpha=0.3)
    axes.legend()
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", help="the PNG to write")
    parser.add_argument("--url", default="http://127.0.0.1:8080")
    parser.add_argument("--token")
    parser.add_argument("--goal", nargs="+", default=["shoulder_pitch=0.8", "elbow_pitch=-0.6"],
                        metavar="JOINT=RAD")
    parser.add_argument("--joint", default="shoulder_pitch", help="the joint to plot")
    parser.add_argument("--arm-mode", choices=("feedforward", "thesis"))
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    client = Porthos(args.url, timeout=120, token=args.token)
    try:
        if args.arm_mode:
            client.control(arm_mode=args.arm_mode)
        mode = client.control()["arm_mode"]
        plan = client.plan(joints=joint_targets(args.goal), seed=args.seed, wait=True)
        if plan["status"] != "succeeded":
            print(f"planning {plan['status']}: {plan.get('error')}", file=sys.stderr)
            return 1
        job = client.execute(plan=plan["id"], wait=True)
        if job["status"] != "succeeded":
            print(f"execution {job['status']}: {job.get('error')}", file=sys.stderr)
            return 1
        trace = client.full_trace(job["id"])
    except PorthosError as error:
        print(f"refused: {error}", file=sys.stderr)
        return 2
    finally:
        client.close()
    if args.joint not in trace["joints"]:
        print(f"no joint {args.joint} in the trace ({', '.join(trace['joints'])})", file=sys.stderr)
        return 1
    j = trace["joints"].index(args.joint)
    worst = max(abs(d[j] - a[j]) for d, a in zip(trace["desired"], trace["actual"]))
    plot(args.out, trace, args.joint, f"{args.joint}: desired vs actual (arm_mode {mode}, {job['id']})")
    print(f"{job['id']}: {len(trace['time'])} samples over {trace['time'][-1] - trace['time'][0]:.2f} s; "
          f"{args.joint} max tracking error {worst:.4f} rad; figure {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
