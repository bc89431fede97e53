"""The runner's end states for kinds the demo does not cover: retries, hard limits, odd results."""

import pytest

from ecofab import NUMERIC_THREADS
from ecofab.jobs import service
from ecofab.jobs.errors import RetryableJobError
from ecofab.jobs.registry import JobKind, JobOutput, JobRegistry
from ecofab.runtime import build_runtime
from ecofab.store.job_repository import JobRepository
from ecofab.store.migrate import upgrade
from ecofab.store.owner import SYSTEM
from tests.conftest import make_settings


@pytest.fixture
def custom_rt(tmp_path):
    registry = JobRegistry()
    calls = {"flaky": 0}

    def flaky(params, progress):
        calls["flaky"] += 1
        if calls["flaky"] < params["fail_times"] + 1:
            raise RetryableJobError("database was locked")
        return {"calls": calls["flaky"]}

    def with_file(params, progress):
        return JobOutput(data={"pages": 1}, files={"instructions.pdf": (b"%PDF-1.4 fake", "application/pdf")})

    def not_json(params, progress):
        return {"when": object()}

    registry.register(JobKind("scraps", "flaky", flaky, max_attempts=3))
    registry.register(JobKind("scraps", "pdf", with_file))
    def wrapped_alarm(params, progress):
        # what a database driver does when the time-limit alarm goes off inside it: it cleans up and raises an
        # error of its own, with the alarm as its context
        from ecofab.jobs.errors import JobTimeLimitExceeded

        try:
            raise JobTimeLimitExceeded("ran past its time limit")
        except JobTimeLimitExceeded:
            raise RuntimeError("connection was closed in the middle of operation") from None

    def own_pid(params, progress):
        import os

        return {"pid": os.getpid(), "blas_threads": os.environ.get("OPENBLAS_NUM_THREADS")}

    def killed(params, progress):
        import os
        import signal

        os.kill(os.getpid(), signal.SIGKILL)

    registry.register(JobKind("scraps", "pid", own_pid))
    registry.register(JobKind("scraps", "die", killed, max_attempts=2))
    registry.register(JobKind("scraps", "bad", not_json))
    registry.register(JobKind("scraps", "alarm", wrapped_alarm))
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://"), registry=registry)
    upgrade(rt.db)
    yield rt
    rt.close()


def test_a_passing_failure_is_retried_until_it_succeeds(custom_rt):
    job = service.submit_job(custom_rt, "scraps", "flaky", {"fail_times": 2}, owner="local")
    job = service.get_job(custom_rt, job.id, owner=SYSTEM)
    assert (job.status, job.attempts, job.result) == ("succeeded", 3, {"calls": 3})


def test_retries_stop_at_max_attempts(custom_rt):
    job = service.submit_job(custom_rt, "scraps", "flaky", {"fail_times": 5}, owner="local")
    job = service.get_job(custom_rt, job.id, owner=SYSTEM)
    assert job.status == "failed" and job.attempts == 3
    assert "gave up after 3 attempts" in job.error["message"]


def test_files_a_job_returns_are_stored_and_listed(custom_rt):
    job = service.submit_job(custom_rt, "scraps", "pdf", {}, owner="local")
    job = service.get_job(custom_rt, job.id, owner=SYSTEM)
    assert job.result == {"pages": 1, "files": {"instructions.pdf": {"size": 13, "media_type": "application/pdf"}}}
    blob = service.job_file(custom_rt, job.id, "instructions.pdf", owner=SYSTEM)
    assert custom_rt.blobs.read(blob) == b"%PDF-1.4 fake"


def test_a_result_that_is_not_json_fails_clearly(custom_rt):
    job = service.get_job(custom_rt, service.submit_job(custom_rt, "scraps", "bad", {}, owner="local").id, owner=SYSTEM)
    assert job.status == "failed" and "not JSON serializable" in job.error["message"]


def test_a_supervised_job_runs_in_its_own_process_and_its_result_is_recorded(custom_rt):
    import os

    custom_rt.supervise = True  # as in a worker process: each attempt in a forked child
    job = service.get_job(custom_rt, service.submit_job(custom_rt, "scraps", "pid", {}, owner="local").id,
                          owner=SYSTEM)
    assert job.status == "succeeded" and job.attempts == 1
    assert job.result["pid"] != os.getpid()  # not this process: the child's
    # the child inherits the process's numeric-library setting (ecofab/__init__.py sets it once, at import)
    assert job.result["blas_threads"] == os.environ["OPENBLAS_NUM_THREADS"] == NUMERIC_THREADS


