"""Bad input gets a clear JSON error with the right status, and leaves the simulation untouched."""

import pytest

from raw_http import read_response

BAD_REQUESTS = [
    # (method, path, raw body, status, error code)
    ("POST", "/v1/base/velocity", '{"v": 0.2,', 400, "malformed_json"),
    ("POST", "/v1/base/velocity", '[0.2, 0.1]', 400, "invalid_type"),
    ("POST", "/v1/base/velocity", '{"v": NaN, "omega": 0}', 400, "malformed_json"),
    ("POST", "/v1/base/velocity", '{"v": Infinity, "omega": 0}', 400, "malformed_json"),
    ("POST", "/v1/base/velocity", '{"v": 1e999, "omega": 0}', 400, "invalid_number"),
    ("POST", "/v1/base/velocity", '{"v": "fast", "omega": 0}', 400, "invalid_type"),
    ("POST", "/v1/base/velocity", '{"v": 0.1}', 400, "missing_field"),
    ("POST", "/v1/base/velocity", '{"v": 0.1, "omega": 0, "speed": 1}', 400, "unknown_field"),
    ("POST", "/v1/base/velocity", '{"v": 5.0, "omega": 0}', 422, "out_of_range"),
    ("POST", "/v1/base/velocity", '{"v": 0, "omega": -9}', 422, "out_of_range"),
    ("POST", "/v1/base/velocity", '{"v": 0.1, "omega": 0, "duration": -1}', 422, "out_of_range"),
    ("POST", "/v1/base/velocity", '{"v": 0.1, "omega": 0, "duration": 1e9}', 422, "out_of_range"),
    ("POST", "/v1/arm/joints", '{"positions": {"knee": 0.1}}', 422, "unknown_joint"),
    ("POST", "/v1/arm/joints", '{"positions": {"claw_left": -0.01}}', 422, "unknown_joint"),
    ("POST", "/v1/arm/joints", '{"positions": {"elbow_pitch": 2.0}}', 422, "out_of_range"),
    ("POST", "/v1/arm/joints", '{"positions": {"elbow_pitch": null}}', 400, "invalid_type"),
    ("POST", "/v1/arm/joints", '{"positions": {}}', 422, "empty"),
    ("POST", "/v1/arm/joints", '{"positions": {"elbow_pitch": 0.1}, "velocity_scale": 0}', 422,
     "out_of_range"),
    ("POST", "/v1/arm/joints", '{}', 400, "missing_field"),
    ("POST", "/v1/gripper", '{"command": "squeeze"}', 422, "invalid_value"),
    ("POST", "/v1/gripper", '{"opening": 0.5}', 422, "out_of_range"),
    ("POST", "/v1/gripper", '{"opening": -0.01}', 422, "out_of_range"),
    ("POST", "/v1/gripper", '{}', 400, "invalid_request"),
    ("POST", "/v1/sim/step", '{"steps": 0}', 422, "out_of_range"),
    ("POST", "/v1/sim/step", '{"steps": 99999999}', 422, "out_of_range"),
    ("POST", "/v1/sim/step", '{"steps": "ten"}', 400, "invalid_type"),
    ("POST", "/v1/sim/step", '{"steps": 2.5}', 400, "invalid_type"),
    ("POST", "/v1/sim/reset", '{"keyframe": "nowhere"}', 422, "unknown_keyframe"),
    ("POST", "/v1/sim/reset", '{"keyframe": 3}', 400, "invalid_type"),
    ("POST", "/v1/sim/pause", '{"now": true}', 400, "unknown_field"),
    ("PUT", "/v1/sim/rate", '{"rtf": -1}', 422, "out_of_range"),
    ("PUT", "/v1/sim/rate", '{"rtf": 0}', 422, "out_of_range"),
    ("PUT", "/v1/sim/rate", '{"rtf": "fast"}', 422, "invalid_value"),
    ("PUT", "/v1/sim/rate", '{}', 400, "missing_field"),
    ("PUT", "/v1/control", '{"arm_mode": "magic"}', 422, "invalid_value"),
    ("PUT", "/v1/control", '{"watchdog_timeout": 0}', 422, "out_of_range"),
    ("PUT", "/v1/control", '{"slip_compensation": "yes"}', 400, "invalid_type"),
    ("GET", "/v1/nothing/here", None, 404, "unknown_route"),
    ("PUT", "/v1/state", '{}', 405, "method_not_allowed"),
    ("DELETE", "/v1/sim/reset", None, 405, "method_not_allowed"),
]


@pytest.fixture(scope="module")
def paused_server(binary, spec):
    from porthos_testing import Server
    process = Server(binary, rtf="max", extra=("--paused",))
    client = process.client(spec)
    client.step(100)
    yield client
    client.close()
    assert process.stop() == 0


@pytest.mark.parametrize("method,path,raw,status,code", BAD_REQUESTS,
                         ids=[f"{m} {p} {r}" for m, p, r, _, _ in BAD_REQUESTS])
