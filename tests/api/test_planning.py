"""Arm planning and execution through the API: jobs, IK, collision checks, and the thesis's task
in table_can end to end (plan around the can against the OctoMap only, execute, never touch it)."""

import math
import re
import subprocess
import time

import pytest

from porthos_testing import Server, wait_job, wait_until

GRIPPER = [-0.5, -0.5, 0.5, -0.5]  # link7 fingers forward, opening vertically (x y z w)
START = [0.45406, -0.18, 0.4447]
GOAL = [0.45406, 0.18, 0.4447]
CAMERA_CLEAR = {"position": [0.28454, -0.15722, 0.70554],
                "orientation": [0.7071, -0.000503, -0.00041502, 0.70712]}


def plan_and_execute(client, joints):
    """Moves the arm to `joints` along a collision-free plan (known objects and OctoMap)."""
    plan = client.post("/v1/plan", {"goal": {"joints": joints}, "wait": True, "seed": 5}).json()
    assert plan.get("status") == "succeeded", plan
    job = client.post("/v1/execute", {"plan": plan["id"], "wait": True}).json()
    assert job["status"] == "succeeded", job


def move_arm(client, joints, tolerance=0.01):
    assert client.post("/v1/arm/joints", {"positions": joints}).status == 200
    wait_until(lambda: all(abs(client.state()["joints"][k]["position"] - v) < tolerance
                           for k, v in joints.items()), timeout=30)


@pytest.fixture(scope="module")
def table(binary, spec):
    """table_can at rtf max; the arm in the camera-clear pose and the OctoMap filled."""
    process = Server(binary, scene="table_can", rtf="max", extra=("--no-octomap",))
    client = process.client(spec)
    ik = client.post("/v1/ik", {"pose": CAMERA_CLEAR}).json()
    client.clear_pose = ik["solutions"][0]
    move_arm(client, client.clear_pose)
    client.post("/v1/octomap/reset")
    for _ in range(5):
        assert client.post("/v1/octomap/integrate").status == 200
    yield client
    client.close()
    assert process.stop() == 0


def test_ik_solves_and_reports_errors(table):
    body = table.post("/v1/ik", {"pose": {"position": START, "orientation": GRIPPER},
                                 "max_solutions": 3}).json()
    assert 1 <= len(body["solutions"]) <= 3
    assert body["position_error"] < 1e-3 and body["orientation_error"] < 0.01
    far = table.post("/v1/ik", {"pose": {"position": [1.5, 0, 0.5], "orientation": GRIPPER}})
    assert far.status == 422 and far.json()["error"]["code"] == "goal_unreachable"


def test_collision_check_of_configurations(table):
    ok = table.post("/v1/collision/check", {}).json()
    assert ok["valid"] is True and ok["min_distance"] > 0
    bad = table.post("/v1/collision/check", {"joints": {"shoulder_pitch": 1.2, "elbow_pitch": 1.2},
                                             "collision": {"sources": "objects"}}).json()
    assert bad["valid"] is False
    assert any(c["b"] == "object:table" for c in bad["contacts"])
    octomap = table.post("/v1/collision/check", {"joints": {"shoulder_pitch": 1.2, "elbow_pitch": 1.2},
                                                 "collision": {"sources": "octomap"}}).json()
    assert octomap["valid"] is False
    assert any(c["b"] == "octomap" for c in octomap["contacts"])


