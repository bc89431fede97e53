"""The job watch: however many watch, one reader per process; every watcher of a job that changes is woken with
its new row; a deleted job ends its watchers; nobody is woken by another job (issue 17 item 2)."""

from __future__ import annotations

import threading

import pytest

from ecofab.jobs import service
from ecofab.jobs.watch import TICK_IDLE_S, JobWatch
from ecofab.runtime import build_runtime
from ecofab.store.job_repository import JobRepository
from ecofab.store.migrate import upgrade
from ecofab.store.models import JobRecord
from ecofab.store.owner import SYSTEM
from tests.conftest import make_settings


@pytest.fixture
def queued(tmp_path):
    rt = build_runtime(make_settings(tmp_path))  # the SQLite queue and no worker: jobs stay queued
    upgrade(rt.db)
    yield rt, [service.submit_job(rt, "lca", "demo", {"limit": 100}, owner="local") for _ in range(2)]
    rt.queue.flush()
    rt.close()


def _watchers(watch, job, n, timeout_s=60.0):
    seen: list = [None] * n
    def one(i):
        seen[i] = watch.wait(job, job.version, timeout_s)
    threads = [threading.Thread(target=one, args=(i,)) for i in range(n)]
    for t in threads:
        t.start()
    return threads, seen


def _until_watching(watch, n):
    import time
    for _ in range(1000):  # a work budget, not a time budget: each try is one short sleep
        if watch.watching() == n:
            return
        time.sleep(0.005)
    raise AssertionError(f"{watch.watching()} watchers, expected {n}")


def test_every_watcher_wakes_with_the_new_row_and_reads_do_not_grow_with_watchers(queued):
    rt, (job, other) = queued
    watch = JobWatch(rt.db)
    threads, seen = _watchers(watch, job, 200)
    others, others_seen = _watchers(watch, other, 3, timeout_s=3 * TICK_IDLE_S)
    _until_watching(watch, 203)
    reads_before = watch.reads
    with rt.db.session() as s:
        assert JobRepository(s, SYSTEM).cancel_queued(job.id)
    for t in threads:
        t.join(30)
    assert not any(t.is_alive() for t in threads)
    assert all(r is not None and r.status == "cancelled" and r.version == job.version + 1 for r in seen)
    # 200 watchers cost the reader a query per tick, not 200: it needed a handful of ticks to see the change
    assert watch.reads - reads_before < 20
    for t in others:
        t.join(30)
    # the other job did not change: its watchers timed out with the row they had
    assert all(r is not None and r.version == other.version and r.status == "queued" for r in others_seen)
    assert watch.watching() == 0


def test_a_deleted_job_ends_its_watchers(queued):
    rt, (job, _) = queued
    watch = JobWatch(rt.db)
    threads, seen = _watchers(watch, job, 2)
    _until_watching(watch, 2)
    with rt.db.session() as s:
        s.delete(s.get(JobRecord, job.id))
    for t in threads:
        t.join(30)
    assert seen == [None, None]


def test_a_job_that_already_moved_or_ended_returns_at_once(queued):
    rt, (job, _) = queued
    watch = JobWatch(rt.db)
    assert watch.wait(job, job.version - 1, 60.0) is job  # the caller is behind: nothing to wait for
    assert watch.reads == 0
