"""Running one job in a worker: claim it, call its kind's function, record how it ended.

In a worker process each attempt runs in a child process of its own, forked by the worker, which supervises it:
the worker's heartbeat thread keeps beating whatever the job's code does (a solver holding the GIL in native code
for a minute starved a heartbeat thread in the same process: its job was taken for dead and run twice at once,
issue 34), and the supervisor can end the child — on cancel, past the hard time limit, or once the attempt was
handed on — which no thread inside the job's process could. Jobs that run inside the submitting call (the
``memory://`` queue of the tests and of one-shot commands) stay in that process.
"""

from __future__ import annotations

import json
import logging
import os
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
from ..store.owner import SYSTEM
from .errors import JobCancelled, JobError, JobInputError, JobTimeLimitExceeded, RetryableJobError
from .progress import ProgressReporter
from .registry import JobContext, JobOutput, UnknownJobKind

if TYPE_CHECKING:
    from ..runtime import Runtime

__all__ = ["RunningJob", "execute_job"]

#: exit code of a job's process whose job asked to be retried (the supervisor re-queues it: only it enqueues)
EXIT_RETRY = 75
#: how often a supervisor looks at its job's row (cancel, hand-over) and at its child
SUPERVISE_POLL_S = 0.2

log = logging.getLogger(__name__)


@dataclass
class RunningJob:
    """What the worker's heartbeat thread needs to know about the job in hand."""

    job_id: str
    deadline: float  # time.monotonic() seconds
    time_limit_s: float
    #: the attempt's token (``jobs.attempt_id``): the heartbeat writes only while the row still names it
    attempt_id: str = ""
    #: the job's own process, when it runs in one (the supervisor's child)
    pid: int | None = None


@dataclass(frozen=True)
class _Attempt:
    """One claimed attempt of a job: everything its process needs, read once at the claim."""

    job_id: str
    attempt_id: str
    tool: str
    kind: str
    params: dict[str, Any]
    owner: str
    attempts: int
    max_attempts: int
    time_limit: float
    deadline: float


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
    with rt.uow(SYSTEM) as uow:  # a worker acts on whoever's job it was handed, by id
        attempt_id = uow.jobs.claim(job_id, rt.worker_id)
        if attempt_id is None:
            log.info("job %s is not queued any more; skipped", job_id)
            return
        job = uow.jobs.get(job_id)
        uow.commit()
    if job is None:  # deleted between the claim and the read
        log.info("job %s vanished after it was claimed; skipped", job_id)
        return
    attempt = _Attempt(job_id, attempt_id, job.tool, job.kind, dict(job.params), job.owner, job.attempts,
                       job.max_attempts, job.time_limit_s, time.monotonic() + job.time_limit_s)
    log.info("job %s (%s/%s) attempt %d of %d started by %s", job_id, attempt.tool, attempt.kind, attempt.attempts,
             attempt.max_attempts, rt.worker_id)
    try:
        kind = rt.registry.get(attempt.tool, attempt.kind)
    except UnknownJobKind as exc:
        _finish(rt, attempt, "failed", error=_error("unknown_kind", f"{exc}. Is this worker running an older ecofab?"))
        return
    if rt.supervise:
        _supervise(rt, attempt, kind)
        return
    rt.running = RunningJob(job_id, attempt.deadline, attempt.time_limit, attempt_id)
    try:
        retry = _run_attempt(rt, attempt, kind)
    except KeyboardInterrupt:
        # the process is being stopped hard (SIGTERM): hand the job back rather than lose it
        _hand_back(rt, attempt)
        raise
    finally:
        rt.running = None
    if retry is not None:
        _retry(rt, attempt, retry)


def _finish(rt: Runtime, a: _Attempt, status: str, **fields: Any) -> bool:
    """Record how attempt ``a`` ended, if it is still the job's attempt (the fence); False if refused."""
    with rt.uow(SYSTEM) as uow:
        finished = uow.jobs.finish(a.job_id, a.attempt_id, status, **fields)
        uow.commit()
    if finished:
        return True
    log.warning("job %s attempt %d: the write of its end (%s) was refused: the attempt was handed on or ended "
                "meanwhile", a.job_id, a.attempts, status)
    return False


