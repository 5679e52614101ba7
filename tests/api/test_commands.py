"""Commands reach the simulation: base velocity (duration, watchdog), arm joints, gripper."""

import math

from porthos_testing import wait_until


def test_state_has_the_contract_fields(client):
    state = client.state()
    assert set(state["joints"]) == {"shoulder_base", "shoulder_pitch", "shoulder_yaw",
                                    "elbow_pitch", "wrist_roll", "wrist_yaw", "wrist_pitch",
                                    "claw_right", "claw_left"}
    pose = state["end_effector"]["pose"]
    assert abs(pose["position"][2] - 0.796) < 0.005  # link7 above the arm with q = 0
    assert abs(math.hypot(*pose["orientation"]) - 1.0) < 1e-9


def test_simulation_runs_in_real_time(client):
    first = client.state()["sim_time"]
    wait_until(lambda: client.state()["sim_time"] > first + 0.3, timeout=5)
    assert client.state()["sim_time"] > first + 0.3


def test_velocity_with_duration_moves_then_stops(client):
    client.reset()
    response = client.post("/v1/base/velocity", {"v": 0.4, "omega": 0.0, "duration": 1.0})
    assert response.status == 200
    body = response.json()
    assert body["has_duration"] is True
    end = body["expires_at"]
    wait_until(lambda: client.state()["sim_time"] > end + 1.0, timeout=10)
    state = client.state()
    assert abs(state["base"]["pose"]["x"] - 0.4) < 0.02
    assert abs(state["base"]["twist"]["v"]) < 1e-3
    assert state["base"]["command"]["last_stop"] == "duration"
    assert abs(state["base"]["odometry"]["x"] - state["base"]["pose"]["x"]) < 0.01


def test_watchdog_stops_the_base(client):
    client.reset()
    assert client.post("/v1/base/velocity", {"v": 0.3, "omega": 0.0}).status == 200
    wait_until(lambda: client.state()["base"]["command"]["last_stop"] == "watchdog", timeout=5)
    state = client.state()
    assert state["base"]["command"]["active"] is False
    assert state["base"]["pose"]["x"] < 0.3  # about 0.5 s of driving


def test_arm_joint_reaches_target(client):
    client.reset()
    assert client.post("/v1/arm/joints", {"positions": {"elbow_pitch": 0.5}}).status == 200
    wait_until(lambda: abs(client.state()["joints"]["elbow_pitch"]["position"] - 0.5) < 0.02,
               timeout=10)
    joint = client.state()["joints"]["elbow_pitch"]
    assert joint["target"] == 0.5
    assert abs(joint["position"] - 0.5) < 0.02


def test_gripper_open_and_opening(client):
    client.reset()
    response = client.post("/v1/gripper", {"command": "open"})
    assert response.status == 200
    assert abs(response.json()["target_opening"] - 0.034) < 1e-9
    wait_until(lambda: client.state()["gripper"]["opening"] > 0.032, timeout=10)
    assert client.post("/v1/gripper", {"opening": 0.01}).status == 200
    wait_until(lambda: abs(client.state()["gripper"]["opening"] - 0.01) < 0.002, timeout=10)
    assert abs(client.state()["gripper"]["opening"] - 0.01) < 0.002


def test_control_mode_can_be_switched(client):
    response = client.put("/v1/control", {"arm_mode": "thesis"})
    assert response.status == 200
    assert response.json()["arm_mode"] == "thesis"
    assert client.get("/v1/control").json()["arm_mode"] == "thesis"
    assert client.put("/v1/control", {"arm_mode": "feedforward"}).json()["arm_mode"] == \
        "feedforward"
