"""Health while jobs wait (issue 34): "degraded" once a job has waited past the bound while a worker looks idle (its
queue has stopped moving: jobs waited 98-138 s with "ok"), and the problem names no count a user could not see."""

import uuid
from datetime import timedelta

from ecofab.jobs import service
from ecofab.store.job_repository import Worker, WorkerRepository
from ecofab.store.models import JobRecord, utcnow
from ecofab.store.owner import SYSTEM


def _queued(rt, owner, waited_s):
    then = utcnow() - timedelta(seconds=waited_s)
    with rt.db.session() as s:
        # the row as it stood ``waited_s`` ago (the repository stamps a new job now)
        s.add(JobRecord(id=uuid.uuid4().hex, tool="lca", kind="demo", owner=owner, params={}, status="queued",
                        time_limit_s=60, max_attempts=1, created_at=then, updated_at=then))


def _worker(rt, job_id=None):
    with rt.db.session() as s:
        WorkerRepository(s).beat(Worker(id=f"w-{uuid.uuid4().hex[:6]}", hostname="h", pid=1, queue="q",
                                        started_at=utcnow()), job_id)


def test_jobs_waiting_past_the_bound_with_an_idle_worker_are_a_degraded_service(rt):
    bound = max(2 * rt.settings.stale_after_s, 4 * rt.settings.heartbeat_interval_s)
    _worker(rt)  # alive, holding no job
    _queued(rt, "ann", waited_s=bound / 2)  # not yet: a worker may be about to take it
    assert service.health(rt, SYSTEM)["status"] == "ok"
    _queued(rt, "ann", waited_s=bound + 5)
    _queued(rt, "ann", waited_s=bound + 50)
    seen = service.health(rt, SYSTEM)
    assert seen["status"] == "degraded" and "2 job(s)" in seen["problem"] and "look idle" in seen["problem"]
    # another user sees the state of the service, but neither Ann's jobs counted nor a count of them
    bob = service.health(rt, "bob")
    assert bob["status"] == "degraded" and bob["jobs"] == {}
    assert bob["problem"].startswith("jobs have waited") and "2" not in bob["problem"]
    assert service.health(rt, "ann")["jobs"] == {"queued": 3}
    assert service.health(rt, None)["jobs"] == {}


def test_jobs_waiting_while_every_worker_is_busy_are_not_a_stalled_queue(rt):
    _worker(rt, job_id="a-running-job")
    _queued(rt, "ann", waited_s=10_000)
    assert service.health(rt, SYSTEM)["status"] == "ok"