def _hand_back(rt: Runtime, a: _Attempt) -> None:
    """The worker was stopped (not the job's fault): back to the queue, the attempt given back."""
    with rt.uow(SYSTEM) as uow:
        requeued = uow.jobs.requeue(a.job_id, a.attempt_id, "re-queued: its worker was stopped", refund_attempt=True)
        uow.commit()
    if requeued:
        rt.queue.enqueue(a.job_id)


def _retry(rt: Runtime, a: _Attempt, reason: str) -> None:
    """A passing failure: re-queued while attempts remain, else failed."""
    if a.attempts < a.max_attempts:
        with rt.uow(SYSTEM) as uow:
            requeued = uow.jobs.requeue(a.job_id, a.attempt_id, f"retrying after: {reason}")
            uow.commit()
        if requeued:
            rt.queue.enqueue(a.job_id)
    else:
        _finish(rt, a, "failed",
                error=_error(RetryableJobError.code, f"{reason} (gave up after {a.attempts} attempts)"))


def _run_attempt(rt: Runtime, a: _Attempt, kind: Any) -> str | None:
    """Call the kind's function and record how it ended (every write fenced by the attempt's token).

    Returns the reason when the job asked to be retried (the caller re-queues it), else None.
    """
    job_id, time_limit = a.job_id, a.time_limit
    progress = ProgressReporter(rt.db, job_id, a.attempt_id, deadline=a.deadline, time_limit_s=time_limit,
                                throttle_s=rt.settings.progress_throttle_s)
    try:
        with _alarm(max(0.001, a.deadline - time.monotonic())):
            if kind.with_context:
                # the job runs as whoever submitted it: what it reads and stores is theirs (store.owner)
                out = kind.run(a.params, progress, JobContext(job_id, rt.db, rt.blobs, a.owner))
            else:
                out = kind.run(a.params, progress)
        data, files = _split_output(out)
        try:
            json.dumps(data)  # fail here, clearly, rather than at the database driver
        except (TypeError, ValueError) as exc:
            raise JobError(f"the job's result could not be stored: it is not JSON ({exc})") from None
        with rt.uow(SYSTEM) as uow:
            names = {}
            for name, (content, media_type) in files.items():
                blob = uow.blobs.put(content, filename=name, media_type=media_type, owner=a.owner)
                uow.jobs.add_file(job_id, name, blob.id)
                names[name] = {"size": blob.size, "media_type": media_type}
            if names:
                data = {**data, "files": names}
            if not uow.jobs.finish(job_id, a.attempt_id, "succeeded", result=data, message="done", progress=1.0):
                raise JobCancelled("this attempt was handed on before its result could be recorded (refused)")
            uow.commit()
    except JobCancelled as exc:
        _finish(rt, a, "cancelled", message=str(exc))
    except JobTimeLimitExceeded:
        _finish(rt, a, "failed", error=_time_limit_error(time_limit))
    except RetryableJobError as exc:
        return str(exc)
    except (JobInputError, JobError) as exc:
        _finish(rt, a, "failed", error=_error(exc.code, str(exc)))
    except ApiError as exc:  # a use case refused (a session deleted meanwhile …): its message is for people
        _finish(rt, a, "failed", error=_error(exc.code, exc.detail))
    except Exception as exc:
        if _raised_by(exc, JobTimeLimitExceeded):
            # the alarm went off inside a library (a database write of a progress report, say) that turned it
            # into an error of its own while it cleaned up: it is still the time limit, not a bug
            _finish(rt, a, "failed", error=_time_limit_error(time_limit))
            return None
        # a bug, not the input: the traceback (which may hold SQL or paths) goes to the log under a reference,
        # the person gets what happened and what to do
        reference = uuid.uuid4().hex[:10]
        log.error("job %s (%s/%s) raised [ref %s]\n%s", job_id, a.tool, a.kind, reference,
                  "".join(traceback.format_exception(exc)))
        _finish(rt, a, "failed", error=_error(
            "internal_error", "The job stopped on an error in ecofab itself, not in your input. It was logged; try "
                              f"again, and if it happens again report it with the reference {reference}.",
            f"reference {reference}"))
    return None


