"""Safe to expose (issue 11): authentication, no cross-site or DNS-rebinding control of the
robot, strict HTTP framing; each finding of the review as a test against the real server."""

import re
import socket
import time
from pathlib import Path

import pytest

from porthos_testing import REPO, Server
from raw_http import exchange, read_response, request_bytes, send, wait_alive

TOKEN = "correct-horse-battery-staple"


@pytest.fixture(scope="module")
def open_server(binary):
    process = Server(binary, rtf="max")
    yield process
    assert process.stop() == 0


@pytest.fixture(scope="module")
def locked_server(binary):
    process = Server(binary, rtf="max", extra=("--token", TOKEN, "--allow-origin",
                                               "https://dashboard.lab", "--allow-host",
                                               "robot.lab"))
    yield process
    assert process.stop() == 0


def base_moving(port, headers=None):
    state = send(port, "GET", "/v1/state", headers=headers).json()
    return state["base"]["command"]["active"]


# ---- authentication


def test_with_a_token_every_route_but_health_needs_it(locked_server):
    port = locked_server.port
    assert send(port, "GET", "/v1/health").status == 200
    refused = send(port, "GET", "/v1/state")
    assert refused.status == 401
    assert refused.error_code() == "unauthorized"
    assert refused.headers["www-authenticate"].startswith("Bearer")
    assert send(port, "GET", "/v1/state",
                headers={"Authorization": "Bearer wrong"}).status == 401
    assert send(port, "GET", "/v1/state",
                headers={"Authorization": f"Bearer {TOKEN}x"}).status == 401
    assert send(port, "GET", "/v1/state",
                headers={"Authorization": f"Bearer {TOKEN}"}).status == 200
    assert send(port, "GET", "/openapi.yaml").status == 401
    # A query token is for WebSocket upgrades only, not for plain requests.
    assert send(port, "GET", f"/v1/state?token={TOKEN}").status in (400, 401)


def test_the_token_can_come_from_the_environment(binary, spec):
    import os
    env = dict(os.environ, PORTHOS_TOKEN=TOKEN)
    process = Server(binary, rtf="max", env=env)
    assert send(process.port, "GET", "/v1/state").status == 401
    assert process.client(spec, token=TOKEN).get("/v1/state").status == 200
    assert process.stop() == 0


def test_a_network_address_without_a_token_refuses_to_start(binary):
    import subprocess
    result = subprocess.run([binary, "--port", "0", "--host", "0.0.0.0"], capture_output=True,
                            text=True, timeout=30)
    assert result.returncode == 2
    assert "needs a token" in result.stderr
    assert "listening" not in result.stdout


# ---- cross-site requests


def test_a_cross_site_simple_request_cannot_drive_the_base(open_server):
    port = open_server.port
    body = '{"v": 0.3, "omega": 0, "duration": 5}'
    # text/plain is what a page may send without a preflight: refused for its type...
    response = send(port, "POST", "/v1/base/velocity", body,
                    headers={"Content-Type": "text/plain", "Origin": "http://evil.example"})
    assert response.status in (403, 415)
    response = send(port, "POST", "/v1/base/velocity", body,
                    headers={"Content-Type": "text/plain"})
    assert response.status == 415
    assert response.error_code() == "unsupported_media_type"
    # ...and a foreign Origin is refused whatever the type.
    response = send(port, "POST", "/v1/base/velocity", body,
                    headers={"Origin": "http://evil.example"})
    assert response.status == 403
    assert response.error_code() == "forbidden_origin"
    response = send(port, "POST", "/v1/base/velocity", body,
                    headers={"Sec-Fetch-Site": "cross-site"})
    assert response.status == 403
    assert not base_moving(port)


def test_an_html_form_cannot_start_a_plan_or_an_execution(open_server):
    port = open_server.port
    # enctype=text/plain sends "name=value": the stray '=' once hid in an ignored object.
    form = '{"goal": {"joints": {"elbow_pitch": 0.3}}, "base": {"a": "=x"}}'
    for path in ("/v1/plan", "/v1/execute"):
        response = send(port, "POST", path, form,
                        headers={"Content-Type": "text/plain", "Origin": "null"})
        assert response.status in (403, 415), response.body
    jobs = send(port, "GET", "/v1/jobs").json()["jobs"]
    assert jobs == []


def test_the_servers_own_pages_and_allowed_origins_pass(open_server, locked_server):
    port = open_server.port
    own = send(port, "GET", "/v1/state", headers={"Origin": f"http://127.0.0.1:{port}"})
    assert own.status == 200
    assert "access-control-allow-origin" not in own.headers
    allowed = send(locked_server.port, "GET", "/v1/state",
                   headers={"Origin": "https://dashboard.lab",
                            "Authorization": f"Bearer {TOKEN}"})
    assert allowed.status == 200
    # A link followed from another site may read (a top-level navigation), never write.
    nav = send(port, "GET", "/v1/health", headers={"Sec-Fetch-Site": "cross-site",
                                                    "Sec-Fetch-Mode": "navigate"})
    assert nav.status == 200


