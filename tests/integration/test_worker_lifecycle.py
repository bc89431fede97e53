"""The job lifecycle with real ``ecofab worker`` processes, on SQLite+SQLite queue and on PostgreSQL+Redis.

These are the guarantees a user relies on: progress is visible while a job runs, cancel works,
errors and time limits end a job with a reason, and a worker that is killed mid-job does not
lose the job (it is re-queued while attempts remain, then failed with a clear message).
"""

import os
import signal
import time

import pytest

from ecofab.jobs import service
from ecofab.store.job_repository import WorkerRepository
from ecofab.store.owner import SYSTEM
from tests.conftest import wait_for

SLOW = {"limit": 20_000, "steps": 40, "step_delay_s": 0.1}  # about 4 s, 40 progress reports


def job(rt, job_id):
    return service.get_job(rt, job_id, owner=SYSTEM)


def ended(rt, job_id):
    j = job(rt, job_id)
    return j if j.status in ("succeeded", "failed", "cancelled") else None


def live_workers(rt):
    with rt.db.session() as s:
        return WorkerRepository(s).live_count(rt.settings.stale_after_s)


def test_submit_progress_result(worker_cluster):
    rt, start = worker_cluster
    start(processes=1)
    wait_for(lambda: live_workers(rt) == 1, what="the worker's first heartbeat")
    j = service.submit_job(rt, "scraps", "demo", SLOW, owner="local")
    seen = set()

    def watch():
        current = job(rt, j.id)
        if current.status == "running":
            seen.add(round(current.progress, 3))
        return current.status == "succeeded"

    wait_for(watch, timeout=60, interval=0.05, what="the job to succeed")
    assert any(0 < p < 1 for p in seen), f"no intermediate progress seen: {sorted(seen)}"
    final = job(rt, j.id)
    assert final.result["primes"] == 2262 and final.progress == 1.0 and final.attempts == 1


def test_cancel_a_running_job(worker_cluster):
    rt, start = worker_cluster
    start()
    j = service.submit_job(rt, "knit", "demo", {**SLOW, "steps": 200}, owner="local")
    wait_for(lambda: job(rt, j.id).progress > 0, timeout=30, what="the job to start")
    service.cancel_job(rt, j.id, owner=SYSTEM)
    final = wait_for(lambda: ended(rt, j.id), timeout=20, what="the cancel to take effect")
    assert final.status == "cancelled"
    assert final.progress < 1


def test_a_queued_job_cancelled_before_any_worker_never_runs(worker_cluster):
    rt, start = worker_cluster
    j = service.submit_job(rt, "hacks", "demo", {"limit": 100}, owner="local")
    assert service.cancel_job(rt, j.id, owner=SYSTEM).status == "cancelled"
    start()
    wait_for(lambda: live_workers(rt) == 1, what="the worker to come up")
    other = service.submit_job(rt, "hacks", "demo", {"limit": 100}, owner="local")
    wait_for(lambda: job(rt, other.id).status == "succeeded", what="a later job to run")
    assert job(rt, j.id).status == "cancelled" and job(rt, j.id).attempts == 0


def test_a_job_that_raises_fails_with_its_reason(worker_cluster):
    rt, start = worker_cluster
    start()
    j = service.submit_job(rt, "lca", "demo", {"limit": 1000, "steps": 4, "fail_at": 0.25}, owner="local")
    final = wait_for(lambda: ended(rt, j.id), what="the job to end")
    assert final.status == "failed" and final.error["code"] == "invalid_input"


def test_a_job_over_its_time_limit_fails(worker_cluster):
    rt, start = worker_cluster
    start()
    j = service.submit_job(rt, "lca", "demo", {**SLOW, "steps": 100}, time_limit_s=1.0, owner="local")
    final = wait_for(lambda: ended(rt, j.id), what="the time limit")
    assert final.status == "failed" and final.error["code"] == "time_limit"
    # the worker survives its job's time-out and takes the next one
    nxt = service.submit_job(rt, "lca", "demo", {"limit": 100}, owner="local")
    assert wait_for(lambda: ended(rt, nxt.id)).status == "succeeded"


def _pid_of(worker_id: str) -> int:
    return int(worker_id.split(":")[1])


def test_worker_process_killed_mid_job_is_requeued_and_finishes(worker_cluster):
    rt, start = worker_cluster
    start(processes=2)
    j = service.submit_job(rt, "scraps", "demo", SLOW, owner="local")
    running = wait_for(lambda: (cur := job(rt, j.id)).progress > 0.1 and cur, timeout=30, what="progress")
    os.kill(_pid_of(running.worker_id), signal.SIGKILL)  # really kill the process running it
    final = wait_for(lambda: ended(rt, j.id), timeout=60, what="the re-queued job to finish")
    assert final.status == "succeeded", final.error
    assert final.attempts == 2
    assert final.worker_id != running.worker_id


