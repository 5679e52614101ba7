"""Arm planning and execution through the API: jobs, IK, collision checks, and the thesis's task
in table_can end to end (plan around the can against the OctoMap only, execute, never touch it);
cancelling plans, held objects, seeded plans, the planner list."""

import math
import re
import subprocess
import time

import pytest

from porthos_testing import SLOWDOWN, Server, wait_job, wait_until

GRIPPER = [-0.5, -0.5, 0.5, -0.5]  # link7 fingers forward, opening vertically (x y z w)
START = [0.45406, -0.18, 0.4447]
GOAL = [0.45406, 0.18, 0.4447]
CAMERA_CLEAR = {"position": [0.28454, -0.15722, 0.70554],
                "orientation": [0.7071, -0.000503, -0.00041502, 0.70712]}
ARM_JOINTS = ["shoulder_base", "shoulder_pitch", "shoulder_yaw", "elbow_pitch", "wrist_roll",
              "wrist_yaw", "wrist_pitch"]
# A planner that cannot reach any goal in seconds: RRT growing by 10 µrad steps, never biased
# towards the goal (at ~10^4 states a second its tree spans well under 0.1 rad a second).
CRAWLING_RRT = {"planner": "RRT", "params": {"range": 1e-5, "goal_bias": 0.0}}


def plan_and_execute(client, joints):
    """Moves the arm to `joints` along a collision-free plan (known objects and OctoMap)."""
    plan = client.post("/v1/plan", {"goal": {"joints": joints}, "wait": True, "seed": 5}).json()
    assert plan.get("status") == "succeeded", plan
    job = client.post("/v1/execute", {"plan": plan["id"], "wait": True}).json()
    assert job["status"] == "succeeded", job


def move_arm(client, joints, tolerance=0.01):
    assert client.post("/v1/arm/joints", {"positions": joints}).status == 200
    assert wait_until(lambda: all(abs(client.state()["joints"][k]["position"] - v) < tolerance
                                  for k, v in joints.items()), timeout=30), joints


def arm_positions(client):
    joints = client.state()["joints"]
    return {name: joints[name]["position"] for name in ARM_JOINTS}


def at_clear_pose(client):
    """Puts the arm in the camera-clear pose (the module's known start), planning around the can
    when it is elsewhere."""
    here = arm_positions(client)
    if max(abs(here[n] - v) for n, v in client.clear_pose.items()) > 0.01:
        plan_and_execute(client, client.clear_pose)
    return client


def plan_to_pose(client, position, seed):
    plan = client.post("/v1/plan", {"goal": {"pose": {"position": position, "orientation": GRIPPER}},
                                    "collision": {"sources": "octomap"}, "wait": True,
                                    "seed": seed}).json()
    assert plan["status"] == "succeeded", plan.get("error")
    done = client.post("/v1/execute", {"plan": plan["id"], "wait": True}).json()
    assert done["status"] == "succeeded", done.get("error")


@pytest.fixture(scope="module")
def server_table(binary, spec):
    """table_can at rtf max; the arm in the camera-clear pose and the OctoMap filled."""
    process = Server(binary, scene="table_can", rtf="max", extra=("--no-octomap",))
    client = process.client(spec)
    ik = client.post("/v1/ik", {"pose": CAMERA_CLEAR})
    assert ik.status == 200, ik.body
    client.clear_pose = ik.json()["solutions"][0]
    move_arm(client, client.clear_pose)
    assert client.post("/v1/octomap/reset").status == 200
    for _ in range(5):
        assert client.post("/v1/octomap/integrate").status == 200
    yield client
    client.close()
    assert process.stop() == 0


@pytest.fixture
def table(server_table):
    """The module's server with the arm in the camera-clear pose."""
    return at_clear_pose(server_table)


def jobs_and_joints(client):
    """What a refused request must leave alone: the job list and the arm."""
    return [j["id"] for j in client.get("/v1/jobs").json()["jobs"]], arm_positions(client)


