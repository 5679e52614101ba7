"""Pick and place tasks end to end in table_pick, checked from the simulated state: the can
leaves the table only between close and release, ends upright within 1 cm of the place
position; refusals come before anything moves; cancel stops the robot safely."""

import numpy as np
import pytest

from porthos_testing import FAST_RTF, TASK_TIMEOUT, scene_object, tilt, wait_job, wait_until

CAN_HOME = [0.48, -0.20, 0.44]
PLACE = [0.50, -0.08, 0.44]


@pytest.fixture
def pick_world(start_server):
    _, client = start_server(scene="table_pick", rtf="max", extra=("--no-octomap",))
    return client


@pytest.fixture
def real_time_pick_world(start_server):
    """At real time, so a stage lasts long enough (a second or more) to be cancelled in."""
    _, client = start_server(scene="table_pick", rtf="1", extra=("--no-octomap",))
    return client


def can(client):
    return scene_object(client, "can")


def cancel_in_stage(client, path, body, stage):
    """Starts a task, cancels it once it runs `stage`; the task's final job."""
    response = client.post(path, body)
    assert response.status == 202, response.body
    job_id = response.json()["id"]
    assert wait_until(lambda: client.get(f"/v1/jobs/{job_id}").json()
                      .get("progress", {}).get("stage") == stage, timeout=10)
    assert client.delete(f"/v1/jobs/{job_id}").status == 202
    job = wait_job(client, job_id, timeout=20)
    assert job["status"] == "canceled", job
    assert wait_until(lambda: all(abs(j["velocity"]) < 0.01
                                  for j in client.state()["joints"].values()), timeout=10)
    return job


def run_task(client, path, body):
    response = client.post(path, {**body, "wait": True})
    assert response.status == 200, response.body
    return response.json()


def test_pick_then_place_moves_the_can_and_stands_it_upright(pick_world):
    picked = run_task(pick_world, "/v1/tasks/pick", {"object": "can"})
    assert picked["kind"] == "task" and picked["status"] == "succeeded", picked
    result = picked["result"]
    assert [s["name"] for s in result["stages"]] == ["open", "pre-grasp", "approach", "close", "lift"]
    assert all(s["status"] == "succeeded" for s in result["stages"])
    assert result["holding"] == "can"
    approach = next(s for s in result["stages"] if s["name"] == "approach")
    assert approach["figures"]["fraction"] >= 0.04 / 0.06
    state = pick_world.state()
    assert state["gripper"]["grasped"] and state["gripper"]["holding"] == "can"
    lifted = can(pick_world)["pose"]
    assert lifted["position"][2] > CAN_HOME[2] + 0.045  # off the table, 5 cm up
    assert tilt(lifted["orientation"]) < 0.05

    placed = run_task(pick_world, "/v1/tasks/place", {"object": "can", "position": PLACE})
    assert placed["status"] == "succeeded", placed
    result = placed["result"]
    assert [s["name"] for s in result["stages"]] == ["transport", "lower", "release", "retreat"]
    assert result["holding"] is None
    assert result["figures"]["placement_error_xy"] < 0.01
    assert result["figures"]["tilt"] < 0.05
    # The simulation agrees: the can stands there, let go of, and stays.
    assert wait_until(lambda: pick_world.state()["gripper"]["holding"] is None, timeout=5)
    final = can(pick_world)["pose"]
    assert np.linalg.norm(np.array(final["position"][:2]) - PLACE[:2]) < 0.01
    assert abs(final["position"][2] - PLACE[2]) < 0.003
    assert tilt(final["orientation"]) < 0.05


