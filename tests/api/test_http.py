"""The HTTP layer's documented limits and behaviours, over raw sockets: the 16 KiB header limit
(431), `Expect: 100-continue`, the idle timeout of keep-alive connections, the request deadline,
--http-threads; pipelined requests, HTTP/1.0, and a large answer to a slow reader."""

import socket
import threading
import time

import pytest

from porthos_testing import Server
from raw_http import RawResponse, read_response, request_bytes, send, wait_alive

HEADER_LIMIT = 16 * 1024


@pytest.fixture(scope="module")
def http_server(binary):
    process = Server(binary, rtf="max", extra=("--paused", "--no-octomap"))
    yield process
    assert process.alive(), process.stderr_text()
    assert process.stop() == 0


def padded_request(port, header_bytes):
    """A GET whose header block is `header_bytes` long (one big X-Pad field)."""
    bare = request_bytes("GET", "/v1/health", port=port, headers={"X-Pad": ""})
    pad = header_bytes - len(bare)
    assert pad > 0
    data = request_bytes("GET", "/v1/health", port=port, headers={"X-Pad": "a" * pad})
    assert len(data) == header_bytes
    return data


def exchange_on(port, data):
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        sock.sendall(data)
        return read_response(sock)


def test_headers_within_the_limit_are_served(http_server):
    response = exchange_on(http_server.port, padded_request(http_server.port, HEADER_LIMIT - 512))
    assert response.status == 200


@pytest.mark.parametrize("size", [HEADER_LIMIT + 1024, HEADER_LIMIT + 4096, 2 * HEADER_LIMIT,
                                  8 * HEADER_LIMIT])
def test_headers_over_16_kib_are_431(http_server, size):
    """The spec: 431 headers_too_large when the request's headers are over 16 KiB, whatever by
    how much."""
    response = exchange_on(http_server.port, padded_request(http_server.port, size))
    assert response is not None
    assert (response.status, response.error_code()) == (431, "headers_too_large"), response.body
    assert response.headers.get("connection", "").lower() == "close"
    assert wait_alive(http_server.port)


def test_many_small_headers_over_16_kib_are_431(http_server):
    headers = {f"X-Field-{i}": "b" * 100 for i in range(250)}  # about 28 KiB
    response = send(http_server.port, "GET", "/v1/health", headers=headers)
    assert (response.status, response.error_code()) == (431, "headers_too_large")


def test_expect_100_continue_gets_the_interim_answer_before_the_body(http_server):
    """curl sends `Expect: 100-continue` for bodies over 1 KiB and waits for the interim 100
    before sending them; the final answer follows the body."""
    port = http_server.port
    body = b'{"steps": 3}'
    data = request_bytes("POST", "/v1/sim/step", body, port=port,
                         headers={"Expect": "100-continue"})
    head, _, rest = data.partition(b"\r\n\r\n")
    assert rest == body
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        sock.sendall(head + b"\r\n\r\n")  # the header block only
        sock.settimeout(5)
        interim = b""
        while b"\r\n\r\n" not in interim:
            chunk = sock.recv(4096)
            assert chunk, "closed before the interim answer"
            interim += chunk
        assert interim == b"HTTP/1.1 100 Continue\r\n\r\n"
        sock.sendall(body)
        response = read_response(sock)
    assert response.status == 200, response.body
    assert response.json()["step"] >= 3


def test_expect_100_continue_with_a_body_over_the_limit_is_refused_at_once(http_server):
    """The limit is checked on Content-Length before the 100: the client never sends the body."""
    port = http_server.port
    data = request_bytes("POST", "/v1/sim/step", b"", port=port,
                         headers={"Content-Type": "application/json", "Expect": "100-continue",
                                  "Content-Length": str(50 << 20)})
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        sock.sendall(data)
        response = read_response(sock)
    assert response.status == 413
    assert response.error_code() == "payload_too_large"


def test_an_idle_keep_alive_connection_is_closed_after_15_s(http_server):
    """A keep-alive connection is kept while it is used (a request 10 s after the last answer is
    served) and closed by the server once it has been idle for more than 15 s."""
    port = http_server.port
    with socket.create_connection(("127.0.0.1", port), timeout=30) as sock:
        sock.sendall(request_bytes("GET", "/v1/health", port=port))
        assert read_response(sock).status == 200
        time.sleep(10.0)  # idle, but under the limit
        sock.sendall(request_bytes("GET", "/v1/health", port=port))
        answered = read_response(sock)
        assert answered is not None and answered.status == 200
        idle_from = time.monotonic()
        sock.settimeout(30)
        assert sock.recv(1) == b""  # the server closed it
        idle = time.monotonic() - idle_from
    # 15 s of idle time; a loaded machine may close it late, never early.
    assert 14.5 < idle < 20, idle


def test_a_header_trickled_byte_by_byte_is_cut_off_30_s_after_its_first_byte(http_server):
    """The request timeout is a deadline from a request's first byte, not an idle timer that
    every byte re-arms: a client sending its header a byte every half second (a slowloris) is
    closed 30 s after it began, without an answer, while other clients are served meanwhile."""
    port = http_server.port
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        began = time.monotonic()
        sock.sendall(b"GET /v1/health HTTP/1.1\r\n")
        trickle = b"X-Slow: " + b"a" * 200  # never ends: no CRLF CRLF within a minute
        sock.settimeout(0.5)
        closed_after = None
        for byte in trickle:
            try:
                sock.sendall(bytes([byte]))
                if sock.recv(1) == b"":
                    closed_after = time.monotonic() - began
                    break
            except socket.timeout:
                pass  # still open: nothing to read
            except (ConnectionResetError, BrokenPipeError):
                closed_after = time.monotonic() - began
                break
            if 10 < time.monotonic() - began < 11:  # meanwhile another client is served at once
                served = time.monotonic()
                assert exchange_on(port, request_bytes("GET", "/v1/health", port=port)).status == 200
                assert time.monotonic() - served < 1.0
    assert closed_after is not None, "the server never cut the trickled header off"
    # 30 s from the first byte; a loaded machine may close it late, never early.
    assert 29.5 < closed_after < 36, closed_after


