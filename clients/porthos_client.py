#!/usr/bin/env python3
"""Python client of the Porthos simulation server: one file, standard library only.

As a library:
    from porthos_client import Porthos, PorthosError
    robot = Porthos("http://127.0.0.1:8080", token=None)
    robot.drive(0.3, 0.0, duration=2.0)
    print(robot.state()["base"]["pose"])

    job = robot.plan(joints={"elbow_pitch": 0.5}, wait=True)
    robot.execute(plan=job["id"], wait=True)
    for message in robot.stream(topics=["state"], rate=5):   # the /v1/stream WebSocket
        print(message["data"]["sim_time"])

  Errors are typed: PorthosError (.status, .code, .message) and its subclasses RefusedError (the
  server answered 4xx), ServerError (5xx), UnreachableError (no connection, or it dropped; status
  None), JobFailedError (.job: wait_job(..., check=True) on a failed or canceled job) and
  JobTimeoutError (.job; also a TimeoutError). Only GET requests are retried, once, when the
  connection drops (e.g. a keep-alive connection the server closed); POST, PUT and DELETE are
  never sent twice: a dropped connection there is an UnreachableError, since the server may or
  may not have acted on it. A connection idle for more than 10 s is replaced before the next
  request (the server closes idle ones after 15 s); that is not a retry.

As a command (the server from --url or PORTHOS_URL, default http://127.0.0.1:8080; the bearer
token from --token or PORTHOS_TOKEN):
    porthos_client.py state
    porthos_client.py --json state | jq .base.pose            # compact one-line JSON
    porthos_client.py drive 0.3 0.2 --duration 2
    porthos_client.py arm elbow_pitch=0.5 shoulder_pitch=-0.3
    porthos_client.py gripper open
    porthos_client.py pause; porthos_client.py step 500; porthos_client.py reset
    porthos_client.py render --kind depth --out depth.png    # (or: snapshot ...)
    porthos_client.py pointcloud --stride 4 --out cloud.pcd
    porthos_client.py octomap --out map.bt                     # or map.ot
    porthos_client.py plan elbow_pitch=0.5 --execute
    porthos_client.py plan --position 0.45,0.18,0.44 --orientation -0.5,-0.5,0.5,-0.5 --execute
    porthos_client.py plan-cartesian --waypoint 0,0.06,0 --frame tool --execute
    porthos_client.py plan-base 1.8 0.55 1.5708 --planner RRT --seed 3 --execute smooth
    porthos_client.py ik --position 0.45406,0.18,0.4447 --orientation -0.5,-0.5,0.5,-0.5
    porthos_client.py check elbow_pitch=1.0
    porthos_client.py pick can; porthos_client.py place can 0.50 -0.08 0.44
    porthos_client.py jobs; porthos_client.py job job-3; porthos_client.py cancel job-3
    porthos_client.py wait job-3 --timeout 60; porthos_client.py trace job-4
    porthos_client.py scene add crate --box 0.2,0.2,0.2 --position 1.5,-0.8,0.1
    porthos_client.py scene export --out mine.scene; porthos_client.py scene import mine.scene
    porthos_client.py scene remove crate; porthos_client.py attach box1; porthos_client.py detach box1
    porthos_client.py stream --topics state --rate 5 --count 10  # one JSON line per message

  Every command prints JSON on stdout (pretty; --json: compact, one line) and a short summary
  on stderr (-q: none). Errors print {"error": {"status", "code", "message"}} on stdout and the
  server's message on stderr. Files: --out PATH, or --out - for the raw bytes on stdout (then no
  JSON). Commands that start a job (plan, execute, pick, place, ...) wait for it, polling
  GET /v1/jobs/{id}, with a progress bar on stderr when stderr is a terminal; --no-wait returns
  the queued job; --wait-timeout S stops waiting (the job goes on). Ctrl-C while waiting cancels
  the job (DELETE /v1/jobs/{id}) before exiting. A negative option value may follow its option
  (--orientation -0.5,...) or be joined to it (--orientation=-0.5,...). Global options (--url,
  --token, --json, -q) may come before or after the command.

Exit codes:
  0    success (for a command that waited on a job: the job succeeded)
  1    bad usage or a local error (unreadable file, ...)
  2    the server refused the request (HTTP 4xx; its code and message on stderr)
  3    the job failed or was canceled
  4    the server is unreachable (connection refused, timed out or dropped)
  5    the server failed (HTTP 5xx)
  6    --wait-timeout / --timeout ran out before the job finished (the job is still running)
  130  interrupted (Ctrl-C); a job being waited on was canceled first
"""

import argparse
import base64
import hashlib
import http.client
import json
import os
import re
import socket
import ssl
import struct
import sys
import time
from urllib.parse import quote, urlencode, urlsplit

DEFAULT_URL = "http://127.0.0.1:8080"
FINISHED = ("succeeded", "failed", "canceled")

EXIT_OK, EXIT_USAGE, EXIT_REFUSED, EXIT_JOB_FAILED = 0, 1, 2, 3
EXIT_UNREACHABLE, EXIT_SERVER_ERROR, EXIT_TIMEOUT, EXIT_INTERRUPTED = 4, 5, 6, 130


# -- errors -------------------------------------------------------------------------------------
class PorthosError(Exception):
    """An error: the HTTP status (None when there was no answer), error code and message."""

    def __init__(self, status, code, message):
        super().__init__(f"{status} {code}: {message}" if status else f"{code}: {message}")
        self.status = status
        self.code = code
        self.message = message

    def document(self):
        """The error as JSON for output: {"error": {"status", "code", "message"}}."""
        return {"error": {"status": self.status, "code": self.code, "message": self.message}}


class RefusedError(PorthosError):
    """The server refused the request (4xx): bad input, a conflict, an unknown name, ..."""


class ServerError(PorthosError):
    """The server failed to answer the request (5xx)."""


class UnreachableError(PorthosError):
    """No answer: the connection was refused, timed out or dropped (status None)."""

    def __init__(self, code, message):
        super().__init__(None, code, message)


class JobFailedError(PorthosError):
    """A job ended failed or canceled; .job is the finished job."""

    def __init__(self, job):
        super().__init__(None, job["status"], f"job {job['id']}: {job.get('error', job['status'])}")
        self.job = job


class JobTimeoutError(PorthosError, TimeoutError):
    """A job did not finish within the wait; .job is its last state (it goes on running)."""

    def __init__(self, job, timeout):
        super().__init__(None, "timeout",
                         f"job {job['id']} still {job['status']} after {timeout:g} s")
        self.job = job


def error_from_answer(status, payload):
    """The typed error of an HTTP error answer (the API's {"error": {"code", "message"}})."""
    try:
        error = json.loads(payload)["error"]
        code, message = error["code"], error["message"]
    except (ValueError, KeyError, TypeError):
        code, message = "http", payload.decode(errors="replace").strip()
    return (RefusedError if status < 500 else ServerError)(status, code, message)


# Connection failures after the request may have been sent: retried for GET only.
DROPPED = (ConnectionResetError, ConnectionAbortedError, BrokenPipeError, http.client.BadStatusLine,
           http.client.IncompleteRead)


