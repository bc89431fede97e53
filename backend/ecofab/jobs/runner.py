"""Running one job in a worker: claim it, call its kind's function, record how it ended."""

from __future__ import annotations

import json
import logging
import signal
import threading
import time
import traceback
import uuid
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..errors import ApiError
from ..store.job_repository import JobRepository
from ..store.owner import acting_as
from .errors import JobCancelled, JobError, JobInputError, JobTimeLimitExceeded, RetryableJobError
from .progress import ProgressReporter
from .registry import JobContext, JobOutput, UnknownJobKind

if TYPE_CHECKING:
    from ..runtime import Runtime

__all__ = ["RunningJob", "execute_job"]

log = logging.getLogger(__name__)


@dataclass
class RunningJob:
    """What the worker's heartbeat thread needs to know about the job in hand."""

    job_id: str
    deadline: float  # time.monotonic() seconds
    time_limit_s: float


@contextmanager
def _alarm(seconds: float) -> Iterator[None]:
    """Interrupt Python code that overruns ``seconds`` (main thread only; elsewhere a no-op).

    Code stuck inside a C call is not interrupted by this; the heartbeat thread's hard limit
    ends such a worker process instead.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def _on_alarm(signum: int, frame: Any) -> None:
        raise JobTimeLimitExceeded(f"ran past its time limit of {seconds:g} s")

    previous = signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _error(code: str, message: str, detail: str | None = None) -> dict[str, Any]:
    return {"code": code, "message": message, "detail": detail}


def _split_output(out: Mapping[str, Any] | JobOutput | None) -> tuple[dict[str, Any], Mapping[str, tuple[bytes, str]]]:
    if out is None:
        return {}, {}
    if isinstance(out, JobOutput):
        return dict(out.data), out.files
    if isinstance(out, Mapping):
        return dict(out), {}
    raise TypeError(f"a job function must return a dict or JobOutput, not {type(out).__name__}")


def _time_limit_error(time_limit: float) -> dict[str, Any]:
    return _error("time_limit", f"The job ran longer than its limit of {time_limit:g} s and was stopped. "
                                "Try a smaller input or looser settings.")


def _raised_by(exc: BaseException, kind: type[BaseException]) -> bool:
    """Whether ``exc`` is ``kind`` or was raised while handling one, or because of one (its context chain)."""
    seen: set[int] = set()
    cur: BaseException | None = exc
    while cur is not None and id(cur) not in seen:
        if isinstance(cur, kind):
            return True
        seen.add(id(cur))
        cur = cur.__cause__ or cur.__context__
    return False


def execute_job(rt: Runtime, job_id: str) -> None:
    """Run job ``job_id`` to its end, unless it is no longer queued (cancelled, or taken).

    Idempotent against duplicate delivery: the claim is a conditional UPDATE, so a second
    delivery of the same id finds the job not queued and returns.
    """
    worker_id = rt.worker_id
    with rt.db.session() as s:
        repo = JobRepository(s)
        if not repo.claim(job_id, worker_id):
            log.info("job %s is not queued any more; skipped", job_id)
            return
        job = repo.get(job_id)
        if job is None:  # deleted between the claim and the read
            log.info("job %s vanished after it was claimed; skipped", job_id)
            return
        tool, kind_name, params, owner = job.tool, job.kind, dict(job.params or {}), job.owner
        attempts, max_attempts, time_limit = job.attempts, job.max_attempts, job.time_limit_s

    def finish(status: str, **fields: Any) -> None:
        with rt.db.session() as s:
            if not JobRepository(s).finish(job_id, worker_id, status, **fields):
                log.warning("job %s was taken from this worker before it ended (%s not recorded)", job_id, status)

    try:
        kind = rt.registry.get(tool, kind_name)
    except UnknownJobKind as exc:
        finish("failed", error=_error("unknown_kind", f"{exc}. Is this worker running an older ecofab?"))
        return

    deadline = time.monotonic() + time_limit
    progress = ProgressReporter(rt.db, job_id, worker_id, deadline=deadline, time_limit_s=time_limit,
                                throttle_s=rt.settings.progress_throttle_s)
    rt.running = RunningJob(job_id, deadline, time_limit)
    try:
        # the job runs as whoever submitted it: what it reads and stores is theirs (store.owner)
        with _alarm(time_limit), acting_as(owner):
            if kind.with_context:
                out = kind.run(params, progress, JobContext(job_id, rt.db, rt.blobs))
            else:
                out = kind.run(params, progress)
        data, files = _split_output(out)
        try:
            json.dumps(data)  # fail here, clearly, rather than at the database driver
        except (TypeError, ValueError) as exc:
            raise JobError(f"the job's result could not be stored: it is not JSON ({exc})") from None
        with rt.db.session() as s:
            repo = JobRepository(s)
            names = {}
            for name, (content, media_type) in files.items():
                blob = rt.blobs.put(s, content, filename=name, media_type=media_type)
                repo.add_file(job_id, name, blob)
                names[name] = {"size": blob.size, "media_type": media_type}
            if names:
                data = {**data, "files": names}
            if not repo.finish(job_id, worker_id, "succeeded", result=data, message="done", progress=1.0):
                raise JobCancelled("taken over before it could be recorded")
    except JobCancelled as exc:
        finish("cancelled", message=str(exc))
    except JobTimeLimitExceeded:
        finish("failed", error=_time_limit_error(time_limit))
    except RetryableJobError as exc:
        if attempts < max_attempts:
            with rt.db.session() as s:
                requeued = JobRepository(s).requeue(job_id, worker_id, f"retrying after: {exc}")
            if requeued:
                rt.queue.enqueue(job_id)
        else:
            finish("failed", error=_error(exc.code, f"{exc} (gave up after {attempts} attempts)"))
    except (JobInputError, JobError) as exc:
        finish("failed", error=_error(exc.code, str(exc)))
    except ApiError as exc:  # a use case refused (a session deleted meanwhile …): its message is for people
        finish("failed", error=_error(exc.code, exc.detail))
    except KeyboardInterrupt:
        # the worker is being stopped hard (SIGTERM): hand the job back rather than lose it
        with rt.db.session() as s:  # the stop is not the job's fault: the attempt is given back
            requeued = JobRepository(s).requeue(job_id, worker_id, "re-queued: its worker was stopped",
                                                refund_attempt=True)
        if requeued:
            rt.queue.enqueue(job_id)
        raise
    except Exception as exc:
        if _raised_by(exc, JobTimeLimitExceeded):
            # the alarm went off inside a library (a database write of a progress report, say) that turned it
            # into an error of its own while it cleaned up: it is still the time limit, not a bug
            finish("failed", error=_time_limit_error(time_limit))
            return
        # a bug, not the input: the traceback (which may hold SQL or paths) goes to the log under a reference,
        # the person gets what happened and what to do
        reference = uuid.uuid4().hex[:10]
        log.error("job %s (%s/%s) raised [ref %s]\n%s", job_id, tool, kind_name, reference,
                  "".join(traceback.format_exception(exc)))
        finish("failed", error=_error(
            "internal_error", "The job stopped on an error in ecofab itself, not in your input. It was logged; try "
                              f"again, and if it happens again report it with the reference {reference}.",
            f"reference {reference}"))
    finally:
        rt.running = None