# -- the job in a child process, supervised --------------------------------------------------------------------

#: held by a worker's heartbeat thread while it uses the database, and by the supervisor while it forks a job's
#: process: a fork while the other thread is inside SQLite (its process-wide mutexes) or the connection pool copies
#: a held lock into the child, which then waits on it for ever (seen under load in CI: a job's process that never
#: wrote its first progress and ran out its 330 s)
FORK_LOCK = threading.Lock()


def _libc() -> Any:
    """libc, opened once in the worker (before any fork): a dlopen in a forked child could wait on the loader's lock
    that another thread of the parent held at the fork."""
    global _LIBC
    if _LIBC is None:
        import ctypes

        try:
            _LIBC = ctypes.CDLL("libc.so.6", use_errno=True)
        except OSError:  # not Linux
            _LIBC = False
    return _LIBC


_LIBC: Any = None


def _die_with_supervisor(supervisor_pid: int) -> None:
    """The job's process is killed when its supervisor ends, however it ends (even SIGKILL): no orphan attempt keeps
    computing, or writing, after the worker that answered for it is gone."""
    libc = _libc()
    if libc:  # not Linux: the reaper's fence still refuses what an orphan writes
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    if os.getppid() != supervisor_pid:  # the supervisor died before the line above took effect
        os._exit(1)


def _child(rt: Runtime, a: _Attempt, kind: Any, supervisor_pid: int, note: int) -> None:
    """The body of a job's process (never returns). ``note``: the pipe that tells the supervisor why to retry."""
    code = 1
    try:
        # Ctrl-C reaches the whole process group: the job ignores it, its supervisor decides (SIGINT lets it finish);
        # SIGTERM ends it at once (the supervisor hands the job back)
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_DFL)
        _die_with_supervisor(supervisor_pid)
        rt.running, rt.heartbeat = None, None  # the heartbeat thread stayed in the supervisor (fork copies one thread)
        retry = _run_attempt(rt, a, kind)
        code = EXIT_RETRY if retry is not None else 0
        if retry is not None:  # a few hundred bytes: the pipe's buffer holds them without a reader
            os.write(note, retry.encode("utf-8", "replace")[:4000])
    except BaseException:  # noqa: BLE001 — whatever happens, the process ends here, never back in huey's loop
        log.exception("job %s: its process failed outside the job", a.job_id)
    finally:
        logging.shutdown()
        os._exit(code)


