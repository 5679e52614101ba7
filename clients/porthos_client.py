#!/usr/bin/env python3
"""Python client of the Porthos simulation server (standard library only).

As a library:
    from porthos_client import Porthos
    robot = Porthos("http://127.0.0.1:8080")
    robot.drive(0.3, 0.0, duration=2.0)
    print(robot.state()["base"]["pose"])

    job = robot.plan(joints={"elbow_pitch": 0.5}, wait=True)
    robot.execute(plan=job["id"], wait=True)

As a command:
    porthos_client.py state
    porthos_client.py drive 0.3 0.2 --duration 2
    porthos_client.py arm elbow_pitch=0.5 shoulder_pitch=0.3
    porthos_client.py gripper open
    porthos_client.py pause; porthos_client.py step 500; porthos_client.py reset
    porthos_client.py render --kind depth --out depth.png
    porthos_client.py plan elbow_pitch=0.5 --execute
    porthos_client.py plan --position 0.45,0.18,0.44 --orientation -0.5,-0.5,0.5,-0.5 --execute
    porthos_client.py jobs; porthos_client.py cancel job-3
    porthos_client.py import-scene shelf.scene; porthos_client.py scene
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

    def gripper(self, command=None, opening=None, force=None):
        """Opens, closes or sets the opening (m); closing on an object, each finger presses it
        with `force` (N, default 3)."""
        body = {"command": command} if command is not None else {"opening": opening}
        if force is not None:
            body["force"] = force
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

    # -- perception -------------------------------------------------------------------------
    def render(self, camera="kinect", kind="rgb", **query):
        """A PNG (bytes): rgb, or depth as 16-bit millimetres."""
        return self.request("GET", "/v1/render", query={"camera": camera, "kind": kind, **query})

    def pointcloud(self, **query):
        """The Kinect's point cloud as binary PCD (bytes)."""
        return self.request("GET", "/v1/pointcloud", query=query or None)

    def octomap(self):
        """The live OctoMap as OctoMap binary (.bt) bytes."""
        return self.request("GET", "/v1/octomap")

    def octomap_stats(self):
        return self.request("GET", "/v1/octomap/stats")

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

    def execute(self, plan=None, trajectory=None, wait=False, controller=None):
        """Executes a succeeded plan job (its id) or an explicit arm trajectory; base plans take a
        `controller` (smooth or waypoint). Returns the job."""
        body = {"plan": plan} if plan is not None else {"trajectory": trajectory}
        body["wait"] = wait
        if controller is not None:
            body["controller"] = controller
        return self.request("POST", "/v1/execute", body)

    def job(self, job_id):
        return self.request("GET", f"/v1/jobs/{job_id}")

    def jobs(self):
        return self.request("GET", "/v1/jobs")

    def cancel(self, job_id):
        return self.request("DELETE", f"/v1/jobs/{job_id}")

    def trace(self, job_id):
        """Desired and actual joint histories of an execution."""
        return self.request("GET", f"/v1/jobs/{job_id}/trace")

    def wait_job(self, job_id, timeout=120.0, interval=0.05):
        """Polls a job until it has finished; returns it."""
        deadline = time.monotonic() + timeout
        while True:
            job = self.job(job_id)
            if job["status"] in ("succeeded", "failed", "canceled"):
                return job
            if time.monotonic() > deadline:
                raise TimeoutError(f"job {job_id} still {job['status']} after {timeout:.0f} s")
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
        return self.request("DELETE", f"/v1/scene/objects/{name}")

    def attach(self, name, **options):
        return self.request("POST", "/v1/scene/attach", {"object": name, **options})

    def detach(self, name):
        return self.request("POST", "/v1/scene/detach", {"object": name})

    def import_scene(self, text):
        """Loads MoveIt .scene text (its objects replace added objects of the same names)."""
        return self.request("POST", "/v1/scene/import", raw=text.encode(),
                            content_type="text/plain")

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


def _numbers(text):
    return [float(x) for x in text.split(",")]