def test_plan_around_the_can_with_the_octomap_only_and_execute(table):
    octomap_only = {"sources": "octomap"}
    # Move to the thesis's start pose, planning against the OctoMap.
    to_start = table.post("/v1/plan", {"goal": {"pose": {"position": START, "orientation": GRIPPER}},
                                       "collision": octomap_only, "wait": True, "seed": 1}).json()
    assert to_start["status"] == "succeeded", to_start.get("error")
    done = table.post("/v1/execute", {"plan": to_start["id"], "wait": True}).json()
    assert done["status"] == "succeeded", done.get("error")
    can_before = next(o for o in table.get("/v1/scene").json()["objects"] if o["name"] == "can")

    plan = table.post("/v1/plan", {"goal": {"pose": {"position": GOAL, "orientation": GRIPPER}},
                                   "planner": "RRTConnect", "collision": octomap_only,
                                   "wait": True, "seed": 2}).json()
    assert plan["status"] == "succeeded", plan.get("error")
    result = plan["result"]
    assert result["valid"] is True
    assert result["ee_path_length"] > 0.36  # the straight line goes through the can
    assert result["planning_time"] < 5.0
    points = result["trajectory"]["points"]
    assert points[0]["t"] == 0 and points[-1]["t"] == pytest.approx(result["trajectory"]["duration"])

    execution = table.post("/v1/execute", {"plan": plan["id"], "wait": True}).json()
    assert execution["status"] == "succeeded", execution.get("error")
    outcome = execution["result"]
    assert outcome["contacts"] == []  # the arm touched nothing (MuJoCo contacts)
    assert outcome["goal_error"] < 0.01
    assert outcome["max_tracking_error"] < 0.05
    pose = table.state()["end_effector"]["pose"]
    assert math.dist(pose["position"], GOAL) < 0.005
    dot = abs(sum(a * b for a, b in zip(pose["orientation"], GRIPPER)))
    assert 2 * math.acos(min(1.0, dot)) < 0.05
    can_after = next(o for o in table.get("/v1/scene").json()["objects"] if o["name"] == "can")
    assert math.dist(can_before["pose"]["position"], can_after["pose"]["position"]) < 0.002

    trace = table.get(f"/v1/jobs/{execution['id']}/trace").json()
    assert trace["joints"] == result["joint_names"]
    assert len(trace["time"]) > 20
    assert len(trace["desired"][0]) == 7 and len(trace["actual"][0]) == 7


def test_orientation_path_constraint_is_kept(table):
    state = table.state()
    here = state["end_effector"]["pose"]
    plan = table.post("/v1/plan", {
        "goal": {"pose": {"position": [here["position"][0], here["position"][1] - 0.12,
                                       here["position"][2] + 0.12],
                          "orientation": here["orientation"], "frame": "world"}},
        "path_constraint": {"orientation": here["orientation"], "frame": "world", "tolerance": 0.1},
        "collision": {"sources": "octomap"}, "wait": True, "seed": 4}).json()
    assert plan.get("status") == "succeeded", plan
    assert plan["result"]["max_orientation_deviation"] <= 0.1 + 1e-6


def test_asynchronous_plan_job_and_listing(table):
    response = table.post("/v1/plan", {"goal": {"joints": {"wrist_roll": 0.3}}, "seed": 3})
    assert response.status == 202
    job = response.json()
    assert job["status"] in ("queued", "running", "succeeded")
    finished = wait_job(table, job["id"])
    assert finished["status"] == "succeeded"
    assert finished["request"]["goal"] == {"joints": {"wrist_roll": 0.3}}
    listed = table.get("/v1/jobs").json()
    assert job["id"] in [j["id"] for j in listed["jobs"]]
    assert "result" not in listed["jobs"][0]
    assert table.get(f"/v1/jobs/{job['id']}/trace").status == 404  # plans have no trace
    assert table.delete(f"/v1/jobs/{job['id']}").status == 409     # already finished