class Porthos:
    """A client of one server over one keep-alive connection."""

    IDLE_RECONNECT = 10.0  # s: the server closes a keep-alive connection idle for 15 s

    def __init__(self, url=DEFAULT_URL, timeout=60.0, token=None):
        parts = urlsplit(url)
        if parts.scheme not in ("http", "https") or not parts.hostname:
            raise ValueError(f"not an http(s) URL: {url!r}")
        self.url = url
        self.secure = parts.scheme == "https"
        self.host = parts.hostname
        self.port = parts.port or (443 if self.secure else 80)
        self.prefix = parts.path.rstrip("/")
        self.timeout = timeout
        self.token = token
        self.last_headers = {}  # of the last answer (e.g. X-Sim-Time of a render)
        self._connection = None
        self._last_used = 0.0

    # -- transport --------------------------------------------------------------------------
    def _connect(self):
        kind = http.client.HTTPSConnection if self.secure else http.client.HTTPConnection
        return kind(self.host, self.port, timeout=self.timeout)

    def _exchange(self, method, path, data, headers):
        if self._connection is not None and time.monotonic() - self._last_used > self.IDLE_RECONNECT:
            self.close()
        if self._connection is None:
            self._connection = self._connect()
        self._connection.request(method, path, body=data, headers=headers)
        response = self._connection.getresponse()
        payload = response.read()
        self._last_used = time.monotonic()
        return response, payload

    def request(self, method, path, body=None, query=None, raw=None, content_type=None):
        """Sends one request; returns the decoded JSON (or bytes for other answers). Raises
        RefusedError/ServerError for an error answer, UnreachableError without one. A GET is
        sent a second time (only) when the connection drops; nothing else is ever resent."""
        target = self.prefix + path + (f"?{urlencode(query)}" if query else "")
        data = raw if raw is not None else (None if body is None else json.dumps(body).encode())
        headers = {}
        if data is not None:
            headers["Content-Type"] = content_type or "application/json"
        if self.token:
            headers["Authorization"] = f"Bearer {self.token}"
        attempts = 2 if method == "GET" else 1
        for attempt in range(1, attempts + 1):
            try:
                response, payload = self._exchange(method, target, data, headers)
                break
            except DROPPED as error:
                self.close()
                if attempt == attempts:
                    resent = "sent twice" if attempts > 1 else "not resent: it may have been applied"
                    raise UnreachableError("connection_dropped", f"{method} {path}: the connection to "
                                           f"{self.url} dropped ({error!r}; {resent})") from None
            except (OSError, http.client.HTTPException) as error:  # refused, timed out, no host
                self.close()
                reason = getattr(error, "strerror", None) or error
                raise UnreachableError("unreachable", f"{method} {path}: {self.url}: {reason}") from None
        self.last_headers = dict(response.getheaders())
        if response.status >= 400:
            raise error_from_answer(response.status, payload)
        kind = response.getheader("Content-Type", "")
        return json.loads(payload) if kind.startswith("application/json") else payload

    def close(self):
        if self._connection is not None:
            self._connection.close()
            self._connection = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    # -- reading ----------------------------------------------------------------------------
    def health(self):
        return self.request("GET", "/v1/health")

    def robot(self):
        return self.request("GET", "/v1/robot")

    def state(self):
        return self.request("GET", "/v1/state")

    def events(self, since=None):
        return self.request("GET", "/v1/events", query=None if since is None else {"since": since})

    def openapi(self):
        """The API's OpenAPI document (YAML text)."""
        return self.request("GET", "/openapi.yaml").decode()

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

    def gripper(self, command=None, opening=None, force=None):
        """Opens, closes or sets the opening (m); closing on an object, each finger presses it
        with `force` (N, default 3)."""
        body = {"command": command} if command is not None else {"opening": opening}
        if force is not None:
            body["force"] = force
        return self.request("POST", "/v1/gripper", body)

    def control(self, **config):
        """The controllers' configuration; with fields (arm_mode, ...) changes them first."""
        return self.request("PUT", "/v1/control", config) if config else \
            self.request("GET", "/v1/control")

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

    # -- perception -------------------------------------------------------------------------
    def render(self, camera="kinect", kind="rgb", **query):
        """A PNG (bytes): rgb, or depth as 16-bit millimetres."""
        return self.request("GET", "/v1/render", query={"camera": camera, "kind": kind, **query})

    def pointcloud(self, **query):
        """The Kinect's point cloud as binary PCD (bytes)."""
        return self.request("GET", "/v1/pointcloud", query=query or None)

    def octomap(self, format="bt"):
        """The live OctoMap as bytes: binary .bt (default) or full .ot."""
        return self.request("GET", "/v1/octomap", query={"format": format})

    def octomap_stats(self):
        return self.request("GET", "/v1/octomap/stats")

    def octomap_reset(self):
        return self.request("POST", "/v1/octomap/reset")

    def octomap_integrate(self):
        return self.request("POST", "/v1/octomap/integrate")

    def octomap_config(self, **config):
        return self.request("PUT", "/v1/octomap/config", config) if config else \
            self.request("GET", "/v1/octomap/config")

    def kinect_config(self, **config):
        return self.request("PUT", "/v1/kinect/config", config) if config else \
            self.request("GET", "/v1/kinect/config")

    # -- planning and execution -------------------------------------------------------------
    def plan(self, joints=None, pose=None, wait=False, **options):
        """Plans the arm to joint targets or a gripper pose ({"position": [...], "orientation":
        [x, y, z, w], "frame": "base"}); options as in the API (planner, timeout, seed, ...).
        Returns the job (with its result when wait=True)."""
        goal = {"joints": dict(joints)} if joints is not None else {"pose": pose}
        return self.request("POST", "/v1/plan", {"goal": goal, "wait": wait, **options})

    def plan_cartesian(self, waypoints, frame="base", wait=False, **options):
        """Plans a straight-line gripper motion through `waypoints` (each {"position": [...],
        optionally "orientation": [x, y, z, w]}) in `frame` (base, world, or tool: offsets from
        the gripper's pose now). Cartesian options (step, max_joint_jump, avoid_collisions,
        min_fraction) go in `cartesian`; others (collision, velocity_scale, ...) as in the API."""
        cartesian = {"waypoints": list(waypoints), "frame": frame, **options.pop("cartesian", {})}
        return self.request("POST", "/v1/plan", {"cartesian": cartesian, "wait": wait, **options})

    def plan_base(self, x, y, theta, wait=False, **options):
        """Plans the base to (x, y, theta); options as in the API (planner, timeout, seed, and
        `base`: mode, bounds, max_v, ...). Returns the job."""
        goal = {"pose2d": {"x": x, "y": y, "theta": theta}}
        return self.request("POST", "/v1/plan", {"group": "base", "goal": goal, "wait": wait, **options})

    def execute(self, plan=None, trajectory=None, wait=False, controller=None, **options):
        """Executes a succeeded plan job (its id) or an explicit arm trajectory; base plans take a
        `controller` (smooth or waypoint) and `base` options (position_tolerance, ...)."""
        body = {"plan": plan} if plan is not None else {"trajectory": trajectory}
        body["wait"] = wait
        if controller is not None:
            body["controller"] = controller
        return self.request("POST", "/v1/execute", {**body, **options})

    def job(self, job_id, fields=None):
        """One job; fields (servers that have it): e.g. "-result.trajectory,-request"."""
        return self.request("GET", f"/v1/jobs/{quote(job_id, safe='')}",
                            query=None if fields is None else {"fields": fields})

    def jobs(self):
        return self.request("GET", "/v1/jobs")

    def cancel(self, job_id):
        return self.request("DELETE", f"/v1/jobs/{quote(job_id, safe='')}")

    def trace(self, job_id, offset=None, limit=None):
        """Desired and actual joint histories of an execution (one page: `limit` samples at
        most from `offset`; full_trace() joins the pages)."""
        query = {k: v for k, v in (("offset", offset), ("limit", limit)) if v is not None}
        return self.request("GET", f"/v1/jobs/{quote(job_id, safe='')}/trace", query=query or None)

    def full_trace(self, job_id):
        """The whole trace of an execution, every page joined."""
        trace = self.trace(job_id)
        while len(trace["time"]) < trace["total"]:
            page = self.trace(job_id, offset=len(trace["time"]))
            if not page["time"]:
                break
            for key in ("time", "desired", "actual"):
                trace[key] += page[key]
        return trace

    def wait_job(self, job_id, timeout=120.0, interval=0.05, on_progress=None, check=False):
        """Polls a job until it has finished; returns it. on_progress(job) sees every poll;
        JobTimeoutError after `timeout` s (None: no limit); with check, JobFailedError when the
        job did not succeed."""
        deadline = None if timeout is None else time.monotonic() + timeout
        while True:
            job = self.job(job_id)
            if on_progress is not None:
                on_progress(job)
            if job["status"] in FINISHED:
                if check and job["status"] != "succeeded":
                    raise JobFailedError(job)
                return job
            if deadline is not None and time.monotonic() > deadline:
                raise JobTimeoutError(job, timeout)
            time.sleep(interval)

    # -- tasks ------------------------------------------------------------------------------
    def pick(self, name, wait=False, **options):
        """Picks object `name` up (a task job: open, pre-grasp, approach, close, lift)."""
        return self.request("POST", "/v1/tasks/pick", {"object": name, "wait": wait, **options})

    def place(self, name, position, wait=False, **options):
        """Puts the held object `name` down with its centre at `position` (world, m)."""
        return self.request("POST", "/v1/tasks/place",
                            {"object": name, "position": list(position), "wait": wait, **options})

    def ik(self, pose, **options):
        return self.request("POST", "/v1/ik", {"pose": pose, **options})

    def collision_check(self, joints=None, **options):
        body = dict(options)
        if joints is not None:
            body["joints"] = dict(joints)
        return self.request("POST", "/v1/collision/check", body)

    def planners(self):
        return self.request("GET", "/v1/planners")

    def urdf(self):
        """The robot as URDF text."""
        return self.request("GET", "/v1/robot/urdf").decode()

    # -- planning scene ---------------------------------------------------------------------
    def scene(self):
        return self.request("GET", "/v1/scene")

    def scene_text(self):
        """The added objects as MoveIt .scene text."""
        return self.request("GET", "/v1/scene", query={"format": "scene"}).decode()

    def add_object(self, name, shape, position, orientation=None, dynamic=False, **extra):
        """shape: {"type": "box", "size": [x, y, z]} | cylinder (radius, length) | sphere (radius)."""
        pose = {"position": list(position)}
        if orientation is not None:
            pose["orientation"] = list(orientation)
        return self.request("POST", "/v1/scene/objects",
                            {"name": name, "shape": shape, "pose": pose, "dynamic": dynamic, **extra})

    def remove_object(self, name):
        return self.request("DELETE", f"/v1/scene/objects/{quote(name, safe='')}")

    def attach(self, name, **options):
        return self.request("POST", "/v1/scene/attach", {"object": name, **options})

    def detach(self, name):
        return self.request("POST", "/v1/scene/detach", {"object": name})

    def import_scene(self, text):
        """Loads MoveIt .scene text (its objects replace added objects of the same names)."""
        return self.request("POST", "/v1/scene/import", raw=text.encode(),
                            content_type="text/plain")

    # -- the live stream --------------------------------------------------------------------
    def stream(self, topics=None, rate=None, read_timeout=None):
        """The /v1/stream WebSocket: iterate it for its messages ({"topic", "data"}); close()
        it (or use `with`). topics: e.g. ["state"] or ["state", "jobs"]; rate: state Hz;
        read_timeout: s a read may wait (None: as long as it takes)."""
        query = {}
        if topics is not None:
            query["topics"] = ",".join(topics)
        if rate is not None:
            query["rate"] = rate
        path = self.prefix + "/v1/stream" + (f"?{urlencode(query)}" if query else "")
        headers = {"Authorization": f"Bearer {self.token}"} if self.token else {}
        ws = WebSocket(self.host, self.port, path, headers, self.timeout, self.secure)
        ws.settimeout(read_timeout)
        return ws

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


