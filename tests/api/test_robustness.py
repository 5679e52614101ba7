"""Nothing crashes or stalls the server: every input is answered (issue 10's findings, each a
regression test), resources stay bounded, faults are survived."""

import os
import random
import resource
import selectors
import signal
import socket
import threading
import time

import pytest

from porthos_testing import REPO, SLOWDOWN, Server, wait_job, wait_until
from raw_http import (exchange, read_response, request_bytes, send, valid_utf8_json,
                      wait_alive)


@pytest.fixture(scope="module")
def target(binary):
    process = Server(binary, rtf="max")
    yield process
    assert process.alive(), process.stderr_text()
    assert process.stop() == 0


# Bytes that are not UTF-8 anywhere a message could quote them: each once killed the server.
BAD_BYTES = [
    ("GET", b"/%FF"),
    ("GET", b"/\xff"),
    ("GET", b"/v1/render?%FF=1"),
    ("GET", b"/v1/render?camera=%FF"),
    ("GET", b"/v1/render?width=%FF"),
    ("GET", b"/v1/jobs/%C3%28"),
    ("DELETE", b"/v1/scene/objects/%FF"),
    ("GET", b"/v1/render?width=16%00zzz"),
]


@pytest.mark.parametrize("method,path", BAD_BYTES)
def test_bytes_that_are_not_utf8_in_the_target_are_400(target, method, path):
    response = send(target.port, method, path)
    assert response is not None
    assert response.status == 400
    assert valid_utf8_json(response)["code"] == "malformed_http"
    assert wait_alive(target.port)


@pytest.mark.parametrize("body", [b'{"a":"\xff"}', b"{\xff}", b'{"v": 0.1, "omega": "\xc3\x28"}'])
def test_json_bodies_with_bad_bytes_are_400_with_clean_json(target, body):
    response = send(target.port, "POST", "/v1/base/velocity", body)
    assert response.status == 400
    assert valid_utf8_json(response)["code"] == "malformed_json"
    assert wait_alive(target.port)


def test_scene_text_with_bad_bytes_is_400_with_clean_json(target):
    body = b"s\n* bad\xffname\n1\nbox\n0.1 0.1 0.1\n0 0 5\n0 0 0 1\n1 1 1 1\n.\n"
    response = send(target.port, "POST", "/v1/scene/import", body,
                    headers={"Content-Type": "text/plain"})
    assert response.status == 400
    assert valid_utf8_json(response)["code"] == "malformed_scene"
    body = b"s\n* ok\n1\nbox\n0.1 \xff 0.1\n0 0 5\n0 0 0 1\n1 1 1 1\n.\n"
    response = send(target.port, "POST", "/v1/scene/import", body,
                    headers={"Content-Type": "text/plain"})
    assert response.status == 400
    valid_utf8_json(response)
    assert wait_alive(target.port)


@pytest.mark.parametrize("body,code", [
    (b"{}\x00garbage", "malformed_json"),
    (b'{"steps": 1}\x00{"steps": 999}', "malformed_json"),
])
def test_nothing_after_the_json_value_is_ignored(target, body, code):
    response = send(target.port, "POST", "/v1/sim/step", body)
    assert response.status == 400
    assert response.error_code() == code


@pytest.mark.parametrize("query", ["width=1&width=2", "width=%2B16", "width=%2016", "width=16%20",
                                   "width=0x10", "distance=inf", "distance=1e", "width="])
def test_query_numbers_are_strict(target, query):
    response = send(target.port, "GET", f"/v1/render?kind=depth&{query}")
    assert response.status == 400, (query, response.body)


def test_an_encoded_slash_stays_inside_its_segment(target):
    response = send(target.port, "GET", "/v1/jobs/job-1%2Ftrace")
    assert response.status == 404
    assert response.error_code() == "unknown_job"


def test_every_post_route_survives_random_garbage(target, spec):
    rng = random.Random(10)
    routes = [path for path, ops in spec.document["paths"].items()
              if "post" in ops and "{" not in path]
    for i in range(300):
        path = rng.choice(routes)
        size = rng.choice([0, 1, 2, 7, 64, 300, 4000])
        body = bytes(rng.randrange(256) for _ in range(size))
        if rng.random() < 0.5:
            body = b"{" + body  # looks like JSON at first
        response = send(target.port, "POST", path, body)
        assert response is not None, (path, body)
        assert 400 <= response.status < 500 or response.status in (200, 201, 202), \
            (path, body, response.status, response.body)
        valid_utf8_json(response) if response.status >= 400 else None
    assert wait_alive(target.port)


