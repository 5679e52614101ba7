"""The process: command line, the ready line, concurrency, graceful shutdown."""

import shutil
import signal
import subprocess
import threading

import pytest

from porthos_testing import REPO, Server


def test_ready_line_and_sigint_shutdown(binary):
    process = Server(binary)
    assert process.first_line == f"listening on http://127.0.0.1:{process.port}"
    assert process.stop(signal.SIGINT) == 0


def test_sigterm_while_clients_are_connected(binary, spec):
    process = Server(binary)
    clients = [process.client(spec) for _ in range(4)]
    for c in clients:
        assert c.get("/v1/health").status == 200
    assert process.stop(signal.SIGTERM) == 0


def test_sixteen_concurrent_clients(binary, spec):
    process = Server(binary)
    failures = []

    def worker():
        c = process.client(spec)
        try:
            for _ in range(100):
                response = c.get("/v1/state")
                if response.status != 200:
                    failures.append(response.status)
        except Exception as error:  # noqa: BLE001 - reported below
            failures.append(repr(error))
        finally:
            c.close()

    threads = [threading.Thread(target=worker) for _ in range(16)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=60)
    assert not any(t.is_alive() for t in threads)
    assert failures == []
    assert process.stop() == 0


@pytest.mark.parametrize("args,message", [
    (["--rtf", "fast"], "--rtf"),
    (["--rtf", "-2"], "--rtf"),
    (["--scene", "atlantis"], "atlantis"),
    (["--scene", "/nonexistent/scene.xml"], "outside --mjcf-dir"),
    (["--scene", "/nonexistent/scene.xml", "--scene-dir", "/nonexistent"], "not found"),
    (["--host", "0.0.0.0"], "needs a token"),
    (["--host", "not-an-address"], "cannot listen"),
])
def test_bad_command_line_exits_with_a_message(binary, args, message):
    result = subprocess.run([binary, "--port", "0", *args], capture_output=True, text=True,
                            timeout=30)
    assert result.returncode != 0
    assert message in result.stderr
    assert "listening" not in result.stdout


def test_port_in_use_is_reported(binary):
    first = Server(binary)
    result = subprocess.run([binary, "--port", str(first.port)], capture_output=True, text=True,
                            timeout=30)
    assert result.returncode == 2
    assert "cannot listen" in result.stderr
    assert first.stop() == 0


@pytest.mark.parametrize("scene", ["empty", "cylinder", "narrow_passage", "table_can"])
def test_every_scene_serves(binary, spec, scene):
    process = Server(binary, scene=scene)
    c = process.client(spec)
    assert c.get("/v1/health").json()["scene"] == scene
    state = c.state()
    expected = (1.0, 1.0) if scene == "narrow_passage" else (0.0, 0.0)
    assert abs(state["base"]["pose"]["x"] - expected[0]) < 1e-3
    assert abs(state["base"]["pose"]["y"] - expected[1]) < 1e-3
    c.close()
    assert process.stop() == 0


MARKED_SCENE = """<mujoco model="porthos_marked">
  <include file="../porthos.xml"/>
  <include file="../world_common.xml"/>
  <worldbody>
    <body name="marker" pos="3 0 0.1">
      <geom name="marker" type="box" size="0.1 0.1 0.1"/>
    </body>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0 0 1 0 0 0  0 0 0 0  0 0 0 0 0 0 0  0 0"/>
  </keyframe>
</mujoco>
"""


@pytest.fixture
def own_mjcf_dir(tmp_path):
    """A copy of mjcf/ with one scene of its own (a marker box) and without `cylinder`."""
    directory = tmp_path / "mjcf"
    shutil.copytree(REPO / "mjcf", directory)
    (directory / "scenes" / "marked.xml").write_text(MARKED_SCENE)
    (directory / "scenes" / "cylinder.xml").unlink()
    return directory


def test_mjcf_dir_is_where_scenes_come_from(binary, spec, own_mjcf_dir):
    process = Server(binary, scene="marked", rtf="max", extra=("--mjcf-dir", str(own_mjcf_dir)))
    client = process.client(spec)
    assert client.get("/v1/health").json()["scene"] == "marked"
    assert "marker" in [o["name"] for o in client.get("/v1/scene").json()["objects"]]
    # A world change recomposes the model from the same directory: the marker stays.
    added = client.post("/v1/scene/objects", {"name": "crate", "shape": {"type": "box",
                        "size": [0.2, 0.2, 0.2]}, "pose": {"position": [-2, 0, 0.1]}})
    assert added.status == 201, added.body
    assert {"marker", "crate"} <= {o["name"] for o in added.json()["objects"]}
    client.close()
    assert process.stop() == 0


def test_a_scene_missing_from_the_mjcf_dir_is_not_taken_from_elsewhere(binary, own_mjcf_dir):
    result = subprocess.run([binary, "--port", "0", "--mjcf-dir", str(own_mjcf_dir),
                             "--scene", "cylinder"], capture_output=True, text=True, timeout=30)
    assert result.returncode != 0
    assert "cylinder" in result.stderr
    assert "listening" not in result.stdout


@pytest.mark.parametrize("value", ["0", "65", "two"])
def test_bad_http_threads_exit_with_a_message(binary, value):
    result = subprocess.run([binary, "--port", "0", "--http-threads", value], capture_output=True,
                            text=True, timeout=30)
    assert result.returncode != 0
    assert "--http-threads" in result.stderr
    assert "listening" not in result.stdout