def assert_unchanged(client, before):
    jobs, joints = jobs_and_joints(client)
    assert jobs == before[0]
    assert max(abs(joints[n] - before[1][n]) for n in ARM_JOINTS) < 1e-3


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
    plan_to_pose(table, START, seed=1)  # the thesis's start pose, planning against the OctoMap
    can_before = next(o for o in table.get("/v1/scene").json()["objects"] if o["name"] == "can")

    plan = table.post("/v1/plan", {"goal": {"pose": {"position": GOAL, "orientation": GRIPPER}},
                                   "planner": "RRTConnect", "collision": {"sources": "octomap"},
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
    assert outcome["max_tracking_error"] < 0.005  # feedforward: ~5 mrad at most (README)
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


def test_a_plan_whose_path_the_world_now_blocks_is_refused_at_execution(table):
    """Execution re-checks the plan against the world as it is then: a box put where the
    gripper is going after planning makes the plan stale; once removed, the plan runs."""
    plan = table.post("/v1/plan", {"goal": {"pose": {"position": GOAL, "orientation": GRIPPER}},
                                   "wait": True, "seed": 3}).json()
    assert plan["status"] == "succeeded", plan.get("error")
    box = {"name": "late_box", "shape": {"type": "box", "size": [0.06, 0.06, 0.06]},
           "pose": {"position": GOAL}}
    assert table.post("/v1/scene/objects", box).status == 201
    before = jobs_and_joints(table)
    try:
        refused = table.post("/v1/execute", {"plan": plan["id"], "wait": True})
        assert refused.status == 409, refused.body
        assert refused.json()["error"]["code"] == "plan_stale"
        assert_unchanged(table, before)
    finally:
        assert table.delete("/v1/scene/objects/late_box").status == 200
    done = table.post("/v1/execute", {"plan": plan["id"], "wait": True}).json()
    assert done["status"] == "succeeded", done.get("error")


def test_orientation_path_constraint_is_kept(table):
    plan_to_pose(table, GOAL, seed=2)  # fingers forward, clear of the can
    here = table.state()["end_effector"]["pose"]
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
    assert response.headers["location"] == f"/v1/jobs/{job['id']}"
    assert job["status"] in ("queued", "running", "succeeded")
    finished = wait_job(table, job["id"])
    assert finished["status"] == "succeeded"
    assert finished["request"]["goal"] == {"joints": {"wrist_roll": 0.3}}
    listed = table.get("/v1/jobs").json()
    assert job["id"] in [j["id"] for j in listed["jobs"]]
    assert "result" not in listed["jobs"][0]
    trace = table.get(f"/v1/jobs/{job['id']}/trace")  # plans have no trace
    assert trace.status == 404 and trace.json()["error"]["code"] == "no_trace"
    finished_again = table.delete(f"/v1/jobs/{job['id']}")
    assert finished_again.status == 409 and finished_again.json()["error"]["code"] == "job_finished"
    assert table.get(f"/v1/jobs/{job['id']}").json()["status"] == "succeeded"


def test_a_finished_execution_reports_all_of_its_progress(table):
    plan = table.post("/v1/plan", {"goal": {"joints": {"wrist_roll": 0.4}}, "wait": True,
                                   "collision": {"sources": "octomap"}}).json()
    assert plan.get("status") == "succeeded", plan
    done = table.post("/v1/execute", {"plan": plan["id"], "wait": True}).json()
    assert done["status"] == "succeeded", done
    assert done["progress"]["fraction"] == 1.0


def test_fields_leave_the_dense_trajectory_out_of_a_plan(table):
    full = table.post("/v1/plan", {"goal": {"joints": {"wrist_roll": -0.4}}, "wait": True,
                                   "collision": {"sources": "octomap"}})
    plan = full.json()
    assert plan.get("status") == "succeeded", plan
    lean = table.post("/v1/plan?fields=-result.trajectory,-request",
                      {"goal": {"joints": {"wrist_roll": 0.4}}, "wait": True,
                       "collision": {"sources": "octomap"}})
    assert lean.status == 200
    lean_plan = lean.json()
    assert "trajectory" not in lean_plan["result"] and "request" not in lean_plan
    assert lean_plan["result"]["path"] and lean_plan["status"] == "succeeded"
    assert len(lean.body) < len(full.body) / 3
    picked = table.get(f"/v1/jobs/{plan['id']}?fields=result.path_length,progress").json()
    assert set(picked) == {"id", "kind", "group", "status", "created_at", "result"}
    assert picked["result"] == {"path_length": plan["result"]["path_length"]}
    unknown = table.get(f"/v1/jobs/{plan['id']}?fields=trajectory")
    assert unknown.status == 400 and unknown.json()["error"]["code"] == "unknown_field"
    assert "result" in unknown.json()["error"]["message"]  # it lists the fields there are
    for empty in ("-", "", ",", "result..path", "id,"):
        refused_empty = table.get(f"/v1/jobs/{plan['id']}?fields={empty}")
        assert refused_empty.status == 400, (empty, refused_empty.body)
    before = len(table.get("/v1/jobs").json()["jobs"])
    refused = table.post("/v1/plan?fields=nope", {"goal": {"joints": {"wrist_roll": 0.1}}})
    assert refused.status == 400 and refused.json()["error"]["code"] == "unknown_field"
    assert len(table.get("/v1/jobs").json()["jobs"]) == before  # refused before any job


def test_cancel_an_execution_brakes_to_a_stop(table):
    current = table.state()["joints"]["wrist_roll"]["position"]
    target = -1.2 if current > 0 else 1.2
    plan = table.post("/v1/plan", {"goal": {"joints": {"wrist_roll": target}},
                                   "velocity_scale": 0.2, "acceleration_scale": 0.2,
                                   "collision": {"sources": "octomap"}, "wait": True}).json()
    assert plan.get("status") == "succeeded", plan
    assert table.put("/v1/sim/rate", {"rtf": 1}).status == 200  # slow enough to cancel midway
    try:
        started = table.post("/v1/execute", {"plan": plan["id"]})
        assert started.status == 202
        job_id = started.json()["id"]
        assert wait_until(lambda: table.get(f"/v1/jobs/{job_id}").json().get("progress", {})
                          .get("fraction", 0) > 0.2, timeout=30)
        busy = table.post("/v1/execute", {"plan": plan["id"]})
        assert busy.status == 409  # one arm execution at a time (and it has left the start)
        assert busy.json()["error"]["code"] in ("arm_busy", "start_mismatch")
        assert table.delete(f"/v1/jobs/{job_id}").status == 202
        job = wait_job(table, job_id)
    finally:
        assert table.put("/v1/sim/rate", {"rtf": "max"}).status == 200
    assert job["status"] == "canceled"
    joint = table.state()["joints"]["wrist_roll"]
    assert abs(joint["velocity"]) < 0.05
    assert min(current, target) < joint["position"] < max(current, target)
    assert abs(joint["position"] - target) > 0.1  # it stopped short of the goal
    # The outcome says how far short: its goal error is where the arm stopped.
    assert job["result"]["goal_error"] == pytest.approx(abs(joint["position"] - target), abs=0.01)


BAD_PLANS = [
    ({"goal": {"pose": {"position": START, "orientation": GRIPPER}}, "planner": "Dijkstra"}, 422,
     "unknown_planner"),
    ({"goal": {"pose": {"position": START, "orientation": GRIPPER}}, "params": {"range": "fast"}}, 422,
     "invalid_parameter"),
    ({"goal": {"pose": {"position": START, "orientation": GRIPPER}}, "planner": "BiTRRT",
      "path_constraint": {"orientation": GRIPPER, "tolerance": 0.1}}, 422, "unsupported_planner"),
    ({"goal": {"pose": {"position": [1.5, 0, 0.4], "orientation": GRIPPER}}, "timeout": 60}, 422,
     "goal_unreachable"),
    ({"goal": {"pose": {"position": [0.48, 0.0, 0.44], "orientation": GRIPPER}},
      "collision": {"sources": "objects"}}, 422, "goal_in_collision"),
    ({"goal": {"joints": {"elbow_pitch": 3.0}}}, 422, "out_of_range"),
    ({"goal": {"joints": {"knee": 0.1}}}, 422, "unknown_joint"),
    ({"goal": {"joints": {"claw_left": -0.01}}}, 422, "unknown_joint"),
    ({"goal": {"joints": {"elbow_pitch": 0.1}}, "timeout": 0}, 422, "out_of_range"),
    ({"goal": {"joints": {"elbow_pitch": 0.1}}, "timeout": 1e6}, 422, "out_of_range"),
    ({"goal": {"joints": {"elbow_pitch": 0.1}}, "group": "legs"}, 422, "unknown_group"),
    ({"goal": {}}, 400, "invalid_request"),
    ({"goal": {"joints": {"elbow_pitch": 0.1},
               "pose": {"position": START, "orientation": GRIPPER}}}, 400, "invalid_request"),
]


@pytest.mark.parametrize("body,status,code", BAD_PLANS,
                         ids=[f"{b[2]}-{i}" for i, b in enumerate(BAD_PLANS)])
def test_bad_plan_requests_are_refused_at_once_and_change_nothing(table, body, status, code):
    before = jobs_and_joints(table)
    began = time.monotonic()
    response = table.post("/v1/plan", body)
    assert response.status == status, response.body
    assert response.json()["error"]["code"] == code
    assert time.monotonic() - began < 2.0 * SLOWDOWN  # refused before planning: no timeout burnt
    assert_unchanged(table, before)  # no job was created, the arm did not move


def test_a_non_finite_number_in_a_plan_is_400(table):
    before = jobs_and_joints(table)
    raw = table.request("POST", "/v1/plan", raw='{"goal": {"joints": {"elbow_pitch": NaN}}}')
    assert raw.status == 400
    assert raw.json()["error"]["code"] == "malformed_json"
    assert_unchanged(table, before)


def test_objects_inside_the_robot_are_refused_and_padding_makes_a_start_collide(table):
    joints = arm_positions(table)
    here = table.state()["end_effector"]["pose"]["position"]
    sphere = {"type": "sphere", "radius": 0.03}
    inside = table.post("/v1/scene/objects", {"name": "intruder", "shape": sphere, "pose": {"position": here}})
    assert inside.status == 409 and inside.json()["error"]["code"] == "overlaps_robot"
    assert "intruder" not in [o["name"] for o in table.get("/v1/scene").json()["objects"]]
    after = arm_positions(table)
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
        # 5-9 cm away: inside the 10 cm padding, not touching. Said at once, with what to change.
        error = response.json()["error"]
        assert error["code"] == "start_within_padding", error
        assert "intruder" in error["message"] and "padding" in error["message"]
        clearance_mm = float(re.search(r"clearance to the world is ([0-9.]+) mm", error["message"]).group(1))
        assert 0 < clearance_mm < 100
    finally:
        assert table.delete("/v1/scene/objects/intruder").status == 200


def test_a_plan_that_cannot_be_found_in_time_fails_and_cannot_be_executed(table):
    """A plan job that fails (here: no path within 0.5 s, deterministically) is a finished job
    with the reason; executing it is a 422 plan_failed that moves nothing."""
    failed = table.post("/v1/plan", {"goal": {"joints": {"shoulder_base": 0.0}}, "timeout": 0.5,
                                     "wait": True, **CRAWLING_RRT})
    assert failed.status == 200, failed.body
    job = failed.json()
    assert job["status"] == "failed", job
    assert "timeout" in job["error"]
    assert job["result"]["valid"] is False and job["result"]["path"] == []
    # It says how much room its ends had (here plenty: the planner was only slow).
    for end in ("start_clearance", "goal_clearance"):
        clearance = job["result"][end]
        assert clearance["distance"] > 0.01 and len(clearance["closest"]) == 2, job["result"]
    assert "start clearance" in job["error"] and "goal" in job["error"]
    before = jobs_and_joints(table)
    response = table.post("/v1/execute", {"plan": job["id"]})
    assert response.status == 422 and response.json()["error"]["code"] == "plan_failed"
    assert_unchanged(table, before)


TRAJECTORY_FAR = {"joint_names": ["shoulder_base"], "points": [{"t": 0, "positions": [1.5]},
                                                                {"t": 1, "positions": [1.4]}]}


@pytest.mark.parametrize("body,status,code", [
    ({"plan": "job-999999"}, 404, "unknown_plan"),
    ({"trajectory": TRAJECTORY_FAR}, 409, "start_mismatch"),
    ({"trajectory": {"joint_names": ["knee"], "points": [{"t": 0, "positions": [0]},
                                                         {"t": 1, "positions": [0]}]}}, 422,
     "unknown_joint"),
    ({"trajectory": {"joint_names": ["wrist_roll"], "points": [{"t": 0, "positions": [0]},
                                                               {"t": 0, "positions": [0]}]}}, 422,
     "invalid_value"),  # times must increase
    ({}, 400, "invalid_request"),
])
def test_bad_executions_are_refused_and_change_nothing(table, body, status, code):
    before = jobs_and_joints(table)
    response = table.post("/v1/execute", body)
    assert response.status == status, response.body
    if code is not None:
        assert response.json()["error"]["code"] == code
    assert_unchanged(table, before)


def test_unknown_jobs_are_404(table):
    for response in (table.get("/v1/jobs/job-999999"), table.delete("/v1/jobs/job-999999"),
                     table.get("/v1/jobs/job-999999/trace")):
        assert response.status == 404
        assert response.json()["error"]["code"] == "unknown_job"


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


# ---- an execution that runs into something reports the contact


def test_an_execution_into_the_can_reports_the_contact(start_server):
    """Explicit trajectories are not collision-checked: this one swings the arm down through the
    can (and the table behind it). The execution ends without reaching its goal and its
    contacts name the arm links and the can they touched."""
    _, client = start_server(scene="table_can", rtf="max", extra=("--no-octomap",))
    q0 = arm_positions(client)
    goal = dict(q0, shoulder_pitch=1.2, elbow_pitch=1.2)
    points = [{"t": 0.1 * k, "positions": [q0[n] + (goal[n] - q0[n]) * k / 20 for n in ARM_JOINTS]}
              for k in range(21)]
    job = client.post("/v1/execute", {"trajectory": {"joint_names": ARM_JOINTS, "points": points},
                                      "wait": True}).json()
    assert job["status"] == "failed", job  # blocked: it never settles at the goal
    result = job["result"]
    assert result["goal_reached"] is False
    assert result["contacts"], result
    assert all(re.fullmatch(r"(link\d|claw\d)/\w+", c) for c in result["contacts"]), result
    assert any(c.endswith("/can") for c in result["contacts"]), result["contacts"]


# ---- cancelling plan jobs


@pytest.fixture
def one_worker(start_server):
    """An empty scene, one planning worker."""
    _, client = start_server(scene="empty", rtf="max",
                             extra=("--no-octomap", "--planning-workers", "1"))
    return client


def start_crawling_plan(client, timeout=30):
    response = client.post("/v1/plan", {"goal": {"joints": {"shoulder_base": 1.2, "elbow_pitch": 0.5}},
                                        "timeout": timeout, **CRAWLING_RRT})
    assert response.status == 202, response.body
    job_id = response.json()["id"]
    assert wait_until(lambda: client.get(f"/v1/jobs/{job_id}").json()["status"] == "running")
    return job_id


def test_cancelling_a_running_plan_stops_its_planner(one_worker):
    """A planner that would run for 30 s stops within a second of the cancel; the job is
    canceled, with what the planner had (no path)."""
    job_id = start_crawling_plan(one_worker)
    cancelled_at = time.monotonic()
    response = one_worker.delete(f"/v1/jobs/{job_id}")
    assert response.status == 202
    job = wait_job(one_worker, job_id, timeout=10)
    assert time.monotonic() - cancelled_at < 1.0
    assert job["status"] == "canceled", job
    assert job["error"] == "canceled while planning"
    assert job["result"]["path"] == [] and job["result"]["planning_time"] < 5
    again = one_worker.delete(f"/v1/jobs/{job_id}")
    assert again.status == 409 and again.json()["error"]["code"] == "job_finished"


def test_cancelling_a_queued_plan_means_it_never_runs(one_worker):
    """With the only worker busy, a second plan waits in the queue; cancelled there, it ends
    canceled without ever planning (no result), and the running one is not affected."""
    running = start_crawling_plan(one_worker)
    queued = one_worker.post("/v1/plan", {"goal": {"joints": {"elbow_pitch": 0.5}}, "seed": 1})
    assert queued.status == 202
    queued_id = queued.json()["id"]
    assert one_worker.get(f"/v1/jobs/{queued_id}").json()["status"] == "queued"
    assert one_worker.delete(f"/v1/jobs/{queued_id}").status == 202
    assert one_worker.get(f"/v1/jobs/{running}").json()["status"] == "running"
    assert one_worker.delete(f"/v1/jobs/{running}").status == 202  # frees the worker
    job = wait_job(one_worker, queued_id, timeout=10)
    assert job["status"] == "canceled", job
    assert "before it started" in job["error"]
    assert "result" not in job
    assert wait_job(one_worker, running, timeout=10)["status"] == "canceled"


# ---- planning with a held object

BEAM = {"name": "beam", "shape": {"type": "box", "size": [0.06, 0.3, 0.06]},
        "pose": {"position": [0.557, 0.0, 1.084]}}
# A 41 cm rod held upright between the open fingers (link7 is at (0.182, 0, 0.796) at home,
# fingers up): from 1 cm below the tool centre point to 1.26 m.
ROD_LENGTH = 0.41


def rod_at(tcp):
    return {"name": "rod", "shape": {"type": "box", "size": [0.02, 0.02, ROD_LENGTH]},
            "pose": {"position": [tcp[0], tcp[1], tcp[2] - 0.01 + ROD_LENGTH / 2]}}


@pytest.fixture
def beam_world(start_server):
    """An empty scene with a beam in the air, where the tip of a rod held upright sweeps when
    shoulder_pitch goes from 0 to 1; the arm itself passes 8 cm below it."""
    _, client = start_server(scene="empty", rtf="max", extra=("--no-octomap",))
    assert client.post("/v1/scene/objects", BEAM).status == 201
    return client


def hold_the_rod(client):
    assert client.post("/v1/gripper", {"command": "open"}).status == 200
    assert wait_until(lambda: client.state()["gripper"]["opening"] > 0.0335, timeout=10)
    assert client.post("/v1/scene/objects", rod_at(client.state()["gripper"]["tcp"]["position"])).status == 201
    response = client.post("/v1/scene/attach", {"object": "rod"})
    assert response.status == 200, response.body
    assert response.json()["attached"][0]["object"] == "rod"


def pitch_plan(client, seed=1):
    plan = client.post("/v1/plan", {"goal": {"joints": {"shoulder_pitch": 1.0}}, "seed": seed,
                                    "collision": {"sources": "objects"}, "wait": True}).json()
    assert plan["status"] == "succeeded", plan
    return plan["result"]


def colliding_points(client, result):
    """Trajectory points in collision (unpadded, known objects), checked one by one."""
    bad = []
    for point in result["trajectory"]["points"]:
        joints = dict(zip(result["trajectory"]["joint_names"], point["positions"]))
        check = client.post("/v1/collision/check", {"joints": joints,
                                                    "collision": {"sources": "objects", "padding": 0}})
        if not check.json()["valid"]:
            bad.append((point["t"], check.json()["contacts"]))
    return bad


def test_a_held_object_is_checked_against_the_world_when_planning(beam_world):
    """Without the rod the arm goes straight (1 rad of path); holding it, the straight line
    would put the rod through the beam, so the plan goes around, and every point of its
    trajectory keeps the rod clear."""
    straight = pitch_plan(beam_world)
    assert straight["path_length"] == pytest.approx(1.0, abs=0.01)
    hold_the_rod(beam_world)
    # The straight line is now blocked, by the rod only.
    halfway = beam_world.post("/v1/collision/check", {"joints": {"shoulder_pitch": 0.5},
                                                      "collision": {"sources": "objects", "padding": 0}})
    contacts = halfway.json()["contacts"]
    assert contacts and all(c["a"] == "attached:rod" and c["b"] == "object:beam" for c in contacts)
    around = pitch_plan(beam_world)
    assert around["path_length"] > 1.2, around["path_length"]
    assert colliding_points(beam_world, around) == []


def test_a_goal_where_only_the_held_object_collides_is_refused(start_server):
    """table_can: the camera-clear pose leaves the bare arm 2.7 cm above the table, but a held
    30 cm rod would go into it: the goal check names the rod."""
    _, client = start_server(scene="table_can", rtf="max", extra=("--no-octomap",))
    goal = {"goal": {"joints": {"shoulder_base": -1.2, "shoulder_pitch": 0.9, "elbow_pitch": 0.9}},
            "collision": {"sources": "objects"}}
    bare = client.post("/v1/collision/check", {"joints": goal["goal"]["joints"],
                                               "collision": {"sources": "objects"}}).json()
    assert bare["valid"] is True, bare
    hold_the_rod(client)
    refused = client.post("/v1/plan", goal)
    assert refused.status == 422, refused.body
    error = refused.json()["error"]
    assert error["code"] == "goal_in_collision"
    assert "rod" in error["message"] and "table" in error["message"]


# ---- seeds


def test_the_same_seed_gives_the_same_arm_path(beam_world):
    """Seeded plans from the same state are reproducible (the simulation is paused so the start
    is the same to the last bit: a running one moves the arm by micro-radians between plans,
    and the planner's path with it). A different seed gives another path: the seed is what
    makes them equal."""
    hold_the_rod(beam_world)  # a plan with a detour: the path depends on the samples
    beam_world.pause()
    first = pitch_plan(beam_world, seed=7)
    second = pitch_plan(beam_world, seed=7)
    assert first["path"] == second["path"]
    assert first["trajectory"] == second["trajectory"]
    others = [pitch_plan(beam_world, seed=s)["path"] for s in (8, 9)]
    assert any(path != first["path"] for path in others)


def test_the_same_seed_gives_the_same_pose_goal_plan(beam_world):
    """A pose goal goes through IK first; IK is decided by an attempt budget drawn from the
    plan's seed, not by wall time, so the goal configuration and the path repeat too."""
    beam_world.pause()
    goal = {"pose": {"position": START, "orientation": GRIPPER}}  # the thesis's start pose

    def pose_plan(seed):
        plan = beam_world.post("/v1/plan", {"goal": goal, "seed": seed, "wait": True,
                                            "collision": {"sources": "objects"}}).json()
        assert plan.get("status") == "succeeded", plan
        return plan["result"]

    first, second = pose_plan(11), pose_plan(11)
    assert first["path"] == second["path"]
    assert first["trajectory"] == second["trajectory"]


# ---- the planners


def test_planners_lists_the_documented_planners(table):
    """README: any OMPL geometric planner is selectable for the arm (RRTConnect by default);
    the base has OMPL's control planners, its modes and its two controllers."""
    planners = table.get("/v1/planners").json()
    assert planners["arm"][0] == "RRTConnect"
    assert {"RRTConnect", "RRT", "PRM", "KPIECE1", "EST", "BiTRRT", "LazyPRM", "BKPIECE1",
            "LBKPIECE1", "SBL", "STRIDE", "RRTstar", "BITstar", "PRMstar"} <= set(planners["arm"])
    assert planners["base"] == ["RRT", "EST", "KPIECE1", "SST", "PDST"]
    assert set(planners["base_modes"]) == {"control", "dubins", "reeds_shepp"}
    assert set(planners["base_controllers"]) == {"smooth", "waypoint"}
    assert "RRTConnect" in planners["base_geometric"]
    assert len(set(planners["arm"])) == len(planners["arm"])


def test_every_listed_arm_planner_is_accepted(table):
    """Each name the list gives is a planner /v1/plan takes (none is unknown_planner)."""
    for name in table.get("/v1/planners").json()["arm"]:
        response = table.post("/v1/plan", {"goal": {"joints": {"wrist_roll": 0.0}},
                                           "planner": name, "timeout": 0.05, "seed": 1,
                                           "wait": True})
        assert response.status == 200, (name, response.body)
        assert response.json()["status"] in ("succeeded", "failed"), (name, response.body)


def test_planning_queue_bounds(start_server):
    _, client = start_server(scene="empty", rtf="max",
                             extra=("--no-octomap", "--planning-workers", "1", "--planning-queue", "1"))
    statuses = []
    for k in range(6):
        body = {"goal": {"joints": {"shoulder_base": 0.1 * k, "elbow_pitch": 0.3}},
                "planner": "PRMstar", "timeout": 1.0}
        response = client.post("/v1/plan", body)
        statuses.append(response.status)
        if response.status == 429:
            assert response.json()["error"]["code"] == "queue_full"
            assert response.headers.get("retry-after") == "1"
    assert 429 in statuses and 202 in statuses