def test_collision_check_with_an_empty_octomap(binary, spec):
    """An empty OctoMap (start-up, after a reset, --no-octomap) made FCL segfault."""
    for extra in (("--no-octomap",), ()):
        process = Server(binary, scene="table_can", extra=extra)
        client = process.client(spec)
        if not extra:
            assert client.post("/v1/octomap/reset").status == 200
        response = client.post("/v1/collision/check", {})
        assert response.status == 200, response.body
        assert response.json()["valid"] is True
        assert client.post("/v1/collision/check", {"joints": {"elbow_pitch": 1.2}}).status == 200
        ik = client.post("/v1/ik", {"pose": {"position": [0.4, 0.0, 0.5]}})
        assert ik.status in (200, 422), ik.body
        client.close()
        assert process.alive(), process.stderr_text()
        assert process.stop() == 0


def test_dubins_base_plans_from_anywhere(binary, spec):
    """A Dubins plan from a start off the origin aborted the process in OMPL."""
    process = Server(binary, scene="cylinder", rtf="max")
    client = process.client(spec)
    for start in ({"x": 0.2, "y": 0, "theta": 0}, {"x": 0.3, "y": 0, "theta": 1e-7}):
        response = client.post("/v1/plan", {
            "group": "base", "goal": {"pose2d": {"x": 1.8, "y": 0.55, "theta": 1.5708}},
            "base": {"mode": "dubins", "start": start}, "seed": 1, "timeout": 2, "wait": True})
        assert response.status in (200, 422), response.body
    # After driving 0.2 m, planning from the real pose.
    assert client.post("/v1/base/velocity", {"v": 0.2, "omega": 0, "duration": 1.0}).status == 200
    assert wait_until(lambda: client.state()["base"]["command"]["active"] is False, timeout=10)
    response = client.post("/v1/plan", {
        "group": "base", "goal": {"pose2d": {"x": 1.8, "y": 0.55, "theta": 1.5708}},
        "base": {"mode": "dubins"}, "seed": 1, "timeout": 2, "wait": True})
    assert response.status in (200, 422), response.body
    client.close()
    assert process.alive(), process.stderr_text()
    assert process.stop() == 0


@pytest.mark.parametrize("body,code,words", [
    ({"group": "base", "goal": {"pose2d": {"x": 1, "y": 0, "theta": 90}}}, "out_of_range",
     "radians"),
    ({"group": "base", "goal": {"pose2d": {"x": 650000, "y": 0, "theta": 0}}}, "out_of_range",
     "metres"),
    ({"goal": {"joints": {"elbow_pitch": 0.3}}, "base": {"pad": "x" * 1000}}, "wrong_group",
     "base plans"),
    ({"group": "base", "goal": {"pose2d": {"x": 1, "y": 0, "theta": 0}}, "velocity_scale": 0.5},
     "wrong_group", "arm plans"),
])
def test_plan_fields_that_would_be_ignored_are_refused(target, spec, body, code, words):
    client = target.client(spec)
    response = client.post("/v1/plan", body)
    assert response.status == 422, response.body
    error = response.json()["error"]
    assert error["code"] == code
    assert words in error["message"]
    client.close()


