"""Sweeps (docs/SWEEPS.md): scripts/sweep runs sweeps/example.yaml (2 scenes x 3 planners x 4
seeds, every plan executed) on this machine with two server processes, resumes what is missing,
reports what it could not run; and submits it to a one-node Slurm cluster brought up here from
Debian's packages (tools/slurm/local_cluster.sh), where one array task is requeued while it runs
and another dies, and the merged results must still hold every run exactly once.

The Slurm test is skipped, with the reason, where slurmd cannot run (not root, packages
missing); a cluster that is installed but does not come up fails it."""

import json
import os
import shutil
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SWEEP = REPO / "scripts" / "sweep"
EXAMPLE = REPO / "sweeps" / "example.yaml"
CLUSTER = REPO / "tools" / "slurm" / "local_cluster.sh"
SLOWDOWN = max(1.0, float(os.environ.get("PORTHOS_TEST_SLOWDOWN", "1")))

EXAMPLE_EXPERIMENTS = {"example.table_can.around_can", "example.empty.around_can"}
EXAMPLE_PLANNERS = {"geometric_RRTConnect", "geometric_RRT", "geometric_KPIECE1"}


def sweep(args, server, env=None, timeout=300):
    environment = dict(os.environ, PORTHOS_SERVER=server)
    environment.pop("PORTHOS_SWEEP_FAULT", None)
    environment.update(env or {})
    return subprocess.run([sys.executable, str(SWEEP), *map(str, args)], capture_output=True,
                          text=True, timeout=timeout * SLOWDOWN, env=environment)


def expected_ids(out):
    return {r["id"] for r in json.loads((out / "manifest.json").read_text())["runs"]}


def records(out, kind=None):
    found = []
    for path in sorted((out / "runs").glob("*.jsonl")):
        for line in path.read_text().splitlines():
            record = json.loads(line)
            if kind is None or record["type"] == kind:
                found.append(record)
    return found


def check_example_results(out):
    """Everything the issue asks of the results: summary counts and cells, the per-task files,
    the merged database with one row per expected run."""
    ids = expected_ids(out)
    assert len(ids) == 24
    summary = json.loads((out / "summary.json").read_text())
    assert (summary["expected"], summary["present"], summary["missing"]) == (24, 24, 0), \
        summary["missing_runs"]
    assert summary["complete"] and summary["duplicates"] == 0 and summary["torn_lines"] == 0
    assert summary["refused"] == 0, [c.get("refusals") for c in summary["cells"]]
    assert len(summary["cells"]) == 6
    for cell in summary["cells"]:
        assert (cell["expected"], cell["present"]) == (4, 4), cell["key"]
        assert 0.0 <= cell["success_rate"] <= 1.0
        # The example's query is easy: most seeds solve it.
        assert cell["solved"] >= 2, cell
        time_stats = cell["planning_time"]
        assert 0 < time_stats["median"] <= time_stats["p90"] <= time_stats["max"]
        assert cell["path_length"]["median"] > 0
        execution = cell["execution"]
        assert execution["executed"] == cell["solved"] and execution["error_unit"] == "rad"
        assert execution["error"]["n"] == execution["executed"]
        assert 0 <= execution["error"]["median"] < 0.05, cell
    timing = summary["timing"]
    assert timing["server_starts"] >= 2 and timing["server_start_seconds"]["median"] > 0

    # Per-task files: JSON lines, a status and OMPL logs for each task that ran runs.
    run_records = [r for r in records(out, "run") if r["outcome"] in ("solved", "unsolved")]
    tasks = {r["task"] for r in run_records}
    assert tasks
    for task in tasks:
        assert (out / "runs" / f"{task}.status.json").exists()
        logs = list((out / "runs").glob(f"{task}.*.ompl.log"))
        assert logs, task
        for path in logs:
            head = path.read_text().splitlines()[:2]
            assert head[0].startswith("Porthos version ") and head[1].startswith("Experiment ")

    # The merged database: OMPL's schema, every expected run exactly once.
    assert summary["database"]["runs"] == 24
    if shutil.which("ompl_benchmark_statistics"):
        assert summary["database"]["writer"] == "ompl_benchmark_statistics", summary["database"]
    with sqlite3.connect(out / "results.db") as db:
        run_ids = [row[0] for row in db.execute("SELECT run_id FROM runs")]
        assert sorted(run_ids) == sorted(ids)
        assert {r[0] for r in db.execute("SELECT name FROM experiments")} == EXAMPLE_EXPERIMENTS
        assert {r[0] for r in db.execute("SELECT name FROM plannerConfigs")} == EXAMPLE_PLANNERS
        assert db.execute("SELECT count(*) FROM enums WHERE name = 'status'").fetchone()[0] == 9
        solved = db.execute("SELECT count(*) FROM runs WHERE solved = 1").fetchone()[0]
        assert solved == sum(c["solved"] for c in summary["cells"])
        views = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'view'")}
        assert views == {"bestPlannerConfigs", "bestPlannerConfigsPerExperiment"}
    return summary