def test_cancel_an_execution_brakes_to_a_stop(table):
    plan_and_execute(table, table.clear_pose)  # away from the table, around the can
    current = table.state()["joints"]["wrist_roll"]["position"]
    target = -1.2 if current > 0 else 1.2
    plan = table.post("/v1/plan", {"goal": {"joints": {"wrist_roll": target}},
                                   "velocity_scale": 0.2, "acceleration_scale": 0.2,
                                   "collision": {"sources": "octomap"}, "wait": True}).json()
    assert plan.get("status") == "succeeded", plan
    table.put("/v1/sim/rate", {"rtf": 1})  # slow enough to cancel midway
    try:
        started = table.post("/v1/execute", {"plan": plan["id"]})
        assert started.status == 202
        job_id = started.json()["id"]
        wait_until(lambda: table.get(f"/v1/jobs/{job_id}").json().get("progress", {}).get("fraction", 0) > 0.2)
        busy = table.post("/v1/execute", {"plan": plan["id"]})
        assert busy.status == 409  # one arm execution at a time (and it has left the start)
        assert table.delete(f"/v1/jobs/{job_id}").status == 202
        job = wait_job(table, job_id)
    finally:
        table.put("/v1/sim/rate", {"rtf": "max"})
    assert job["status"] == "canceled"
    joint = table.state()["joints"]["wrist_roll"]
    assert abs(joint["velocity"]) < 0.05
    assert min(current, target) < joint["position"] < max(current, target)
    assert abs(joint["position"] - target) > 0.1  # it stopped short of the goal


def test_bad_plan_requests_are_refused_at_once(table):
    def refuse(body, status, code):
        began = time.monotonic()
        response = table.post("/v1/plan", body)
        assert response.status == status, response.body
        assert response.json()["error"]["code"] == code
        assert time.monotonic() - began < 2.0  # no timeout burnt
    pose = {"position": START, "orientation": GRIPPER}
    refuse({"goal": {"pose": pose}, "planner": "Dijkstra"}, 422, "unknown_planner")
    refuse({"goal": {"pose": pose}, "params": {"range": "fast"}}, 422, "invalid_parameter")
    refuse({"goal": {"pose": pose}, "planner": "BiTRRT",
            "path_constraint": {"orientation": GRIPPER, "tolerance": 0.1}}, 422, "unsupported_planner")
    refuse({"goal": {"pose": {"position": [1.5, 0, 0.4], "orientation": GRIPPER}}, "timeout": 60},
           422, "goal_unreachable")
    refuse({"goal": {"pose": {"position": [0.48, 0.0, 0.44], "orientation": GRIPPER}},
            "collision": {"sources": "objects"}}, 422, "goal_in_collision")
    refuse({"goal": {"joints": {"elbow_pitch": 3.0}}}, 422, "out_of_range")
    refuse({"goal": {"joints": {"knee": 0.1}}}, 422, "unknown_joint")
    refuse({"goal": {"joints": {"claw_left": -0.01}}}, 422, "unknown_joint")
    refuse({"goal": {"joints": {"elbow_pitch": 0.1}}, "timeout": 0}, 422, "out_of_range")
    refuse({"goal": {"joints": {"elbow_pitch": 0.1}}, "timeout": 1e6}, 422, "out_of_range")
    refuse({"goal": {"joints": {"elbow_pitch": 0.1}}, "group": "legs"}, 422, "unknown_group")
    refuse({"goal": {}}, 400, "invalid_request")
    refuse({"goal": {"joints": {"elbow_pitch": 0.1}, "pose": pose}}, 400, "invalid_request")
    raw = table.request("POST", "/v1/plan", raw='{"goal": {"joints": {"elbow_pitch": NaN}}}')
    assert raw.status == 400


def test_objects_inside_the_robot_are_refused_and_padding_makes_a_start_collide(table):
    joints = {name: j["position"] for name, j in table.state()["joints"].items()}
    here = table.state()["end_effector"]["pose"]["position"]
    sphere = {"type": "sphere", "radius": 0.03}
    inside = table.post("/v1/scene/objects", {"name": "intruder", "shape": sphere, "pose": {"position": here}})
    assert inside.status == 409 and inside.json()["error"]["code"] == "overlaps_robot"
    assert "intruder" not in [o["name"] for o in table.get("/v1/scene").json()["objects"]]
    after = {name: j["position"] for name, j in table.state()["joints"].items()}
    assert max(abs(after[n] - joints[n]) for n in joints) < 1e-3  # nothing shoved the arm
    # A place near the gripper but clear of it: closer than the padding of 10 cm.
    def near_places():
        for offset in (0.05, 0.07, 0.09):
            for axis in range(3):
                for sign in (1, -1):
                    p = list(here)
                    p[axis] += sign * offset
                    yield p
    for place in near_places():
        body = {"name": "intruder", "shape": sphere, "pose": {"position": place}}
        if table.post("/v1/scene/objects", body).status == 201:
            break
    else:
        pytest.fail("no clear place near the gripper")
    try:
        response = table.post("/v1/plan", {"goal": {"joints": {"wrist_roll": 0.1}},
                                           "collision": {"sources": "objects", "padding": 0.1}})
        assert response.status == 422
        assert response.json()["error"]["code"] == "start_in_collision"
    finally:
        assert table.delete("/v1/scene/objects/intruder").status == 200