def _kill(pid: int) -> int | None:
    """SIGKILL the job's process and reap it; its wait status (None if it was already reaped)."""
    try:
        os.kill(pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    try:
        return os.waitpid(pid, 0)[1]
    except ChildProcessError:
        return None


def _supervise(rt: Runtime, a: _Attempt, kind: Any) -> None:
    """Run attempt ``a`` in a forked child and watch it until it ends; stop it on cancel, past the hard limit, or
    once the attempt was handed on; record what the child could not."""
    parent = os.getpid()
    _libc()
    try:
        note_r, note_w = os.pipe()
        with FORK_LOCK:
            pid = os.fork()
    except OSError as exc:  # out of processes or memory: not the job's fault; another worker may have room
        log.error("job %s: could not start its process (%s)", a.job_id, exc)
        _retry(rt, a, f"its process could not be started ({exc})")
        return
    if pid == 0:
        os.close(note_r)
        _child(rt, a, kind, parent, note_w)
    os.close(note_w)
    rt.running = RunningJob(a.job_id, a.deadline, a.time_limit, a.attempt_id, pid)
    try:
        _watch(rt, a, pid, note_r)
    except KeyboardInterrupt:
        # the worker is being stopped hard (SIGTERM): the job's process with it, and the job handed back
        _kill(pid)
        _hand_back(rt, a)
        raise
    finally:
        rt.running = None
        os.close(note_r)


def _watch(rt: Runtime, a: _Attempt, pid: int, note: int) -> None:
    # past the soft limit (the alarm inside the job) by this much, the job is stuck where the alarm cannot reach
    # (inside C code): its process is ended
    grace = max(5.0, 0.1 * a.time_limit)
    while True:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            _ended(rt, a, status, note)
            return
        try:
            with rt.uow(SYSTEM) as uow:
                state = uow.jobs.attempt_state(a.job_id)
        except Exception:  # noqa: BLE001 — a database hiccup: the job goes on; look again at the next poll
            log.exception("job %s: could not read its state; trying again", a.job_id)
            time.sleep(SUPERVISE_POLL_S)
            continue
        if state is None or state[0] != "running" or state[1] != a.attempt_id:
            if state is not None and state[1] == a.attempt_id:
                # the child recorded the end itself and is exiting: reap it
                _ended(rt, a, _wait_briefly(pid), note)
                return
            # handed on (the reaper judged this worker dead: it was stopped, or cut off) or deleted: stop the work
            log.warning("job %s attempt %d was handed on while it ran; its process %d is stopped and anything it "
                        "would still write is refused", a.job_id, a.attempts, pid)
            _kill(pid)
            return
        if state[2]:
            _kill(pid)
            _finish(rt, a, "cancelled", message="cancelled on request")
            return
        if time.monotonic() > a.deadline + grace:
            _kill(pid)
            _finish(rt, a, "failed", message="stopped", error={"code": "time_limit", "message": (
                f"The job ran longer than its limit of {a.time_limit:g} s and did not stop, so its process was "
                "ended. Try a smaller input or looser settings."), "detail": None})
            return
        time.sleep(SUPERVISE_POLL_S)


def _wait_briefly(pid: int, timeout_s: float = 5.0) -> int | None:
    """The child's wait status once it exits by itself within ``timeout_s``, else after SIGKILL."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        done, status = os.waitpid(pid, os.WNOHANG)
        if done:
            return status
        time.sleep(0.02)
    return _kill(pid)


def _ended(rt: Runtime, a: _Attempt, status: int | None, note: int) -> None:
    """The job's process has exited: re-queue a retry it asked for; record a death it could not."""
    code = os.waitstatus_to_exitcode(status) if status is not None else None
    if code == EXIT_RETRY:
        _retry(rt, a, os.read(note, 4096).decode("utf-8", "replace") or "a passing failure")
        return
    with rt.uow(SYSTEM) as uow:
        state = uow.jobs.attempt_state(a.job_id)
    if state is None or state[0] != "running" or state[1] != a.attempt_id:
        return  # recorded by the child, or handed on
    how = f"signal {-code}" if code is not None and code < 0 else f"exit status {code}"
    # killed from outside (the kernel's out-of-memory killer, most often) or crashed in native code: like a lost
    # worker, it is tried again while attempts remain
    log.error("job %s attempt %d: its process %d ended (%s) without recording an end", a.job_id, a.attempts,
              os.getpid(), how)
    if a.attempts < a.max_attempts:
        with rt.uow(SYSTEM) as uow:
            requeued = uow.jobs.requeue(a.job_id, a.attempt_id,
                                        f"re-queued: its process ended ({how}) on attempt {a.attempts}")
            uow.commit()
        if requeued:
            rt.queue.enqueue(a.job_id)
        return
    _finish(rt, a, "failed", error=_error(
        "process_died", f"The job's process ended ({how}) without finishing, on attempt {a.attempts} of "
                        f"{a.max_attempts}, so it was given up. This is most often a lack of memory: try a smaller "
                        "input.", how))
