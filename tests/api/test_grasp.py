"""The physical grasp and Cartesian motion end to end in table_pick: move to the lab's pre-grasp,
approach along the fingers in a straight line, close on the can (held by friction), lift it,
put it back down and let go. Everything is checked from the simulated state."""

import numpy as np
import pytest

from porthos_testing import scene_object, tilt, wait_until

# The lab's grasp of the can (porthos_moves.cpp): link7 beside it, fingers along world +x.
GRASP = [0.41065, -0.189451, 0.472776]
FINGERS_ALONG_X = [0.7071068, 0.7071068, 0.0, 0.0]
APPROACH = 0.06  # m along the fingers (the lab's desired approach; 0.04 minimum)
CAN_HOME = [0.48, -0.20, 0.44]


@pytest.fixture
def pick(start_server):
    _, client = start_server(scene="table_pick", rtf="max", extra=("--no-octomap",))
    return client


def plan_and_run(client, body):
    plan = client.post("/v1/plan", {**body, "wait": True}).json()
    assert plan["status"] == "succeeded", plan
    done = client.post("/v1/execute", {"plan": plan["id"], "wait": True}).json()
    assert done.get("status") == "succeeded", done
    return plan["result"], done["result"]


def can(client):
    return scene_object(client, "can")


def test_approach_close_lift_and_put_back(pick):
    assert pick.post("/v1/gripper", {"command": "open"}).status == 200
    assert wait_until(lambda: pick.state()["gripper"]["opening"] > 0.0335, timeout=10)

    # Pre-grasp: 6 cm back from the grasp along the fingers, planned around the can and table.
    pre = [GRASP[0] - APPROACH, GRASP[1], GRASP[2]]
    plan_and_run(pick, {"goal": {"pose": {"position": pre, "orientation": FINGERS_ALONG_X,
                                          "frame": "world"}},
                        "seed": 1, "collision": {"sources": "objects"}})

    # The approach: a straight line along the fingers; the open pads pass the can about 4 mm away.
    approach, _ = plan_and_run(pick, {"cartesian": {"waypoints": [{"position": [0, APPROACH, 0]}],
                                                    "frame": "tool"},
                                      "collision": {"sources": "objects", "padding": 0.001}})
    assert approach["planner"] == "cartesian"
    assert approach["cartesian"]["fraction"] == 1.0
    assert approach["cartesian"]["max_line_deviation"] < 0.001
    assert abs(approach["ee_path_length"] - APPROACH) < 0.002
    state = pick.state()
    assert np.linalg.norm(np.array(state["end_effector"]["pose"]["position"]) - GRASP) < 0.003
    assert state["gripper"]["fingers"]["right"]["touching"] is None  # not pushed aside
    assert np.linalg.norm(np.array(can(pick)["pose"]["position"]) - CAN_HOME) < 0.002

    # Close: both pads stop on the can and press it with the grip force.
    assert pick.post("/v1/gripper", {"command": "close", "force": 3.0}).status == 200
    grasped = wait_until(lambda: (s := pick.state())["gripper"]["grasped"] and s, timeout=10)
    assert grasped, pick.state()["gripper"]
    gripper = grasped["gripper"]
    assert gripper["holding"] == "can"
    for finger in gripper["fingers"].values():
        assert finger["touching"] == "can" and finger["pressing"]
    assert wait_until(lambda: all(abs(f["normal_force"] - 3.0) < 0.5
                                  for f in pick.state()["gripper"]["fingers"].values()), timeout=5)
    assert abs(pick.state()["gripper"]["opening"] - 0.024) < 0.002  # the can's diameter

    # Lift 10 cm straight up. The can stands on the table at the start, so this line is planned
    # without collision checks (what touches at the start is the can and its table).
    up = [GRASP[0], GRASP[1], GRASP[2] + 0.10]
    plan_and_run(pick, {"cartesian": {"waypoints": [{"position": up}], "frame": "world",
                                      "avoid_collisions": False}})
    lifted = can(pick)
    assert lifted["dynamic"] is True
    assert lifted["pose"]["position"][2] > CAN_HOME[2] + 0.095  # GET /v1/scene: where it is now
    assert pick.state()["gripper"]["holding"] == "can"
    assert tilt(lifted["pose"]["orientation"]) < 0.05

    # While it is held the planners carry it: with the gripper 2 cm lower than where it grasped,
    # the arm is 6 cm above the table but the can it holds is 2 cm into it.
    low = [GRASP[0], GRASP[1], GRASP[2] - 0.02]
    ik = pick.post("/v1/ik", {"pose": {"position": low, "orientation": FINGERS_ALONG_X, "frame": "world"},
                              "check_collisions": False}).json()
    check = pick.post("/v1/collision/check", {"joints": ik["solutions"][0],
                                              "collision": {"sources": "objects", "padding": 0}}).json()
    assert check["valid"] is False, check
    assert [(c["a"], c["b"]) for c in check["contacts"]] == [("attached:can", "object:table")], check
    assert abs(check["contacts"][0]["depth"] - 0.02) < 0.004

    # Put it back down and let go.
    down = [GRASP[0], GRASP[1], GRASP[2] + 0.002]
    plan_and_run(pick, {"cartesian": {"waypoints": [{"position": down}], "frame": "world",
                                      "avoid_collisions": False}})
    assert pick.post("/v1/gripper", {"command": "open"}).status == 200
    assert wait_until(lambda: pick.state()["gripper"]["holding"] is None, timeout=10)
    assert wait_until(lambda: pick.state()["gripper"]["opening"] > 0.0335, timeout=10)
    placed = can(pick)
    assert np.linalg.norm(np.array(placed["pose"]["position"][:2]) - CAN_HOME[:2]) < 0.01
    assert abs(placed["pose"]["position"][2] - CAN_HOME[2]) < 0.003
    assert tilt(placed["pose"]["orientation"]) < 0.05


