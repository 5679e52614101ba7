#!/usr/bin/env python3
"""Bounded soak (docs/RELIABILITY.md): random valid and invalid requests from several clients
for MINUTES, against one server in the table_can scene, with the server's memory (RSS), open
file descriptors and thread count sampled at the start and the end. Prints one JSON object with
the counts by status, the resource figures and whether the server stayed alive; exits non-zero
on a dropped connection, a 5xx other than 503, or a dead server.

    /usr/bin/python3 bench/reliability/soak.py [--minutes 20] [--clients 4]
"""

import argparse
import http.client
import json
import os
import random
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]

GOOD = [
    ("GET", "/v1/state", None), ("GET", "/v1/health", None), ("GET", "/v1/jobs", None),
    ("GET", "/v1/events", None), ("GET", "/v1/scene", None), ("GET", "/v1/octomap/stats", None),
    ("GET", "/v1/render?kind=depth&width=160&height=120", None),
    ("POST", "/v1/base/velocity", {"v": 0.1, "omega": 0.2, "duration": 0.5}),
    ("POST", "/v1/arm/joints", {"positions": {"wrist_pitch": 0.2}}),
    ("POST", "/v1/gripper", {"command": "open"}),
    ("POST", "/v1/plan", {"goal": {"joints": {"elbow_pitch": 0.5}}, "timeout": 1.0}),
    ("POST", "/v1/plan", {"group": "base", "goal": {"pose2d": {"x": -0.5, "y": 0.3, "theta": 0}},
                          "base": {"mode": "dubins"}, "timeout": 1.0}),
    ("POST", "/v1/collision/check", {"joints": {"elbow_pitch": 1.0}}),
    ("POST", "/v1/ik", {"pose": {"position": [0.4, 0.0, 0.4]}}),
    ("POST", "/v1/scene/objects", {"name": "soak", "shape": {"type": "box", "size": [0.1, 0.1, 0.1]},
                                   "pose": {"position": [2.0, 2.0, 0.05]}}),
    ("DELETE", "/v1/scene/objects/soak", None),
]
BAD = [
    ("GET", "/%FF", None), ("GET", "/v1/jobs/%C3%28", None), ("GET", "/v1/nothing", None),
    ("POST", "/v1/base/velocity", "{\"v\": 9"), ("POST", "/v1/base/velocity", {"v": 9, "omega": 0}),
    ("POST", "/v1/plan", {"goal": {}}), ("POST", "/v1/plan", {"group": "base", "goal": {
        "pose2d": {"x": 1, "y": 0, "theta": 90}}}),
    ("PUT", "/v1/octomap/config", {"resolution": 0.001}), ("POST", "/v1/sim/step", {"steps": 5}),
    ("POST", "/v1/execute", {"plan": "job-999999"}), ("DELETE", "/v1/jobs/job-999999", None),
]


def proc_figures(pid):
    status = Path(f"/proc/{pid}/status").read_text()
    rss = int(re.search(r"VmRSS:\s+(\d+)", status).group(1))
    threads = int(re.search(r"Threads:\s+(\d+)", status).group(1))
    return {"rss_mb": round(rss / 1024, 1), "threads": threads,
            "fds": len(os.listdir(f"/proc/{pid}/fd"))}


def client(port, deadline, counts, failures, seed):
    rng = random.Random(seed)
    while time.monotonic() < deadline:
        method, path, body = rng.choice(GOOD if rng.random() < 0.7 else BAD)
        if isinstance(body, dict):
            body = json.dumps(body)
        if rng.random() < 0.05 and method == "POST":
            body = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 200)))
        connection = http.client.HTTPConnection("127.0.0.1", port, timeout=120)
        try:
            headers = {"Content-Type": "application/json"} if body is not None else {}
            connection.request(method, path, body=body, headers=headers)
            response = connection.getresponse()
            response.read()
            status = response.status
        except Exception as error:  # a dropped connection is a failure, counted and reported
            failures.append(f"{method} {path}: {error!r}")
            status = "dropped"
        finally:
            connection.close()
        counts[status] = counts.get(status, 0) + 1
        if status != "dropped" and status >= 500 and status != 503:
            failures.append(f"{method} {path}: {status}")


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", default=str(REPO / "build" / "bin" / "porthos-server"))
    parser.add_argument("--minutes", type=float, default=20)
    parser.add_argument("--clients", type=int, default=4)
    args = parser.parse_args()
    process = subprocess.Popen([args.server, "--port", "0", "--scene", "table_can"],
                               stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    port = int(re.search(r":(\d+)$", process.stdout.readline().strip()).group(1))
    time.sleep(2.0)
    start = proc_figures(process.pid)
    deadline = time.monotonic() + args.minutes * 60
    counts, failures = {}, []
    threads = [threading.Thread(target=client, args=(port, deadline, counts, failures, i))
               for i in range(args.clients)]
    for t in threads:
        t.start()
    middle = None
    while any(t.is_alive() for t in threads):
        time.sleep(5)
        if middle is None and time.monotonic() > deadline - args.minutes * 30:
            middle = proc_figures(process.pid)
    for t in threads:
        t.join()
    end = proc_figures(process.pid) if process.poll() is None else None
    alive = process.poll() is None
    process.terminate()
    code = process.wait(timeout=20)
    result = {"minutes": args.minutes, "clients": args.clients,
              "requests": sum(counts.values()), "by_status": {str(k): v for k, v in counts.items()},
              "failures": failures[:20], "failure_count": len(failures),
              "start": start, "middle": middle, "end": end,
              "server_alive": alive, "exit_code": code}
    print(json.dumps(result, indent=1))
    return 0 if alive and code == 0 and not failures else 1


if __name__ == "__main__":
    sys.exit(main())
