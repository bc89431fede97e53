import uuid
from datetime import timedelta

import pytest

from ecofab.jobs.errors import JobCancelled, JobTimeLimitExceeded
from ecofab.jobs.progress import ProgressReporter
from ecofab.store.job_repository import JobRepository
from ecofab.store.models import utcnow
from ecofab.store.owner import SYSTEM


class Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


@pytest.fixture
def running_job(rt):
    job_id = uuid.uuid4().hex
    with rt.db.session() as s:
        repo = JobRepository(s, SYSTEM)
        repo.add(job_id=job_id, tool="lca", kind="demo", params={}, time_limit_s=60, max_attempts=1)
        attempt_id = repo.claim(job_id, "w1")
    assert attempt_id
    return job_id, attempt_id


def _job(rt, job_id):
    with rt.db.session() as s:
        return JobRepository(s, SYSTEM).get(job_id)


def test_writes_are_throttled_but_the_first_lands(rt, running_job):
    clock = Clock()
    p = ProgressReporter(rt.db, *running_job, deadline=1e9, time_limit_s=60, throttle_s=1.0, clock=clock)
    p(0.1, "a")
    clock.now += 0.5
    p(0.2, "b")  # within the throttle window: not written
    assert (_job(rt, running_job[0]).progress, p.writes) == (0.1, 1)
    clock.now += 0.6
    p(0.3, "c")
    job = _job(rt, running_job[0])
    assert (job.progress, job.message, p.writes) == (0.3, "c", 2)


def test_the_first_partial_result_is_written_at_once_and_a_throttled_one_is_kept(rt, running_job):
    clock = Clock()
    p = ProgressReporter(rt.db, *running_job, deadline=1e9, time_limit_s=60, throttle_s=1.0, clock=clock)
    p(0.05, "building")
    clock.now += 0.1
    p(0.2, "1 found", partial={"options": [1]})  # inside the window, but the first partial: written
    assert _job(rt, running_job[0]).partial == {"options": [1]}
    clock.now += 0.1
    p(0.3, "2 found", partial={"options": [1, 2]})  # throttled: held back, not lost
    assert _job(rt, running_job[0]).partial == {"options": [1]}
    clock.now += 1.0
    p(0.4, "still searching")  # the next write carries the held-back partial
    assert _job(rt, running_job[0]).partial == {"options": [1, 2]}


@pytest.mark.parametrize("bad", [-0.1, 1.5, float("nan")])
def test_fraction_must_be_within_0_and_1(rt, running_job, bad):
    p = ProgressReporter(rt.db, *running_job, deadline=1e9, time_limit_s=60)
    with pytest.raises(ValueError, match="0..1"):
        p(bad)


def test_raises_once_the_deadline_has_passed(rt, running_job):
    clock = Clock()
    p = ProgressReporter(rt.db, *running_job, deadline=clock.now + 5, time_limit_s=5, clock=clock)
    p(0.5)
    clock.now += 6
    with pytest.raises(JobTimeLimitExceeded, match="5 s"):
        p(0.6)


def test_cancel_request_surfaces_at_the_next_report(rt, running_job):
    p = ProgressReporter(rt.db, *running_job, deadline=1e9, time_limit_s=60, throttle_s=0)
    p(0.1)
    with rt.db.session() as s:
        assert JobRepository(s, SYSTEM).request_cancel(running_job[0])
    with pytest.raises(JobCancelled):
        p(0.2)


def test_a_job_taken_over_by_another_worker_stops(rt, running_job):
    p = ProgressReporter(rt.db, *running_job, deadline=1e9, time_limit_s=60, throttle_s=0)
    with rt.db.session() as s:
        assert JobRepository(s, SYSTEM).requeue(*running_job, "reaped")
        # re-claimed by the same worker id: the attempt token, not the worker's name, is the fence
        assert JobRepository(s, SYSTEM).claim(running_job[0], "w1")
    with pytest.raises(JobCancelled, match="handed on"):
        p(0.5)
    assert _job(rt, running_job[0]).progress == 0.0  # the stale attempt's report did not land


def test_every_write_of_a_stale_attempt_is_refused(rt, running_job):
    job_id, old = running_job
    with rt.db.session() as s:
        repo = JobRepository(s, SYSTEM)
        assert repo.requeue_stale(job_id, utcnow() + timedelta(seconds=1), "reaped")  # its heartbeat is "old"
        new = repo.claim(job_id, "w2")
    assert new and new != old
    with rt.db.session() as s:
        repo = JobRepository(s, SYSTEM)
        assert not repo.record_progress(job_id, old, 0.9, "late", {"options": ["late"]})
        assert not repo.touch(job_id, old)
        assert not repo.finish(job_id, old, "succeeded", result={"late": True})
        assert not repo.requeue(job_id, old, "late hand-back")
        assert repo.record_progress(job_id, new, 0.5, "the new attempt")
    job = _job(rt, job_id)
    assert (job.status, job.progress, job.partial, job.result, job.attempts) == ("running", 0.5, None, None, 2)
