import json
import os
import subprocess
import sys

from ecofab.store.migrate import head_revision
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
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def test_serve_runs_web_and_workers_and_ctrl_c_stops_them_all(tmp_path):
    import urllib.request

    server = LiveServer(tmp_path / "var", workers=1)
    try:
        def health():
            with urllib.request.urlopen(server.url + "/api/health", timeout=5) as resp:
                return json.load(resp)

        body = wait_for(lambda: (h := health())["workers"] == 1 and h, timeout=30, what="a live worker")
        assert body["database"]["ok"] and body["queue"]["ok"]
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