class WebSocket:
    """A minimal WebSocket client (RFC 6455) of JSON text messages: the opening handshake,
    masked frames out, fragmented frames in, ping answered, close."""

    GUID = "258EAFA5-E914-47DA-95CA-C5AB0DC85B11"

    def __init__(self, host, port, path, headers, timeout, secure=False):
        self._socket = None
        self._open = False  # after the handshake: close() sends a close frame
        try:
            self._socket = socket.create_connection((host, port), timeout=timeout)
            if secure:
                self._socket = ssl.create_default_context().wrap_socket(self._socket, server_hostname=host)
        except OSError as error:
            raise UnreachableError("unreachable", f"ws://{host}:{port}{path}: {error}") from None
        self._file = self._socket.makefile("rb")
        key = base64.b64encode(os.urandom(16)).decode()
        host_header = f"[{host}]:{port}" if ":" in host else f"{host}:{port}"
        lines = [f"GET {path} HTTP/1.1", f"Host: {host_header}", "Upgrade: websocket",
                 "Connection: Upgrade", f"Sec-WebSocket-Key: {key}", "Sec-WebSocket-Version: 13"]
        lines += [f"{name}: {value}" for name, value in headers.items()]
        try:
            self._socket.sendall(("\r\n".join(lines) + "\r\n\r\n").encode())
            status, answer_headers = self._read_http_head()
            if status != 101:
                length = int(answer_headers.get("content-length", "0"))
                payload = self._file.read(length) if length else b""
                self.close()
                raise error_from_answer(status, payload)
        except OSError as error:
            self.close()
            raise UnreachableError("unreachable", f"ws://{host}:{port}{path}: {error}") from None
        accept = base64.b64encode(hashlib.sha1((key + self.GUID).encode()).digest()).decode()
        if answer_headers.get("sec-websocket-accept") != accept:
            self.close()
            raise UnreachableError("bad_handshake", "the server's Sec-WebSocket-Accept is wrong")
        self._open = True

    def settimeout(self, seconds):
        self._socket.settimeout(seconds)

    def _read_http_head(self):
        status_line = self._file.readline().decode("latin-1")
        parts = status_line.split()
        if len(parts) < 2 or not parts[1].isdigit():
            raise ConnectionResetError(f"not an HTTP answer: {status_line!r}")
        headers = {}
        while True:
            line = self._file.readline().decode("latin-1").strip()
            if not line:
                return int(parts[1]), headers
            name, _, value = line.partition(":")
            headers[name.strip().lower()] = value.strip()

    def _read_exact(self, count):
        data = self._file.read(count)
        if len(data) < count:
            raise ConnectionResetError("the stream closed mid-frame")
        return data

    def _read_frame(self):
        first, second = self._read_exact(2)
        length = second & 0x7F
        if length == 126:
            length = struct.unpack("!H", self._read_exact(2))[0]
        elif length == 127:
            length = struct.unpack("!Q", self._read_exact(8))[0]
        mask = self._read_exact(4) if second & 0x80 else None
        payload = self._read_exact(length)
        if mask:
            payload = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
        return bool(first & 0x80), first & 0x0F, payload

    def _send_frame(self, opcode, payload):
        mask = os.urandom(4)
        size = len(payload)
        if size < 126:
            header = struct.pack("!BB", 0x80 | opcode, 0x80 | size)
        elif size < 65536:
            header = struct.pack("!BBH", 0x80 | opcode, 0x80 | 126, size)
        else:
            header = struct.pack("!BBQ", 0x80 | opcode, 0x80 | 127, size)
        self._socket.sendall(header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload)))

    def recv(self):
        """The next message (text: decoded JSON; binary: bytes), or None once the server closed."""
        kind, message = None, b""
        while True:
            try:
                fin, opcode, payload = self._read_frame()
            except (OSError, ValueError) as error:
                raise UnreachableError("connection_dropped", f"the stream dropped: {error}") from None
            if opcode == 0x8:  # close: answer it and end
                try:
                    self._send_frame(0x8, payload[:2])
                except OSError:
                    pass
                self._open = False
                self.close()
                return None
            if opcode == 0x9:  # ping
                self._send_frame(0xA, payload)
                continue
            if opcode == 0xA:  # pong
                continue
            if opcode in (0x1, 0x2):
                kind, message = opcode, payload
            else:  # a continuation
                message += payload
            if fin:
                return json.loads(message) if kind == 0x1 else message

    def send(self, message):
        """Sends a JSON message, e.g. {"topics": ["jobs"]} or {"rate": 5}."""
        self._send_frame(0x1, json.dumps(message).encode())

    def __iter__(self):
        while True:
            message = self.recv()
            if message is None:
                return
            yield message

    def close(self):
        if self._socket is not None:
            if self._open:
                try:
                    self._send_frame(0x8, struct.pack("!H", 1000))
                except OSError:
                    pass
            self._open = False
            self._file.close()
            self._socket.close()
            self._socket = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


