#!/usr/bin/env python3
"""Bounded load test on loopback (docs/RELIABILITY.md): wrk hammers GET /v1/state while the
robot executes (arm trajectories back and forth), the OctoMap integrates at 10 Hz and planning
saturates the worker (back-to-back PRMstar plans, the queue kept full). Prints one JSON object:
wrk's throughput and latency, the real-time factor seen meanwhile, and every error count.

    /usr/bin/python3 bench/reliability/loadtest.py [--server build/bin/porthos-server]
        [--seconds 30] [--connections 16]
"""

import argparse
import http.client
import json
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def start_server(binary, *args):
    process = subprocess.Popen([binary, "--port", "0", *args], stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, text=True)
    line = process.stdout.readline()
    port = int(re.search(r":(\d+)$", line.strip()).group(1))
    return process, port


def call(port, method, path, body=None):
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    headers = {"Content-Type": "application/json"} if body is not None else {}
    connection.request(method, path, body=json.dumps(body) if body is not None else None,
                       headers=headers)
    response = connection.getresponse()
    data = response.read()
    connection.close()
    return response.status, data


class Background:
    def __init__(self):
        self.stop = threading.Event()
        self.counts = {}
        self.lock = threading.Lock()

    def count(self, what, status):
        with self.lock:
            key = f"{what}:{status}"
            self.counts[key] = self.counts.get(key, 0) + 1

    def run(self, target):
        thread = threading.Thread(target=target, daemon=True)
        thread.start()
        return thread


def executions(port, bg):
    state = json.loads(call(port, "GET", "/v1/state")[1])
    q = state["joints"]["wrist_roll"]["position"]
    sign = 1
    while not bg.stop.is_set():
        points = [{"t": 0.1 * k, "positions": [q + sign * 0.05 * k]} for k in range(11)]
        status, _ = call(port, "POST", "/v1/execute", {"trajectory": {
            "joint_names": ["wrist_roll"], "points": points}, "wait": True})
        bg.count("execute", status)
        q += sign * 0.5
        sign = -sign


def planning(port, bg):
    while not bg.stop.is_set():
        status, _ = call(port, "POST", "/v1/plan", {"goal": {"joints": {"elbow_pitch": 0.4}},
                                                    "planner": "PRMstar", "timeout": 2.0})
        bg.count("plan", status)
        if status == 429:
            time.sleep(0.2)


def rtf_monitor(port, bg, samples):
    while not bg.stop.is_set():
        state = json.loads(call(port, "GET", "/v1/state")[1])
        samples.append(state["real_time_factor"])
        time.sleep(0.5)


def wrk(port, seconds, connections):
    out = subprocess.run(["wrk", "-t2", f"-c{connections}", f"-d{seconds}s", "--latency",
                          f"http://127.0.0.1:{port}/v1/state"], capture_output=True, text=True)
    text = out.stdout
    figures = {"requests_per_s": float(re.search(r"Requests/sec:\s+([\d.]+)", text).group(1))}
    for pct in ("50", "99"):
        m = re.search(rf"\s{pct}%\s+([\d.]+)(us|ms|s)", text)
        value, unit = float(m.group(1)), m.group(2)
        figures[f"p{pct}_ms"] = value / 1000 if unit == "us" else value * 1000 if unit == "s" else value
    errors = re.search(r"Non-2xx or 3xx responses: (\d+)", text)
    figures["non_2xx"] = int(errors.group(1)) if errors else 0
    socket_errors = re.search(r"Socket errors: (.*)", text)
    figures["socket_errors"] = socket_errors.group(1) if socket_errors else "none"
    return figures


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", default=str(REPO / "build" / "bin" / "porthos-server"))
    parser.add_argument("--seconds", type=int, default=30)
    parser.add_argument("--connections", type=int, default=16)
    args = parser.parse_args()
    process, port = start_server(args.server, "--scene", "table_can", "--octomap-rate", "10",
                                 "--planning-queue", "4")
    bg = Background()
    rtf = []
    threads = [bg.run(lambda: executions(port, bg)), bg.run(lambda: planning(port, bg)),
               bg.run(lambda: rtf_monitor(port, bg, rtf))]
    time.sleep(2.0)
    figures = wrk(port, args.seconds, args.connections)
    bg.stop.set()
    for t in threads:
        t.join(timeout=30)
    stats = json.loads(call(port, "GET", "/v1/octomap/stats")[1])
    alive = process.poll() is None
    process.terminate()
    code = process.wait(timeout=15)
    result = {"wrk": figures, "connections": args.connections, "seconds": args.seconds,
              "rtf_min": min(rtf[2:]) if len(rtf) > 2 else None,
              "rtf_mean": sum(rtf[2:]) / max(1, len(rtf) - 2),
              "octomap_frames": stats["frames_integrated"],
              "background_requests": bg.counts, "server_alive": alive, "exit_code": code}
    print(json.dumps(result, indent=1))
    return 0 if alive and code == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
