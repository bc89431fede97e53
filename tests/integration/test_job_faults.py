"""Faults a running job must survive (issue 34), with real ``ecofab worker`` processes on SQLite and on
PostgreSQL+Redis (``backend`` in tests/conftest.py).

* a job that holds the GIL in native code for 3× the stale bound is not taken for dead: it runs once;
* a stopped worker's job is run again once, elsewhere, and what the stopped worker writes when it resumes is refused;
  on its own host the stopped worker is ended before the job is handed on;
* cancel ends a running job that never reports (CPU-bound, or inside one C call) within seconds;
* past the hard limit a job that does not stop is ended by its supervisor.

The worker processes run with a stale bound of 2 s and a heartbeat of 0.3 s (``worker_env``), so each test costs
seconds.
"""

import os
import signal
import time
from pathlib import Path

import pytest

from ecofab.config import load_settings
from ecofab.jobs import service
from ecofab.runtime import build_runtime
from ecofab.store.migrate import upgrade
from ecofab.store.models import utcnow
from ecofab.store.owner import SYSTEM
from tests.conftest import WorkerProcess, wait_for, worker_env

STALE_AFTER_S = 2.0  # worker_env's ECOFAB_STALE_AFTER
#: cancel must end a running job within this (issue 34). The supervisor looks at the cancel flag every 0.2 s and
#: SIGKILLs the job's process, so an idle machine takes ~0.3 s; the bound leaves a 15× margin for a 2-core machine
#: shared with other test runs (the worst seen here: see docs/api.md, "what survives what")
CANCEL_BOUND_S = 5.0


def job(rt, job_id):
    return service.get_job(rt, job_id, owner=SYSTEM)


def ended(rt, job_id):
    j = job(rt, job_id)
    return j if j.status in ("succeeded", "failed", "cancelled") else None


def _pid_of(worker_id: str) -> int:
    return int(worker_id.split(":")[1])


def _children(pid: int) -> list[int]:
    """The live child processes of ``pid`` (a worker process's job processes)."""
    try:
        text = " ".join(Path(f"/proc/{pid}/task/{t}/children").read_text() for t in os.listdir(f"/proc/{pid}/task"))
    except OSError:
        return []
    return [int(c) for c in text.split()]


