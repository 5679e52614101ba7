"""Whole-body plans (group whole_body): base and arm planned together in SE(2) x R^7 and executed
from one timed trajectory, checked from the simulated state: the base ends where the plan says
and the gripper where the goal asked, both halves started in the same step."""

import math

import numpy as np
import pytest

from porthos_testing import foxglove_first_message, scene_object

ARM = ["shoulder_base", "shoulder_pitch", "shoulder_yaw", "elbow_pitch", "wrist_roll", "wrist_yaw",
       "wrist_pitch"]


@pytest.fixture
def two_tables_server(start_server):
    return start_server(scene="two_tables", rtf="max", extra=("--no-octomap",))


@pytest.fixture
def two_tables(two_tables_server):
    return two_tables_server[1]


def plan(client, goal, **extra):
    response = client.post("/v1/plan", {"group": "whole_body", "goal": goal, "seed": 1,
                                        "wait": True, **extra})
    assert response.status == 200, response.body
    job = response.json()
    assert job["group"] == "whole_body" and job["status"] == "succeeded", job
    return job


def execute(client, plan_id):
    response = client.post("/v1/execute", {"plan": plan_id, "wait": True})
    assert response.status == 200, response.body
    job = response.json()
    assert job["group"] == "whole_body" and job["status"] == "succeeded", job
    return job


def test_a_configuration_goal_drives_the_base_and_moves_the_arm_at_once(two_tables):
    joints = {"shoulder_pitch": 0.3, "elbow_pitch": 0.8, "wrist_pitch": 0.5}
    job = plan(two_tables, {"pose2d": {"x": 0.8, "y": -0.6, "theta": -1.0}, "joints": joints})
    result = job["result"]
    assert result["valid"] is True
    assert result["base_travel"] > 0.9
    # One clock: the arm's trajectory and the base's have the same duration and samples.
    assert result["trajectory"]["duration"] == pytest.approx(result["base"]["trajectory"]["duration"])
    assert len(result["trajectory"]["points"]) == len(result["base"]["trajectory"]["points"])
    run = execute(two_tables, job["id"])["result"]
    # Both halves ran from the same simulation step.
    assert run["arm"]["started_at_sim_time"] == run["base"]["started_at_sim_time"]
    state = two_tables.state()
    pose = state["base"]["pose"]
    assert math.hypot(pose["x"] - 0.8, pose["y"] + 0.6) < 0.02
    assert abs(math.remainder(pose["theta"] + 1.0, 2 * math.pi)) < 0.02
    for name, value in joints.items():
        assert state["joints"][name]["position"] == pytest.approx(value, abs=0.02)


def test_a_gripper_pose_out_of_reach_is_reached_by_driving(two_tables):
    can = scene_object(two_tables, "can")["pose"]["position"]
    target = [can[0], can[1], can[2] + 0.15]
    start = two_tables.state()["base"]["pose"]
    job = plan(two_tables, {"pose": {"position": target, "frame": "world",
                                     "position_tolerance": 0.005}}, timeout=20)
    result = job["result"]
    goal_base = result["goal"]["pose2d"]
    assert math.hypot(goal_base["x"] - start["x"], goal_base["y"] - start["y"]) > 0.3
    execute(two_tables, job["id"])
    gripper = np.array(two_tables.state()["end_effector"]["pose"]["position"])
    assert np.linalg.norm(gripper - np.array(target)) < 0.03


def test_whole_body_refusals_come_before_anything_moves(two_tables):
    before = two_tables.state()["base"]["pose"]
    response = two_tables.post("/v1/plan", {"group": "whole_body",
                                            "goal": {"joints": {"elbow_pitch": 0.5}}})
    assert response.status == 422 and response.json()["error"]["code"] == "invalid_goal"
    can = scene_object(two_tables, "can")["pose"]["position"]
    response = two_tables.post("/v1/plan", {"group": "whole_body",
                                            "goal": {"pose2d": {"x": can[0], "y": can[1],
                                                                "theta": 0}}})
    assert response.status == 422 and response.json()["error"]["code"] == "goal_in_collision"
    response = two_tables.post("/v1/plan", {"group": "whole_body", "base": {"mode": "dubins"},
                                            "goal": {"pose2d": {"x": 1, "y": 0, "theta": 0}}})
    assert response.status == 422 and response.json()["error"]["code"] == "wrong_group"
    after = two_tables.state()["base"]["pose"]
    assert math.hypot(after["x"] - before["x"], after["y"] - before["y"]) < 1e-4


def test_an_object_put_in_the_path_after_planning_makes_the_plan_stale(two_tables):
    """Execution re-checks the whole path against the world as it is then."""
    job = plan(two_tables, {"pose2d": {"x": 0.8, "y": -0.6, "theta": -1.0},
                            "joints": {"shoulder_pitch": 0.3}})
    box = {"name": "late_box", "shape": {"type": "box", "size": [0.2, 0.2, 0.4]},
           "pose": {"position": [0.4, -0.3, 0.2]}}
    assert two_tables.post("/v1/scene/objects", box).status == 201
    before = two_tables.state()["base"]["pose"]
    refused = two_tables.post("/v1/execute", {"plan": job["id"], "wait": True})
    assert refused.status == 409, refused.body
    assert refused.json()["error"]["code"] == "plan_stale"
    after = two_tables.state()["base"]["pose"]
    assert math.hypot(after["x"] - before["x"], after["y"] - before["y"]) < 1e-4
    assert two_tables.delete("/v1/scene/objects/late_box").status in (200, 204)
    execute(two_tables, job["id"])


def test_the_live_scene_draws_the_whole_body_plans_gripper_path(two_tables_server):
    """/scene's plan line is the gripper's path in the world, the base's motion included."""
    server, client = two_tables_server
    plan(client, {"pose2d": {"x": 0.8, "y": -0.6, "theta": -1.0}, "joints": {"elbow_pitch": 0.8}})
    update = foxglove_first_message(server.port, "/scene")
    drawn = [e for e in update["entities"] if e["id"] == "plan"]
    assert len(drawn) == 1 and drawn[0]["frame_id"] == "world"
    points = drawn[0]["lines"][0]["points"]
    start = client.state()["end_effector"]["pose"]["position"]
    assert abs(points[0]["x"] - start[0]) < 0.02 and abs(points[0]["y"] - start[1]) < 0.02
    # The base drives 1 m: the gripper's path goes with it.
    assert math.hypot(points[-1]["x"] - points[0]["x"], points[-1]["y"] - points[0]["y"]) > 0.7