def test_a_supervised_job_whose_process_dies_is_tried_again_then_failed(custom_rt):
    custom_rt.supervise = True
    job = service.get_job(custom_rt, service.submit_job(custom_rt, "scraps", "die", {}, owner="local").id,
                          owner=SYSTEM)
    # killed from outside (as the out-of-memory killer does) on both of its 2 attempts
    assert job.status == "failed" and job.attempts == 2 and job.error["code"] == "process_died"
    assert "signal 9" in job.error["message"]


def test_a_supervised_retry_is_re_queued_by_the_supervisor(custom_rt):
    custom_rt.supervise = True
    job = service.get_job(custom_rt, service.submit_job(custom_rt, "scraps", "flaky", {"fail_times": 5},
                                                        owner="local").id, owner=SYSTEM)
    # each child starts from the parent's count (a fresh process), so every attempt fails: 3 attempts, then failed
    assert job.status == "failed" and job.attempts == 3 and "database was locked" in job.error["message"]


def test_a_refused_use_case_fails_the_job_with_its_own_message(tmp_path):
    from ecofab.errors import NotFound

    registry = JobRegistry()

    def gone(params, progress):
        raise NotFound("there is no packing session with id 'abc'")

    registry.register(JobKind("scraps", "gone", gone))
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://"), registry=registry)
    upgrade(rt.db)
    job = service.get_job(rt, service.submit_job(rt, "scraps", "gone", {}, owner="local").id, owner=SYSTEM)
    assert job.status == "failed" and job.error["code"] == "not_found" and "abc" in job.error["message"]
    rt.close()


def test_a_bug_in_a_job_shows_what_to_do_and_keeps_the_traceback_in_the_log(tmp_path, caplog):
    registry = JobRegistry()

    def buggy(params, progress):
        raise RuntimeError("(sqlite3.OperationalError) no such column: secret [SQL: SELECT secret FROM users]")

    registry.register(JobKind("scraps", "buggy", buggy))
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://"), registry=registry)
    upgrade(rt.db)
    try:
        with caplog.at_level("ERROR"):
            job = service.get_job(rt, service.submit_job(rt, "scraps", "buggy", {}, owner="local").id, owner=SYSTEM)
        error = job.error
        assert job.status == "failed" and error["code"] == "internal_error"
        shown = error["message"] + (error["detail"] or "")
        assert "SQL" not in shown and "Traceback" not in shown and "secret" not in shown
        reference = error["detail"].split()[-1]
        assert reference in error["message"]
        assert any(reference in r.getMessage() and "SELECT secret" in r.getMessage() for r in caplog.records)
    finally:
        rt.close()


def test_a_stopped_worker_gives_its_job_back_without_using_an_attempt(custom_rt):
    job = service.submit_job(custom_rt, "scraps", "pdf", {}, owner="local")
    with custom_rt.db.session() as s:
        repo = JobRepository(s, SYSTEM)
        rec = repo.get(job.id)
        # as if a worker had claimed it (attempt 2 of a re-run) and was then stopped with SIGTERM
        from ecofab.store.models import JobRecord

        s.query(JobRecord).filter_by(id=job.id).update({"status": "running", "worker_id": "w1", "attempt_id": "a1",
                                                        "attempts": 2})
    with custom_rt.db.session() as s:
        assert JobRepository(s, SYSTEM).requeue(job.id, "a1", "re-queued: its worker was stopped",
                                              refund_attempt=True)
    with custom_rt.db.session() as s:
        rec = JobRepository(s, SYSTEM).get(job.id)
        assert rec.status == "queued" and rec.attempts == 1


def test_a_time_limit_turned_into_another_error_by_a_library_is_still_the_time_limit(custom_rt):
    job = service.submit_job(custom_rt, "scraps", "alarm", {}, owner="local")
    job = service.get_job(custom_rt, job.id, owner=SYSTEM)
    assert job.status == "failed" and job.error["code"] == "time_limit"


def test_a_heartbeat_reaps_only_after_a_whole_stale_bound_of_landed_beats(custom_rt, monkeypatch):
    import time

    from ecofab.jobs.worker import WorkerIdentity, _Heartbeat

    reaped = []
    monkeypatch.setattr("ecofab.jobs.worker.reap_stale_jobs", lambda rt: reaped.append(rt))
    beat = _Heartbeat(custom_rt, WorkerIdentity("w-reap", "host", 1, "memory"))
    beat.beat()  # the first beat after start (or after a failed one): every other worker may still be catching up
    assert reaped == [] and beat.healthy_since is not None
    beat.healthy_since = time.monotonic() - custom_rt.settings.stale_after_s - 1  # beating for longer than the bound
    beat.beat()
    assert reaped == [custom_rt]