def test_refusals_come_before_anything_moves(pick_world):
    before = pick_world.state()["joints"]
    cases = [
        ("/v1/tasks/pick", {"object": "ghost"}, 404, "unknown_object"),
        ("/v1/tasks/pick", {"object": "table"}, 422, "not_graspable"),
        ("/v1/tasks/pick", {"object": "can", "force": 9}, 422, "out_of_range"),
        ("/v1/tasks/pick", {"object": "can", "speed": 1}, 400, "unknown_field"),
        ("/v1/tasks/place", {"object": "can", "position": PLACE}, 409, "not_attached"),
        ("/v1/tasks/place", {"object": "can", "position": [0.5, 0, 0.44], "frame": "base"}, 422,
         "invalid_value"),
    ]
    for path, body, status, code in cases:
        response = pick_world.post(path, body)
        assert response.status == status, (body, response.body)
        assert response.json()["error"]["code"] == code, (body, response.body)
    after = pick_world.state()["joints"]
    assert all(abs(after[k]["position"] - before[k]["position"]) < 1e-3 for k in before)
    assert np.linalg.norm(np.array(can(pick_world)["pose"]["position"]) - CAN_HOME) < 0.002


def test_place_refuses_a_position_off_any_surface_and_pick_while_holding(pick_world):
    assert run_task(pick_world, "/v1/tasks/pick", {"object": "can"})["status"] == "succeeded"
    off = pick_world.post("/v1/tasks/place", {"object": "can", "position": [0.5, -0.1, 0.60]})
    assert off.status == 422 and off.json()["error"]["code"] == "invalid_goal", off.body
    assert "no surface under" in off.json()["error"]["message"]
    again = pick_world.post("/v1/tasks/pick", {"object": "can"})
    assert again.status == 409 and again.json()["error"]["code"] == "holding", again.body
    assert pick_world.state()["gripper"]["holding"] == "can"


def test_cancel_during_the_move_stops_the_arm_and_leaves_the_can(real_time_pick_world):
    pick_world = real_time_pick_world
    job = cancel_in_stage(pick_world, "/v1/tasks/pick", {"object": "can"}, "pre-grasp")
    stages = job["result"]["stages"]
    assert stages[-1]["name"] == "pre-grasp" and stages[-1]["status"] == "canceled", stages
    assert job["result"]["holding"] is None
    assert np.linalg.norm(np.array(can(pick_world)["pose"]["position"]) - CAN_HOME) < 0.002


def test_a_can_too_wide_for_the_jaw_is_not_graspable(start_server):
    _, client = start_server(scene="table_can", rtf="max", extra=("--no-octomap",))
    refused = client.post("/v1/tasks/pick", {"object": "can"})
    assert refused.status == 422, refused.body
    error = refused.json()["error"]
    assert error["code"] == "not_graspable"
    assert "60 mm wide" in error["message"] and "34 mm" in error["message"], error


def test_cancel_mid_transport_stops_the_arm_with_the_can_held(real_time_pick_world):
    """Cancelled while carrying the can, the arm brakes and the can stays in the hand: held, off
    the table, never in between."""
    pick_world = real_time_pick_world
    assert run_task(pick_world, "/v1/tasks/pick", {"object": "can"})["status"] == "succeeded"
    job = cancel_in_stage(pick_world, "/v1/tasks/place", {"object": "can", "position": PLACE},
                          "transport")
    assert job["result"]["stages"][-1]["name"] == "transport"
    assert job["result"]["holding"] == "can"
    state = pick_world.state()
    assert state["gripper"]["grasped"] and state["gripper"]["holding"] == "can"
    assert can(pick_world)["pose"]["position"][2] > CAN_HOME[2] + 0.03  # still off the table


# two_tables: the can 1.8 m ahead on table_a, out of reach from the start; table_b 2.5 m to the left.
CAN_A = [1.78, -0.20, 0.44]
PLACE_B = [0.10, 2.28, 0.44]


@pytest.fixture
def two_tables(start_server):
    _, client = start_server(scene="two_tables", rtf=FAST_RTF, extra=("--no-octomap",))
    return client


def stage_named(job, name):
    return next(s for s in job["result"]["stages"] if s["name"] == name)