def test_bad_request_is_refused_and_changes_nothing(paused_server, method, path, raw, status,
                                                    code):
    before = paused_server.get("/v1/state").body
    response = paused_server.request(method, path, raw=raw)
    assert response.status == status, response.body
    error = response.json()["error"]
    assert error["code"] == code
    assert error["message"]
    assert paused_server.get("/v1/state").body == before


def test_body_over_the_limit_is_413(paused_server):
    before = paused_server.get("/v1/state").body
    big = '{"v": 0.1, "omega": 0, "pad": "' + "x" * (1 << 20) + '"}'
    response = paused_server.request("POST", "/v1/base/velocity", raw=big)
    assert response.status == 413
    assert response.json()["error"]["code"] == "payload_too_large"
    assert paused_server.get("/v1/state").body == before


def test_bad_percent_encoding_is_400(paused_server):
    before = paused_server.get("/v1/state").body
    response = paused_server.request("GET", "/v1/st%zzate")
    assert response.status == 400
    assert response.json()["error"]["code"] == "malformed_http"
    assert paused_server.get("/v1/state").body == before


@pytest.mark.parametrize("host", [False, True], ids=["no_host", "with_host"])
def test_garbage_on_the_socket_is_400_malformed_http(paused_server, host):
    """The spec: 400 malformed_http for what is "not HTTP". Without a Host line the garbage is
    still not HTTP (a missing Host is a complaint about an HTTP request)."""
    import socket
    before = paused_server.get("/v1/state").body
    garbage = b"\x00\x01 NOT HTTP AT ALL\r\n"
    if host:
        garbage += f"Host: 127.0.0.1:{paused_server.port}\r\n".encode()
    with socket.create_connection(("127.0.0.1", paused_server.port), timeout=10) as sock:
        sock.sendall(garbage + b"\r\n")
        response = read_response(sock)
    assert response.status == 400
    assert response.error_code() == "malformed_http", response.body
    assert paused_server.get("/v1/health").status == 200
    assert paused_server.get("/v1/state").body == before


@pytest.mark.parametrize("path,body,code,hint", [
    ("/v1/base/velocity", {"v": 0.1, "omega": 0, "time": 1}, "unknown_field",
     "did you mean 'duration'? (the body takes: duration omega v)"),
    ("/v1/arm/joints", {"positions": {"elbow": 0.1}}, "unknown_joint",
     "(arm joints: shoulder_base, shoulder_pitch, shoulder_yaw, elbow_pitch, wrist_roll, wrist_yaw, wrist_pitch)"),
    ("/v1/sim/reset", {"keyframe": "nope"}, "unknown_keyframe", "(its keyframes: home)"),
    ("/v1/scene/attach", {"object": "ghost"}, "unknown_object", "(objects: floor)"),
    ("/v1/plan", {"goal": {"joints": {"elbow": 1}}}, "unknown_joint", "(its joints: shoulder_base"),
], ids=["field", "joint", "keyframe", "object", "plan_joint"])
def test_a_wrong_name_says_what_the_right_ones_are(paused_server, path, body, code, hint):
    response = paused_server.post(path, body)
    assert response.status in (400, 404, 422), response.body
    error = response.json()["error"]
    assert error["code"] == code and hint in error["message"], error


@pytest.mark.parametrize("body,code,says", [
    ({"goal": {"joints": {"shoulder_pitch": 5.0}}}, "out_of_range",
     "goal: joint 'shoulder_pitch' at 5 rad is outside its limits [-1.484, 1.484] rad"),
    ({"goal": {"pose": {"position": [480, -200, 440]}}}, "goal_unreachable",
     "m from the robot's base, far beyond the arm's reach: positions are in metres (were millimetres sent?)"),
], ids=["joint_limit", "millimetres"])
def test_a_plan_refusal_gives_the_numbers(paused_server, body, code, says):
    response = paused_server.post("/v1/plan", {**body, "wait": True})
    assert response.status == 422, response.body
    error = response.json()["error"]
    assert error["code"] == code and says in error["message"], error


def test_planner_names_ignore_case(start_server):
    _, client = start_server(scene="empty", rtf="max", extra=("--no-octomap",))
    arm = client.post("/v1/plan", {"goal": {"joints": {"shoulder_pitch": 0.5}}, "planner": "rrtconnect",
                                   "seed": 1, "wait": True})
    assert arm.status == 200 and arm.json()["status"] == "succeeded", arm.body
    assert arm.json()["result"]["planner"] == "RRTConnect"
    base = client.post("/v1/plan", {"group": "base", "goal": {"pose2d": {"x": 0.5, "y": 0, "theta": 0}},
                                    "planner": "kpiece1", "seed": 1, "wait": True})
    assert base.status == 200 and base.json()["result"]["planner"] == "KPIECE1", base.body
    unknown = client.post("/v1/plan", {"goal": {"joints": {"shoulder_pitch": 0.5}}, "planner": "rrtx"})
    assert unknown.status == 422 and unknown.json()["error"]["code"] == "unknown_planner", unknown.body
