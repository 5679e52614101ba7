"""Test support: start the real porthos-server on a free port and talk to it over real sockets,
validating every response against api/openapi.yaml (status documented, body matches its schema)."""

import http.client
import json
import math
import os
import re
import select
import signal
import subprocess
import tempfile
import threading
import time
from pathlib import Path

import jsonschema
import websocket
import yaml

REPO = Path(__file__).resolve().parents[2]
# How much slower than a release build on an idle machine this run may be (scripts/sanitize.sh
# sets it): waits scale by it, never the bounds a test asserts.
SLOWDOWN = max(1.0, float(os.environ.get("PORTHOS_TEST_SLOWDOWN", "1")))
# The rate of scenes that would run as fast as they can: at rtf max a task's checks (their wall
# time) pass in the simulation too, about 50 times over; under a sanitizer, whose checks take tens
# of seconds, that is hours of simulated time, during which a parked base creeps. Real time then.
FAST_RTF = "max" if SLOWDOWN <= 1 else "1"
# A task's timeout (s of simulated time): the default 60 s, or the largest allowed (600) when a
# sanitizer slows the checks a task makes after its drive (about 14 s under ASan).
TASK_TIMEOUT = 60.0 if SLOWDOWN <= 1 else 600.0
SPEC_PATH = REPO / "api" / "openapi.yaml"


# Errors of the HTTP layer itself, which any route may answer.
PROTOCOL_ERRORS = {"malformed_http", "payload_too_large", "headers_too_large", "missing_host",
                   "bad_host", "unauthorized", "forbidden_origin", "unsupported_media_type",
                   "too_many_connections", "overloaded"}


def with_nullable_as_null_type(schema):
    """OpenAPI 3.0's `nullable: true` as JSON Schema's type list (Draft 4 does not know it)."""
    if isinstance(schema, dict):
        schema = {key: with_nullable_as_null_type(value) for key, value in schema.items()}
        if schema.pop("nullable", False) and isinstance(schema.get("type"), str):
            schema["type"] = [schema["type"], "null"]
        return schema
    if isinstance(schema, list):
        return [with_nullable_as_null_type(item) for item in schema]
    return schema


def without_required(schema):
    """The schema with every `required` list dropped: what an answer cut down with ?fields=
    (a job's chosen fields) is checked against: each field it has must still match."""
    if isinstance(schema, dict):
        return {key: without_required(value) for key, value in schema.items() if key != "required"}
    if isinstance(schema, list):
        return [without_required(item) for item in schema]
    return schema


class Spec:
    def __init__(self, path=SPEC_PATH):
        self.document = with_nullable_as_null_type(yaml.safe_load(path.read_text()))
        self.resolver = jsonschema.RefResolver.from_schema(self.document)
        self.partial_resolver = jsonschema.RefResolver.from_schema(without_required(self.document))
        self.templates = []
        for template in self.document["paths"]:
            pattern = "^" + re.sub(r"\{[^/]+\}", "[^/]+", template) + "$"
            self.templates.append((re.compile(pattern), template))

    def operation(self, method, path):
        for pattern, template in self.templates:
            if pattern.match(path):
                return template, self.document["paths"][template].get(method.lower())
        return None, None

    def schema(self, name):
        return {"$ref": f"#/components/schemas/{name}"}

    def validate(self, instance, schema, partial=False):
        resolver = self.partial_resolver if partial else self.resolver
        jsonschema.Draft4Validator(schema, resolver=resolver).validate(instance)

    def check_request(self, method, path, body):
        """Raises AssertionError when an accepted JSON request body is not what the spec
        documents for the operation."""
        template, operation = self.operation(method, path)
        assert operation is not None, f"{method} {path}: not in the spec"
        request_body = operation.get("requestBody")
        assert request_body is not None, f"{method} {template}: the spec documents no body"
        if "$ref" in request_body:
            request_body = self.resolver.resolve(request_body["$ref"])[1]
        schema = request_body["content"]["application/json"]["schema"]
        try:
            self.validate(body, schema)
        except jsonschema.ValidationError as error:
            raise AssertionError(f"{method} {template}: the request body does not match the "
                                 f"spec: {error.message}") from error

    def check_response(self, method, path, status, content_type, body, partial=False):
        """Raises AssertionError when the response is not what the spec documents (`partial`:
        an answer cut down with ?fields=, whose fields must match but need not all be there)."""
        template, operation = self.operation(method, path)
        if status >= 400:
            # Every error, documented route or not, has the error shape.
            assert content_type.startswith("application/json"), (status, content_type)
            error = json.loads(body)
            self.validate(error, self.schema("Error"))
            if error["error"]["code"] in PROTOCOL_ERRORS:
                return  # documented once for every route (info.description)
        if template is None or operation is None:
            assert status in (404, 405), f"{method} {path} -> {status}: not in the spec"
            return
        responses = operation["responses"]
        assert str(status) in responses, f"{method} {template}: status {status} is not documented"
        response = responses[str(status)]
        if "$ref" in response:
            response = self.resolver.resolve(response["$ref"])[1]
        content = response.get("content", {})
        if not content:
            return
        media = next((m for m in content if content_type.startswith(m)), None)
        assert media is not None, f"{method} {template}: {content_type} is not documented ({list(content)})"
        if media == "application/json":
            schema = content[media]["schema"]
            if partial:
                schema = self.partial_resolver.resolve(schema["$ref"])[1] if "$ref" in schema else schema
            self.validate(json.loads(body), schema, partial)