# -- command line: argument types ------------------------------------------------------------
def _numbers(text, count=None):
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not comma-separated numbers: {text!r}") from None
    if count is not None and len(values) not in ((count,) if isinstance(count, int) else count):
        raise argparse.ArgumentTypeError(f"{text!r}: expected {count} comma-separated numbers")
    return values


def _vector(count):
    return lambda text: _numbers(text, count)


def _number_or_max(text):
    return text if text == "max" else float(text)


def _joint_targets(items):
    targets = {}
    for item in items:
        name, sign, value = item.partition("=")
        try:
            targets[name] = float(value)
        except ValueError:
            raise SystemExit(f"error: expected joint=value (radians), not {item!r}") from None
        if not sign:
            raise SystemExit(f"error: expected joint=value, not {item!r}")
    return targets


def _settings(items):
    """key=value pairs; a value that parses as JSON (a number, true, false) is taken as such."""
    settings = {}
    for item in items or ():
        key, _, value = item.partition("=")
        try:
            settings[key] = json.loads(value)
        except ValueError:
            settings[key] = value
    return settings


def _options(args, *names):
    """The named arguments that were given, by their API names."""
    return {name: getattr(args, name) for name in names if getattr(args, name, None) is not None}


def _collision(args):
    spec = {k: v for k, v in (("sources", getattr(args, "sources", None)),
                              ("padding", getattr(args, "padding", None))) if v is not None}
    return {"collision": spec} if spec else {}


# -- command line: output and jobs ------------------------------------------------------------
class ProgressBar:
    """A one-line bar of a job's progress (fraction and stage) on stderr, when it is a terminal."""

    def __init__(self, stream=None, width=30):
        self.stream = stream or sys.stderr
        self.width = width
        self.enabled = self.stream.isatty()
        self.shown = False

    def update(self, job):
        if not self.enabled:
            return
        progress = job.get("progress") or {}
        fraction = progress.get("fraction", 1.0 if job["status"] == "succeeded" else 0.0)
        fraction = min(1.0, max(0.0, fraction))
        filled = int(round(fraction * self.width))
        stage = progress.get("stage") or progress.get("phase") or ""
        if "stage_index" in progress and "stages" in progress:
            stage += f" ({progress['stage_index'] + 1}/{progress['stages']})"
        self.stream.write(f"\r{job['id']} {job['kind']} {job['status']:<9} "
                          f"[{'#' * filled}{'.' * (self.width - filled)}] {fraction * 100:3.0f}% "
                          f"{stage}\x1b[K")
        self.stream.flush()
        self.shown = True

    def finish(self):
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()
            self.shown = False


class Interrupted(Exception):
    """Ctrl-C while waiting on a job (job_id None: before any)."""

    def __init__(self, job_id=None):
        super().__init__(job_id)
        self.job_id = job_id


def job_summary(job):
    text = f"{job['id']}: {job['kind']} {job['group']} {job['status']}"
    result = job.get("result") or {}
    figures = [f"{k} {result[k]:.4g}" for k in ("planning_time", "path_length", "duration",
                                                 "goal_error", "position_error", "yaw_error")
               if isinstance(result.get(k), (int, float))]
    if "figures" in result:
        figures += [f"{k} {v:.4g}" for k, v in sorted(result["figures"].items())]
    if figures:
        text += " (" + ", ".join(figures) + ")"
    if job.get("error"):
        text += f": {job['error']}"
    return text


def wait_for(client, args, job):
    """Waits for a job the command started (unless --no-wait), with the progress bar; Ctrl-C
    raises Interrupted(job id)."""
    if getattr(args, "no_wait", False) or job["status"] in FINISHED:
        return job
    bar = ProgressBar()
    try:
        return client.wait_job(job["id"], timeout=getattr(args, "wait_timeout", None),
                               on_progress=bar.update)
    except KeyboardInterrupt:
        raise Interrupted(job["id"]) from None
    finally:
        bar.finish()