def test_bad_executions(table):
    assert table.post("/v1/execute", {"plan": "job-999999"}).status == 404
    failed = table.post("/v1/plan", {"goal": {"joints": {"shoulder_base": -1.2, "shoulder_pitch": 0.9,
                                                         "elbow_pitch": 0.9}},
                                     "planner": "PRMstar", "timeout": 0.001, "wait": True}).json()
    assert failed["status"] in ("failed", "succeeded")
    if failed["status"] == "failed":
        response = table.post("/v1/execute", {"plan": failed["id"]})
        assert response.status == 422 and response.json()["error"]["code"] == "plan_failed"
    far = {"joint_names": ["shoulder_base"], "points": [{"t": 0, "positions": [1.5]},
                                                         {"t": 1, "positions": [1.4]}]}
    response = table.post("/v1/execute", {"trajectory": far})
    assert response.status == 409 and response.json()["error"]["code"] == "start_mismatch"
    bad_joint = {"joint_names": ["knee"], "points": [{"t": 0, "positions": [0]}, {"t": 1, "positions": [0]}]}
    assert table.post("/v1/execute", {"trajectory": bad_joint}).status == 422
    backwards = {"joint_names": ["wrist_roll"], "points": [{"t": 0, "positions": [0]}, {"t": 0, "positions": [0]}]}
    assert table.post("/v1/execute", {"trajectory": backwards}).status == 422
    assert table.post("/v1/execute", {}).status == 400
    assert table.get("/v1/jobs/job-999999").status == 404
    assert table.delete("/v1/jobs/job-999999").status == 404


def test_explicit_trajectory_executes(table):
    q = table.state()["joints"]["wrist_roll"]["position"]
    trajectory = {"joint_names": ["wrist_roll"],
                  "points": [{"t": 0.1 * k, "positions": [q + 0.02 * k]} for k in range(11)]}
    job = table.post("/v1/execute", {"trajectory": trajectory, "wait": True}).json()
    assert job["status"] == "succeeded", job.get("error")
    assert abs(table.state()["joints"]["wrist_roll"]["position"] - (q + 0.2)) < 0.01


def test_urdf_export_passes_check_urdf(table, tmp_path):
    response = table.get("/v1/robot/urdf")
    assert response.status == 200
    path = tmp_path / "porthos.urdf"
    path.write_bytes(response.body)
    out = subprocess.run(["check_urdf", str(path)], capture_output=True, text=True, timeout=30)
    assert out.returncode == 0, out.stdout + out.stderr
    assert "robot name is: porthos" in out.stdout
    assert re.search(r"Successfully Parsed XML", out.stdout)


def test_planning_queue_bounds(binary, spec):
    process = Server(binary, scene="empty", rtf="max",
                     extra=("--no-octomap", "--planning-workers", "1", "--planning-queue", "1"))
    client = process.client(spec)
    statuses = []
    for k in range(6):
        body = {"goal": {"joints": {"shoulder_base": 0.1 * k, "elbow_pitch": 0.3}},
                "planner": "PRMstar", "timeout": 1.0}
        statuses.append(client.post("/v1/plan", body).status)
    assert 429 in statuses and 202 in statuses
    client.close()
    assert process.stop() == 0
