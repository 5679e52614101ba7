"""Pause, step, resume, reset and rate; determinism of stepped runs."""

import pytest

from porthos_testing import wait_until


@pytest.fixture
def paused(start_server):
    process, client = start_server(rtf="max")
    client.pause()
    yield client
    client.close()


def test_pause_stops_time_and_step_advances_exactly(paused):
    t0 = paused.state()["sim_time"]
    step0 = paused.state()["step"]
    assert paused.state()["sim_time"] == t0
    reply = paused.step(100)
    assert reply["step"] == step0 + 100
    state = paused.state()
    assert state["paused"] is True
    assert state["step"] == step0 + 100
    assert abs(state["sim_time"] - (t0 + 100 * 0.002)) < 1e-9


def test_step_while_running_is_409(client):
    response = client.post("/v1/sim/step", {"steps": 10})
    assert response.status == 409
    assert response.json()["error"]["code"] == "not_paused"


def test_resume_runs_again(paused):
    t0 = paused.state()["sim_time"]
    assert paused.post("/v1/sim/resume").json() == {"paused": False}
    assert wait_until(lambda: paused.state()["sim_time"] > t0 + 1.0)
    assert paused.state()["paused"] is False


def test_reset_restores_home_and_controllers(paused):
    assert paused.post("/v1/base/velocity", {"v": 0.5, "omega": 1.0, "duration": 5}).status == 200
    assert paused.post("/v1/arm/joints", {"positions": {"shoulder_pitch": 1.0}}).status == 200
    paused.step(500)
    assert paused.state()["base"]["pose"]["x"] > 0.1
    assert paused.state()["joints"]["shoulder_pitch"]["position"] > 0.3
    reply = paused.post("/v1/sim/reset").json()
    assert reply == {"sim_time": 0.0, "keyframe": "home"}
    state = paused.state()
    assert state["sim_time"] == 0.0 and state["step"] == 0
    assert state["joints"]["shoulder_pitch"]["target"] == 0.0
    assert state["base"]["command"]["active"] is False
    assert state["base"]["command"]["last_stop"] == "reset"
    assert state["base"]["pose"]["x"] == 0.0 and state["base"]["pose"]["y"] == 0.0
    assert abs(state["joints"]["shoulder_pitch"]["position"]) < 1e-9


def run_script(client):
    client.reset()
    assert client.post("/v1/base/velocity", {"v": 0.3, "omega": -0.5, "duration": 1.5}).status == 200
    assert client.post("/v1/arm/joints", {"positions": {"elbow_pitch": 0.7, "wrist_yaw": -0.4}}).status == 200
    client.step(400)
    assert client.post("/v1/gripper", {"command": "open"}).status == 200
    client.step(300)
    state = client.state()
    del state["real_time_factor"]  # a wall-clock measurement
    return state


def test_same_commands_from_the_same_start_are_bit_identical(paused):
    first = run_script(paused)
    second = run_script(paused)
    # The JSON carries every double at full (round-trip) precision.
    assert first == second
    assert first["base"]["pose"]["x"] != 0.0


def test_rate_can_be_set_and_measured(start_server):
    """The measured factor follows the one set. Wall-clock bounds, so they leave room for a
    loaded 2-core machine: the empty scene without the OctoMap steps at ~25x real time on one
    core, so 4x is reached unless the sim thread is starved, and "max" is clearly faster than 4x.
    The factor is measured over the last second: each wait allows a few seconds to settle."""
    process, client = start_server(rtf="1", extra=("--no-octomap",))
    assert client.put("/v1/sim/rate", {"rtf": 4}).json() == {"rtf": 4}
    assert client.state()["rtf"] == 4
    assert wait_until(lambda: 3.2 < client.state()["real_time_factor"] < 4.8, timeout=5), \
        client.state()["real_time_factor"]
    assert client.put("/v1/sim/rate", {"rtf": "max"}).json() == {"rtf": "max"}
    assert wait_until(lambda: client.state()["real_time_factor"] > 8.0, timeout=5), \
        client.state()["real_time_factor"]
    assert client.state()["rtf"] == "max"
