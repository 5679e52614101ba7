#!/usr/bin/env python3
"""Python client of the Porthos simulation server (standard library only).

As a library:
    from porthos_client import Porthos
    robot = Porthos("http://127.0.0.1:8080")
    robot.drive(0.3, 0.0, duration=2.0)
    print(robot.state()["base"]["pose"])

As a command:
    porthos_client.py state
    porthos_client.py drive 0.3 0.2 --duration 2
    porthos_client.py arm elbow_pitch=0.5 shoulder_pitch=0.3
    porthos_client.py gripper open
    porthos_client.py pause; porthos_client.py step 500; porthos_client.py reset
"""

import argparse
import http.client
import json
import sys
import time
from urllib.parse import urlencode, urlsplit


class PorthosError(Exception):
    """An error answer of the server: HTTP status, error code and message."""

    def __init__(self, status, code, message):
        super().__init__(f"{status} {code}: {message}")
        self.status = status
        self.code = code
        self.message = message


class Porthos:
    """One keep-alive connection to a server."""

    def __init__(self, url="http://127.0.0.1:8080", timeout=60.0):
        parts = urlsplit(url)
        self.host = parts.hostname or "127.0.0.1"
        self.port = parts.port or 80
        self.timeout = timeout
        self._connection = None

    # -- transport --------------------------------------------------------------------------
    def request(self, method, path, body=None, query=None, raw=None, content_type=None):
        """Sends one request; returns the decoded JSON (or bytes for non-JSON answers)."""
        if query:
            path = f"{path}?{urlencode(query)}"
        data = raw if raw is not None else (None if body is None else json.dumps(body).encode())
        headers = {}
        if data is not None:
            headers["Content-Type"] = content_type or "application/json"
        for attempt in range(2):
            if self._connection is None:
                self._connection = http.client.HTTPConnection(self.host, self.port,
                                                              timeout=self.timeout)
            try:
                self._connection.request(method, path, body=data, headers=headers)
                response = self._connection.getresponse()
                payload = response.read()
                break
            except (http.client.HTTPException, ConnectionError):
                self._connection.close()
                self._connection = None
                if attempt:
                    raise
        kind = response.getheader("Content-Type", "")
        if response.status >= 400:
            try:
                error = json.loads(payload)["error"]
                raise PorthosError(response.status, error["code"], error["message"])
            except (ValueError, KeyError):
                raise PorthosError(response.status, "http", payload.decode(errors="replace"))
        return json.loads(payload) if kind.startswith("application/json") else payload

    def close(self):
        if self._connection is not None:
            self._connection.close()
            self._connection = None

    # -- reading ----------------------------------------------------------------------------
    def health(self):
        return self.request("GET", "/v1/health")

    def robot(self):
        return self.request("GET", "/v1/robot")

    def state(self):
        return self.request("GET", "/v1/state")

    # -- commanding -------------------------------------------------------------------------
    def drive(self, v, omega, duration=None):
        body = {"v": v, "omega": omega}
        if duration is not None:
            body["duration"] = duration
        return self.request("POST", "/v1/base/velocity", body)

    def stop_base(self):
        return self.drive(0.0, 0.0)

    def arm(self, positions, velocity_scale=None):
        body = {"positions": dict(positions)}
        if velocity_scale is not None:
            body["velocity_scale"] = velocity_scale
        return self.request("POST", "/v1/arm/joints", body)

    def gripper(self, command=None, opening=None):
        body = {"command": command} if command is not None else {"opening": opening}
        return self.request("POST", "/v1/gripper", body)

    def control(self, **config):
        return self.request("PUT", "/v1/control", config)

    # -- simulation -------------------------------------------------------------------------
    def pause(self):
        return self.request("POST", "/v1/sim/pause")

    def resume(self):
        return self.request("POST", "/v1/sim/resume")

    def step(self, steps=1):
        return self.request("POST", "/v1/sim/step", {"steps": steps})

    def reset(self, keyframe=None):
        return self.request("POST", "/v1/sim/reset", {} if keyframe is None else
                            {"keyframe": keyframe})

    def rate(self, rtf):
        return self.request("PUT", "/v1/sim/rate", {"rtf": rtf})

    # -- helpers ----------------------------------------------------------------------------
    def wait_until(self, predicate, timeout=30.0, interval=0.05):
        """Polls the state until predicate(state) is true; returns that state."""
        deadline = time.monotonic() + timeout
        while True:
            state = self.state()
            if predicate(state):
                return state
            if time.monotonic() > deadline:
                raise TimeoutError("condition not met within %.1f s" % timeout)
            time.sleep(interval)


def _number_or_max(text):
    return text if text == "max" else float(text)


def main(argv=None):
    parser = argparse.ArgumentParser(description="Porthos simulation server client")
    parser.add_argument("--url", default="http://127.0.0.1:8080")
    commands = parser.add_subparsers(dest="command", required=True)
    for name in ("health", "robot", "state", "pause", "resume"):
        commands.add_parser(name)
    drive = commands.add_parser("drive", help="base velocity command")
    drive.add_argument("v", type=float)
    drive.add_argument("omega", type=float)
    drive.add_argument("--duration", type=float)
    arm = commands.add_parser("arm", help="arm hold targets: joint=value ...")
    arm.add_argument("targets", nargs="+")
    arm.add_argument("--velocity-scale", type=float)
    gripper = commands.add_parser("gripper", help="open | close | opening in metres")
    gripper.add_argument("what")
    step = commands.add_parser("step")
    step.add_argument("steps", type=int, nargs="?", default=1)
    reset = commands.add_parser("reset")
    reset.add_argument("keyframe", nargs="?")
    rate = commands.add_parser("rate", help="real-time factor or 'max'")
    rate.add_argument("rtf", type=_number_or_max)
    args = parser.parse_args(argv)

    client = Porthos(args.url)
    try:
        if args.command == "drive":
            result = client.drive(args.v, args.omega, args.duration)
        elif args.command == "arm":
            positions = {}
            for item in args.targets:
                name, _, value = item.partition("=")
                positions[name] = float(value)
            result = client.arm(positions, args.velocity_scale)
        elif args.command == "gripper":
            result = (client.gripper(command=args.what) if args.what in ("open", "close")
                      else client.gripper(opening=float(args.what)))
        elif args.command == "step":
            result = client.step(args.steps)
        elif args.command == "reset":
            result = client.reset(args.keyframe)
        elif args.command == "rate":
            result = client.rate(args.rtf)
        else:
            result = getattr(client, args.command)()
    except PorthosError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