class Response:
    def __init__(self, status, headers, body):
        self.status = status
        self.headers = headers
        self.body = body

    @property
    def content_type(self):
        return self.headers.get("content-type", "")

    def json(self):
        return json.loads(self.body)


# The server closes a keep-alive connection after 15 s without a request; a client that was quiet
# longer opens a new one first (as browsers and requests' pools do) rather than send into a
# connection the server is closing. This is not a retry: no request is ever sent twice.
IDLE_RECONNECT = 10.0


class Client:
    """One keep-alive connection; every exchange is checked against the spec. Requests are never
    retried: a dropped connection fails the test that saw it."""

    def __init__(self, port, spec, timeout=60 * SLOWDOWN, token=None):
        self.port = port
        self.spec = spec
        self.timeout = timeout
        self.token = token
        self.connection = self._connect()
        self.last_used = time.monotonic()

    def _connect(self):
        return http.client.HTTPConnection("127.0.0.1", self.port, timeout=self.timeout)

    def close(self):
        self.connection.close()

    def request(self, method, path, body=None, raw=None, headers=None, check=True):
        data = raw if raw is not None else (None if body is None else json.dumps(body))
        if isinstance(data, str):
            data = data.encode()
        all_headers = {"Content-Type": "application/json"} if data is not None else {}
        if self.token:
            all_headers["Authorization"] = f"Bearer {self.token}"
        all_headers.update(headers or {})
        if time.monotonic() - self.last_used > IDLE_RECONNECT:
            self.connection.close()
            self.connection = self._connect()
        self.connection.request(method, path, body=data, headers=all_headers)
        reply = self.connection.getresponse()
        payload = reply.read()
        self.last_used = time.monotonic()
        response = Response(reply.status, {k.lower(): v for k, v in reply.getheaders()}, payload)
        if reply.getheader("connection", "").lower() == "close":
            self.connection.close()
            self.connection = self._connect()
        if check and response.status < 300:
            # A body the server accepted must be one the spec describes (raw JSON bodies too).
            sent = body
            if sent is None and raw is not None and \
                    all_headers.get("Content-Type", "").startswith("application/json"):
                try:
                    sent = json.loads(raw)
                except (ValueError, RecursionError):
                    sent = None
            if sent is not None:
                self.spec.check_request(method, path.split("?")[0], sent)
        if check:
            target, _, query = path.partition("?")
            self.spec.check_response(method, target, response.status, response.content_type,
                                     payload, partial="fields=" in query)
        return response

    def get(self, path, **kw):
        return self.request("GET", path, **kw)

    def post(self, path, body=None, **kw):
        return self.request("POST", path, body=body, **kw)

    def put(self, path, body=None, **kw):
        return self.request("PUT", path, body=body, **kw)

    def delete(self, path, **kw):
        return self.request("DELETE", path, **kw)

    # Conveniences used by many tests.
    def state(self):
        response = self.get("/v1/state")
        assert response.status == 200
        return response.json()

    def pause(self):
        assert self.post("/v1/sim/pause").status == 200

    def step(self, steps):
        response = self.post("/v1/sim/step", {"steps": steps})
        assert response.status == 200, response.body
        return response.json()

    def reset(self):
        assert self.post("/v1/sim/reset").status == 200


