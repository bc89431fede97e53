"""Use cases of the job system, shared by the REST API and the CLI.

Each one is a unit of work (``rt.uow(owner)``: only ``owner``'s jobs are found). A new job is recorded in the
caller's transaction and sent to the queue only after it commits (:class:`JobOrder`), so a worker always finds
the job — and whatever the job names, stored in the same transaction — when its message arrives.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from marshmallow import ValidationError

from ..errors import Conflict, NotFound, ServiceUnavailable, ValidationFailed
from ..store.blobs import StoredFile
from ..store.database import iso_utc
from ..store.job_repository import Job
from ..store.models import TERMINAL_STATUSES
from ..store.owner import SYSTEM, Owner, check_owner
from ..store.unit_of_work import SqlUnitOfWork
from .registry import UnknownJobKind

if TYPE_CHECKING:
    from collections.abc import Callable

    from ..runtime import Runtime
    from ..store.database import Database
    from ..store.unit_of_work import UnitOfWork

__all__ = ["JobOrder", "cancel_job", "get_job", "health", "job_file", "job_view", "kept_job_file", "list_jobs",
           "submit_job"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class JobOrder:
    """A job of one kind for ``owner``: :meth:`record` it inside a use case's unit of work, :meth:`send` it to the
    queue once that has committed.

    ``time_limit_s`` may shorten (never lengthen) the kind's own limit.
    """

    rt: Runtime
    tool: str
    kind: str
    owner: str
    time_limit_s: float | None = None

    def record(self, uow: UnitOfWork, params: dict[str, Any] | None = None) -> str:
        """Validate ``params`` against the kind's schema and add the job, queued, to ``uow`` (not committed: the
        caller commits); its id."""
        if not isinstance(self.owner, str) or not self.owner:  # a job is always someone's: SYSTEM owns no job
            raise TypeError(f"a job's owner is a user name, not {self.owner!r}")
        try:
            kind = self.rt.registry.get(self.tool, self.kind)
        except UnknownJobKind as exc:
            raise ValidationFailed(str(exc), errors={"kind": [f"must be one of: {', '.join(exc.known)}"]}) from None
        params = dict(params or {})
        if kind.params_schema is not None:
            try:
                params = kind.params_schema().load(params)
            except ValidationError as exc:
                raise ValidationFailed(f"the parameters of a {self.tool}/{self.kind} job are not valid",
                                       errors={"params": exc.messages}) from None
        limit = kind.time_limit_s if self.time_limit_s is None else min(float(self.time_limit_s), kind.time_limit_s)
        # a job belongs to whoever submitted it (store.owner): only they see it, and it runs as them
        return uow.jobs.add(tool=self.tool, kind=self.kind, owner=self.owner, params=params,
                            max_attempts=kind.max_attempts, time_limit_s=limit).id

    def send(self, job_id: str) -> Job:
        """Enqueue a recorded job whose transaction has committed; the job as it is now. The queue's server down:
        the job is failed (no orphan "queued" row) and the caller hears 503."""
        try:
            self.rt.queue.enqueue(job_id)
        except Exception as exc:  # the queue's server is down: say so
            log.exception("could not enqueue job %s", job_id)
            with self.rt.uow(self.owner) as uow:
                uow.jobs.fail_unqueued(job_id, str(exc))
                uow.commit()
            raise ServiceUnavailable(f"The job queue ({self.rt.queue.url.split('?')[0]}) cannot be reached: {exc}. "
                                     "Check that it is running, then submit again.") from exc
        return get_job(self.rt, job_id, owner=self.owner)

    def send_view(self, job_id: str) -> dict[str, Any]:
        """:meth:`send`, answered as the job's view (``job_view``)."""
        return job_view(self.send(job_id))


