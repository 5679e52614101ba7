"""Base planning and execution through the API: thesis experiment 2 in the cylinder scene with both
controllers, the geometric (Dubins) mode, cancellation, a path blocked during execution, bad input."""

import math
import time

import pytest

from porthos_testing import Server, wait_job, wait_until

GOAL = {"x": 1.8, "y": 0.55, "theta": math.pi / 2}  # thesis experiment 2


def plan(client, **extra):
    body = {"group": "base", "goal": {"pose2d": GOAL}, "planner": "RRT", "seed": 3, "wait": True}
    body.update(extra)
    job = client.post("/v1/plan", body).json()
    assert job["status"] == "succeeded", job
    return job


def back_home(client):
    assert client.post("/v1/sim/reset").status == 200
    assert wait_until(lambda: abs(client.state()["base"]["twist"]["v"]) < 1e-3)


@pytest.fixture(scope="module")
def cylinder(binary, spec):
    process = Server(binary, scene="cylinder", rtf="max", extra=("--no-octomap",))
    client = process.client(spec)
    yield client
    client.close()
    assert process.stop() == 0


def test_thesis_experiment_2_with_both_controllers(cylinder):
    back_home(cylinder)
    job = plan(cylinder)
    result = job["result"]
    assert result["mode"] == "control" and result["planner"] == "RRT"
    assert result["path_states"] == len(result["path"]) == len(result["controls"]) + 1
    assert result["states_sampled"] > 0 and result["path_length"] > 1.88
    assert result["goal_position_error"] <= 0.05 and result["goal_yaw_error"] <= 0.1
    for control in result["controls"]:
        assert 0.0 <= control["v"] <= 1.0 + 1e-9
        assert abs(control["omega"]) <= math.pi / 4 + 1e-9
    points = result["trajectory"]["points"]
    assert points[0]["v"] == 0.0 and points[-1]["v"] == 0.0

    outcomes = {}
    for controller in ("smooth", "waypoint"):
        back_home(cylinder)
        done = cylinder.post("/v1/execute", {"plan": job["id"], "controller": controller,
                                             "wait": True}).json()
        assert done["status"] == "succeeded", done
        assert done["group"] == "base"
        outcome = done["result"]
        assert outcome["contacts"] == [], outcome  # never touched the cylinder
        outcomes[controller] = outcome
        trace = cylinder.get(f"/v1/jobs/{done['id']}/trace").json()
        assert trace["joints"] == ["x", "y", "theta"]
        assert len(trace["time"]) > 100
        final = cylinder.state()["base"]["pose"]
        assert math.hypot(final["x"] - GOAL["x"], final["y"] - GOAL["y"]) == pytest.approx(
            outcome["position_error"], abs=0.005)
    smooth, waypoint = outcomes["smooth"], outcomes["waypoint"]
    # Targets: better than the thesis's 4.7 cm / 0.009 rad, and faster than stopping at every state.
    assert smooth["position_error"] <= 0.02, smooth
    assert smooth["yaw_error"] <= 0.02, smooth
    assert smooth["duration"] < waypoint["duration"], (smooth, waypoint)
    assert smooth["max_cross_track_error"] < 0.15


def test_dubins_paths_end_at_the_goal(cylinder):
    back_home(cylinder)
    job = plan(cylinder, planner="RRTConnect", base={"mode": "dubins", "turning_radius": 0.5})
    result = job["result"]
    assert result["mode"] == "dubins"
    assert result["goal_position_error"] < 1e-6 and result["goal_yaw_error"] < 1e-6
    for control in result["controls"]:
        if control["omega"] != 0:
            assert abs(control["v"] / control["omega"]) == pytest.approx(0.5)
    done = cylinder.post("/v1/execute", {"plan": job["id"], "wait": True}).json()
    assert done["status"] == "succeeded", done
    assert done["result"]["contacts"] == []
    assert done["result"]["position_error"] <= 0.02


def test_cancel_brakes_the_base_to_a_stop(cylinder):
    back_home(cylinder)
    job = plan(cylinder)
    assert cylinder.put("/v1/sim/rate", {"rtf": 1}).status == 200
    try:
        started = cylinder.post("/v1/execute", {"plan": job["id"]})
        assert started.status == 202
        run_id = started.json()["id"]
        assert wait_until(lambda: cylinder.get(f"/v1/jobs/{run_id}").json().get("progress", {})
                          .get("fraction", 0) > 0.1, timeout=30)
        # One base execution at a time, and no manual driving meanwhile.
        busy = cylinder.post("/v1/execute", {"plan": job["id"]})
        assert busy.status == 409
        assert busy.json()["error"]["code"] in ("base_busy", "start_mismatch")
        manual = cylinder.post("/v1/base/velocity", {"v": 0.1, "omega": 0})
        assert manual.status == 409 and manual.json()["error"]["code"] == "base_busy"
        assert cylinder.delete(f"/v1/jobs/{run_id}").status == 202
        done = wait_job(cylinder, run_id, timeout=120)
    finally:
        assert cylinder.put("/v1/sim/rate", {"rtf": "max"}).status == 200
    assert done["status"] == "canceled"
    twist = cylinder.state()["base"]["twist"]
    assert abs(twist["v"]) < 0.02 and abs(twist["omega"]) < 0.05
    assert done["result"]["position_error"] > 0.1  # it stopped short of the goal


