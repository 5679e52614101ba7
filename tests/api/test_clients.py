"""End-to-end: the shipped Python client and the curl examples against a real server."""

import os
import subprocess
import sys

import numpy as np
import pytest

from porthos_testing import REPO, scene_object
from readers import read_png

sys.path.insert(0, str(REPO / "clients"))
from porthos_client import Porthos, PorthosError  # noqa: E402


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
    assert bad.returncode == 1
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
    assert out.returncode == 1 and "422 out_of_range" in out.stderr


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
    _, client = start_server(scene="two_tables", rtf="max", extra=("--no-octomap",))
    script = str(REPO / "clients" / "examples" / "pick_and_place.py")
    out = subprocess.run([sys.executable, script, "--url", f"http://127.0.0.1:{client.port}"],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stdout + out.stderr
    for stage in ("base placement", "carry", "drive", "open", "pre-grasp", "approach", "close", "lift",
                  "transport", "lower", "release", "retreat"):
        assert f"  {stage} " in out.stdout, out.stdout
    assert "mm from the target in x, y" in out.stdout
    can = scene_object(client, "can")
    assert abs(can["pose"]["position"][0] - 0.10) < 0.01 and abs(can["pose"]["position"][1] - 2.28) < 0.01