def test_cartesian_requests_are_checked(pick):
    cases = [
        ({"cartesian": {"waypoints": []}}, 422, "invalid_value"),
        ({"cartesian": {"waypoints": [{"orientation": [0, 0, 0, 1]}]}}, 400, None),
        ({"cartesian": {"waypoints": [{"position": [0, 0, 0.1]}], "frame": "moon"}}, 422, "invalid_value"),
        ({"cartesian": {"waypoints": [{"position": [0, 0, 0.1]}], "step": 0}, "wait": True}, 422,
         "out_of_range"),
        ({"cartesian": {"waypoints": [{"position": [0, 0, 0.1]}]}, "planner": "RRT"}, 400,
         "invalid_request"),
        ({"cartesian": {"waypoints": [{"position": [0, 0, 0.1]}]}, "goal": {"joints": {"elbow_pitch": 1}}},
         400, "invalid_request"),
        ({"group": "base", "cartesian": {"waypoints": [{"position": [0, 0, 0.1]}]}}, 422, "wrong_group"),
    ]
    for body, status, code in cases:
        response = pick.post("/v1/plan", body)
        assert response.status == status, (body, response.body)
        if code:
            assert response.json()["error"]["code"] == code, (body, response.body)


def test_a_line_out_of_reach_reports_how_far_it_got(pick):
    """1.5 m straight ahead from the pre-grasp: the arm stops where IK does, and says what
    fraction it achieved."""
    pre = [GRASP[0] - APPROACH, GRASP[1], GRASP[2] + 0.1]
    plan_and_run(pick, {"goal": {"pose": {"position": pre, "orientation": FINGERS_ALONG_X,
                                          "frame": "world"}},
                        "seed": 1, "collision": {"sources": "objects"}})
    far = [1.5, GRASP[1], GRASP[2] + 0.1]
    plan = pick.post("/v1/plan", {"cartesian": {"waypoints": [{"position": far}],
                                                "frame": "world", "min_fraction": 0.05},
                                  "collision": {"sources": "objects"}, "wait": True}).json()
    assert plan["status"] == "succeeded", plan
    cartesian = plan["result"]["cartesian"]
    assert 0.05 <= cartesian["fraction"] < 0.5
    assert "no IK solution" in cartesian["stopped"]
    refused = pick.post("/v1/plan", {"cartesian": {"waypoints": [{"position": far}],
                                                   "frame": "world"},
                                     "collision": {"sources": "objects"}, "wait": True}).json()
    assert refused["status"] == "failed"
    assert "of the Cartesian path can be followed" in refused["error"]
