"""Shared by the reproduction steps: the repository's paths, starting real porthos-server
processes on a free port, a small JSON-over-HTTP client, stepping a paused simulation until a job
ends, and the machine/commit description written at the top of the report."""

import http.client
import json
import os
import platform
import re
import select
import signal
import subprocess
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
BIN = REPO / "build" / "bin"
SERVER = BIN / "porthos-server"

# The thesis's joint order (trace rows, plan results).
ARM_JOINTS = ["shoulder_base", "shoulder_pitch", "shoulder_yaw", "elbow_pitch", "wrist_roll",
              "wrist_yaw", "wrist_pitch"]


class ApiError(Exception):
    def __init__(self, status, body):
        super().__init__(f"HTTP {status}: {body[:500]!r}")
        self.status = status
        self.body = body


class Server:
    """One porthos-server on --port 0; stderr to a temporary file (shown when it fails)."""

    def __init__(self, scene, extra=(), rtf="max", paused=True):
        args = [str(SERVER), "--port", "0", "--scene", scene, "--rtf", rtf, *extra]
        if paused:
            args.append("--paused")
        self.stderr = tempfile.NamedTemporaryFile(prefix="porthos-reproduce-", suffix=".log",
                                                  delete=False)
        self.process = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=self.stderr,
                                        text=True)
        ready, _, _ = select.select([self.process.stdout], [], [], 60)
        line = self.process.stdout.readline().strip() if ready else ""
        match = re.fullmatch(r"listening on http://127\.0\.0\.1:(\d+)", line)
        if not match:
            self.stop()
            raise RuntimeError(f"server did not start ({line!r}): {self.log()[-2000:]}")
        self.port = int(match.group(1))

    def log(self):
        self.stderr.flush()
        return Path(self.stderr.name).read_text(errors="replace")

    def stop(self):
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        try:
            os.unlink(self.stderr.name)
        except OSError:
            pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.stop()


class Client:
    """JSON over HTTP, one connection per request (the server closes idle keep-alive
    connections after 15 s; a reproduction run does not need the speed)."""

    def __init__(self, port, timeout=600):
        self.port = port
        self.timeout = timeout

    def request(self, method, path, body=None, raw=False):
        connection = http.client.HTTPConnection("127.0.0.1", self.port, timeout=self.timeout)
        try:
            data = None if body is None else json.dumps(body).encode()
            headers = {"Content-Type": "application/json"} if data is not None else {}
            connection.request(method, path, body=data, headers=headers)
            response = connection.getresponse()
            payload = response.read()
        finally:
            connection.close()
        if response.status >= 400:
            raise ApiError(response.status, payload.decode(errors="replace"))
        if raw:
            return payload
        return json.loads(payload) if payload else None

    def get(self, path, **kw):
        return self.request("GET", path, **kw)

    def post(self, path, body=None, **kw):
        return self.request("POST", path, body if body is not None else {}, **kw)

    def put(self, path, body, **kw):
        return self.request("PUT", path, body, **kw)

    def state(self):
        return self.get("/v1/state")

    def step(self, steps):
        return self.post("/v1/sim/step", {"steps": steps})

    def trace(self, job_id):
        """The whole trace of an execution job (all pages)."""
        first = self.get(f"/v1/jobs/{job_id}/trace?offset=0&limit=10000")
        trace = {"joints": first["joints"], "time": list(first["time"]),
                 "desired": list(first["desired"]), "actual": list(first["actual"])}
        while len(trace["time"]) < first["total"]:
            page = self.get(f"/v1/jobs/{job_id}/trace?offset={len(trace['time'])}&limit=10000")
            if not page["time"]:
                break
            for key in ("time", "desired", "actual"):
                trace[key].extend(page[key])
        return trace

    def run_job_stepped(self, job_id, chunk=1000, max_sim_time=600.0):
        """Steps the paused simulation (2 ms a step) until the job has finished; returns it.
        Stepping makes the run independent of the machine's speed and load."""
        stepped = 0
        while True:
            job = self.get(f"/v1/jobs/{job_id}")
            if job["status"] in ("succeeded", "failed", "canceled"):
                return job
            if stepped * 0.002 > max_sim_time:
                raise RuntimeError(f"job {job_id} still {job['status']} after {max_sim_time} s")
            self.step(chunk)
            stepped += chunk

    def wait_job(self, job_id, timeout=600):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            job = self.get(f"/v1/jobs/{job_id}")
            if job["status"] in ("succeeded", "failed", "canceled"):
                return job
            time.sleep(0.05)
        raise RuntimeError(f"job {job_id} did not finish in {timeout} s")


def run(cmd, timeout=None, cwd=None, log=None):
    """Runs a command, its output going to `log` as it comes (kept when it fails or overruns);
    returns (output text, wall seconds). Raises on failure or timeout, with the output's end."""
    began = time.monotonic()
    temporary = log is None
    if temporary:
        handle, log = tempfile.mkstemp(prefix="porthos-reproduce-", suffix=".txt")
        os.close(handle)
    log = Path(log)
    with open(log, "w") as out:
        process = subprocess.Popen([str(c) for c in cmd], stdout=out, stderr=subprocess.STDOUT,
                                   text=True, cwd=cwd)
        try:
            code = process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
            raise RuntimeError(f"{Path(str(cmd[0])).name} overran its {timeout} s limit and was "
                               f"stopped; its output so far is in {log}: "
                               f"{log.read_text()[-600:]!r}") from None
    text = log.read_text()
    if code != 0:
        raise RuntimeError(f"{' '.join(map(str, cmd))} failed ({code}):\n{text[-3000:]}")
    if temporary:
        log.unlink()
    return text, time.monotonic() - began


def machine():
    """What the report states about where and from what it ran."""
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    memory = ""
    try:
        kb = int(re.search(r"MemTotal:\s+(\d+)", Path("/proc/meminfo").read_text()).group(1))
        memory = f"{kb / 1024 / 1024:.1f} GiB"
    except (OSError, AttributeError):
        pass

    def git(*args):
        try:
            return subprocess.run(["git", *args], cwd=REPO, stdout=subprocess.PIPE,
                                  stderr=subprocess.DEVNULL, text=True).stdout.rstrip("\n")
        except OSError:
            return ""

    dirty = [line for line in git("status", "--porcelain").splitlines() if line]
    server_built = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(SERVER.stat().st_mtime))
    os_name = platform.platform()
    try:
        pretty = re.search(r'PRETTY_NAME="([^"]+)"', Path("/etc/os-release").read_text())
        os_name = pretty.group(1) if pretty else os_name
    except OSError:
        pass
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "memory": memory,
        "os": os_name,
        "kernel": platform.release(),
        "commit": git("rev-parse", "HEAD"),
        "commit_subject": git("log", "-1", "--format=%s")[:100],
        "dirty": dirty,
        "server_built": server_built,
        "load_before": os.getloadavg(),
    }
