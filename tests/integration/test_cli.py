import json
import os
import subprocess
import sys

import pytest

from ecofab.store.migrate import head_revision
from ecofab.store.owner import SYSTEM
from tests.conftest import LiveServer, wait_for


def ecofab(tmp_path, *args, **env):
    full = {k: v for k, v in os.environ.items() if not k.startswith("ECOFAB_")}
    full.update(ECOFAB_DATA_DIR=str(tmp_path / "var"), ECOFAB_DEBUG="1", **env)
    return subprocess.run([sys.executable, "-m", "ecofab.cli", *args], capture_output=True, text=True,
                          env=full, timeout=120)


def test_help_lists_the_commands_and_the_tools(tmp_path):
    out = ecofab(tmp_path, "--help").stdout
    for command in ("serve", "worker", "db", "health", "jobs"):
        assert command in out
    assert "lca" in out and "scraps" in out


def test_db_upgrade_then_a_job_from_the_command_line_as_json(tmp_path):
    up = ecofab(tmp_path, "db", "upgrade", "--json")
    assert up.returncode == 0 and json.loads(up.stdout)["revision"] == head_revision()
    run = ecofab(tmp_path, "jobs", "submit", "scraps", "demo", "--params", '{"limit": 1000}', "--wait", "--json",
                 ECOFAB_QUEUE_URL="memory://")
    body = json.loads(run.stdout)
    assert run.returncode == 0 and body["status"] == "succeeded" and body["result"]["primes"] == 168
    listed = json.loads(ecofab(tmp_path, "jobs", "list", "--json").stdout)
    assert [j["id"] for j in listed["jobs"]] == [body["id"]]


def test_bad_parameters_exit_2_with_the_problem(tmp_path):
    ecofab(tmp_path, "db", "upgrade")
    run = ecofab(tmp_path, "jobs", "submit", "lca", "demo", "--params", '{"limit": 0}', "--json",
                 ECOFAB_QUEUE_URL="memory://")
    assert run.returncode == 2
    problem = json.loads(run.stdout)
    assert problem["status"] == 422 and "limit" in problem["errors"]["params"]
    text = ecofab(tmp_path, "jobs", "submit", "lca", "demo", "--params", "{limit}", ECOFAB_QUEUE_URL="memory://")
    assert text.returncode == 2 and "--params is not JSON" in text.stderr


def _children(pid: int) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout
    return [int(p) for p in out.split()]


def _alive(pid: int) -> bool:
    """Running (a zombie has ended: it waits only for a parent — init here, in a container — to reap it)."""
    try:
        os.kill(pid, 0)
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().rsplit(")", 1)[1].split()[0] != "Z"
    except (ProcessLookupError, FileNotFoundError):
        return False


def test_serve_runs_web_and_workers_and_ctrl_c_stops_them_all(tmp_path):
    import urllib.request

    server = LiveServer(tmp_path / "var", workers=1)
    try:
        def health():
            with urllib.request.urlopen(server.url + "/api/health", timeout=5) as resp:
                return json.load(resp)

        body = wait_for(lambda: (h := health())["workers"] == 1 and h, timeout=30, what="a live worker")
        assert body["database"]["ok"] and body["queue"]["ok"]
        # one serve per data directory: a second one says which process holds it and exits
        second = ecofab(tmp_path, "serve", "--port", "1", "--workers", "0")
        assert second.returncode == 2 and "another ecofab serve" in second.stderr
        assert str(server.proc.pid) in second.stderr
        family = _children(server.proc.pid)
        family += [g for c in family for g in _children(c)]
        assert len(family) >= 4  # gunicorn master + web worker, huey consumer + its worker process
    finally:
        code = server.stop(timeout=40)
    assert code == 0
    assert [p for p in family if _alive(p)] == []


def test_health_on_a_database_never_migrated_says_what_to_run(tmp_path):
    run = ecofab(tmp_path, "health")
    assert run.returncode == 1 and "Traceback" not in run.stderr
    assert "DOWN" in run.stdout and "degraded" in run.stdout
    detail = json.loads(ecofab(tmp_path, "health", "--json").stdout)["database"]["error"]
    assert "ecofab db upgrade" in detail


def _family(pid: int) -> list[int]:
    out, todo = [], [pid]
    while todo:
        kids = _children(todo.pop())
        out += kids
        todo += kids
    return out