def test_options_lists_the_methods_and_grants_nothing(open_server):
    response = send(open_server.port, "OPTIONS", "/v1/base/velocity",
                    headers={"Origin": f"http://127.0.0.1:{open_server.port}",
                             "Access-Control-Request-Method": "POST"})
    assert response.status == 204
    assert "POST" in response.headers["allow"]
    assert not any(h.startswith("access-control-") for h in response.headers)
    foreign = send(open_server.port, "OPTIONS", "/v1/base/velocity",
                   headers={"Origin": "http://evil.example"})
    assert foreign.status == 403


# ---- DNS rebinding


@pytest.mark.parametrize("host,code", [
    ("attacker.example:PORT", "bad_host"),
    ("127.0.0.1:1", "bad_host"),
    (None, "missing_host"),
])
def test_only_known_hosts_are_answered(open_server, host, code):
    port = open_server.port
    headers = {"Host": None} if host is None else {}
    data = request_bytes("GET", "/v1/state", host=(host or "x").replace("PORT", str(port)),
                         headers=headers, port=port)
    if host is None:
        data = data.replace(b"Host: x\r\n", b"")
    response = exchange(port, data)
    assert response.status == 400
    assert response.error_code() == code


def test_a_doubled_host_is_refused_and_allowed_hosts_pass(open_server, locked_server):
    port = open_server.port
    data = request_bytes("GET", "/v1/state", port=port).replace(
        b"\r\n\r\n", f"\r\nHost: 127.0.0.1:{port}\r\n\r\n".encode())
    response = exchange(port, data)
    assert response.status == 400
    assert response.error_code() == "bad_host"
    for host in (f"localhost:{port}", f"[::1]:{port}", f"LOCALHOST:{port}"):
        assert send(port, "GET", "/v1/state", host=host).status == 200, host
    ok = send(locked_server.port, "GET", "/v1/state", host=f"robot.lab:{locked_server.port}",
              headers={"Authorization": f"Bearer {TOKEN}"})
    assert ok.status == 200


# ---- HTTP framing


@pytest.mark.parametrize("encoding", ["gzip", "chunked, identity", "xchunked", "identity"])
def test_a_smuggled_request_never_runs(open_server, encoding):
    port = open_server.port
    smuggled = request_bytes("POST", "/v1/sim/pause", port=port)
    data = (f"POST /v1/base/velocity HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
            f"Content-Type: application/json\r\nTransfer-Encoding: {encoding}\r\n\r\n").encode()
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        sock.sendall(data + smuggled)
        first = read_response(sock)
        assert first.status == 400
        assert first.error_code() == "malformed_http"
        assert first.headers.get("connection", "").lower() == "close"
        assert read_response(sock, timeout=3) is None  # nothing else is answered
    assert send(port, "GET", "/v1/state").json()["paused"] is False


@pytest.mark.parametrize("extra", [
    "Content-Length: 2\r\nContent-Length: 2\r\n",
    "Content-Length: 2, 2\r\n",
    "Content-Length: 2\r\nTransfer-Encoding: chunked\r\n",
    "X-Folded: a\r\n b\r\n",
])
def test_ambiguous_lengths_and_folded_headers_are_refused(open_server, extra):
    port = open_server.port
    data = (f"POST /v1/sim/pause HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
            f"Content-Type: application/json\r\n{extra}\r\n{{}}").encode()
    response = exchange(port, data)
    assert response.status == 400
    assert response.error_code() == "malformed_http"
    assert wait_alive(port)


def test_chunked_bodies_still_work(open_server):
    port = open_server.port
    body = b'{"steps": 1}'
    data = (f"POST /v1/sim/reset HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\n"
            f"Content-Type: application/json\r\nTransfer-Encoding: chunked\r\n\r\n").encode() + \
        f"{len(b'{}'):x}\r\n".encode() + b"{}\r\n0\r\n\r\n"
    response = exchange(port, data)
    assert response.status == 200, response.body


# ---- files and paths


def test_no_route_reads_or_writes_a_client_supplied_path():
    """The routes never open files: what they serve is built in memory (the spec is embedded)."""
    file_apis = re.compile(r"std::ifstream|std::ofstream|fopen\(|std::filesystem::|open\(|"
                           r"LoadFile\(|mj_loadXML|writeBinary\(|\.write\(")
    for source in sorted((REPO / "server" / "routes").glob("*.cpp")):
        text = source.read_text()
        for line in text.splitlines():
            if file_apis.search(line) and "ostringstream" not in line and "->tree->write" not in line:
                pytest.fail(f"{source.name}: {line.strip()}")


def test_scene_files_on_the_command_line_come_from_configured_directories(binary, tmp_path):
    import subprocess
    outside = tmp_path / "scene.xml"
    outside.write_text((REPO / "mjcf" / "scenes" / "empty.xml").read_text())
    result = subprocess.run([binary, "--port", "0", "--scene", str(outside)],
                            capture_output=True, text=True, timeout=30)
    assert result.returncode == 2
    assert "outside --mjcf-dir" in result.stderr
    sneaky = subprocess.run([binary, "--port", "0", "--scene",
                             str(REPO / "mjcf" / ".." / ".." / outside.name)],
                            capture_output=True, text=True, timeout=30)
    assert sneaky.returncode == 2