def test_out_of_reach_the_tasks_drive_the_base_first(two_tables):
    """Pick drives to table_a, place drives the held can to table_b: base placement, carry and
    drive come first, the arm's stages follow from where the base stopped, and the can ends
    upright within 1 cm of the place on the other table."""
    picked = run_task(two_tables, "/v1/tasks/pick", {"object": "can", "timeout": TASK_TIMEOUT})
    assert picked["status"] == "succeeded", picked
    assert picked["group"] == "whole_body"
    assert [s["name"] for s in picked["result"]["stages"]] == [
        "base placement", "carry", "drive", "open", "pre-grasp", "approach", "close", "lift"]
    placement = stage_named(picked, "base placement")["figures"]
    drive = stage_named(picked, "drive")["figures"]
    assert 1.0 < placement["travel"] < 1.6, placement
    assert drive["position_error"] < 0.02 and drive["yaw_error"] < 0.02, drive
    pose = two_tables.state()["base"]["pose"]
    assert np.hypot(pose["x"] - placement["x"], pose["y"] - placement["y"]) < 0.03, (pose, placement)
    assert pose["x"] + 0.25 < 1.625  # stopped short of table_a's edge
    assert two_tables.state()["gripper"]["holding"] == "can"
    assert scene_object(two_tables, "can")["pose"]["position"][2] > CAN_A[2] + 0.045

    # The middle of table_b is 0.375 m from every edge: no base pose reaches it. Refused, unmoved.
    before = two_tables.state()["base"]["pose"]
    far = two_tables.post("/v1/tasks/place", {"object": "can", "position": [0.0, 2.5, 0.44]})
    assert far.status == 422 and far.json()["error"]["code"] == "goal_unreachable", far.body
    assert "no base pose around it is collision-free" in far.json()["error"]["message"], far.body
    after = two_tables.state()["base"]["pose"]
    assert np.hypot(after["x"] - before["x"], after["y"] - before["y"]) < 1e-3

    placed = run_task(two_tables, "/v1/tasks/place",
                      {"object": "can", "position": PLACE_B, "timeout": TASK_TIMEOUT})
    assert placed["status"] == "succeeded", placed
    assert [s["name"] for s in placed["result"]["stages"]] == [
        "base placement", "carry", "drive", "transport", "lower", "release", "retreat"]
    assert placed["result"]["figures"]["placement_error_xy"] < 0.01
    assert placed["result"]["figures"]["tilt"] < 0.05
    assert wait_until(lambda: two_tables.state()["gripper"]["holding"] is None, timeout=5)
    final = scene_object(two_tables, "can")["pose"]
    assert np.linalg.norm(np.array(final["position"][:2]) - PLACE_B[:2]) < 0.01
    assert abs(final["position"][2] - PLACE_B[2]) < 0.003
    assert tilt(final["orientation"]) < 0.05


def test_cancel_while_driving_stops_the_base(start_server):
    """Cancelled on its way to table_a at speed, the base brakes to a stop; nothing was grasped."""
    _, client = start_server(scene="two_tables", rtf="1", extra=("--no-octomap",))
    response = client.post("/v1/tasks/pick", {"object": "can"})
    assert response.status == 202, response.body
    job_id = response.json()["id"]
    assert wait_until(lambda: client.get(f"/v1/jobs/{job_id}").json()
                      .get("progress", {}).get("stage") == "drive", timeout=10)
    assert wait_until(lambda: client.state()["base"]["twist"]["v"] > 0.2, timeout=10)
    assert client.delete(f"/v1/jobs/{job_id}").status == 202
    job = wait_job(client, job_id, timeout=20)
    assert job["status"] == "canceled", job
    stages = job["result"]["stages"]
    assert [s["name"] for s in stages] == ["base placement", "carry", "drive"], stages
    assert stages[-1]["status"] == "canceled", stages
    assert job["result"]["holding"] is None
    assert wait_until(lambda: abs(client.state()["base"]["twist"]["v"]) < 0.01, timeout=10)
    stopped = client.state()["base"]["pose"]
    assert 0.05 < stopped["x"] < 1.2, stopped  # on its way, short of the placement
    assert np.linalg.norm(np.array(can(client)["pose"]["position"]) - CAN_A) < 0.002