def cancel_interrupted(client, args, job_id, patience=15.0):
    """After Ctrl-C while waiting on a job: cancels it, waits (a little) for it to end, prints
    its last state; returns the exit code (130)."""
    client.close()  # the interrupted exchange may have left the connection mid-answer
    try:
        try:
            client.cancel(job_id)
        except RefusedError as error:
            if error.code != "job_finished":
                raise
        try:
            job = client.wait_job(job_id, timeout=patience)
        except JobTimeoutError as error:
            job = error.job
        report(args, job, f"interrupted: {job_id} canceled, now {job['status']}")
    except PorthosError as error:
        report(args, error.document(), f"interrupted; canceling {job_id} failed: {error}")
    except KeyboardInterrupt:
        report(args, None, f"interrupted again: {job_id} may still run")
    return EXIT_INTERRUPTED


def download(client, path, query, out):
    """GETs a file: to `out`, or to stdout as raw bytes when out is '-' (then no JSON)."""
    data = client.request("GET", path, query=query or None)
    if isinstance(data, (dict, list)):
        data = json.dumps(data).encode()
    if out == "-":
        sys.stdout.buffer.write(data)
        sys.stdout.flush()
        return None, f"{len(data)} bytes written to stdout"
    with open(out, "wb") as file:
        file.write(data)
    kind = client.last_headers.get("Content-Type", "")
    return {"saved": out, "bytes": len(data), "content_type": kind}, f"saved {len(data)} bytes to {out}"


def _pose(args):
    pose = {"position": args.position}
    if args.orientation is not None:
        pose["orientation"] = args.orientation
    if args.frame is not None:
        pose["frame"] = args.frame
    return pose


# -- command line: one function per command, each returning (result, summary) ----------------
def cmd_get(name):
    def command(client, args):
        result = getattr(client, name)()
        return result, f"{name}: ok"
    return command


def cmd_health(client, args):
    h = client.health()
    return h, f"{h['status']}: version {h['version']}, scene {h['scene']}, sim_time {h['sim_time']:.2f} s"


def cmd_robot(client, args):
    robot = client.robot()
    return robot, f"{len(robot.get('joints', []))} joints"


def cmd_state(client, args):
    s = client.state()
    pose = s["base"]["pose"]
    return s, (f"sim_time {s['sim_time']:.2f} s{' (paused)' if s['paused'] else ''}, base at "
               f"({pose['x']:.3f}, {pose['y']:.3f}, {pose['theta']:.3f})")


def cmd_events(client, args):
    events = client.events(args.since)
    return events, f"{len(events.get('events', []))} events ({events.get('count')} logged in all)"


def cmd_jobs(client, args):
    listing = client.jobs()
    counts = {}
    for job in listing["jobs"]:
        counts[job["status"]] = counts.get(job["status"], 0) + 1
    return listing, f"{len(listing['jobs'])} jobs" + \
        "".join(f", {n} {status}" for status, n in sorted(counts.items()))


def cmd_config(name):
    def command(client, args):
        settings = _settings(args.set)
        return getattr(client, name)(**settings), f"{name.replace('_', ' ')}: " + \
            ("changed" if settings else "as it is")
    return command


def cmd_urdf(client, args):
    return download(client, "/v1/robot/urdf", None, args.out)


def cmd_spec(client, args):
    return download(client, "/openapi.yaml", None, args.out)


def cmd_drive(client, args):
    return client.drive(args.v, args.omega, args.duration), \
        f"driving at v {args.v} m/s, omega {args.omega} rad/s" + \
        (f" for {args.duration} s" if args.duration is not None else "")


def cmd_stop(client, args):
    return client.stop_base(), "base stopping"


def cmd_arm(client, args):
    targets = _joint_targets(args.targets)
    return client.arm(targets, args.velocity_scale), "arm targets " + \
        ", ".join(f"{k} {v:g}" for k, v in targets.items())


def cmd_gripper(client, args):
    if args.what in ("open", "close"):
        result = client.gripper(command=args.what, force=args.force)
    else:
        try:
            opening = float(args.what)
        except ValueError:
            raise SystemExit(f"error: gripper takes open, close or an opening in m, not {args.what!r}")
        result = client.gripper(opening=opening, force=args.force)
    return result, f"gripper {args.what}"


def cmd_simple(name, summary):
    def command(client, args):
        return getattr(client, name)(), summary
    return command


def cmd_step(client, args):
    result = client.step(args.steps)
    return result, f"stepped {args.steps}: sim_time {result.get('sim_time', 0):.3f} s"


def cmd_reset(client, args):
    return client.reset(args.keyframe), f"reset to {args.keyframe or 'home'}"


def cmd_rate(client, args):
    return client.rate(args.rtf), f"real-time factor {args.rtf}"


def cmd_render(client, args):
    query = {"camera": args.camera, "kind": args.kind,
             **_options(args, "width", "height", "distance", "azimuth", "elevation")}
    if args.lookat is not None:
        query["lookat"] = ",".join(f"{x:g}" for x in args.lookat)
    if args.realism is not None:
        query["realism"] = args.realism
    return download(client, "/v1/render", query, args.out)


def cmd_pointcloud(client, args):
    query = _options(args, "camera", "frame", "stride", "width", "height")
    for flag in ("rgb", "realism"):
        if getattr(args, flag) is not None:
            query[flag] = getattr(args, flag)
    result, summary = download(client, "/v1/pointcloud", query, args.out)
    points = client.last_headers.get("X-Points")
    if result is not None and points is not None:
        result["points"] = int(points)
        summary += f" ({points} points)"
    return result, summary


def cmd_octomap(client, args):
    fmt = args.format or ("ot" if args.out.endswith(".ot") else "bt")
    return download(client, "/v1/octomap", {"format": fmt}, args.out)


def cmd_plan(client, args):
    options = {**_options(args, "planner", "timeout", "seed", "velocity_scale", "acceleration_scale"),
               **_collision(args)}
    if args.position is not None:
        job = client.plan(pose=_pose(args), **options)
    elif args.targets:
        job = client.plan(joints=_joint_targets(args.targets), **options)
    else:
        raise SystemExit("error: plan needs joint=value targets or --position")
    return plan_then_execute(client, args, job)


def cmd_plan_cartesian(client, args):
    waypoints = [{"position": w[:3], **({"orientation": w[3:]} if len(w) == 7 else {})}
                 for w in args.waypoint]
    cartesian = _options(args, "step", "max_joint_jump", "min_fraction")
    if args.no_avoid_collisions:
        cartesian["avoid_collisions"] = False
    options = {**_options(args, "velocity_scale", "timeout", "seed"), **_collision(args)}
    job = client.plan_cartesian(waypoints, frame=args.frame, cartesian=cartesian, **options)
    return plan_then_execute(client, args, job)


def cmd_plan_base(client, args):
    options = {**_options(args, "planner", "timeout", "seed"), **_collision(args)}
    if args.mode:
        options["base"] = {"mode": args.mode, **({"reverse": True} if args.mode == "reeds_shepp" else {})}
    job = client.plan_base(*args.pose, **options)
    return plan_then_execute(client, args, job, controller=args.execute)


def plan_then_execute(client, args, job, controller=None):
    """Waits for the plan; with --execute executes it and waits for that."""
    job = wait_for(client, args, job)
    if not args.execute or job["status"] != "succeeded":
        return job, job_summary(job)
    if not args.quiet:
        print(job_summary(job), file=sys.stderr)
    options = {"controller": controller} if isinstance(controller, str) else {}
    options.update(_base_execution(args))
    return run_execution(client, args, client.execute(plan=job["id"], **options))


