#!/usr/bin/env python3
"""Live stream figures (docs/BENCHMARKS.md): for 1, 4 and 16 clients of GET /v1/stream (state at
50 Hz each, plus the same number of Foxglove clients subscribed to every channel for the last
run), the state rate each client gets and the real-time factor meanwhile; and the latency from a
step to its state message on loopback (paused server: POST /v1/sim/step, then the time until the
stream delivers that step; the reply is sent once the step's snapshot is published), at the
default rate and at 500 Hz. Prints one JSON object.

    /usr/bin/python3 bench/bench_stream.py [--server build/bin/porthos-server] [--seconds 10]
"""

import argparse
import http.client
import json
import re
import statistics
import subprocess
import threading
import time

import websocket


def start_server(binary, *args):
    process = subprocess.Popen([binary, "--port", "0", *args], stdout=subprocess.PIPE,
                               stderr=subprocess.DEVNULL, text=True)
    port = int(re.search(r":(\d+)$", process.stdout.readline().strip()).group(1))
    return process, port


def get(port, path, method="GET", body=None):
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    connection.request(method, path, body=json.dumps(body) if body is not None else None,
                       headers={"Content-Type": "application/json"} if body is not None else {})
    response = connection.getresponse()
    data = json.loads(response.read() or b"null")
    connection.close()
    return data


def stream_client(port, seconds, counts, index, stop):
    ws = websocket.create_connection(f"ws://127.0.0.1:{port}/v1/stream?topics=state&rate=50",
                                     timeout=10)
    ws.recv()  # the first, then count for `seconds`
    started = time.monotonic()
    n = 0
    while time.monotonic() - started < seconds and not stop.is_set():
        ws.recv()
        n += 1
    counts[index] = n / (time.monotonic() - started)
    ws.close()


def foxglove_client(port, stop, images):
    """Subscribes to every channel (the Kinect images at their default 5 Hz included) and
    appends the rate of /kinect/depth frames it got to `images`."""
    ws = websocket.create_connection(f"ws://127.0.0.1:{port}/v1/foxglove",
                                     subprotocols=["foxglove.websocket.v1"], timeout=10)
    ws.recv()
    channels = json.loads(ws.recv())["channels"]
    ws.send(json.dumps({"op": "subscribe", "subscriptions": [
        {"id": k, "channelId": c["id"]} for k, c in enumerate(channels)]}))
    depth = next(k for k, c in enumerate(channels) if c["topic"] == "/kinect/depth")
    frames, first, last = 0, None, None
    while not stop.is_set():
        frame = ws.recv()
        if isinstance(frame, bytes) and frame[0] == 1 and int.from_bytes(frame[1:5], "little") == depth:
            frames += 1
            last = time.monotonic()
            first = first or last
    images.append((frames - 1) / (last - first) if frames > 1 else 0.0)
    ws.close()


def run_clients(binary, clients, seconds, foxglove):
    process, port = start_server(binary)
    try:
        time.sleep(2)  # the OctoMap's first frames
        counts = [0.0] * clients
        stop = threading.Event()
        threads = [threading.Thread(target=stream_client, args=(port, seconds, counts, k, stop))
                   for k in range(clients)]
        images = []
        threads += [threading.Thread(target=foxglove_client, args=(port, stop, images))
                    for _ in range(clients if foxglove else 0)]
        for t in threads:
            t.start()
        rtf = []
        started = time.monotonic()
        while time.monotonic() - started < seconds:
            time.sleep(1.0)
            rtf.append(get(port, "/v1/state")["real_time_factor"])
        stop.set()
        for t in threads:
            t.join(timeout=30)
        return {"clients": clients, "foxglove_clients": clients if foxglove else 0,
                "state_rate_hz_min": round(min(counts), 1),
                "state_rate_hz_mean": round(sum(counts) / clients, 1),
                "rtf_min": round(min(rtf[1:]), 3), "rtf_mean": round(sum(rtf[1:]) / len(rtf[1:]), 3),
                "kinect_depth_hz_per_foxglove_client": [round(r, 1) for r in images]}
    finally:
        process.terminate()
        process.wait(timeout=15)


def latency(binary, rate, samples=200):
    process, port = start_server(binary, "--paused")
    try:
        ws = websocket.create_connection(
            f"ws://127.0.0.1:{port}/v1/stream?topics=state&rate={rate}", timeout=10)
        ws.recv()
        out = []
        for _ in range(samples):
            step = get(port, "/v1/sim/step", "POST", {"steps": 1})
            sent = time.perf_counter()
            target = step["sim_time"] if isinstance(step, dict) and "sim_time" in step else None
            while True:
                data = json.loads(ws.recv())["data"]
                if target is None or data["sim_time"] >= target - 1e-9:
                    break
            out.append((time.perf_counter() - sent) * 1e3)
        ws.close()
        out.sort()
        return {"rate_hz": rate, "median_ms": round(statistics.median(out), 2),
                "p99_ms": round(out[int(0.99 * len(out)) - 1], 2)}
    finally:
        process.terminate()
        process.wait(timeout=15)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--server", default="build/bin/porthos-server")
    parser.add_argument("--seconds", type=float, default=10.0)
    args = parser.parse_args()
    figures = {"runs": [run_clients(args.server, n, args.seconds, False) for n in (1, 4, 16)]}
    figures["runs"].append(run_clients(args.server, 2, args.seconds, True))
    figures["latency"] = [latency(args.server, 50), latency(args.server, 500)]
    print(json.dumps(figures, indent=2))


if __name__ == "__main__":
    main()
