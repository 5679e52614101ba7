"""GET /v1/foxglove, the Foxglove WebSocket protocol, checked by the protocol's own client library
(@foxglove/ws-protocol's FoxgloveClient, from npm, tests/foxglove/client_check.mjs): channels
advertised with their schemas, /tf and /joint_states decoded and matching GET /v1/state. Also the
handshake's refusals, from Python."""

import json
import subprocess
from pathlib import Path

import pytest
import websocket

from porthos_testing import SLOWDOWN, Server, foxglove_first_message

FOXGLOVE = Path(__file__).resolve().parents[1] / "foxglove"
TOKEN = "foxglove-secret"


@pytest.fixture(scope="module")
def npm_client():
    subprocess.run([str(FOXGLOVE / "install.sh")], check=True, timeout=600)
    return FOXGLOVE / "client_check.mjs"


def run_check(npm_client, port, token=None):
    args = ["node", str(npm_client), f"ws://127.0.0.1:{port}/v1/foxglove",
            f"http://127.0.0.1:{port}"] + ([token] if token else [])
    return subprocess.run(args, capture_output=True, text=True, timeout=60 * SLOWDOWN)


def test_the_foxglove_client_library_sees_the_robot_as_the_state_says(server, npm_client):
    result = run_check(npm_client, server.port)
    assert result.returncode == 0, result.stdout + result.stderr
    print(result.stdout)


def test_with_a_token_the_foxglove_client_needs_it(binary, npm_client):
    process = Server(binary, extra=("--token", TOKEN))
    try:
        assert run_check(npm_client, process.port).returncode != 0
        result = run_check(npm_client, process.port, TOKEN)
        assert result.returncode == 0, result.stdout + result.stderr
    finally:
        assert process.stop() == 0, process.stderr_text()


def test_the_foxglove_route_needs_its_subprotocol(server):
    with pytest.raises(websocket.WebSocketBadStatusException) as refused:
        websocket.create_connection(f"ws://127.0.0.1:{server.port}/v1/foxglove",
                                    timeout=10 * SLOWDOWN).close()
    assert refused.value.status_code == 400


def test_unknown_channels_and_ops_get_a_status_not_a_close(server):
    ws = websocket.create_connection(f"ws://127.0.0.1:{server.port}/v1/foxglove",
                                     subprotocols=["foxglove.websocket.v1"], timeout=10 * SLOWDOWN)
    try:
        info = json.loads(ws.recv())
        assert info["op"] == "serverInfo" and "time" in info["capabilities"]
        advertise = json.loads(ws.recv())
        topics = {c["topic"] for c in advertise["channels"]}
        assert {"/tf", "/joint_states", "/scene", "/octomap", "/jobs"} <= topics
        ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 99}]}))
        assert json.loads(ws.recv())["level"] == 2
        ws.send(json.dumps({"op": "setParameters", "parameters": []}))
        assert json.loads(ws.recv())["op"] == "status"
        ws.send("not json")
        assert json.loads(ws.recv())["op"] == "status"
        scene = next(c["id"] for c in advertise["channels"] if c["topic"] == "/scene")
        ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 7, "channelId": scene}]}))
        frame = ws.recv()
        while isinstance(frame, str):
            frame = ws.recv()
        assert frame[0] == 1 and int.from_bytes(frame[1:5], "little") == 7
        update = json.loads(frame[13:])
        frames = {e["frame_id"] for e in update["entities"]}
        assert {"base_link", "link1", "claw1"} <= frames
    finally:
        ws.close()


def test_the_scene_draws_the_latest_plans_path(server, client):
    plan = client.post("/v1/plan", {"goal": {"joints": {"shoulder_base": 0.4, "elbow_pitch": 0.5}},
                                    "seed": 3, "wait": True}).json()
    assert plan["status"] == "succeeded", plan
    update = foxglove_first_message(server.port, "/scene")
    drawn = [e for e in update["entities"] if e["id"] == "plan"]
    assert len(drawn) == 1 and drawn[0]["frame_id"] == "world"
    points = drawn[0]["lines"][0]["points"]
    assert len(points) > 10
    # The gripper starts near where the state says it is and moves.
    start = client.state()["end_effector"]["pose"]["position"]
    assert abs(points[0]["x"] - start[0]) < 0.05 and abs(points[0]["z"] - start[2]) < 0.05
    assert abs(points[-1]["x"] - points[0]["x"]) + abs(points[-1]["y"] - points[0]["y"]) > 0.05


@pytest.mark.parametrize("rate", ["0", "31", "-1"])
def test_an_image_rate_outside_0_to_30_hz_is_refused(server, rate):
    with pytest.raises(websocket.WebSocketBadStatusException) as refused:
        websocket.create_connection(
            f"ws://127.0.0.1:{server.port}/v1/foxglove?image_rate={rate}",
            subprotocols=["foxglove.websocket.v1"], timeout=10 * SLOWDOWN).close()
    assert refused.value.status_code == 422


def test_kinect_images_come_at_the_image_rate_and_stop_when_unsubscribed(server):
    ws = websocket.create_connection(f"ws://127.0.0.1:{server.port}/v1/foxglove?image_rate=10",
                                     subprotocols=["foxglove.websocket.v1"], timeout=10 * SLOWDOWN)
    try:
        json.loads(ws.recv())  # serverInfo
        channels = {c["topic"]: c for c in json.loads(ws.recv())["channels"]}
        calibration = channels["/kinect/calibration"]
        assert calibration["schemaName"] == "foxglove.CameraCalibration"
        ws.send(json.dumps({"op": "subscribe",
                            "subscriptions": [{"id": 3, "channelId": calibration["id"]}]}))
        stamps = []
        while len(stamps) < 6:
            frame = ws.recv()
            if isinstance(frame, str) or frame[0] != 1:
                continue
            assert int.from_bytes(frame[1:5], "little") == 3
            stamps.append(int.from_bytes(frame[5:13], "little") / 1e9)
            message = json.loads(frame[13:])
        assert message["frame_id"] == "kinect_optical"
        assert (message["width"], message["height"]) == (640, 480)
        fx, cx, fy, cy = message["K"][0], message["K"][2], message["K"][4], message["K"][5]
        # Pixel centres at integers (ROS, OpenCV, Foxglove): the optical axis at 319.5, 239.5.
        assert fx == pytest.approx(fy) and fx > 400
        assert (cx, cy) == (pytest.approx(319.5, abs=1e-9), pytest.approx(239.5, abs=1e-9))
        gaps = [b - a for a, b in zip(stamps, stamps[1:])]
        assert all(0.05 <= g <= 0.3 for g in gaps), gaps  # ~0.1 s of simulated time apart
        ws.send(json.dumps({"op": "unsubscribe", "subscriptionIds": [3]}))
        ws.settimeout(1.0)
        late = []
        try:
            while True:
                frame = ws.recv()
                if not isinstance(frame, str) and frame[0] == 1:
                    late.append(frame)
        except websocket.WebSocketTimeoutException:
            pass
        assert len(late) <= 1  # one frame may have been rendering as the unsubscribe arrived
    finally:
        ws.close()