def test_steps_are_bounded_per_request_and_in_total(binary, spec):
    process = Server(binary, rtf="max", extra=("--paused",))
    client = process.client(spec)
    assert client.post("/v1/sim/step", {"steps": 50001}).status == 422
    # Many large step requests at once: those beyond the pending bound get 429, all answer.
    results = []

    def step():
        c = process.client(spec)
        results.append(c.post("/v1/sim/step", {"steps": 50000}).status)
        c.close()

    threads = [threading.Thread(target=step) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert sorted(results).count(200) >= 2 and set(results) <= {200, 429}, results
    client.close()
    assert process.stop() == 0


def test_octomap_config_is_bounded(target, spec):
    client = target.client(spec)
    for change in ({"resolution": 0.005}, {"max_range": 20}):
        response = client.put("/v1/octomap/config", change)
        assert response.status == 422, response.body
        assert response.json()["error"]["code"] == "out_of_range"
    client.close()


def test_a_large_scene_import_is_refused_before_any_work(target, spec):
    objects = "".join(f"* box{i}\n1\nbox\n0.1 0.1 0.1\n{i} 30 0.05\n0 0 0 1\n1 1 1 1\n"
                      for i in range(300))
    started = time.monotonic()
    response = send(target.port, "POST", "/v1/scene/import", "big\n" + objects + ".\n",
                    headers={"Content-Type": "text/plain"})
    assert response.status == 422
    assert response.error_code() == "out_of_range"
    assert time.monotonic() - started < 2.0


def test_route_limits_above_a_mebibyte_work_with_content_length(target):
    body = "big\n" + "#" * (2 << 20) + "\n"  # 2 MiB: within import's 8 MiB, over the 1 MiB default
    response = send(target.port, "POST", "/v1/scene/import", body,
                    headers={"Content-Type": "text/plain"})
    assert response.status == 400  # parsed (and refused as a scene), not 413
    assert response.error_code() == "malformed_scene"


def test_an_oversized_body_is_refused_and_the_drain_ends(target):
    with socket.create_connection(("127.0.0.1", target.port), timeout=10) as sock:
        sock.sendall(request_bytes("POST", "/v1/sim/step", b"", port=target.port,
                                   headers={"Content-Type": "application/json",
                                            "Content-Length": str(100 << 20)}))
        started = time.monotonic()
        from raw_http import read_response
        response = read_response(sock)
        assert response.status == 413
        # Keep sending: the server stops reading and closes within its drain limits.
        closed = False
        try:
            while time.monotonic() - started < 8:
                sock.sendall(b"x" * 65536)
                time.sleep(0.01)
        except OSError:
            closed = True
        assert closed
        assert time.monotonic() - started < 6


def test_a_waiting_plan_cancelled_while_queued_gets_its_answer(binary, spec):
    process = Server(binary, scene="table_can", rtf="max")
    blocker = process.client(spec)
    # A long plan holds the only worker; the next one waits in the queue.
    slow = blocker.post("/v1/plan", {"goal": {"joints": {"elbow_pitch": 0.6}}, "planner": "PRMstar",
                                     "timeout": 3})
    assert slow.status == 202
    results = {}

    def wait_for_queued():
        c = process.client(spec)
        results["queued"] = c.post("/v1/plan", {"goal": {"joints": {"elbow_pitch": 0.5}},
                                                "wait": True})
        c.close()

    thread = threading.Thread(target=wait_for_queued)
    thread.start()
    # The waiting plan's job, not the slow one (which may itself still be queued for a moment).
    queued = wait_until(lambda: [j for j in blocker.get("/v1/jobs").json()["jobs"]
                                 if j["status"] == "queued" and j["id"] != slow.json()["id"]],
                        timeout=10)
    assert queued
    assert blocker.delete(f"/v1/jobs/{queued[0]['id']}").status == 202
    thread.join(timeout=20)
    assert results["queued"].status == 200
    assert results["queued"].json()["status"] == "canceled"
    blocker.close()
    assert process.stop() == 0


def test_trace_is_paged(binary, spec):
    process = Server(binary, rtf="max")
    client = process.client(spec)
    plan = client.post("/v1/plan", {"goal": {"joints": {"elbow_pitch": 0.8}}, "seed": 1,
                                    "wait": True}).json()
    execution = client.post("/v1/execute", {"plan": plan["id"], "wait": True}).json()
    full = client.get(f"/v1/jobs/{execution['id']}/trace").json()
    assert full["total"] == len(full["time"]) > 10
    page = client.get(f"/v1/jobs/{execution['id']}/trace?offset=5&limit=3").json()
    assert page["offset"] == 5 and page["time"] == full["time"][5:8]
    assert client.get(f"/v1/jobs/{execution['id']}/trace?limit=0").status == 422
    client.close()
    assert process.stop() == 0


@pytest.mark.skipif("undefined" in os.environ.get("PORTHOS_SANITIZE", ""),
                    reason="UBSan's vptr check tests memory through a pipe: with no file "
                           "descriptor left it reports valid objects as invalid (and no "
                           "suppression applies, as it cannot read their type)")
def test_the_server_backs_off_at_the_file_descriptor_limit(binary, spec):
    def low_limit():
        resource.setrlimit(resource.RLIMIT_NOFILE, (64, 64))

    process = Server(binary, rtf="max", preexec_fn=low_limit)
    sockets = []
    try:
        for _ in range(200):
            try:
                sockets.append(socket.create_connection(("127.0.0.1", process.port), timeout=2))
            except OSError:
                break
        time.sleep(2.0)
        log = process.stderr_text()
        # Not a flood: the accept failure is logged about once a second, not in a tight loop.
        assert log.count("accept failed") <= 10, log[-2000:]
        assert len(log) < 100_000
    finally:
        for s in sockets:
            s.close()
    assert wait_alive(process.port, timeout=10 * SLOWDOWN)
    assert process.stop() == 0


def test_connections_per_client_are_bounded(binary):
    process = Server(binary, rtf="max", extra=("--max-connections-per-client", "4"))
    sockets = [socket.create_connection(("127.0.0.1", process.port), timeout=5) for _ in range(4)]
    refused = exchange(process.port, request_bytes("GET", "/v1/health", port=process.port))
    assert refused is not None and refused.status == 429
    assert refused.error_code() == "too_many_connections"
    for s in sockets:
        s.close()
    assert wait_alive(process.port)
    assert process.stop() == 0


def test_a_divergence_is_survived_and_reported(binary, spec):
    process = Server(binary, scene=str(REPO / "tests" / "scenes" / "unstable.xml"), rtf="max")
    client = process.client(spec)
    assert wait_until(lambda: client.get("/v1/health").json()["instability_resets"] >= 1)
    events = client.get("/v1/events").json()
    assert events["count"] >= 1
    assert events["events"][0]["kind"] == "diverged"
    assert "restored" in events["events"][0]["message"]
    assert client.get(f"/v1/events?since={events['count']}").json()["events"] == []
    # Serving goes on and the simulation steps.
    t0 = client.state()["sim_time"]
    assert wait_until(lambda: client.state()["sim_time"] > t0 + 0.5)
    client.close()
    assert process.stop() == 0


def test_shutdown_with_work_in_flight_answers_everyone(binary, spec):
    process = Server(binary, scene="table_can")
    client = process.client(spec)
    plan = client.post("/v1/plan", {"goal": {"joints": {"shoulder_base": 1.2, "elbow_pitch": 0.5}},
                                    "seed": 1, "wait": True}).json()
    assert plan["status"] == "succeeded"
    answers = {}

    def wait_execution():
        c = process.client(spec)
        answers["execution"] = c.post("/v1/execute", {"plan": plan["id"], "wait": True})
        c.close()

    def wait_plan():
        c = process.client(spec)
        answers["plan"] = c.post("/v1/plan", {"goal": {"joints": {"elbow_pitch": 0.2}},
                                              "planner": "PRMstar", "timeout": 30, "wait": True})
        c.close()

    threads = [threading.Thread(target=wait_execution), threading.Thread(target=wait_plan)]
    for t in threads:
        t.start()

    def both_running():  # both requests are in flight: their jobs exist and run
        jobs = client.get("/v1/jobs").json()["jobs"]
        return {j["kind"] for j in jobs if j["status"] == "running"} >= {"plan", "execute"}
    assert wait_until(both_running, timeout=10), client.get("/v1/jobs").json()
    started = time.monotonic()
    process.process.send_signal(signal.SIGTERM)
    assert process.process.wait(timeout=10) == 0
    assert time.monotonic() - started < 5
    for t in threads:
        t.join(timeout=5)
    for name in ("execution", "plan"):
        assert answers[name].status == 200, answers
    # The execution was stopped midway; the optimising planner was stopped long before its
    # 30 s (it answers with the best path it had, or none).
    assert answers["execution"].json()["status"] == "canceled", answers["execution"].json()
    plan_job = answers["plan"].json()
    assert plan_job["status"] in ("canceled", "succeeded"), plan_job
    assert plan_job["result"]["planning_time"] < 5


def test_slow_readers_are_bounded_by_the_response_budget(binary, spec):
    """Clients that ask for large answers and never read them hold at most the response budget:
    past it, large answers are refused with 503 `overloaded` and Retry-After, small ones still
    go out, and once the slow clients go away large answers are served again."""
    process = Server(binary, scene="table_can", rtf="max", extra=("--response-budget-mb", "32"))
    client = process.client(spec)
    # The case: 14 MB clouds, far more than the kernel's socket buffers take in.
    cloud = "/v1/pointcloud?stride=1&rgb=true&width=1280&height=960"
    size = len(client.get(cloud).body)
    assert 10 << 20 < size < 16 << 20, size  # two fit in the budget, a third does not
    slow = []
    try:
        for _ in range(12):
            s = socket.socket()
            s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)  # a small window, never read
            s.settimeout(10)
            s.connect(("127.0.0.1", process.port))
            s.sendall(request_bytes("GET", cloud, port=process.port))
            slow.append(s)
        statuses, heads = [], []
        for s in slow:  # only each answer's status line is read: the bodies stay in flight
            head = b""
            while b"\r\n" not in head:
                chunk = s.recv(1)
                assert chunk, "a slow client's connection was closed without an answer"
                head += chunk
            heads.append(head)
            statuses.append(int(head.split()[1]))
        assert statuses[0] == 200 and set(statuses) <= {200, 503}, statuses
        assert 503 in statuses, statuses
        refused = statuses.index(503)
        answer = read_response(slow[refused], data=heads[refused])
        assert answer.headers.get("retry-after") == "1"
        assert answer.error_code() == "overloaded"
        # Small answers are never held back.
        assert client.get("/v1/health").status == 200
    finally:
        for s in slow:
            s.close()
    assert wait_until(lambda: client.get(cloud).status == 200, timeout=10)
    client.close()
    assert process.stop() == 0