def _gone(pid: int) -> bool:
    """No such process any more, or only its zombie (dead, not yet reaped by its parent)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return True
    return "\nState:\tZ" in status or "\nState:\tX" in status


def test_a_job_holding_the_gil_three_times_the_stale_bound_is_not_requeued_and_runs_once(worker_cluster,
                                                                                         record_property):
    rt, start = worker_cluster
    start(processes=2)  # a second worker process whose reaper would hand the job on if its heartbeat went stale
    hold_s = 3 * STALE_AFTER_S
    j = service.submit_job(rt, "scraps", "hold", {"seconds": hold_s, "how": "gil"}, owner="local")
    running = wait_for(lambda: (cur := job(rt, j.id)).status == "running" and cur, timeout=30, what="the job to run")
    # while the job's process holds its GIL, the heartbeat (its supervisor's, another process) stays fresh
    oldest_beat = 0.0
    while (cur := job(rt, j.id)).status == "running":
        if cur.heartbeat_at is not None:
            beat = cur.heartbeat_at if cur.heartbeat_at.tzinfo else cur.heartbeat_at.replace(tzinfo=utcnow().tzinfo)
            oldest_beat = max(oldest_beat, (utcnow() - beat).total_seconds())
        time.sleep(0.1)
    final = wait_for(lambda: ended(rt, j.id), timeout=30, what="the job to end")
    assert final.status == "succeeded", final.error
    assert final.result["seconds"] >= hold_s  # it really held that long, in one C call
    # one claim, one attempt: never re-queued, never run by a second worker
    assert final.attempts == 1 and final.worker_id == running.worker_id
    # the figure docs/api.md quotes (--junitxml, -o junit_family=xunit1)
    record_property("oldest_heartbeat_s", round(oldest_beat, 3))
    assert oldest_beat < STALE_AFTER_S, f"a heartbeat {oldest_beat:.1f} s old was seen"


def _two_hosts(tmp_path: Path, backend):
    """A runtime and two single-process workers that take each other for other machines (no signals between them)."""
    settings = load_settings({"data_dir": tmp_path / "var", "database_url": backend.database_url,
                              "queue_url": backend.queue_url, "stale_after_s": STALE_AFTER_S, "debug": True},
                             environ={})
    rt = build_runtime(settings)
    upgrade(rt.db)
    return rt, lambda host, i: WorkerProcess(worker_env(tmp_path, backend, ECOFAB_WORKER_HOST=host), 1,
                                             tmp_path / f"worker-{host}-{i}.log")


def test_a_stopped_workers_job_runs_again_once_and_its_late_writes_are_refused(tmp_path, backend):
    rt, worker = _two_hosts(tmp_path, backend)
    a = worker("host-a", 0)
    b = None
    try:
        # 60 progress reports over ~6 s: the stopped attempt has reports left to try when it resumes
        j = service.submit_job(rt, "lca", "demo", {"limit": 30_000, "steps": 60, "step_delay_s": 0.1},
                               owner="local")
        first = wait_for(lambda: (cur := job(rt, j.id)).progress > 0.1 and cur, timeout=30, what="attempt 1")
        assert first.worker_id.startswith("host-a:")
        b = worker("host-b", 1)
        os.killpg(a.proc.pid, signal.SIGSTOP)  # the whole of worker A: consumer, worker process, job process
        try:
            final = wait_for(lambda: ended(rt, j.id), timeout=60, what="worker B to run the job again")
            assert final.status == "succeeded", final.error
            assert final.attempts == 2 and final.worker_id.startswith("host-b:")
            assert final.result["primes"] == 3245  # π(30 000), the prime-counting function's value
            seen = (final.version, final.status, final.progress, final.message, final.result)
        finally:
            os.killpg(a.proc.pid, signal.SIGCONT)
        # A resumes mid-job: its next write names attempt 1, which is not the job's any more
        wait_for(lambda: "refused" in a.output(), timeout=30, what="worker A to find its writes refused")
        time.sleep(3 * 0.3)  # a few more of A's heartbeats and reports, had any of them landed
        after = job(rt, j.id)
        assert (after.version, after.status, after.progress, after.message, after.result) == seen
        # A lives on and takes the next job (its stopped attempt's process was ended, not the worker)
        nxt = service.submit_job(rt, "lca", "demo", {"limit": 100}, owner="local")
        assert wait_for(lambda: ended(rt, nxt.id), timeout=60).status == "succeeded"
    finally:
        a.stop()
        if b is not None:
            b.stop()
        rt.queue.flush()
        rt.close()


def test_on_its_own_host_a_stopped_worker_is_ended_before_its_job_runs_again(worker_cluster):
    rt, start = worker_cluster
    start(processes=2)
    j = service.submit_job(rt, "scraps", "demo", {"limit": 20_000, "steps": 40, "step_delay_s": 0.1},
                           owner="local")
    first = wait_for(lambda: (cur := job(rt, j.id)).progress > 0.1 and cur, timeout=30, what="attempt 1")
    stopped = _pid_of(first.worker_id)
    job_process = _children(stopped)
    assert len(job_process) == 1  # the attempt runs in a child of the worker process
    os.kill(stopped, signal.SIGSTOP)  # the supervisor only: its job's process keeps computing
    final = wait_for(lambda: ended(rt, j.id), timeout=60, what="the job to run again")
    assert final.status == "succeeded" and final.attempts == 2, final.error
    # the reaper ended the stopped worker (and with it attempt 1's process) before handing the job on
    assert _gone(stopped) and _gone(job_process[0])


@pytest.mark.parametrize("how", ["spin", "gil"])
def test_cancel_ends_a_running_job_that_never_reports_within_seconds(worker_cluster, how, record_property):
    rt, start = worker_cluster
    start(processes=1)
    j = service.submit_job(rt, "knit", "hold", {"seconds": 120, "how": how}, owner="local")
    running = wait_for(lambda: (cur := job(rt, j.id)).status == "running" and cur, timeout=30, what="the job to run")
    job_process = wait_for(lambda: _children(_pid_of(running.worker_id)), timeout=10, what="the job's process")[0]
    time.sleep(0.5)  # well inside its loop (spin) or its C call (gil)
    asked = time.monotonic()
    service.cancel_job(rt, j.id, owner=SYSTEM)
    final = wait_for(lambda: ended(rt, j.id), timeout=30, interval=0.02, what="the cancel")
    wait_for(lambda: _gone(job_process), timeout=30, interval=0.02, what="the job's process to end")
    took = time.monotonic() - asked
    record_property("cancel_s", round(took, 3))  # the figure docs/api.md quotes (--junitxml, -o junit_family=xunit1)
    assert final.status == "cancelled" and final.message == "cancelled on request"
    assert took < CANCEL_BOUND_S, f"cancel took {took:.2f} s"
    # the worker is free again at once
    nxt = service.submit_job(rt, "knit", "demo", {"limit": 100}, owner="local")
    assert wait_for(lambda: ended(rt, nxt.id), timeout=30).status == "succeeded"


def test_a_job_that_ignores_its_time_limit_is_ended_by_its_supervisor(worker_cluster):
    rt, start = worker_cluster
    start(processes=1)
    # a job that swallows the time-limit alarm (a broad except in a loop), as one deep in C never sees it: its
    # supervisor ends it past the limit + 5 s grace
    j = service.submit_job(rt, "lca", "hold", {"seconds": 120, "how": "stubborn"}, time_limit_s=0.5, owner="local")
    final = wait_for(lambda: ended(rt, j.id), timeout=60, what="the hard limit")
    assert final.status == "failed" and final.error["code"] == "time_limit" and "did not stop" in final.error["message"]
    assert final.attempts == 1