def _base_execution(args):
    base = _options(args, "position_tolerance", "yaw_tolerance")
    if getattr(args, "no_monitor", False):
        base["monitor"] = False
    return {"base": base} if base else {}


def run_execution(client, args, job):
    job = wait_for(client, args, job)
    return job, job_summary(job)


def cmd_execute(client, args):
    if args.trajectory is not None:
        with open(args.trajectory) as file:
            trajectory = json.load(file)
        job = client.execute(trajectory=trajectory)
    elif args.plan is not None:
        job = client.execute(plan=args.plan, controller=args.controller, **_base_execution(args))
    else:
        raise SystemExit("error: execute needs a plan job id or --trajectory FILE")
    return run_execution(client, args, job)


def cmd_pick(client, args):
    options = _options(args, "force", "timeout")
    if args.grasp_position is not None:
        options["grasp"] = {"position": args.grasp_position, "orientation": args.grasp_orientation
                            or [0.0, 0.0, 0.0, 1.0]}
    return run_execution(client, args, client.pick(args.object, **options))


def cmd_place(client, args):
    job = client.place(args.object, args.position, **_options(args, "timeout"))
    return run_execution(client, args, job)


def cmd_job(client, args):
    job = client.job(args.id)
    return job, job_summary(job)


def cmd_wait(client, args):
    args.wait_timeout = args.timeout
    return run_execution(client, args, client.job(args.id))


def cmd_cancel(client, args):
    job = client.cancel(args.id)
    if args.wait:
        job = client.wait_job(args.id, timeout=args.timeout)
    return job, f"cancel requested: {job_summary(job)}"


def cmd_trace(client, args):
    if args.offset is None and args.limit is None:
        trace = client.full_trace(args.id)
    else:
        trace = client.trace(args.id, args.offset, args.limit)
    span = f", {trace['time'][0]:.2f}-{trace['time'][-1]:.2f} s" if trace["time"] else ""
    return trace, f"trace of {args.id}: {len(trace['time'])} of {trace['total']} samples of " \
                  f"{', '.join(trace['joints'])}{span}"


def cmd_ik(client, args):
    options = {**_options(args, "max_solutions", "seed", "timeout"), **_collision(args)}
    if args.no_check_collisions:
        options["check_collisions"] = False
    result = client.ik(_pose(args), **options)
    return result, f"{len(result['solutions'])} IK solutions (position error " \
                   f"{result['position_error']:.2g} m, {result['attempts']} attempts)"


def cmd_check(client, args):
    options = {**_options(args, "max_contacts"), **_collision(args)}
    targets = _joint_targets(args.targets) if args.targets else None
    result = client.collision_check(targets, **options)
    return result, ("valid" if result["valid"] else f"in collision ({len(result['contacts'])} contacts)") \
        + f", min distance {result['min_distance']:.3f} m"


def scene_summary(scene):
    added = [o["name"] for o in scene["objects"] if o["source"] == "added"]
    held = [a["object"] for a in scene["attached"]]
    return f"scene {scene['scene']}: {len(scene['objects'])} objects" + \
        (f", added {', '.join(added)}" if added else "") + (f", held {', '.join(held)}" if held else "")


def cmd_scene_show(client, args):
    scene = client.scene()
    return scene, scene_summary(scene)


def cmd_scene_add(client, args):
    if args.box is not None:
        shape = {"type": "box", "size": args.box}
    elif args.cylinder is not None:
        shape = {"type": "cylinder", "radius": args.cylinder[0], "length": args.cylinder[1]}
    elif args.sphere is not None:
        shape = {"type": "sphere", "radius": args.sphere}
    else:
        raise SystemExit("error: scene add needs --box, --cylinder or --sphere")
    extra = _options(args, "frame", "mass", "rgba")
    scene = client.add_object(args.name, shape, args.position, args.orientation, args.dynamic, **extra)
    return scene, f"added {args.name}; " + scene_summary(scene)


def cmd_scene_remove(client, args):
    scene = client.remove_object(args.name)
    return scene, f"removed {args.name}; " + scene_summary(scene)


def cmd_scene_import(client, args):
    if args.file == "-":
        text = sys.stdin.read()
    else:
        with open(args.file) as file:
            text = file.read()
    scene = client.import_scene(text)
    return scene, f"imported {args.file}; " + scene_summary(scene)


def cmd_scene_export(client, args):
    return download(client, "/v1/scene", {"format": "scene"}, args.out)


def cmd_attach(client, args):
    options = _options(args, "link")
    if args.touch_links:
        options["touch_links"] = args.touch_links.split(",")
    scene = client.attach(args.name, **options)
    return scene, f"attached {args.name}; " + scene_summary(scene)


def cmd_detach(client, args):
    scene = client.detach(args.name)
    return scene, f"detached {args.name}; " + scene_summary(scene)


def cmd_stream(client, args):
    """Prints every message as one JSON line (whatever --json says), --count of them or until
    the server closes or Ctrl-C."""
    count = 0
    topics = args.topics.split(",") if args.topics else None
    with client.stream(topics, args.rate) as ws:
        try:
            for message in ws:
                print(json.dumps(message, separators=(",", ":")), flush=True)
                count += 1
                if args.count is not None and count >= args.count:
                    break
        except KeyboardInterrupt:
            pass
    return None, f"{count} stream messages"


# -- command line: the parser -----------------------------------------------------------------
class Parser(argparse.ArgumentParser):
    """Bad usage exits 1 (argparse's own 2 is the code of a refused request here)."""

    def error(self, message):
        self.print_usage(sys.stderr)
        self.exit(EXIT_USAGE, f"{self.prog}: error: {message}\n")