def test_the_validation_queue_is_bounded(binary, spec):
    """Requests checked on the validation thread (world changes, IK, plans) are at most 64
    pending: past that they are refused at once with 429 `queue_full` and Retry-After, while the
    thread is still busy, and every accepted one is still answered."""
    process = Server(binary, rtf="max", extra=("--no-octomap", "--max-connections-per-client", "128"))
    client = process.client(spec)
    pending = lambda: client.get("/v1/health").json()["validation_queue"]["pending"]
    assert client.get("/v1/health").json()["validation_queue"] == {"pending": 0, "capacity": 64}
    # A slow check: a scene of 256 objects of 32 shapes each (about a second to rebuild here).
    shapes = lambda i: "".join(f"box\n0.05 0.05 0.05\n{i % 16 + 0.06 * (k % 8)} "
                               f"{30 + i // 16 + 0.06 * (k // 8)} 0.05\n0 0 0 1\n1 1 1 1\n"
                               for k in range(32))
    scene = "big\n" + "".join(f"* box{i}\n32\n{shapes(i)}" for i in range(256)) + ".\n"
    sockets = []
    try:
        slow = socket.create_connection(("127.0.0.1", process.port), timeout=120)
        sockets.append(slow)
        slow.sendall(request_bytes("POST", "/v1/scene/import", scene, port=process.port,
                                   headers={"Content-Type": "text/plain"}))
        assert wait_until(lambda: pending() == 1)
        # 65 quick checks behind it, in any order the I/O threads take them: 63 fill the
        # queue, 2 find it full.
        for i in range(65):
            s = socket.create_connection(("127.0.0.1", process.port), timeout=120)
            sockets.append(s)
            s.sendall(request_bytes("DELETE", f"/v1/scene/objects/none{i}", port=process.port))
        order = []  # the sockets in the order their answers arrive
        with selectors.DefaultSelector() as waiting:
            for s in sockets:
                waiting.register(s, selectors.EVENT_READ)
            deadline = time.monotonic() + 120 * SLOWDOWN
            while len(order) < len(sockets):
                assert time.monotonic() < deadline, f"{len(sockets) - len(order)} never answered"
                for key, _ in waiting.select(timeout=1):
                    waiting.unregister(key.fileobj)
                    order.append(key.fileobj)
        answers = {s: read_response(s, timeout=120) for s in sockets}
        assert all(a is not None for a in answers.values()), "a connection closed unanswered"
        assert answers[slow].status == 200, answers[slow].body
        quick = [answers[s] for s in order if s is not slow]
        statuses = [a.status for a in quick]
        assert statuses.count(429) == 2 and statuses.count(404) == 63, statuses
        # The refusals came at once, before the import (which the other 63 waited behind) was done.
        # (The import's answer and the first 404 are written by different I/O threads, so
        # either may come first.)
        assert order.index(slow) >= 2 and statuses[:2] == [429, 429], (order.index(slow), statuses)
        for a in quick[:2]:
            assert a.error_code() == "queue_full" and a.headers.get("retry-after") == "1"
        assert all(a.error_code() == "unknown_object" for a in quick[2:])
    finally:
        for s in sockets:
            s.close()
    assert wait_until(lambda: pending() == 0)
    client.close()
    assert process.stop() == 0
