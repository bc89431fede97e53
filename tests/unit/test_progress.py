import uuid

import pytest

from ecofab.jobs.errors import JobCancelled, JobTimeLimitExceeded
from ecofab.jobs.progress import ProgressReporter
from ecofab.store.job_repository import JobRepository
from ecofab.store.models import JobRecord


class Clock:
    def __init__(self):
        self.now = 100.0

    def __call__(self):
        return self.now


@pytest.fixture
def running_job(rt):
    job_id = uuid.uuid4().hex
    with rt.db.session() as s:
        repo = JobRepository(s)
        repo.add(JobRecord(id=job_id, tool="lca", kind="demo", params={}, time_limit_s=60, max_attempts=1))
        assert repo.claim(job_id, "w1")
    return job_id


def _job(rt, job_id):
    with rt.db.session() as s:
        return JobRepository(s).get(job_id)


def test_writes_are_throttled_but_the_first_lands(rt, running_job):
    clock = Clock()
    p = ProgressReporter(rt.db, running_job, "w1", deadline=1e9, time_limit_s=60, throttle_s=1.0, clock=clock)
    p(0.1, "a")
    clock.now += 0.5
    p(0.2, "b")  # within the throttle window: not written
    assert (_job(rt, running_job).progress, p.writes) == (0.1, 1)
    clock.now += 0.6
    p(0.3, "c")
    job = _job(rt, running_job)
    assert (job.progress, job.message, p.writes) == (0.3, "c", 2)


def test_the_first_partial_result_is_written_at_once_and_a_throttled_one_is_kept(rt, running_job):
    clock = Clock()
    p = ProgressReporter(rt.db, running_job, "w1", deadline=1e9, time_limit_s=60, throttle_s=1.0, clock=clock)
    p(0.05, "building")
    clock.now += 0.1
    p(0.2, "1 found", partial={"options": [1]})  # inside the window, but the first partial: written
    assert _job(rt, running_job).partial == {"options": [1]}
    clock.now += 0.1
    p(0.3, "2 found", partial={"options": [1, 2]})  # throttled: held back, not lost
    assert _job(rt, running_job).partial == {"options": [1]}
    clock.now += 1.0
    p(0.4, "still searching")  # the next write carries the held-back partial
    assert _job(rt, running_job).partial == {"options": [1, 2]}


@pytest.mark.parametrize("bad", [-0.1, 1.5, float("nan")])
def test_fraction_must_be_within_0_and_1(rt, running_job, bad):
    p = ProgressReporter(rt.db, running_job, "w1", deadline=1e9, time_limit_s=60)
    with pytest.raises(ValueError, match="0..1"):
        p(bad)


def test_raises_once_the_deadline_has_passed(rt, running_job):
    clock = Clock()
    p = ProgressReporter(rt.db, running_job, "w1", deadline=clock.now + 5, time_limit_s=5, clock=clock)
    p(0.5)
    clock.now += 6
    with pytest.raises(JobTimeLimitExceeded, match="5 s"):
        p(0.6)


def test_cancel_request_surfaces_at_the_next_report(rt, running_job):
    p = ProgressReporter(rt.db, running_job, "w1", deadline=1e9, time_limit_s=60, throttle_s=0)
    p(0.1)
    with rt.db.session() as s:
        assert JobRepository(s).request_cancel(running_job)
    with pytest.raises(JobCancelled):
        p(0.2)


def test_a_job_taken_over_by_another_worker_stops(rt, running_job):
    p = ProgressReporter(rt.db, running_job, "w1", deadline=1e9, time_limit_s=60, throttle_s=0)
    with rt.db.session() as s:
        assert JobRepository(s).requeue(running_job, "w1", "reaped")
        assert JobRepository(s).claim(running_job, "w2")
    with pytest.raises(JobCancelled, match="taken over"):
        p(0.5)