def global_options():
    """--url, --token, --json and -q, accepted before and after the command."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--url", default=argparse.SUPPRESS,
                        help=f"the server (default $PORTHOS_URL or {DEFAULT_URL})")
    common.add_argument("--token", default=argparse.SUPPRESS,
                        help="bearer token (default $PORTHOS_TOKEN)")
    common.add_argument("--json", action="store_true", default=argparse.SUPPRESS,
                        help="compact one-line JSON on stdout")
    common.add_argument("-q", "--quiet", action="store_true", default=argparse.SUPPRESS,
                        help="no summary on stderr")
    common.add_argument("--http-timeout", type=float, default=argparse.SUPPRESS,
                        help="seconds to wait for an answer (default 60)")
    return common


def add_wait_options(parser):
    parser.set_defaults(waits=True)  # exit 3 when the job fails
    parser.add_argument("--no-wait", action="store_true", help="return the job at once")
    parser.add_argument("--wait-timeout", type=float, help="stop waiting after this many seconds")


def add_collision_options(parser):
    parser.add_argument("--sources", choices=("objects", "octomap", "both"), help="collision sources")
    parser.add_argument("--padding", type=float, help="collision padding (m)")


def add_pose_options(parser, required=False):
    parser.add_argument("--position", type=_vector(3), required=required, help="x,y,z (m)")
    parser.add_argument("--orientation", type=_vector(4), help="quaternion x,y,z,w")
    parser.add_argument("--frame", choices=("base", "world"), help="default base")


def build_parser():
    common = global_options()
    parser = Parser(prog="porthos_client.py", description="Porthos simulation server client",
                    parents=[common], formatter_class=argparse.RawDescriptionHelpFormatter,
                    epilog=__doc__[__doc__.index("Exit codes:"):])
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def command(name, func, help=None, **kw):
        sub = commands.add_parser(name, help=help, parents=[common], **kw)
        sub.set_defaults(func=func)
        return sub

    # meta and state
    command("health", cmd_health, "liveness and version (needs no token)")
    command("robot", cmd_robot, "joints, links, cameras, drive parameters")
    command("state", cmd_state, "the simulation's state")
    command("events", cmd_events, "what happened (divergences, overflows)").add_argument(
        "--since", type=int)
    command("planners", cmd_get("planners"), "planner names per group")
    command("urdf", cmd_urdf, "the robot as URDF").add_argument("--out", required=True)
    command("spec", cmd_spec, "the OpenAPI document").add_argument("--out", required=True)
    for name, help in (("control", "controller configuration (--set arm_mode=thesis ...)"),
                       ("kinect_config", "the Kinect depth model (--set noise=false ...)"),
                       ("octomap_config", "OctoMap integration settings (--set ...)")):
        command(name.replace("_", "-"), cmd_config(name), help).add_argument(
            "--set", action="append", metavar="KEY=VALUE", help="change a field (repeatable)")
    # commands
    drive = command("drive", cmd_drive, "base velocity command")
    drive.add_argument("v", type=float)
    drive.add_argument("omega", type=float)
    drive.add_argument("--duration", type=float)
    command("stop", cmd_stop, "stop the base")
    arm = command("arm", cmd_arm, "arm hold targets: joint=value ...")
    arm.add_argument("targets", nargs="+")
    arm.add_argument("--velocity-scale", type=float)
    gripper = command("gripper", cmd_gripper, "open | close | opening in metres")
    gripper.add_argument("what")
    gripper.add_argument("--force", type=float, help="grip force per finger (N)")
    # simulation
    command("pause", cmd_simple("pause", "paused"), "pause the simulation")
    command("resume", cmd_simple("resume", "resumed"), "resume the simulation")
    command("step", cmd_step, "step a paused simulation").add_argument(
        "steps", type=int, nargs="?", default=1)
    command("reset", cmd_reset, "reset to a keyframe").add_argument("keyframe", nargs="?")
    command("rate", cmd_rate, "real-time factor or 'max'").add_argument("rtf", type=_number_or_max)
    # perception
    render = command("render", cmd_render, "save a camera image (PNG)", aliases=["snapshot"])
    render.add_argument("--camera", default="kinect", help="kinect, overview or a model camera")
    render.add_argument("--kind", choices=("rgb", "depth"), default="rgb")
    render.add_argument("--width", type=int)
    render.add_argument("--height", type=int)
    render.add_argument("--lookat", type=_vector(3), help="x,y,z (overview)")
    render.add_argument("--distance", type=float)
    render.add_argument("--azimuth", type=float)
    render.add_argument("--elevation", type=float)
    render.add_argument("--realism", choices=("true", "false"), help="the Kinect depth model")
    render.add_argument("--out", required=True, help="PNG path, or - for stdout")
    cloud = command("pointcloud", cmd_pointcloud, "save the point cloud (binary PCD)")
    cloud.add_argument("--camera")
    cloud.add_argument("--frame", choices=("world", "camera"))
    cloud.add_argument("--stride", type=int)
    cloud.add_argument("--width", type=int)
    cloud.add_argument("--height", type=int)
    cloud.add_argument("--rgb", choices=("true", "false"))
    cloud.add_argument("--realism", choices=("true", "false"))
    cloud.add_argument("--out", required=True, help="PCD path, or - for stdout")
    octomap = command("octomap", cmd_octomap, "save the OctoMap (.bt or .ot)")
    octomap.add_argument("--format", choices=("bt", "ot"), help="default: from --out's extension")
    octomap.add_argument("--out", required=True)
    command("octomap-stats", cmd_get("octomap_stats"), "OctoMap size and figures")
    command("octomap-reset", cmd_simple("octomap_reset", "OctoMap emptied"), "empty the OctoMap")
    command("octomap-integrate", cmd_simple("octomap_integrate", "Kinect frame integrated"),
            "integrate one Kinect frame now")
    # planning
    plan = command("plan", cmd_plan, "plan the arm: joint=value ... or --position/--orientation")
    plan.add_argument("targets", nargs="*")
    add_pose_options(plan)
    plan.add_argument("--planner")
    plan.add_argument("--timeout", type=float, help="planning time (s)")
    plan.add_argument("--seed", type=int)
    plan.add_argument("--velocity-scale", type=float)
    plan.add_argument("--acceleration-scale", type=float)
    add_collision_options(plan)
    plan.add_argument("--execute", action="store_true", help="then execute it")
    add_wait_options(plan)
    cart = command("plan-cartesian", cmd_plan_cartesian, "plan a straight gripper motion")
    cart.add_argument("--waypoint", action="append", required=True, type=_vector((3, 7)),
                      help="x,y,z or x,y,z,qx,qy,qz,qw (repeatable)")
    cart.add_argument("--frame", choices=("base", "world", "tool"), default="base")
    cart.add_argument("--step", type=float)
    cart.add_argument("--max-joint-jump", type=float)
    cart.add_argument("--min-fraction", type=float)
    cart.add_argument("--no-avoid-collisions", action="store_true")
    cart.add_argument("--velocity-scale", type=float)
    cart.add_argument("--timeout", type=float)
    cart.add_argument("--seed", type=int)
    add_collision_options(cart)
    cart.add_argument("--execute", action="store_true", help="then execute it")
    add_wait_options(cart)
    base = command("plan-base", cmd_plan_base, "plan the base to X Y THETA")
    base.add_argument("pose", type=float, nargs=3, metavar=("X", "Y", "THETA"))
    base.add_argument("--planner")
    base.add_argument("--timeout", type=float, help="planning time (s)")
    base.add_argument("--seed", type=int)
    base.add_argument("--mode", choices=("control", "dubins", "reeds_shepp"))
    add_collision_options(base)
    base.add_argument("--execute", choices=("smooth", "waypoint"),
                      help="then execute it with this controller")
    base.add_argument("--position-tolerance", type=float, help="m (execution)")
    base.add_argument("--yaw-tolerance", type=float, help="rad (execution)")
    base.add_argument("--no-monitor", action="store_true", help="(execution)")
    add_wait_options(base)
    execute = command("execute", cmd_execute, "execute a plan job (or --trajectory FILE.json)")
    execute.add_argument("plan", nargs="?")
    execute.add_argument("--trajectory", help="a JSON file: {joint_names, points: [{t, positions}]}")
    execute.add_argument("--controller", choices=("smooth", "waypoint"), help="base plans")
    execute.add_argument("--position-tolerance", type=float, help="m (base plans)")
    execute.add_argument("--yaw-tolerance", type=float, help="rad (base plans)")
    execute.add_argument("--no-monitor", action="store_true", help="base plans")
    add_wait_options(execute)
    ik = command("ik", cmd_ik, "inverse kinematics of a gripper pose")
    add_pose_options(ik, required=True)
    ik.add_argument("--max-solutions", type=int)
    ik.add_argument("--seed", type=int)
    ik.add_argument("--timeout", type=float)
    ik.add_argument("--no-check-collisions", action="store_true")
    add_collision_options(ik)
    check = command("check", cmd_check, "collision check of joint=value ... (others as they are)",
                    aliases=["collision-check"])
    check.add_argument("targets", nargs="*")
    check.add_argument("--max-contacts", type=int)
    add_collision_options(check)
    # tasks
    pick = command("pick", cmd_pick, "pick an object up (task)")
    pick.add_argument("object")
    pick.add_argument("--force", type=float, help="grip force per finger (N)")
    pick.add_argument("--timeout", type=float, help="s of simulated time")
    pick.add_argument("--grasp-position", type=_vector(3), help="x,y,z (world) of a given grasp")
    pick.add_argument("--grasp-orientation", type=_vector(4), help="x,y,z,w of a given grasp")
    add_wait_options(pick)
    place = command("place", cmd_place, "put the held object down at X Y Z (task)")
    place.add_argument("object")
    place.add_argument("position", type=float, nargs=3, metavar=("X", "Y", "Z"))
    place.add_argument("--timeout", type=float, help="s of simulated time")
    add_wait_options(place)
    # jobs
    command("jobs", cmd_jobs, "list the jobs")
    command("job", cmd_job, "show one job", aliases=["show"]).add_argument("id")
    wait = command("wait", cmd_wait, "wait for a job to finish (Ctrl-C cancels it)")
    wait.add_argument("id")
    wait.add_argument("--timeout", type=float, help="stop waiting after this many seconds")
    wait.set_defaults(waits=True)
    cancel = command("cancel", cmd_cancel, "cancel a job")
    cancel.add_argument("id")
    cancel.add_argument("--wait", action="store_true", help="until it has ended")
    cancel.add_argument("--timeout", type=float, default=30.0, help="for --wait (s)")
    trace = command("trace", cmd_trace, "an execution's desired and actual positions")
    trace.add_argument("id")
    trace.add_argument("--offset", type=int, help="one page from here (default: every page)")
    trace.add_argument("--limit", type=int)
    # scene
    scene = command("scene", cmd_scene_show, "the planning scene: show | add | remove | import | export")
    actions = scene.add_subparsers(dest="action", metavar="ACTION")

    def action(name, func, help):
        sub = actions.add_parser(name, help=help, parents=[common])
        sub.set_defaults(func=func)
        return sub

    action("show", cmd_scene_show, "the objects (the default)")
    add = action("add", cmd_scene_add, "add an object")
    add.add_argument("name")
    add.add_argument("--box", type=_vector(3), help="sizes x,y,z (m)")
    add.add_argument("--cylinder", type=_vector(2), help="radius,length (m)")
    add.add_argument("--sphere", type=float, help="radius (m)")
    add.add_argument("--position", type=_vector(3), required=True)
    add.add_argument("--orientation", type=_vector(4))
    add.add_argument("--frame", choices=("world", "base"))
    add.add_argument("--dynamic", action="store_true", help="a free body (default fixed)")
    add.add_argument("--mass", type=float)
    add.add_argument("--rgba", type=_vector(4))
    action("remove", cmd_scene_remove, "remove an added object").add_argument("name")
    action("import", cmd_scene_import, "load a MoveIt .scene file (- for stdin)").add_argument("file")
    action("export", cmd_scene_export, "save the added objects as .scene text").add_argument(
        "--out", required=True, help="path, or - for stdout")
    command("import-scene", cmd_scene_import, "(the same as scene import)").add_argument("file")
    attach = command("attach", cmd_attach, "the gripper (or --link) holds an object")
    attach.add_argument("name")
    attach.add_argument("--link")
    attach.add_argument("--touch-links", help="comma-separated link names")
    command("detach", cmd_detach, "let go of an object").add_argument("name")
    stream = command("stream", cmd_stream, "print /v1/stream messages, one JSON line each")
    stream.add_argument("--topics", help="comma-separated: state, jobs (default both)")
    stream.add_argument("--rate", type=float, help="state messages per second")
    stream.add_argument("--count", type=int, help="stop after this many messages")
    return parser


def value_options(parser):
    """The option strings (of every sub-command) that take a value."""
    found = set()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                found |= value_options(sub)
        elif action.option_strings and action.nargs != 0:
            found.update(action.option_strings)
    return found


NEGATIVE_VALUE = re.compile(r"^-\.?\d")


def join_negative_values(argv, options):
    """['--orientation', '-0.5,...'] -> ['--orientation=-0.5,...']: argparse takes a value that
    starts with '-' for an option of its own otherwise."""
    out = []
    for token in argv:
        if out and out[-1] in options and NEGATIVE_VALUE.match(token):
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out


def report(args, result, summary):
    if result is not None:
        print(json.dumps(result, separators=(",", ":")) if args.json else json.dumps(result, indent=2))
    if summary and not args.quiet:
        print(summary, file=sys.stderr)


def main(argv=None):
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    args = parser.parse_args(join_negative_values(argv, value_options(parser)))
    for name, default in (("json", False), ("quiet", False), ("http_timeout", 60.0)):
        if not hasattr(args, name):
            setattr(args, name, default)
    url = getattr(args, "url", None) or os.environ.get("PORTHOS_URL") or DEFAULT_URL
    token = getattr(args, "token", None) or os.environ.get("PORTHOS_TOKEN") or None
    try:
        client = Porthos(url, timeout=args.http_timeout, token=token)
    except ValueError as error:
        parser.error(str(error))
    try:
        result, summary = args.func(client, args)
        code = EXIT_OK
        if getattr(args, "waits", False) and result and result.get("status") in ("failed", "canceled"):
            code = EXIT_JOB_FAILED
        report(args, result, summary)
        return code
    except PorthosError as error:
        if isinstance(error, JobTimeoutError):
            report(args, error.job, f"error: {error.message} (not canceled)")
            return EXIT_TIMEOUT
        report(args, error.document(), f"error: {error}")
        if isinstance(error, JobFailedError):
            return EXIT_JOB_FAILED
        if isinstance(error, RefusedError):
            return EXIT_REFUSED
        if isinstance(error, ServerError):
            return EXIT_SERVER_ERROR
        return EXIT_UNREACHABLE
    except Interrupted as interrupted:
        return cancel_interrupted(client, args, interrupted.job_id)
    except KeyboardInterrupt:
        report(args, None, "interrupted")
        return EXIT_INTERRUPTED
    except OSError as error:  # local files
        report(args, None, f"error: {error}")
        return EXIT_USAGE
    finally:
        client.close()


if __name__ == "__main__":
    sys.exit(main())
