"""End-to-end: the shipped Python client (library and command), its examples and the curl
examples against a real server. The tests never retry: a dropped connection fails them."""

import json
import os
import pty
import signal
import socket
import struct
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from porthos_testing import FAST_RTF, REPO, SLOWDOWN, TASK_TIMEOUT, scene_object, wait_until
from readers import read_octomap_bt, read_octomap_ot, read_pcd, read_png

sys.path.insert(0, str(REPO / "clients"))
from porthos_client import (JobFailedError, Porthos, PorthosError, RefusedError,  # noqa: E402
                            UnreachableError)

SCRIPT = str(REPO / "clients" / "porthos_client.py")
EXAMPLES = REPO / "clients" / "examples"
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# A long arm motion (about 10 s of simulated time) to interrupt.
SLOW_PLAN = ("plan", "shoulder_base=1.5", "elbow_pitch=1.2", "--velocity-scale", "0.02", "--execute")


def cli_env(**extra):
    """The environment without the user's PORTHOS_URL / PORTHOS_TOKEN, plus `extra`."""
    env = {k: v for k, v in os.environ.items() if k not in ("PORTHOS_URL", "PORTHOS_TOKEN")}
    env.update(extra)
    return env


def cli(*args, url=None, env=None, timeout=60):
    """Runs the command-line client once; the CompletedProcess."""
    command = [sys.executable, SCRIPT, *(("--url", url) if url else ()), *args]
    return subprocess.run(command, capture_output=True, text=True, env=env or cli_env(),
                          timeout=timeout * SLOWDOWN)


def url_of(server):
    return f"http://127.0.0.1:{server.port}"


@pytest.fixture(autouse=True)
def library_requests_match_the_spec(monkeypatch, spec):
    """Every JSON body the library sends (in this process) and the server accepts is one the
    spec describes, as for the tests' own requests (porthos_testing.Client)."""
    exchange = Porthos._exchange

    def checked(self, method, path, data, headers):
        response, payload = exchange(self, method, path, data, headers)
        if data is not None and response.status < 300 and \
                headers.get("Content-Type") == "application/json":
            route = path.split("?")[0]
            assert "/v1/" in route, route
            spec.check_request(method, route[route.index("/v1/"):], json.loads(data))
        return response, payload

    monkeypatch.setattr(Porthos, "_exchange", checked)


@pytest.fixture(autouse=True)
def at_home(client):
    """The module's server is shared: each test starts with the robot at home and no objects."""
    for obj in client.get("/v1/scene").json()["objects"]:
        if obj["source"] == "added":
            assert client.delete(f"/v1/scene/objects/{obj['name']}").status == 200
    client.reset()


def test_python_client_drives_the_robot(server):
    robot = Porthos(f"http://127.0.0.1:{server.port}")
    robot.drive(0.3, 0.0, duration=1.0)
    state = robot.wait_until(lambda s: s["base"]["command"]["last_stop"] == "duration", timeout=10)
    assert state["base"]["pose"]["x"] > 0.2
    assert state["base"]["pose"]["x"] < 0.4  # 1 s at 0.3 m/s, with the ramps
    robot.arm({"elbow_pitch": 0.4})
    robot.wait_until(lambda s: abs(s["joints"]["elbow_pitch"]["position"] - 0.4) < 0.02)  # raises
    try:
        robot.drive(10.0, 0.0)
    except PorthosError as error:
        assert error.status == 422 and error.code == "out_of_range"
    else:
        raise AssertionError("expected a 422")
    robot.close()


