"""GET /v1/stream, the live WebSocket: state at the requested rate and in the /v1/state schema,
every job's events in order, topics and rate changed by message, bad queries refused before the
upgrade with the API's errors, the token and the origin checked as on every route, and a client
that stops reading never stalls the server."""

import json
import socket
import time

import pytest
import websocket

from porthos_testing import SLOWDOWN, Server, wait_job

TOKEN = "stream-secret"


def connect(server, query="", headers=None, timeout=10):
    return websocket.create_connection(f"ws://127.0.0.1:{server.port}/v1/stream{query}",
                                       timeout=timeout * SLOWDOWN, header=headers or [])


UPGRADE = {"Connection": "Upgrade", "Upgrade": "websocket", "Sec-WebSocket-Version": "13",
           "Sec-WebSocket-Key": "dGhlIHNhbXBsZSBub25jZQ=="}


def refusal(server, spec, query="", headers=None, token=None):
    """The HTTP status and error code of an upgrade the server refuses (checked against the
    spec), on a connection of its own: a refusal closes it."""
    client = server.client(spec, token=token)
    try:
        response = client.get("/v1/stream" + query, headers={**UPGRADE, **(headers or {})})
        return response.status, response.json()["error"]["code"]
    finally:
        client.close()


def receive(ws, topic, count, timeout=10):
    """The next `count` messages of `topic` (others skipped)."""
    out = []
    deadline = time.monotonic() + timeout * SLOWDOWN
    while len(out) < count:
        assert time.monotonic() < deadline, f"only {len(out)} {topic} messages"
        message = json.loads(ws.recv())
        if message["topic"] == topic:
            out.append(message["data"])
    return out


def test_a_plain_get_is_told_to_upgrade(client):
    response = client.get("/v1/stream")
    assert response.status == 426
    assert response.json()["error"]["code"] == "upgrade_required"
    assert response.headers.get("upgrade") == "websocket"


def test_state_comes_in_the_state_schema_and_moves_on(server, spec):
    ws = connect(server, "?topics=state")
    try:
        states = receive(ws, "state", 5)
    finally:
        ws.close()
    for state in states:
        spec.validate(state, spec.schema("State"))
    times = [s["sim_time"] for s in states]
    assert times == sorted(times) and times[-1] > times[0]  # each message is a newer step


def test_the_state_rate_is_kept_and_can_be_changed(server):
    ws = connect(server, "?topics=state&rate=10")
    try:
        receive(ws, "state", 1)
        started = time.monotonic()
        slow = receive(ws, "state", 10)
        slow_period = (time.monotonic() - started) / len(slow)
        ws.send(json.dumps({"rate": 100}))
        receive(ws, "state", 5)  # those queued before the change
        started = time.monotonic()
        fast = receive(ws, "state", 50)
        fast_period = (time.monotonic() - started) / len(fast)
    finally:
        ws.close()
    assert slow_period >= 0.09  # never faster than asked (10 Hz)
    assert [s["sim_time"] for s in slow] == sorted(s["sim_time"] for s in slow)
    assert fast_period < slow_period / 3  # the change took effect
    assert fast_period >= 0.0099


def test_every_job_event_arrives_in_order(server, client):
    ws = connect(server, "?topics=jobs")
    try:
        job = client.post("/v1/plan", {"goal": {"joints": {"shoulder_base": 0.3}}, "seed": 1}).json()
        done = wait_job(client, job["id"])
        assert done["status"] == "succeeded", done
        events = []
        while not events or events[-1]["event"] not in ("succeeded", "failed", "canceled"):
            events += [e for e in receive(ws, "jobs", 1) if e["job"]["id"] == job["id"]]
    finally:
        ws.close()
    names = [e["event"] for e in events]
    assert names[0] == "created" and names[-1] == "succeeded", names
    assert "running" in names
    assert all(e["job"]["kind"] == "plan" for e in events)
    assert events[-1]["job"]["status"] == "succeeded"


def test_topics_change_by_message_and_bad_messages_are_answered(server):
    ws = connect(server, "?topics=jobs")
    try:
        ws.send(json.dumps({"topics": ["state"]}))
        assert receive(ws, "state", 1)
        ws.send(json.dumps({"topics": ["weather"]}))
        error = receive(ws, "error", 1)[0]
        assert error["error"] == "invalid_value" and "weather" in error["message"]
        ws.send("{not json")
        assert receive(ws, "error", 1)[0]["error"] == "malformed_json"
        ws.send(json.dumps({"rate": 0}))
        assert receive(ws, "error", 1)[0]["error"] == "out_of_range"
        ws.send(json.dumps({"rate": 20, "colour": "red"}))
        assert receive(ws, "error", 1)[0]["error"] == "unknown_field"
        assert receive(ws, "state", 2)  # still streaming, nothing changed by the bad ones
    finally:
        ws.close()


@pytest.mark.parametrize("query,status,code", [
    ("?rate=0", 422, "out_of_range"),
    ("?rate=501", 422, "out_of_range"),
    ("?rate=fast", 400, "invalid_type"),
    ("?topics=state,weather", 422, "invalid_value"),
    ("?colour=red", 400, "unknown_parameter"),
])
def test_bad_queries_are_refused_before_the_upgrade(server, spec, query, status, code):
    assert refusal(server, spec, query) == (status, code)


def test_a_foreign_page_cannot_open_the_stream(server, spec):
    assert refusal(server, spec, headers={"Origin": "http://evil.example"}) == \
        (403, "forbidden_origin")


def test_with_a_token_the_stream_needs_it_as_header_or_query(binary, spec):
    process = Server(binary, extra=("--token", TOKEN))
    try:
        assert refusal(process, spec, "?topics=state") == (401, "unauthorized")
        assert refusal(process, spec, "?token=wrong") == (401, "unauthorized")
        for ws in (connect(process, f"?topics=state&token={TOKEN}"),
                   connect(process, "?topics=state", headers=[f"Authorization: Bearer {TOKEN}"])):
            try:
                assert receive(ws, "state", 1)
            finally:
                ws.close()
    finally:
        assert process.stop() == 0, process.stderr_text()


def test_a_client_that_stops_reading_never_stalls_the_server(server, client):
    # Tiny receive buffer, 500 Hz of state, and never a read: the server must keep serving.
    sock = socket.create_connection(("127.0.0.1", server.port))
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    ws = websocket.WebSocket()
    ws.connect(f"ws://127.0.0.1:{server.port}/v1/stream?topics=state&rate=500", socket=sock)
    try:
        before = client.state()["sim_time"]
        for _ in range(20):
            assert client.get("/v1/health").status == 200
            time.sleep(0.05)
        after = client.state()
        assert after["sim_time"] - before >= 0.5  # the simulation went on
        ws.settimeout(10 * SLOWDOWN)
        latest = receive(ws, "state", 1)[0]  # and the stream still works once read
        assert latest["sim_time"] > 0
    finally:
        ws.close()


def test_stopping_the_server_closes_streams_and_exits_cleanly(binary):
    process = Server(binary)
    ws = connect(process, "?topics=state")
    receive(ws, "state", 1)
    assert process.stop() == 0, process.stderr_text()
    closed = False
    for _ in range(100000):  # whatever was in flight, then the close
        try:
            if ws.recv() == "":
                closed = True
                break
        except (websocket.WebSocketConnectionClosedException, ConnectionError, OSError):
            closed = True
            break
    assert closed