def test_consumer_killed_whole_then_restarted_recovers_the_job(worker_cluster):
    rt, start = worker_cluster
    first = start(processes=1)
    j = service.submit_job(rt, "hacks", "demo", SLOW, owner="local")
    wait_for(lambda: job(rt, j.id).progress > 0.1, timeout=30, what="progress")
    first.kill_group()  # an OOM kill or a lost machine: no process of it survives
    assert job(rt, j.id).status == "running"  # nobody has noticed yet
    start(processes=1)
    final = wait_for(lambda: ended(rt, j.id), timeout=60, what="the new worker to recover the job")
    assert final.status == "succeeded" and final.attempts == 2


def test_a_job_whose_workers_keep_dying_fails_with_a_clear_message(worker_cluster):
    rt, start = worker_cluster
    start(processes=1)
    j = service.submit_job(rt, "lca", "demo", {**SLOW, "steps": 400}, owner="local")
    for attempt in (1, 2):
        running = wait_for(lambda a=attempt: (cur := job(rt, j.id)).status == "running" and cur.attempts == a
                           and cur.progress > 0 and cur, timeout=60, what=f"attempt {attempt} to run")
        os.kill(_pid_of(running.worker_id), signal.SIGKILL)
    final = wait_for(lambda: ended(rt, j.id), timeout=60, what="the job to be given up")
    assert final.status == "failed"
    assert final.error["code"] == "worker_lost"
    assert "stopped responding" in final.error["message"] and "2 of 2" in final.error["message"]


@pytest.mark.parametrize("n", [6])
def test_many_jobs_across_two_processes_each_run_once(worker_cluster, n):
    rt, start = worker_cluster
    start(processes=2)
    ids = [service.submit_job(rt, "knit", "demo", {"limit": 5000, "steps": 2}, owner="local").id for _ in range(n)]
    finals = [wait_for(lambda i=i: ended(rt, i), timeout=60) for i in ids]
    assert [f.status for f in finals] == ["succeeded"] * n
    assert all(f.attempts == 1 for f in finals)
    assert len({f.worker_id for f in finals}) >= 1


def test_a_worker_stopped_with_sigterm_hands_its_job_back_without_using_an_attempt(worker_cluster):
    rt, start = worker_cluster
    first = start(processes=1)
    j = service.submit_job(rt, "scraps", "demo", SLOW, owner="local")
    wait_for(lambda: job(rt, j.id).progress > 0.1, timeout=30, what="progress")
    first.proc.send_signal(signal.SIGTERM)  # a stop that interrupts the job in hand
    first.proc.wait(30)
    handed_back = wait_for(lambda: (cur := job(rt, j.id)).status == "queued" and cur, timeout=30,
                           what="the job to be handed back")
    assert handed_back.attempts == 0  # the stop was not the job's fault
    start(processes=1)
    final = wait_for(lambda: ended(rt, j.id), timeout=60, what="the job to run again")
    assert final.status == "succeeded" and final.attempts == 1


def test_a_queued_job_whose_message_was_lost_is_run_and_health_says_so_meanwhile(tmp_path, backend):
    """A submission's message lost (a kill between the commit and the enqueue; Redis restarted without
    persistence): the job must not wait forever, and health must not read ok while it waits with no worker."""
    from ecofab.config import load_settings
    from ecofab.runtime import build_runtime
    from ecofab.store.migrate import upgrade
    from tests.conftest import WorkerProcess, worker_env

    settings = load_settings({"data_dir": tmp_path / "var", "database_url": backend.database_url,
                              "queue_url": backend.queue_url, "debug": True, "stale_after_s": 2.0}, environ={})
    rt = build_runtime(settings)
    upgrade(rt.db)
    try:
        j = service.submit_job(rt, "lca", "demo", {"limit": 100}, owner="local")
        rt.queue.flush()  # the message is gone; the job row says queued
        health = service.health(rt, SYSTEM)
        assert health["status"] == "degraded" and "no live worker" in health["problem"]
        time.sleep(1.2)  # older than the bound below
        w = WorkerProcess(worker_env(tmp_path, backend, ECOFAB_LOST_QUEUED_AFTER="1"), 1, tmp_path / "w.log")
        try:
            final = wait_for(lambda: ended(rt, j.id), timeout=60, what="the lost job to run")
            assert final.status == "succeeded" and final.attempts == 1
            assert service.health(rt, SYSTEM)["status"] == "ok"
        finally:
            w.stop()
    finally:
        rt.queue.flush()
        rt.close()