def max_concurrent_servers(out):
    events = []
    for record in records(out, "server"):
        if record["event"] == "start":
            events.append((record["t"] - record["seconds"], 1))
        elif record["event"] == "stop":
            events.append((record["t"], -1))
    running = peak = 0
    for _, step in sorted(events):
        running += step
        peak = max(peak, running)
    return peak


def test_local_example_runs_resumes_and_merges(tmp_path, server_binary):
    out = tmp_path / "example"
    done = sweep(["run", EXAMPLE, "--local", 2, "--out", out], server_binary)
    assert done.returncode == 0, done.stderr
    check_example_results(out)
    assert max_concurrent_servers(out) == 2
    starts = [r for r in records(out, "server") if r["event"] == "start"]
    stops = [r for r in records(out, "server") if r["event"] == "stop"]
    assert len(starts) == len(stops) and all(r["returncode"] == 0 for r in stops), stops

    # A task's results lost (as if it had been killed): only its runs run again, with the
    # same seeded results (the start state is re-established bit for bit).
    lost = sorted((out / "runs").glob("l01-*.jsonl"))[0]
    before = {r["id"]: r for r in records(out, "run") if r["task"] == lost.stem}
    assert before
    for path in (out / "runs").glob(f"{lost.stem}.*"):
        path.unlink()
    done = sweep(["run", EXAMPLE, "--local", 2, "--out", out], server_binary)
    assert done.returncode == 0, done.stderr
    assert f"{len(before)} to run" in done.stderr, done.stderr
    check_example_results(out)
    again = {r["id"]: r for r in records(out, "run") if r["task"].startswith("l02-")}
    assert set(again) == set(before)
    for run_id, record in before.items():
        assert again[run_id]["outcome"] == record["outcome"], run_id
        assert again[run_id]["states_sampled"] == record["states_sampled"], run_id

    # Nothing missing: nothing runs, nothing changes.
    done = sweep(["run", EXAMPLE, "--local", 2, "--out", out], server_binary)
    assert done.returncode == 0 and " 0 to run" in done.stderr, done.stderr
    assert not list((out / "runs").glob("l03-*.jsonl"))
    check_example_results(out)
    status = sweep(["status", out], server_binary)
    assert status.returncode == 0 and "24/24 runs present" in status.stdout, status.stdout


def test_local_failures_are_reported_then_retried(tmp_path, server_binary):
    sweep_file = tmp_path / "small.json"
    sweep_file.write_text(json.dumps({
        "name": "small", "scenes": ["empty"],
        "problems": [{"name": "reach", "goal": {"joints": {"elbow_pitch": 0.6,
                                                           "shoulder_pitch": 0.5}}}],
        "planners": ["RRTConnect", "NoSuchPlanner"], "seeds": {"count": 4}, "timeout": 2}))
    out = tmp_path / "small"

    # No server can start: every run is missing, with the reason, and the exit status says so.
    done = sweep(["run", sweep_file, "--local", 1, "--out", out], server_binary,
                 env={"PORTHOS_SERVER": "/bin/false"})
    assert done.returncode == 1, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert (summary["expected"], summary["present"], summary["missing"]) == (8, 0, 8)
    assert not summary["complete"]
    assert {m["id"] for m in summary["missing_runs"]} == expected_ids(out)
    assert all(m["last_error"] for m in summary["missing_runs"]), summary["missing_runs"]
    assert summary["database"]["runs"] == 0
    assert "missing: " in done.stdout

    # The same directory with a working server that is killed after two runs: the tool starts
    # another and finishes; the unknown planner's runs are present, refused, with the reason.
    done = sweep(["run", sweep_file, "--local", 1, "--out", out], server_binary,
                 env={"PORTHOS_SWEEP_FAULT": "kill-server@l02-*:2"})
    assert done.returncode == 0, done.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert (summary["expected"], summary["present"], summary["missing"]) == (8, 8, 0)
    assert summary["refused"] == 4 and summary["solved"] == 4
    refused = next(c for c in summary["cells"] if c["planner"] == "NoSuchPlanner")
    assert refused["success_rate"] == 0 and "unknown_planner" in refused["refusals"][0]
    assert "warning: the server refused 4 runs" in done.stderr
    died = [r for r in records(out, "server") if r["event"] == "died"]
    assert len(died) == 1 and summary["timing"]["server_starts"] == 2
    assert summary["database"]["runs"] == 8