def submit_job(rt: Runtime, tool: str, kind_name: str, params: dict[str, Any] | None = None, *, owner: str,
               time_limit_s: float | None = None) -> Job:
    """Validate ``params`` against the kind's schema, record the job as ``owner``'s, queued, and enqueue it."""
    order = JobOrder(rt, tool, kind_name, owner, time_limit_s)
    with rt.uow(owner) as uow:
        job_id = order.record(uow, params)
        uow.commit()
    return order.send(job_id)


def get_job(rt: Runtime, job_id: str, *, owner: Owner) -> Job:
    """The job, if ``owner`` may see it (404 otherwise, another user's job as much as a missing one)."""
    with rt.uow(owner) as uow:
        return uow.jobs.load(job_id)


def _job_of(db: Database, job_id: str, owner: Owner) -> Job:
    with SqlUnitOfWork(db, owner=owner) as uow:
        return uow.jobs.load(job_id)


def finished_result(db: Database, job_id: str, tool: str, kind: str, what: str, *, owner: Owner) -> dict[str, Any]:
    """The result of a succeeded job of one kind (a layout another use case builds on): 404 for no such job of that
    kind, 409 while it has no result. ``db``: the runtime's or a job context's database."""
    missing = NotFound(f"there is no {what} job with id {job_id!r} (a {tool}.{kind} job)")
    try:
        job = _job_of(db, job_id, owner)
    except NotFound:
        raise missing from None
    if job.tool != tool or job.kind != kind:
        raise missing
    if job.status != "succeeded" or not job.result:
        raise Conflict(f"{what} job {job_id} has no result: it is {job.status}", job_status=job.status)
    return dict(job.result)


def job_params(db: Database, job_id: str, *, owner: Owner) -> dict[str, Any]:
    """The parameters a job was submitted with (404 for no such job)."""
    return dict(_job_of(db, job_id, owner).params)


def list_jobs(rt: Runtime, *, owner: Owner, tool: str | None = None, status: str | None = None,
              limit: int = 50) -> list[Job]:
    with rt.uow(owner) as uow:
        return uow.jobs.list(tool=tool, status=status, limit=limit)


def cancel_job(rt: Runtime, job_id: str, *, owner: Owner) -> Job:
    """Cancel a queued job at once, or a running one within a second or so: its worker polls the flag and ends the
    job's process (a job deep in native code never reaches its next progress report)."""
    with rt.uow(owner) as uow:
        job = uow.jobs.load(job_id)
        if job.status in TERMINAL_STATUSES:
            raise Conflict(f"job {job_id} has already ended ({job.status}); there is nothing to cancel")
        if not uow.jobs.cancel_queued(job_id) and not uow.jobs.request_cancel(job_id):
            raise Conflict(f"job {job_id} ended while it was being cancelled")
        uow.commit()
    return get_job(rt, job_id, owner=owner)


def job_file(rt: Runtime, job_id: str, name: str, *, owner: Owner) -> StoredFile:
    with rt.uow(owner) as uow:
        files = uow.jobs.files(job_id)
    if name not in files:
        raise NotFound(f"job {job_id} has no file named {name!r}; it has: {', '.join(files) or 'none'}")
    return files[name]


def kept_job_file(rt: Runtime, job_id: str, name: str, *, owner: Owner) -> bytes | None:
    """The bytes of a file a job produced, or None when it has none of that name (or is not ``owner``'s)."""
    with rt.uow(owner) as uow:
        blob = uow.jobs.files(job_id).get(name)
    return None if blob is None else rt.blobs.path_for(blob.sha256).read_bytes()


def job_view(job: Job) -> dict[str, Any]:
    """The JSON shape of a job in API answers and ``--json`` CLI output."""
    return {
        "id": job.id, "tool": job.tool, "kind": job.kind, "owner": job.owner, "params": job.params,
        "status": job.status, "progress": job.progress, "message": job.message, "error": job.error,
        "attempts": job.attempts, "max_attempts": job.max_attempts, "time_limit_s": job.time_limit_s,
        "cancel_requested": job.cancel_requested, "worker_id": job.worker_id, "version": job.version,
        "created_at": iso_utc(job.created_at), "started_at": iso_utc(job.started_at),
        "finished_at": iso_utc(job.finished_at), "heartbeat_at": iso_utc(job.heartbeat_at),
        "has_result": job.status == "succeeded", "partial": job.partial,
    }