def _joint_targets(items):
    targets = {}
    for item in items:
        name, _, value = item.partition("=")
        targets[name] = float(value)
    return targets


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
    render = commands.add_parser("render", help="save a PNG")
    render.add_argument("--camera", default="kinect")
    render.add_argument("--kind", choices=("rgb", "depth"), default="rgb")
    render.add_argument("--width", type=int)
    render.add_argument("--height", type=int)
    render.add_argument("--out", required=True)
    plan = commands.add_parser("plan", help="plan the arm: joint=value ... or --position/--orientation")
    plan.add_argument("targets", nargs="*")
    plan.add_argument("--position", type=_numbers, help="x,y,z (m)")
    plan.add_argument("--orientation", type=_numbers, help="x,y,z,w")
    plan.add_argument("--frame", choices=("base", "world"), default="base")
    plan.add_argument("--planner")
    plan.add_argument("--timeout", type=float)
    plan.add_argument("--seed", type=int)
    plan.add_argument("--sources", choices=("objects", "octomap", "both"))
    plan.add_argument("--execute", action="store_true", help="then execute it and wait")
    plan_base = commands.add_parser("plan-base", help="plan the base to x y theta")
    plan_base.add_argument("pose", type=float, nargs=3, metavar=("X", "Y", "THETA"))
    plan_base.add_argument("--planner")
    plan_base.add_argument("--timeout", type=float)
    plan_base.add_argument("--seed", type=int)
    plan_base.add_argument("--mode", choices=("control", "dubins", "reeds_shepp"))
    plan_base.add_argument("--execute", choices=("smooth", "waypoint"),
                           help="then execute it with this controller and wait")
    execute = commands.add_parser("execute", help="execute a plan job and wait")
    execute.add_argument("plan")
    execute.add_argument("--controller", choices=("smooth", "waypoint"), help="base plans")
    for name in ("job", "cancel", "trace"):
        commands.add_parser(name).add_argument("id")
    for name in ("jobs", "scene", "planners", "urdf"):
        commands.add_parser(name)
    scene_import = commands.add_parser("import-scene", help="load a MoveIt .scene file")
    scene_import.add_argument("file")
    args = parser.parse_args(argv)

    client = Porthos(args.url)
    try:
        if args.command == "drive":
            result = client.drive(args.v, args.omega, args.duration)
        elif args.command == "arm":
            result = client.arm(_joint_targets(args.targets), args.velocity_scale)
        elif args.command == "gripper":
            result = (client.gripper(command=args.what) if args.what in ("open", "close")
                      else client.gripper(opening=float(args.what)))
        elif args.command == "step":
            result = client.step(args.steps)
        elif args.command == "reset":
            result = client.reset(args.keyframe)
        elif args.command == "rate":
            result = client.rate(args.rtf)
        elif args.command == "render":
            size = {k: getattr(args, k) for k in ("width", "height") if getattr(args, k)}
            with open(args.out, "wb") as out:
                out.write(client.render(args.camera, args.kind, **size))
            result = {"saved": args.out}
        elif args.command == "plan":
            options = {k: getattr(args, k) for k in ("planner", "timeout", "seed")
                       if getattr(args, k) is not None}
            if args.sources:
                options["collision"] = {"sources": args.sources}
            if args.position:
                pose = {"position": args.position, "frame": args.frame}
                if args.orientation:
                    pose["orientation"] = args.orientation
                result = client.plan(pose=pose, wait=True, **options)
            else:
                result = client.plan(joints=_joint_targets(args.targets), wait=True, **options)
            if args.execute:
                if result["status"] != "succeeded":
                    print(f"error: planning {result['status']}: {result.get('error')}", file=sys.stderr)
                    return 1
                result = client.execute(plan=result["id"], wait=True)
            if result["status"] != "succeeded":
                print(json.dumps(result, indent=2))
                return 1
        elif args.command == "plan-base":
            options = {k: getattr(args, k) for k in ("planner", "timeout", "seed")
                       if getattr(args, k) is not None}
            if args.mode:
                options["base"] = {"mode": args.mode, "reverse": args.mode == "reeds_shepp"}
            result = client.plan_base(*args.pose, wait=True, **options)
            if args.execute and result["status"] == "succeeded":
                result = client.execute(plan=result["id"], wait=True, controller=args.execute)
            if result["status"] != "succeeded":
                print(json.dumps(result, indent=2))
                return 1
        elif args.command == "execute":
            result = client.execute(plan=args.plan, wait=True, controller=args.controller)
        elif args.command in ("job", "cancel", "trace"):
            result = getattr(client, args.command)(args.id)
        elif args.command == "urdf":
            print(client.urdf())
            return 0
        elif args.command == "import-scene":
            with open(args.file) as scene_file:
                result = client.import_scene(scene_file.read())
        else:
            result = getattr(client, args.command)()
    except PorthosError as error:
        print(f"error: {error}", file=sys.stderr)
        return 1
    print(json.dumps(result, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