class Server:
    """A porthos-server process on a free port. Its stderr goes to a file (a pipe nobody reads
    could block a chatty server); stderr_text() reads it at any time. Its stdout's first line is
    the ready line; a thread keeps reading the rest (stdout_lines) so it can never fill the pipe."""

    all_started = []

    def __init__(self, binary, scene="empty", rtf="1", extra=(), env=None, preexec_fn=None):
        self.binary = binary
        self.args = [binary, "--port", "0", "--scene", scene, "--rtf", rtf,
                     "--scene-dir", str(REPO / "tests" / "scenes"), *extra]
        self.stderr_file = tempfile.NamedTemporaryFile(prefix="porthos-server-", suffix=".log",
                                                       delete=False)
        self.process = subprocess.Popen(self.args, stdout=subprocess.PIPE, stderr=self.stderr_file,
                                        text=True, errors="replace", env=env,
                                        preexec_fn=preexec_fn)
        Server.all_started.append(self)
        self.first_line = self._read_line(timeout=30 * SLOWDOWN)
        match = re.fullmatch(r"listening on http://127\.0\.0\.1:(\d+)", self.first_line)
        if not match:
            self.stop()
            raise RuntimeError(f"unexpected first line {self.first_line!r}: {self.stderr_text()}")
        self.port = int(match.group(1))
        self.stdout_lines = []
        threading.Thread(target=self._drain_stdout, daemon=True).start()

    def _drain_stdout(self):
        for line in self.process.stdout:
            self.stdout_lines.append(line.rstrip("\n"))

    def _read_line(self, timeout):
        ready, _, _ = select.select([self.process.stdout], [], [], timeout)
        if not ready:
            return ""
        return self.process.stdout.readline().rstrip("\n")

    def client(self, spec, token=None):
        return Client(self.port, spec, token=token)

    def stderr_text(self):
        self.stderr_file.flush()
        return Path(self.stderr_file.name).read_text(errors="replace")

    def alive(self):
        return self.process.poll() is None

    def stop(self, sig=signal.SIGTERM, timeout=15):
        if self.process.poll() is None:
            self.process.send_signal(sig)
            try:
                self.process.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
                raise AssertionError("server did not shut down within %s s" % timeout)
        return self.process.returncode


def wait_until(predicate, timeout=10.0, interval=0.02):
    deadline = time.monotonic() + timeout * SLOWDOWN
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(interval)
    return predicate()


def scene_object(client, name):
    """Object `name` of GET /v1/scene (its simulated pose for a free body)."""
    return next(o for o in client.get("/v1/scene").json()["objects"] if o["name"] == name)


def tilt(quaternion):
    """Angle (rad) of a body's z axis from the world's, for a quaternion [x, y, z, w]."""
    x, y, _, _ = quaternion
    return math.acos(max(-1.0, min(1.0, 1.0 - 2.0 * (x * x + y * y))))


def wait_job(client, job_id, timeout=60):
    """Polls a job until it has finished; returns it (fails the test when it does not)."""
    def done():
        job = client.get(f"/v1/jobs/{job_id}").json()
        return job if job["status"] in ("succeeded", "failed", "canceled") else None
    job = wait_until(done, timeout=timeout, interval=0.05)
    assert job, f"job {job_id} did not finish"
    return job


def foxglove_first_message(port, topic):
    """Connects to GET /v1/foxglove, subscribes to `topic` and returns its first message's JSON
    payload (a Message Data frame: opcode, subscription id, time, then the payload)."""
    ws = websocket.create_connection(f"ws://127.0.0.1:{port}/v1/foxglove",
                                     subprotocols=["foxglove.websocket.v1"], timeout=10 * SLOWDOWN)
    try:
        ws.recv()  # serverInfo
        channels = json.loads(ws.recv())["channels"]
        channel = next(c["id"] for c in channels if c["topic"] == topic)
        ws.send(json.dumps({"op": "subscribe", "subscriptions": [{"id": 3, "channelId": channel}]}))
        frame = ws.recv()
        while isinstance(frame, str):
            frame = ws.recv()
        return json.loads(frame[13:])
    finally:
        ws.close()


def server_binary(config):
    path = config.getoption("--server") or os.environ.get("PORTHOS_SERVER") or str(
        REPO / "build" / "bin" / "porthos-server")
    if not Path(path).exists():
        raise RuntimeError(f"server binary {path} not found; build first or pass --server")
    return path