def test_an_object_on_the_path_stops_the_base(cylinder):
    back_home(cylinder)
    job = plan(cylinder)
    points = job["result"]["trajectory"]["points"]
    ahead = points[int(len(points) * 0.8)]
    assert cylinder.put("/v1/sim/rate", {"rtf": 1}).status == 200
    try:
        started = cylinder.post("/v1/execute", {"plan": job["id"]})
        assert started.status == 202
        run_id = started.json()["id"]
        assert wait_until(lambda: cylinder.get(f"/v1/jobs/{run_id}").json()["status"] == "running")
        added = cylinder.post("/v1/scene/objects", {
            "name": "crate", "shape": {"type": "box", "size": [0.3, 0.3, 0.4]},
            "pose": {"position": [ahead["x"], ahead["y"], 0.2]}})
        assert added.status == 201, added.body
        done = wait_job(cylinder, run_id, timeout=120)
    finally:
        assert cylinder.put("/v1/sim/rate", {"rtf": "max"}).status == 200
    try:
        assert done["status"] == "failed", done
        assert "blocked" in done["error"] and "crate" in done["error"], done["error"]
        assert not any("crate" in c for c in done["result"]["contacts"])
        twist = cylinder.state()["base"]["twist"]
        assert abs(twist["v"]) < 0.02
    finally:
        assert cylinder.delete("/v1/scene/objects/crate").status == 200


def base_body(goal=GOAL, **extra):
    body = {"group": "base", "goal": {"pose2d": goal}}
    body.update(extra)
    return body


def jobs_and_pose(client):
    """What a refused request must leave alone: the job list and the base."""
    state = client.state()
    return [j["id"] for j in client.get("/v1/jobs").json()["jobs"]], state["base"]["pose"]


def assert_unchanged(client, before):
    jobs, pose = jobs_and_pose(client)
    assert jobs == before[0]
    assert math.hypot(pose["x"] - before[1]["x"], pose["y"] - before[1]["y"]) < 1e-3


BAD_BASE_PLANS = [
    (base_body(planner="Dijkstra"), 422, "unknown_planner"),
    (base_body(planner="PRM"), 422, "unknown_planner"),  # geometric: only with a dubins mode
    (base_body({"x": 1.0, "y": 0.0, "theta": 0}), 422, "goal_in_collision"),
    (base_body(base={"start": {"x": 1.0, "y": 0.1, "theta": 0}}), 422, "start_in_collision"),
    (base_body(base={"bounds": {"x_low": -1, "x_high": 1, "y_low": -1, "y_high": 1}}), 422,
     "goal_out_of_bounds"),
    (base_body(base={"bounds": {"x_low": 1, "x_high": -1, "y_low": -1, "y_high": 1}}), 422,
     "invalid_bounds"),
    (base_body(base={"max_v": 5.0}), 422, "out_of_range"),
    (base_body(base={"mode": "astar"}), 422, "invalid_value"),
    (base_body(base={"integrator": "leapfrog"}), 422, "invalid_value"),
    (base_body(base={"mode": "dubins", "reverse": True}), 422, "invalid_value"),
    (base_body(base={"speed": 1}), 400, "unknown_field"),
    (base_body(params={"no_such": 1}), 422, "invalid_parameter"),
    (base_body(timeout=0), 422, "out_of_range"),
    ({"group": "base", "goal": {"joints": {"elbow_pitch": 0.1}}}, 422, "invalid_goal"),
    ({"goal": {"pose2d": GOAL}}, 422, "invalid_goal"),  # the arm takes no pose2d
]


@pytest.mark.parametrize("body,status,code", BAD_BASE_PLANS,
                         ids=[f"{b[2]}-{i}" for i, b in enumerate(BAD_BASE_PLANS)])
def test_bad_base_plans_are_refused_at_once_and_change_nothing(cylinder, body, status, code):
    back_home(cylinder)
    before = jobs_and_pose(cylinder)
    began = time.monotonic()
    response = cylinder.post("/v1/plan", body)
    assert response.status == status, response.body
    assert response.json()["error"]["code"] == code, response.body
    assert time.monotonic() - began < 2.0  # refused before planning
    assert_unchanged(cylinder, before)


def test_a_non_finite_base_goal_is_400(cylinder):
    before = jobs_and_pose(cylinder)
    raw = cylinder.request("POST", "/v1/plan",
                           raw='{"group": "base", "goal": {"pose2d": {"x": NaN, "y": 0, "theta": 0}}}')
    assert raw.status == 400
    assert raw.json()["error"]["code"] == "malformed_json"
    assert_unchanged(cylinder, before)


@pytest.fixture(scope="module")
def plans_of_both_groups(cylinder):
    base_plan = plan(cylinder)
    arm_plan = cylinder.post("/v1/plan", {"goal": {"joints": {"elbow_pitch": 0.3}}, "wait": True,
                                          "seed": 1}).json()
    assert arm_plan["status"] == "succeeded", arm_plan
    return {"base": base_plan["id"], "arm": arm_plan["id"]}


@pytest.mark.parametrize("group,extra,code", [
    ("arm", {"controller": "smooth"}, "wrong_group"),
    ("arm", {"group": "base"}, "wrong_group"),
    ("base", {"group": "arm"}, "wrong_group"),
    ("base", {"controller": "pid"}, "unknown_controller"),
    ("base", {"base": {"position_tolerance": -1}}, "out_of_range"),
])
def test_plans_of_one_group_do_not_execute_on_the_other(cylinder, plans_of_both_groups, group,
                                                        extra, code):
    back_home(cylinder)
    before = jobs_and_pose(cylinder)
    response = cylinder.post("/v1/execute", {"plan": plans_of_both_groups[group], **extra})
    assert response.status == 422, response.body
    assert response.json()["error"]["code"] == code
    assert_unchanged(cylinder, before)
    assert cylinder.state()["base"]["command"]["active"] is False