def test_python_client_command_line(server):
    url = f"http://127.0.0.1:{server.port}"
    script = str(REPO / "clients" / "porthos_client.py")
    out = subprocess.run([sys.executable, script, "--url", url, "arm", "wrist_roll=0.3"],
                         capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stderr
    assert '"wrist_roll": 0.3' in out.stdout
    bad = subprocess.run([sys.executable, script, "--url", url, "gripper", "0.9"],
                         capture_output=True, text=True, timeout=30)
    assert bad.returncode == 2  # refused
    assert "422 out_of_range" in bad.stderr


def test_curl_examples_run_clean(server):
    env = dict(os.environ, PORTHOS=f"http://127.0.0.1:{server.port}")
    out = subprocess.run(["bash", str(REPO / "clients" / "curl_examples.sh")], env=env,
                         capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "-> HTTP 422" in out.stdout


def test_python_client_plans_executes_and_edits_the_scene(server, tmp_path):
    robot = Porthos(f"http://127.0.0.1:{server.port}")
    job = robot.plan(joints={"elbow_pitch": 0.5, "wrist_pitch": -0.3}, seed=2, wait=True)
    assert job["status"] == "succeeded", job
    done = robot.execute(plan=job["id"], wait=True)
    assert done["status"] == "succeeded" and done["result"]["goal_error"] < 0.01
    assert len(robot.trace(done["id"])["time"]) > 2
    robot.add_object("crate", {"type": "box", "size": [0.2, 0.2, 0.2]}, [1.5, 0.8, 0.1])
    text = robot.scene_text()
    assert "* crate" in text
    robot.remove_object("crate")
    assert "crate" not in [o["name"] for o in robot.scene()["objects"]]
    # The exported text brings the crate back where it was.
    scene = robot.import_scene(text)
    crate = next(o for o in scene["objects"] if o["name"] == "crate")
    assert crate["source"] == "added"
    assert crate["pose"]["position"] == pytest.approx([1.5, 0.8, 0.1], abs=1e-6)
    assert crate["shapes"][0]["size"] == pytest.approx([0.2, 0.2, 0.2])
    robot.remove_object("crate")
    # A depth image of the empty scene from the Kinect: the floor, nearer at the bottom rows.
    depth = read_png(robot.render(kind="depth", width=160, height=120, realism="false"))
    assert depth.shape == (120, 160)
    assert (depth > 0).mean() > 0.9  # the floor fills the view
    rows = depth.astype(float).mean(axis=1)
    assert rows[-10:].mean() < rows[60:70].mean()  # not blank: the floor comes closer below
    assert np.ptp(depth) > 100  # mm
    robot.close()


def test_python_client_command_line_plans_and_renders(server, tmp_path):
    url = f"http://127.0.0.1:{server.port}"
    script = str(REPO / "clients" / "porthos_client.py")
    run = lambda *args: subprocess.run([sys.executable, script, "--url", url, *args],  # noqa: E731
                                       capture_output=True, text=True, timeout=60)
    out = run("plan", "shoulder_pitch=0.2", "--seed", "1", "--execute")
    assert out.returncode == 0, out.stdout + out.stderr
    assert '"kind": "execute"' in out.stdout
    image = tmp_path / "rgb.png"
    out = run("render", "--width", "160", "--height", "120", "--out", str(image))
    assert out.returncode == 0, out.stderr
    rgb = read_png(image.read_bytes())
    assert rgb.shape == (120, 160, 3)
    assert rgb.std() > 5  # a picture, not a blank
    out = run("plan", "elbow_pitch=9")
    assert out.returncode == 2 and "422 out_of_range" in out.stderr


def test_python_client_plans_and_drives_the_base(server):
    url = f"http://127.0.0.1:{server.port}"
    script = str(REPO / "clients" / "porthos_client.py")
    out = subprocess.run([sys.executable, script, "--url", url, "plan-base", "0.6", "0.3", "0.5",
                          "--mode", "dubins", "--execute", "smooth"],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stdout + out.stderr
    assert '"group": "base"' in out.stdout and '"kind": "execute"' in out.stdout
    robot = Porthos(url)
    pose = robot.state()["base"]["pose"]
    assert abs(pose["x"] - 0.6) < 0.02 and abs(pose["y"] - 0.3) < 0.02
    assert abs(pose["theta"] - 0.5) < 0.02
    robot.close()


def test_pick_and_place_example_moves_the_can(start_server):
    """clients/examples/pick_and_place.py in two_tables, as its help says: it drives to the can,
    picks it, drives it to the other table and places it, printing every stage and the final
    error; the simulation agrees that the can stands at the default target (0.10, 2.28)."""
    _, client = start_server(scene="two_tables", rtf=FAST_RTF, extra=("--no-octomap",))
    script = str(REPO / "clients" / "examples" / "pick_and_place.py")
    out = subprocess.run([sys.executable, script, "--url", f"http://127.0.0.1:{client.port}",
                          "--timeout", str(TASK_TIMEOUT)],
                         capture_output=True, text=True, timeout=300 * SLOWDOWN)
    assert out.returncode == 0, out.stdout + out.stderr
    for stage in ("base placement", "carry", "drive", "open", "pre-grasp", "approach", "close", "lift",
                  "transport", "lower", "release", "retreat"):
        assert f"  {stage} " in out.stdout, out.stdout
    assert "mm from the target in x, y" in out.stdout
    can = scene_object(client, "can")
    assert abs(can["pose"]["position"][0] - 0.10) < 0.01 and abs(can["pose"]["position"][1] - 2.28) < 0.01


# ---- the command line: exit codes, output, options --------------------------------------------

def test_cli_exit_codes_tell_refused_unreachable_and_bad_usage_apart(server):
    refused = cli("gripper", "0.9", url=url_of(server))
    assert refused.returncode == 2, refused.stderr
    assert "422 out_of_range" in refused.stderr and "opening" in refused.stderr  # the server's message
    error = json.loads(refused.stdout)["error"]
    assert error["status"] == 422 and error["code"] == "out_of_range" and error["message"]
    missing = cli("job", "job-999999", url=url_of(server))
    assert missing.returncode == 2 and json.loads(missing.stdout)["error"]["status"] == 404
    unreachable = cli("state", url="http://127.0.0.1:1")
    assert unreachable.returncode == 4, unreachable.stderr
    error = json.loads(unreachable.stdout)["error"]
    assert error["status"] is None and error["code"] == "unreachable"
    assert "127.0.0.1:1" in unreachable.stderr
    usage = cli("drive", "0.3", url=url_of(server))  # omega missing
    assert usage.returncode == 1 and "usage:" in usage.stderr


def test_cli_prints_pretty_json_or_one_line_with_json(server):
    pretty = cli("state", url=url_of(server))
    assert pretty.returncode == 0, pretty.stderr
    assert len(pretty.stdout.strip().splitlines()) > 10
    assert "sim_time" in json.loads(pretty.stdout) and "base at" in pretty.stderr  # the summary
    for args in (("--json", "state"), ("state", "--json")):  # before or after the command
        compact = cli(*args, url=url_of(server))
        assert compact.returncode == 0, compact.stderr
        lines = compact.stdout.splitlines()
        assert len(lines) == 1 and json.loads(lines[0])["base"]["pose"]["x"] == pytest.approx(0, abs=0.01)
    quiet = cli("-q", "--json", "health", url=url_of(server))
    assert quiet.returncode == 0 and quiet.stderr == "" and json.loads(quiet.stdout)["status"] == "ok"


def test_cli_takes_negative_option_values(server, client):
    pose = ("--position", "0.45406,0.18,0.4447")
    for orientation in (("--orientation", "-0.5,-0.5,0.5,-0.5"), ("--orientation=-0.5,-0.5,0.5,-0.5",)):
        out = cli("--json", "ik", *pose, *orientation, url=url_of(server))
        assert out.returncode == 0, out.stderr
        assert len(json.loads(out.stdout)["solutions"]) == 1
    out = cli("--json", "plan", *pose, "--orientation", "-0.5,-0.5,0.5,-0.5", "--seed", "1",
              url=url_of(server))
    assert out.returncode == 0, out.stderr
    job = json.loads(out.stdout)
    assert job["status"] == "succeeded"
    assert job["request"]["goal"]["pose"]["orientation"] == [-0.5, -0.5, 0.5, -0.5]
    out = cli("--json", "scene", "add", "crate", "--box", "0.2,0.2,0.2", "--position", "1.5,-0.8,0.1",
              url=url_of(server))
    assert out.returncode == 0, out.stderr
    assert scene_object(client, "crate")["pose"]["position"] == pytest.approx([1.5, -0.8, 0.1], abs=1e-6)


def test_cli_reads_the_url_and_the_token_from_the_environment(start_server):
    token = "client-secret"
    process, _ = start_server(rtf="max", extra=("--no-octomap", "--token", token))
    url = url_of(process)
    out = cli("--json", "state", env=cli_env(PORTHOS_URL=url, PORTHOS_TOKEN=token))
    assert out.returncode == 0, out.stderr
    assert "sim_time" in json.loads(out.stdout)
    refused = cli("state", env=cli_env(PORTHOS_URL=url))
    assert refused.returncode == 2 and "401 unauthorized" in refused.stderr
    assert cli("state", "--token", token, env=cli_env(PORTHOS_URL=url, PORTHOS_TOKEN="wrong")).returncode == 0
    assert cli("health", env=cli_env(PORTHOS_URL=url)).returncode == 0  # needs no token
    # PORTHOS_URL is where the command goes, unless --url says otherwise.
    nowhere = cli_env(PORTHOS_URL="http://127.0.0.1:1", PORTHOS_TOKEN=token)
    assert cli("health", env=nowhere).returncode == 4
    assert cli("health", url=url, env=nowhere).returncode == 0
    # The library and its WebSocket send the token too.
    with Porthos(url, token=token) as robot:
        assert robot.state()["paused"] is False
        with robot.stream(topics=["state"], read_timeout=10) as ws:
            assert ws.recv()["topic"] == "state"
    with pytest.raises(RefusedError) as refusal:
        Porthos(url).state()
    assert refusal.value.status == 401 and refusal.value.code == "unauthorized"
    with pytest.raises(RefusedError) as refusal:
        Porthos(url).stream(topics=["state"])
    assert refusal.value.status == 401


def test_cli_wait_timeout_cancel_and_a_canceled_job(server, client):
    url = url_of(server)
    out = cli("--json", *SLOW_PLAN, "--wait-timeout", "1", url=url)
    assert out.returncode == 6, out.stdout + out.stderr  # still running
    job = json.loads(out.stdout)
    assert job["kind"] == "execute" and job["status"] == "running", job
    cancel = cli("--json", "cancel", job["id"], "--wait", url=url)
    assert cancel.returncode == 0, cancel.stderr
    assert json.loads(cancel.stdout)["status"] == "canceled"
    waited = cli("--json", "wait", job["id"], url=url)
    assert waited.returncode == 3, waited.stderr  # the job was canceled
    assert json.loads(waited.stdout)["status"] == "canceled"
    shown = cli("--json", "job", job["id"], url=url)
    assert shown.returncode == 0 and json.loads(shown.stdout)["id"] == job["id"]
    listing = json.loads(cli("--json", "jobs", url=url).stdout)
    assert job["id"] in [j["id"] for j in listing["jobs"]]
    with pytest.raises(JobFailedError) as failure:
        Porthos(url).wait_job(job["id"], check=True)
    assert failure.value.job["status"] == "canceled" and failure.value.code == "canceled"


def test_ctrl_c_cancels_the_job_being_waited_on(server, client):
    """SIGINT to a client waiting on a long execution, its stderr a terminal: the progress bar
    was drawn, the job is canceled (DELETE), the client exits 130 with the canceled job."""
    before = {j["id"] for j in client.get("/v1/jobs").json()["jobs"]}
    master, slave = pty.openpty()
    process = subprocess.Popen([sys.executable, SCRIPT, "--url", url_of(server), "--json", *SLOW_PLAN],
                               stdout=subprocess.PIPE, stderr=slave, text=True, env=cli_env())
    os.close(slave)
    terminal = []

    def read_terminal():
        while True:
            try:
                data = os.read(master, 4096)
            except OSError:  # EIO: the client closed its end
                return
            if not data:
                return
            terminal.append(data)

    reader = threading.Thread(target=read_terminal, daemon=True)
    reader.start()
    try:
        def running_execution():
            jobs = client.get("/v1/jobs").json()["jobs"]
            return next((j for j in jobs if j["id"] not in before and j["kind"] == "execute"
                         and j["status"] == "running"), None)
        job = wait_until(running_execution, timeout=20)
        assert job, "the execution did not start"
        time.sleep(0.5)  # a few polls: the bar is drawn
        process.send_signal(signal.SIGINT)
        stdout, _ = process.communicate(timeout=30 * SLOWDOWN)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    reader.join(timeout=5)
    os.close(master)
    text = b"".join(terminal).decode(errors="replace")
    assert process.returncode == 130, text
    assert json.loads(stdout)["status"] == "canceled"
    assert client.get(f"/v1/jobs/{job['id']}").json()["status"] == "canceled"
    assert f"{job['id']} execute running" in text and "%" in text  # the progress bar
    assert "interrupted" in text


def test_cli_stream_prints_state_lines(server):
    out = cli("stream", "--topics", "state", "--rate", "20", "--count", "3", url=url_of(server))
    assert out.returncode == 0, out.stderr
    messages = [json.loads(line) for line in out.stdout.splitlines()]
    assert len(messages) == 3 and {m["topic"] for m in messages} == {"state"}
    times = [m["data"]["sim_time"] for m in messages]
    assert times[0] < times[1] < times[2]


def test_library_stream_delivers_job_events(server):
    with Porthos(url_of(server)) as robot, robot.stream(topics=["jobs"], read_timeout=10) as ws:
        job = robot.plan(joints={"elbow_pitch": 0.3}, seed=1, wait=True)
        events = []
        while "succeeded" not in events:
            message = ws.recv()
            assert message is not None and message["topic"] == "jobs"
            if message["data"]["job"]["id"] == job["id"]:
                events.append(message["data"]["event"])
        ws.send({"topics": ["state"]})  # a message of ours, masked, understood
        assert ws.recv()["topic"] in ("jobs", "state")
    assert events[0] == "created"


def test_cli_downloads_images_clouds_and_octomaps(server, tmp_path):
    url = url_of(server)
    depth = tmp_path / "depth.png"
    out = cli("render", "--kind", "depth", "--width", "160", "--height", "120", "--realism", "false",
              "--out", str(depth), url=url)
    assert out.returncode == 0, out.stderr
    assert read_png(depth.read_bytes()).shape == (120, 160)
    raw = subprocess.run([sys.executable, SCRIPT, "--url", url, "snapshot", "--width", "64",
                          "--height", "48", "--out", "-"], capture_output=True, env=cli_env(), timeout=60)
    assert raw.returncode == 0 and read_png(raw.stdout).shape == (48, 64, 3)
    cloud = tmp_path / "cloud.pcd"
    out = cli("--json", "pointcloud", "--stride", "8", "--out", str(cloud), url=url)
    assert out.returncode == 0, out.stderr
    header, points = read_pcd(cloud.read_bytes())
    assert json.loads(out.stdout)["points"] == len(points) > 100
    for name, reader in (("map.bt", read_octomap_bt), ("map.ot", read_octomap_ot)):
        path = tmp_path / name
        out = cli("octomap", "--out", str(path), url=url)
        assert out.returncode == 0, out.stderr
        reader(path.read_bytes())  # raises on the other format
    urdf = tmp_path / "porthos.urdf"
    assert cli("urdf", "--out", str(urdf), url=url).returncode == 0
    assert "<robot" in urdf.read_text()


def test_cli_edits_the_scene(server, client, tmp_path):
    url = url_of(server)
    assert cli("scene", "add", "crate", "--box", "0.2,0.2,0.2", "--position", "1.5,0.8,0.1",
               url=url).returncode == 0
    exported = tmp_path / "mine.scene"
    assert cli("scene", "export", "--out", str(exported), url=url).returncode == 0
    assert "* crate" in exported.read_text()
    removed = cli("--json", "scene", "remove", "crate", url=url)
    assert removed.returncode == 0
    assert "crate" not in [o["name"] for o in json.loads(removed.stdout)["objects"]]
    assert cli("scene", "import", str(exported), url=url).returncode == 0
    assert scene_object(client, "crate")["pose"]["position"] == pytest.approx([1.5, 0.8, 0.1], abs=1e-6)
    shown = json.loads(cli("--json", "scene", url=url).stdout)
    assert "crate" in [o["name"] for o in shown["objects"]]
    again = cli("scene", "add", "crate", "--box", "0.2,0.2,0.2", "--position", "1.5,0.8,0.1", url=url)
    assert again.returncode == 2 and "409 name_taken" in again.stderr
    unknown = cli("attach", "no_such_thing", url=url)
    assert unknown.returncode == 2 and "404 unknown_object" in unknown.stderr
    check = cli("--json", "check", "elbow_pitch=0.4", url=url)
    assert check.returncode == 0 and json.loads(check.stdout)["valid"] is True


# ---- the library: typed errors and the retry policy -------------------------------------------

class DroppingServer:
    """A fake HTTP server on a free port that closes the first `drops` connections after reading
    their request, and answers the next ones {"ok": true}; it counts the requests per method."""

    def __init__(self, drops):
        self.drops = drops
        self.requests = []
        self.listener = socket.create_server(("127.0.0.1", 0))
        self.port = self.listener.getsockname()[1]
        threading.Thread(target=self._serve, daemon=True).start()

    def _serve(self):
        while True:
            try:
                connection, _ = self.listener.accept()
            except OSError:
                return
            with connection:
                data = b""
                while b"\r\n\r\n" not in data:
                    chunk = connection.recv(65536)
                    if not chunk:
                        break
                    data += chunk
                if not data:
                    continue
                self.requests.append(data.split(b" ", 1)[0].decode())
                if len(self.requests) <= self.drops:
                    connection.shutdown(socket.SHUT_RDWR)
                    continue
                body = b'{"ok": true}'
                connection.sendall(b"HTTP/1.1 200 OK\r\nContent-Type: application/json\r\n"
                                   b"Connection: close\r\nContent-Length: %d\r\n\r\n%s" % (len(body), body))

    def close(self):
        self.listener.close()


def test_library_retries_a_dropped_get_once_and_never_a_post():
    fake = DroppingServer(drops=1)
    try:
        assert Porthos(f"http://127.0.0.1:{fake.port}").state() == {"ok": True}
        assert fake.requests == ["GET", "GET"]
    finally:
        fake.close()
    fake = DroppingServer(drops=1)
    try:
        with pytest.raises(UnreachableError) as dropped:
            Porthos(f"http://127.0.0.1:{fake.port}").pause()
        assert dropped.value.code == "connection_dropped" and dropped.value.status is None
        assert fake.requests == ["POST"]  # sent once
    finally:
        fake.close()
    fake = DroppingServer(drops=2)
    try:
        with pytest.raises(UnreachableError):
            Porthos(f"http://127.0.0.1:{fake.port}").state()
        assert fake.requests == ["GET", "GET"]  # one retry, no more
    finally:
        fake.close()


def test_library_errors_are_typed(server):
    robot = Porthos(url_of(server))
    with pytest.raises(RefusedError) as refusal:
        robot.arm({"elbow_pitch": 9.0})
    assert (refusal.value.status, refusal.value.code) == (422, "out_of_range")
    assert isinstance(refusal.value, PorthosError) and refusal.value.message
    with pytest.raises(RefusedError) as refusal:
        robot.trace(robot.plan(joints={"elbow_pitch": 0.2}, seed=1, wait=True)["id"])
    assert refusal.value.status == 404 and refusal.value.code == "no_trace"
    robot.close()
    with pytest.raises(UnreachableError) as unreachable:
        Porthos("http://127.0.0.1:1").health()
    assert unreachable.value.status is None and isinstance(unreachable.value, PorthosError)


# ---- the examples ---------------------------------------------------------------------------

def test_drive_around_example_reaches_the_far_side_of_the_cylinder(start_server):
    """clients/examples/drive_around.py: experiment 2 in the cylinder scene; the simulation
    agrees that the base ended at the goal, (1.8, 0.55, pi/2), behind the cylinder."""
    _, client = start_server(scene="cylinder", rtf="max", extra=("--no-octomap",))
    out = subprocess.run([sys.executable, str(EXAMPLES / "drive_around.py"), "--url",
                          f"http://127.0.0.1:{client.port}"],
                         capture_output=True, text=True, timeout=300 * SLOWDOWN)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "cylinder: centre (1.00, 0.00), radius 0.20 m" in out.stdout
    assert "contacts: none" in out.stdout and "closest approach" in out.stdout
    pose = client.state()["base"]["pose"]
    assert abs(pose["x"] - 1.8) < 0.05 and abs(pose["y"] - 0.55) < 0.05
    assert abs(pose["theta"] - 1.5708) < 0.05
    executions = [j for j in client.get("/v1/jobs").json()["jobs"] if j["kind"] == "execute"]
    assert [j["group"] for j in executions] == ["base"] and executions[0]["status"] == "succeeded"


def test_plot_tracking_example_draws_desired_and_actual(server, tmp_path):
    """clients/examples/plot_tracking.py: a PNG of the figure's size with both curves drawn
    (desired C0 blue, dashed over actual C1 orange), from a trace of dozens of samples."""
    figure = tmp_path / "tracking.png"
    out = subprocess.run([sys.executable, str(EXAMPLES / "plot_tracking.py"), str(figure), "--url",
                          url_of(server), "--joint", "shoulder_pitch"],
                         capture_output=True, text=True, timeout=120 * SLOWDOWN)
    assert out.returncode == 0, out.stdout + out.stderr
    data = figure.read_bytes()
    assert data[:8] == PNG_SIGNATURE and 10_000 < len(data) < 2_000_000
    width, height = struct.unpack(">II", data[16:24])  # IHDR
    assert (width, height) == (800, 500)
    samples = int(out.stdout.split(" samples")[0].split()[-1])
    assert samples > 20
    error = float(out.stdout.split("max tracking error ")[1].split()[0])
    assert error < 0.05
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image
    pixels = matplotlib.image.imread(str(figure))[..., :3]
    for colour in ((0x1f, 0x77, 0xb4), (0xff, 0x7f, 0x0e)):
        near = (np.abs(pixels - np.array(colour) / 255.0).max(axis=2) < 0.06).sum()
        assert near > 200, (colour, near)  # a drawn curve, not a legend swatch alone