def _is_pool(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/cmdline", "rb") as fh:
            return b"ecofab.cli\x00worker" in fh.read()
    except FileNotFoundError:
        return False


def _health(url):
    import urllib.request

    with urllib.request.urlopen(url + "/api/health", timeout=5) as resp:
        return json.load(resp)


def test_serve_killed_leaves_nothing_running_and_starts_again(tmp_path):
    import signal

    server = LiveServer(tmp_path / "var", workers=1)
    wait_for(lambda: _health(server.url)["workers"] == 1, timeout=30, what="a live worker")
    family = _family(server.proc.pid)
    assert len(family) >= 4
    os.kill(server.proc.pid, signal.SIGKILL)  # an OOM kill of the supervisor itself
    server.proc.wait(10)
    wait_for(lambda: not [p for p in family if _alive(p)], timeout=30, what="every child to stop with it")
    again = LiveServer(tmp_path / "var", workers=1)  # the data directory is free again
    try:
        assert _health(again.url)["database"]["ok"]
    finally:
        assert again.stop(timeout=40) == 0


def test_a_killed_worker_pool_is_restarted_while_the_web_keeps_serving(tmp_path):
    import signal

    server = LiveServer(tmp_path / "var", workers=1)
    try:
        wait_for(lambda: _health(server.url)["workers"] == 1, timeout=30, what="a live worker")
        pools = [p for p in _children(server.proc.pid) if _is_pool(p)]
        assert len(pools) == 1
        os.killpg(pools[0], signal.SIGKILL)  # the whole pool, its worker processes too
        assert _health(server.url)["database"]["ok"]  # the web is still up
        wait_for(lambda: [p for p in _children(server.proc.pid) if p not in pools and _is_pool(p)], timeout=30,
                 what="a new worker pool")
        wait_for(lambda: _health(server.url)["workers"] >= 1, timeout=60, what="its worker to be live")
    finally:
        assert server.stop(timeout=40) == 0


def test_ctrl_c_during_a_long_job_stops_everything_and_hands_the_job_back(tmp_path):
    import urllib.request

    from ecofab.config import load_settings
    from ecofab.jobs import service
    from ecofab.runtime import build_runtime

    server = LiveServer(tmp_path / "var", workers=1, ECOFAB_STOP_GRACE="1")
    wait_for(lambda: _health(server.url)["workers"] == 1, timeout=30, what="a live worker")
    body = json.dumps({"kind": "demo", "params": {"limit": 20_000, "steps": 600, "step_delay_s": 0.1}}).encode()
    req = urllib.request.Request(server.url + "/api/scraps/jobs", data=body, method="POST",
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=10) as resp:
        job_id = json.load(resp)["id"]
    rt = build_runtime(load_settings({"data_dir": tmp_path / "var"}, environ={}))
    try:
        wait_for(lambda: service.get_job(rt, job_id, owner=SYSTEM).status == "running", timeout=30,
                 what="the job to run")
        family = _family(server.proc.pid)
        assert server.stop(timeout=60) == 0  # a job of a minute: it cannot finish in the 1 s grace
        assert [p for p in family if _alive(p)] == []
        job = service.get_job(rt, job_id, owner=SYSTEM)
        assert job.status == "queued" and job.attempts == 0  # handed back, not orphaned, no attempt used
    finally:
        rt.close()


def test_serve_on_a_port_in_use_says_so_and_stops(tmp_path):
    import socket

    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        run = ecofab(tmp_path, "serve", "--port", str(port), "--workers", "0")
    assert run.returncode != 0 and "could not start" in run.stderr


MISSING = [
    ["lca", "inventory", "{missing}"],
    ["knit", "field", "{missing}"],
    ["knit", "layout", "{missing}"],
    ["hacks", "check", "{missing}"],
    ["scraps", "auto", "--set", "{missing}"],
    ["scraps", "extract", "{missing}"],
]


@pytest.mark.parametrize("argv", MISSING, ids=lambda a: " ".join(a[:2]))
def test_a_missing_input_file_is_one_line_and_exit_2_naming_it(tmp_path, argv):
    # `scraps auto --set nothing.csv` printed a FileNotFoundError traceback; others exited 1
    missing = str(tmp_path / "not-there.input")
    proc = ecofab(tmp_path, *[a.format(missing=missing) for a in argv])
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and missing in lines[0] and "no such file" in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr


def test_a_missing_input_with_json_is_a_problem_on_stdout(tmp_path):
    proc = ecofab(tmp_path, "knit", "field", str(tmp_path / "gone.obj"), "--json")
    assert proc.returncode == 2
    problem = json.loads(proc.stdout)
    assert problem["code"] == "validation_failed" and "gone.obj" in problem["detail"]