def test_a_pick_takes_the_grasp_it_is_given(pick_world):
    """The lab's grasp given in the request (the pads 3.3 cm above the can's centre, the fingers
    along world +x): the gripper closes there; a grasp beside the object is refused unmoved."""
    # The fingers (link7's y axis) along world +x, closing along y, link7's z down.
    fingers_along_x = [0.7071068, 0.7071068, 0, 0]
    beside = pick_world.post("/v1/tasks/pick", {"object": "can", "grasp": {
        "position": [0.48, -0.10, 0.473], "orientation": fingers_along_x}})
    assert beside.status == 422 and beside.json()["error"]["code"] == "invalid_goal", beside.body
    assert "0.088 m from 'can'" in beside.json()["error"]["message"], beside.body
    grasp = [0.48, -0.20, 0.473]
    picked = run_task(pick_world, "/v1/tasks/pick", {"object": "can", "grasp": {
        "position": grasp, "orientation": fingers_along_x}})
    assert picked["status"] == "succeeded", picked
    assert [s["name"] for s in picked["result"]["stages"]] == ["open", "pre-grasp", "approach", "close", "lift"]
    state = pick_world.state()
    assert state["gripper"]["holding"] == "can"
    # Lifted 5 cm straight up from where it closed: the tool centre point over the given one.
    tcp = np.array(state["gripper"]["tcp"]["position"])
    assert np.linalg.norm(tcp[:2] - grasp[:2]) < 0.01, tcp
    assert abs(tcp[2] - (grasp[2] + 0.05)) < 0.01, tcp


def test_a_task_past_its_timeout_fails_saying_so(pick_world):
    """Out of simulated time mid-stage, the task stops its motion and fails (not 'canceled')."""
    job = run_task(pick_world, "/v1/tasks/pick", {"object": "can", "timeout": 2.0})
    assert job["status"] == "failed", job
    assert "ran past its timeout" in job["error"], job
    stages = job["result"]["stages"]
    assert [s["name"] for s in stages] == ["open", "pre-grasp"], stages  # 3.5 s of moving
    assert stages[-1]["status"] == "failed", stages
    assert job["result"]["holding"] is None
    assert wait_until(lambda: all(abs(j["velocity"]) < 0.01
                                  for j in pick_world.state()["joints"].values()), timeout=10)


def test_a_start_inside_the_padding_is_planned_with_less_padding(pick_world):
    """A lid put above the gripper, 5-10 mm from it: the pre-grasp plan from there is refused
    with the task's 1 cm padding (start_within_padding), so the task plans it with 5 mm, says so
    in the stage's figures, and the pick goes on."""
    client = pick_world

    def refused(padding):
        response = client.post("/v1/plan", {"goal": {"joints": {"shoulder_base": 0.3}},
                                            "collision": {"padding": padding, "sources": "objects"},
                                            "wait": True})
        return response.status == 422 and response.json()["error"]["code"] == "start_within_padding"

    def put_lid(height):
        client.delete("/v1/scene/objects/lid")  # 404 the first time
        lid = {"name": "lid", "shape": {"type": "box", "size": [0.1, 0.1, 0.02]},
               "pose": {"position": [0.18, 0.0, height]}}
        assert client.post("/v1/scene/objects", lid).status == 201

    low, high = 0.86, 1.0  # the lid's centre: touching the gripper .. far above it
    for _ in range(10):  # bisection to a clearance of about 7.5 mm
        put_lid((low + high) / 2)
        if refused(0.0075):
            low = (low + high) / 2
        else:
            high = (low + high) / 2
    put_lid(high)
    assert refused(0.01) and not refused(0.005)
    picked = run_task(client, "/v1/tasks/pick", {"object": "can"})
    assert picked["status"] == "succeeded", picked
    pre_grasp = next(s for s in picked["result"]["stages"] if s["name"] == "pre-grasp")
    assert pre_grasp["figures"]["padding"] == 0.005
    assert picked["result"]["holding"] == "can"
