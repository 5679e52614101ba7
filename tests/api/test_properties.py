"""Property-based API test (Hypothesis): random valid and invalid requests built from the
OpenAPI schemas, against a live server in the states that matter. Whatever is sent:
- the answer is documented (status and body match the spec), never a 5xx but a documented 503;
- no connection is dropped without an answer, the server stays alive;
- the simulation keeps stepping."""

import http.client
import json
from urllib.parse import quote
import threading
import time

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from porthos_testing import Server, wait_until
from schema_strategies import SchemaStrategies

STATES = ["startup", "empty_octomap", "paused", "executing", "rebuilding"]
EXAMPLES = 120


def clamp(value):
    """Keeps a random request cheap: short planner budgets and executions, few steps."""
    if isinstance(value, dict):
        out = {}
        for key, v in value.items():
            if key in ("timeout", "simplify_timeout") and isinstance(v, (int, float)):
                v = min(v, 1.0)
            elif key in ("duration", "t") and isinstance(v, (int, float)):
                v = min(v, 3.0)
            elif key == "steps" and isinstance(v, int):
                v = min(v, 500)
            out[key] = clamp(v)
        return out
    if isinstance(value, list):
        return [clamp(v) for v in value]
    return value


@pytest.fixture(scope="module", params=STATES)
def live(request, binary, spec):
    state = request.param
    scene = "table_can" if state in ("empty_octomap", "rebuilding") else "empty"
    process = Server(binary, scene=scene, rtf="1")
    client = process.client(spec)
    stop = threading.Event()
    workers = []
    if state == "empty_octomap":
        assert client.post("/v1/octomap/reset").status == 200
    elif state == "paused":
        client.pause()
    elif state == "executing":
        plan = client.post("/v1/plan", {"goal": {"joints": {"shoulder_base": 1.5}}, "seed": 1,
                                        "velocity_scale": 0.1, "wait": True}).json()
        assert plan["status"] == "succeeded", plan
        assert client.post("/v1/execute", {"plan": plan["id"]}).status == 202
    elif state == "rebuilding":
        def rebuild():
            c = process.client(spec)
            while not stop.is_set():
                c.post("/v1/scene/objects", {"name": "churn", "shape": {
                    "type": "box", "size": [0.1, 0.1, 0.1]}, "pose": {"position": [2, 2, 0.05]}})
                c.delete("/v1/scene/objects/churn")
            c.close()
        workers.append(threading.Thread(target=rebuild))
        workers[-1].start()
    yield state, process, client
    stop.set()
    for w in workers:
        w.join(timeout=30)
    assert process.alive(), process.stderr_text()
    # The simulation still steps (random requests may have paused it or slowed it down).
    assert client.post("/v1/sim/resume").status == 200
    assert client.put("/v1/sim/rate", {"rtf": 1}).status == 200
    t0 = client.state()["sim_time"]
    assert wait_until(lambda: client.state()["sim_time"] > t0, timeout=10), "the simulation stopped"
    client.close()
    assert process.stop() == 0


def operations(spec):
    out = []
    for path, ops in spec.document["paths"].items():
        for method, op in ops.items():
            if method in ("get", "post", "put", "delete"):
                out.append((method.upper(), path, op))
    return out


@st.composite
def requests(draw, spec):
    strategies = SchemaStrategies(spec.document)
    method, template, op = draw(st.sampled_from(operations(spec)))
    path = template
    for name in ("id", "name"):
        path = path.replace("{" + name + "}", draw(st.sampled_from(
            ["job-1", "job-2", "job-999999", "churn", "can", "%41", "x" * 70])))
    query = {}
    for parameter in op.get("parameters", []):
        if parameter.get("in") == "query" and draw(st.booleans()):
            value = draw(strategies.valid(parameter.get("schema", {})))
            query[parameter["name"]] = json.dumps(value) if not isinstance(value, str) else value
    if query:
        # Percent-encoded as a client would send them (http.client sends ASCII only).
        path += "?" + "&".join(f"{k}={quote(str(v), safe='')}" for k, v in query.items())
    body = None
    content = op.get("requestBody", {}).get("content", {})
    if "application/json" in content:
        schema = content["application/json"]["schema"]
        body = draw(st.one_of(strategies.valid(schema), strategies.mutated(schema)))
        body = json.dumps(clamp(body))
    elif "text/plain" in content:
        body = draw(st.sampled_from(["s\n* a\n1\nbox\n0.1 0.1 0.1\n3 3 0.05\n0 0 0 1\n1 1 1 1\n.\n",
                                     "garbage", "", "s\n.\n"]))
    return method, path, body


def send(process, method, path, body):
    connection = http.client.HTTPConnection("127.0.0.1", process.port, timeout=60)
    headers = {}
    if body is not None:
        headers["Content-Type"] = "text/plain" if path.endswith("/import") else "application/json"
    connection.request(method, path, body=body.encode() if body is not None else None,
                       headers=headers)
    reply = connection.getresponse()  # raises when dropped: a failure
    payload = reply.read()
    connection.close()
    return reply.status, reply.getheader("content-type", ""), payload


@settings(max_examples=EXAMPLES, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow,
                                 HealthCheck.data_too_large])
@given(data=st.data())
def test_every_request_is_answered_as_documented(live, spec, data):
    state, process, _ = live
    method, path, body = data.draw(requests(spec))
    status, content_type, payload = send(process, method, path, body)
    assert status < 500 or status == 503, (state, method, path, body, status, payload)
    spec.check_response(method, path.split("?")[0], status, content_type, payload)
    assert process.alive(), process.stderr_text()
