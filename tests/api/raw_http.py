"""Raw HTTP over a socket, for requests no HTTP library would send (bad bytes, smuggling,
folded headers) and for reading exactly what the server answers."""

import json
import socket
import time


class RawResponse:
    def __init__(self, status, headers, body, status_line="", rest=b""):
        self.status = status
        self.headers = headers
        self.body = body
        self.status_line = status_line  # "HTTP/1.1 200 OK"
        self.rest = rest  # bytes read past this answer (the next pipelined one's)

    def json(self):
        return json.loads(self.body)

    def error_code(self):
        return self.json()["error"]["code"]


def read_response(sock, timeout=10.0, data=b""):
    """Reads one response (Content-Length framed, as this server always sends); None when the
    server closed the connection without answering. `data`: its first bytes, already read; a
    body cut short by a close comes back short."""
    sock.settimeout(timeout)
    while b"\r\n\r\n" not in data:
        chunk = sock.recv(65536)
        if not chunk:
            return None
        data += chunk
    head, rest = data.split(b"\r\n\r\n", 1)
    lines = head.decode("latin-1").split("\r\n")
    status = int(lines[0].split()[1])
    headers = {}
    for line in lines[1:]:
        name, value = line.split(":", 1)
        headers[name.strip().lower()] = value.strip()
    length = int(headers.get("content-length", "0"))
    while len(rest) < length:
        chunk = sock.recv(65536)
        if not chunk:
            break
        rest += chunk
    return RawResponse(status, headers, rest[:length], lines[0], rest[length:])


def exchange(port, data, timeout=10.0):
    """Sends raw bytes on a new connection and reads one response."""
    with socket.create_connection(("127.0.0.1", port), timeout=timeout) as sock:
        sock.sendall(data)
        return read_response(sock, timeout)


def request_bytes(method, target, body=b"", headers=None, host=None, port=None):
    """A well-formed request, as bytes; `target` may hold any bytes."""
    if isinstance(target, str):
        target = target.encode("latin-1")
    if isinstance(body, str):
        body = body.encode()
    lines = [method.encode() + b" " + target + b" HTTP/1.1"]
    all_headers = {"Host": host or f"127.0.0.1:{port}"}
    if body:
        all_headers["Content-Type"] = "application/json"
        all_headers["Content-Length"] = str(len(body))
    all_headers.update(headers or {})
    for name, value in all_headers.items():
        if value is None:
            continue
        lines.append(f"{name}: {value}".encode("latin-1"))
    return b"\r\n".join(lines) + b"\r\n\r\n" + body


def send(port, method, target, body=b"", headers=None, host=None, timeout=10.0):
    return exchange(port, request_bytes(method, target, body, headers, host, port), timeout)


def valid_utf8_json(response):
    """The error body is JSON text (valid UTF-8) with the error shape."""
    text = response.body.decode("utf-8")  # raises on bad bytes
    error = json.loads(text)["error"]
    assert set(error) == {"code", "message"}, error
    return error


def wait_alive(port, timeout=5.0):
    """True when the server answers /v1/health within `timeout`."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        try:
            response = send(port, "GET", "/v1/health", timeout=2.0)
            if response is not None and response.status == 200:
                return True
        except OSError:
            pass
        time.sleep(0.05)
    return False
