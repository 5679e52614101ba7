"""The process: command line, the ready line, concurrency, graceful shutdown."""

import signal
import subprocess
import threading

import pytest

from porthos_testing import Server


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
        t.join()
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