# ---------------------------------------------------------------------------------------------
# Slurm
# ---------------------------------------------------------------------------------------------

def cluster_logs(state):
    text = []
    for name in ("slurmctld.log", "slurmd.log", "munged.log"):
        path = Path(state) / name
        if path.exists():
            text.append(f"---- {name}\n" + "\n".join(path.read_text().splitlines()[-20:]))
    return "\n".join(text)


@pytest.fixture
def slurm_cluster():
    # munged needs every directory above its socket searchable by all: not under pytest's
    # private tmp_path.
    state = tempfile.mkdtemp(prefix="porthos-slurm-")
    started = subprocess.run([str(CLUSTER), "start", state], capture_output=True, text=True,
                             timeout=120 * SLOWDOWN,
                             env=dict(os.environ, SLURM_LOCAL_CPUS="2"))
    if started.returncode == 77:
        shutil.rmtree(state, ignore_errors=True)
        pytest.skip(started.stderr.strip().splitlines()[-1])
    try:
        assert started.returncode == 0, started.stderr
        yield state, {"SLURM_CONF": f"{state}/slurm.conf"}
    finally:
        subprocess.run([str(CLUSTER), "stop", state], capture_output=True, timeout=120)
        shutil.rmtree(state, ignore_errors=True)


def wait_for(predicate, seconds, what):
    deadline = time.monotonic() + seconds * SLOWDOWN
    while time.monotonic() < deadline:
        if predicate():
            return
        time.sleep(0.5)
    raise AssertionError(f"{what} not within {seconds * SLOWDOWN:.0f} s")


def test_slurm_array_with_requeue_and_failure(tmp_path, server_binary, slurm_cluster):
    state, env = slurm_cluster
    out = tmp_path / "slurm"
    # Task 0 stalls after 2 runs (the test requeues it, as pre-emption would); task 1 dies
    # after 3 runs (the merge job resubmits what it left).
    faults = {"PORTHOS_SWEEP_FAULT": "stall@s01-t0000:2,exit@s01-t0001:3"}
    submitted = sweep(["submit", EXAMPLE, "--out", out], server_binary, env={**env, **faults})
    assert submitted.returncode == 0, submitted.stderr + cluster_logs(state)
    script = (out / "slurm" / "s01" / "array.sbatch").read_text()
    for line in ("#SBATCH --array=0-3", "#SBATCH --requeue", "#SBATCH --signal=B:USR1@"):
        assert line in script, script
    array_job = json.loads((out / "slurm" / "submissions.json").read_text())[0]["array_job"]
    squeue_env = dict(os.environ, **env)

    def squeue():
        return subprocess.run(["squeue", "-h", "-o", "%i %T %R"], capture_output=True,
                              text=True, env=squeue_env, timeout=60).stdout

    try:
        wait_for(lambda: (out / "runs" / "s01-t0000.stalled").exists(), 120,
                 "task 0 stalling")
        requeue = subprocess.run(["scontrol", "requeue", f"{array_job}_0"], capture_output=True,
                                 text=True, env=squeue_env, timeout=60)
        assert requeue.returncode == 0, requeue.stderr
        wait_for(lambda: not squeue().strip(), 300, "every job finishing")
    except AssertionError as error:
        raise AssertionError(f"{error}\nsqueue:\n{squeue()}\n{cluster_logs(state)}\n"
                             f"{sweep(['status', out], server_binary, env=env).stdout}") from None

    summary = check_example_results(out)
    submissions = summary["slurm"]["submissions"]
    assert [s["reason"] for s in submissions] == ["initial", "resubmit 1 of missing runs"]
    assert submissions[1]["runs"] == 3  # what task 1 did not do
    ended = summary["tasks"]["ended"]
    assert ended["s01-t0000"] == ["stopped", "done"]  # requeued, resumed
    assert "s01-t0001" not in ended  # died without a word
    assert ended["s02-t0000"] == ["done"]
    status = json.loads((out / "runs" / "s01-t0000.status.json").read_text())
    assert status["attempt"] == 1 and status["state"] == "done"
    by_task = {}
    for record in records(out, "run"):
        by_task.setdefault(record["task"], []).append(record["id"])
    assert len(by_task["s01-t0000"]) == 6 and len(by_task["s01-t0001"]) == 3
    assert len(by_task["s02-t0000"]) == 3
    assert "resubmitted 3 missing runs" in (out / "slurm" / "s01" / "merge.out").read_text()