def _probe(check: Callable[[], object]) -> dict[str, Any]:
    started = time.perf_counter()
    try:
        check()
    except Exception as exc:  # reachability is the question; the reason goes to the caller
        return {"ok": False, "error": f"{type(exc).__name__}: {exc}"[:300]}
    return {"ok": True, "latency_ms": round(1000 * (time.perf_counter() - started), 2)}


def health(rt: Runtime, viewer: Owner | None) -> dict[str, Any]:
    """Version, database and queue reachability, live workers and job counts (``/api/health`` and
    ``ecofab health``).

    ``viewer``: whose job counts are shown — a user's own, every user's for SYSTEM (an admin, the operator's CLI),
    none for None (nobody signed in). The status and its problem judge the whole service, but name no count a
    user could not see.
    """
    from datetime import timedelta

    from .. import __version__
    from ..store.models import utcnow

    if viewer is not None:
        check_owner(viewer)
    database = {"backend": rt.db.engine.dialect.name, **_probe(rt.db.ping)}
    queue = {"backend": rt.queue.url.split(":", 1)[0], **_probe(rt.queue.ping)}
    workers, idle, jobs, every, stalled = 0, 0, {}, {}, 0
    # a job waiting this long while a worker looks idle is a queue that has stopped moving (a lost message, a
    # worker wedged outside a job): health must not read ok (issue 34: jobs waited 98-138 s with "ok")
    stall_after_s = max(2 * rt.settings.stale_after_s, 4 * rt.settings.heartbeat_interval_s)
    if database["ok"]:
        from ..store.database import StorageError

        try:
            with rt.uow(SYSTEM) as uow:
                workers = uow.workers.live_count(rt.settings.stale_after_s)
                idle = uow.workers.idle_count(rt.settings.stale_after_s)
                every = uow.jobs.count_by_status()
                if idle:
                    cutoff = utcnow() - timedelta(seconds=stall_after_s)
                    stalled = len(uow.jobs.queued_before(cutoff, limit=1000))
            if viewer is not None:
                if viewer is SYSTEM:
                    jobs = every
                else:
                    with rt.uow(viewer) as uow:
                        jobs = uow.jobs.count_by_status()
        except StorageError as exc:  # reachable, but not usable: most often a schema never created
            database = {**database, "ok": False,
                        "error": f"the database answers but its tables are not usable ({type(exc).__name__}); "
                                 "run `ecofab db upgrade`"}
    if database["ok"]:
        if queue["ok"]:
            queue["pending"] = rt.queue.pending()
    status = "ok" if database["ok"] and queue["ok"] else "degraded"
    out = {"status": status, "version": __version__, "database": database, "queue": queue,
           "workers": workers, "jobs": jobs, "debug": rt.settings.debug, "mode": rt.settings.mode,
           "allowed_hosts": list(rt.settings.allowed_hosts)}
    every_user = viewer is SYSTEM  # only the system's view may see how many jobs all users have
    if database["ok"] and every.get("queued") and not workers:
        # jobs wait and nothing can take them: say so (an operator's probe should not read "ok")
        out["status"] = "degraded"
        out["problem"] = ((f"{every['queued']} job(s)" if every_user else "jobs are") +
                          " waiting and no live worker: start one (ecofab worker, or ecofab serve)")
    elif database["ok"] and stalled:
        out["status"] = "degraded"
        out["problem"] = ((f"{stalled} job(s) have" if every_user else "jobs have") +
                          f" waited over {stall_after_s:g} s while {idle} worker(s) look idle: the queue is not "
                          "moving (check the workers' logs; restarting them re-delivers the jobs)")
    return out