def test_pipelined_requests_are_answered_in_order(http_server):
    """Thousands of requests sent at once on one connection, before any answer is read: each is
    answered, in order, the shared state document whole every time, and the last one's
    Connection: close closes the connection after its answer."""
    port = http_server.port
    targets = ["/v1/health", "/v1/state", "/v1/no-such-route"] * 1000
    data = b"".join(request_bytes("GET", t, port=port) for t in targets[:-1])
    data += request_bytes("GET", targets[-1], port=port, headers={"Connection": "close"})
    with socket.create_connection(("127.0.0.1", port), timeout=30) as sock:
        # Sent beside the reading: the answers (megabytes) fill the socket before the requests
        # are all sent.
        sender = threading.Thread(target=sock.sendall, args=(data,))
        sender.start()
        answer = RawResponse(0, {}, b"")
        statuses = []
        for target in targets:
            answer = read_response(sock, timeout=30, data=answer.rest)
            assert answer is not None, f"closed after {len(statuses)} answers"
            statuses.append(answer.status)
            if target == "/v1/state":
                assert answer.json()["paused"] is True
        sender.join()
        assert statuses == [200, 200, 404] * 1000
        assert answer.headers.get("connection") == "close"
        assert answer.rest == b"" and sock.recv(1) == b""  # closed after the last answer
    assert wait_alive(port)


def test_http_1_0_closes_unless_asked_to_keep_the_connection(http_server):
    port = http_server.port
    request = b"GET /v1/health HTTP/1.0\r\nHost: 127.0.0.1:%d\r\n\r\n" % port
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        sock.sendall(request)
        answer = read_response(sock)
        assert answer.status_line == "HTTP/1.0 200 OK"
        assert "connection" not in answer.headers  # 1.0 closes by default
        assert answer.json()["status"] == "ok"
        assert answer.rest == b"" and sock.recv(1) == b""
    keep = request.replace(b"\r\n\r\n", b"\r\nConnection: keep-alive\r\n\r\n")
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        for _ in range(3):  # the same connection serves each
            sock.sendall(keep)
            answer = read_response(sock)
            assert answer.status_line == "HTTP/1.0 200 OK"
            assert answer.headers["connection"] == "keep-alive"
            assert answer.rest == b""


def test_a_large_answer_to_a_slow_reader_arrives_whole(http_server):
    """An answer far larger than the socket buffers (a 1 MB vendored script to a 4 KiB receive
    window, read in small pieces with pauses at first, so the rest of the write waits on the
    reader) arrives byte for byte as a fast reader gets it, and the connection then serves the
    next request."""
    port = http_server.port
    target = "/vendor/three.core.js"
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        sock.sendall(request_bytes("GET", target, port=port))
        expected = read_response(sock).body
    assert len(expected) > 500_000
    sock = socket.socket()
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    sock.settimeout(10)
    with sock:
        sock.connect(("127.0.0.1", port))
        sock.sendall(request_bytes("GET", target, port=port))
        data = b""
        while b"\r\n\r\n" not in data or len(data) < len(expected):
            chunk = sock.recv(8192)
            assert chunk, "closed mid-answer"
            data += chunk
            if len(data) < 64 * 1024:
                time.sleep(0.001)  # slow at first, while the server's write waits on the window
        answer = read_response(sock, data=data)
        assert answer.status_line == "HTTP/1.1 200 OK"
        assert answer.body == expected
        sock.sendall(request_bytes("GET", "/v1/health", port=port))
        assert read_response(sock, data=answer.rest).status == 200


@pytest.mark.parametrize("threads", ["1", "4"])
def test_http_threads_serve_concurrent_clients(binary, threads):
    """--http-threads N: even one I/O thread serves others while a request waits for a slow
    plan (handlers never block the I/O threads)."""
    process = Server(binary, rtf="max", extra=("--no-octomap", "--http-threads", threads))
    try:
        port = process.port
        slow = b'{"goal": {"joints": {"shoulder_base": 1.2}}, "planner": "RRT", ' \
               b'"params": {"range": 1e-05, "goal_bias": 0.0}, "timeout": 5, "wait": true}'
        answers = []
        waiter = threading.Thread(target=lambda: answers.append(
            send(port, "POST", "/v1/plan", slow, timeout=20)))
        waiter.start()
        assert wait_alive(port)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline:  # until the plan runs
            jobs = send(port, "GET", "/v1/jobs").json()["jobs"]
            if jobs and jobs[0]["status"] == "running":
                break
            time.sleep(0.02)
        else:
            pytest.fail("the plan did not start")
        statuses = []

        def client():
            for _ in range(10):
                statuses.append(send(port, "GET", "/v1/state").status)
        workers = [threading.Thread(target=client) for _ in range(8)]
        for w in workers:
            w.start()
        for w in workers:
            w.join()
        assert statuses == [200] * 80
        # All answered while the plan (5 s) still ran and its request waited.
        assert send(port, "GET", "/v1/jobs").json()["jobs"][0]["status"] == "running"
        assert not answers
        waiter.join(timeout=20)
        assert answers and answers[0].status == 200
        assert answers[0].json()["status"] == "failed"  # the slow plan ran out of time
    finally:
        assert process.stop() == 0
