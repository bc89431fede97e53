"""All SQL on the ``jobs``, ``job_files`` and ``workers`` tables.

State changes are conditional UPDATEs (``... WHERE status = 'running' AND attempt_id = :mine``), so
a web process, several workers and the stale-job reaper can race without double-running a job or
overwriting each other's decision. Every write of a running job (progress, partial results, the result, the
status, the heartbeat) names its attempt: a process whose attempt was handed on writes nothing (the fence).

A repository sees the rows of the owner it was built with (``store.owner``): a user's, or every row for SYSTEM.
Its answers are :class:`Job` and :class:`~ecofab.store.blobs.StoredFile` values, detached from the transaction.
"""

from __future__ import annotations

import builtins
import dataclasses
import uuid
from dataclasses import dataclass
from datetime import datetime, timedelta
from typing import Any, cast

from sqlalchemy import CursorResult, delete, func, select, update
from sqlalchemy.orm import Session

from .blobs import StoredFile
from .database import as_utc
from .found import existing
from .models import TERMINAL_STATUSES, BlobRecord, JobFile, JobRecord, WorkerRecord, utcnow
from .owner import Owner, check_owner, new_row_owner, owner_filter, sees

__all__ = ["Job", "JobRepository", "Worker", "WorkerRepository"]


@dataclass(frozen=True)
class Job:
    """A job as the use cases, the API and the workers see it: a copy of its row at one moment."""

    id: str
    tool: str
    kind: str
    owner: str
    params: dict[str, Any]
    status: str
    progress: float
    message: str
    result: dict[str, Any] | None
    partial: dict[str, Any] | None
    error: dict[str, Any] | None
    attempts: int
    max_attempts: int
    time_limit_s: float
    cancel_requested: bool
    worker_id: str | None
    attempt_id: str | None
    version: int
    created_at: datetime | None
    started_at: datetime | None
    finished_at: datetime | None
    heartbeat_at: datetime | None
    updated_at: datetime | None

    @classmethod
    def of(cls, record: JobRecord) -> Job:
        values = {f.name: getattr(record, f.name) for f in dataclasses.fields(cls)}
        for when in ("created_at", "started_at", "finished_at", "heartbeat_at", "updated_at"):
            values[when] = as_utc(values[when])
        values["params"] = dict(values["params"] or {})
        values["cancel_requested"] = bool(values["cancel_requested"])
        return cls(**values)


class JobRepository:
    def __init__(self, session: Session, owner: Owner) -> None:
        self.session, self.owner = session, check_owner(owner)

    def add(self, *, tool: str, kind: str, params: dict[str, Any], time_limit_s: float, max_attempts: int = 1,
            owner: str | None = None, job_id: str | None = None, message: str = "waiting for a worker") -> Job:
        """Record a new queued job (``owner``: whose; else this repository's owner's)."""
        record = JobRecord(id=job_id or uuid.uuid4().hex, tool=tool, kind=kind, owner=new_row_owner(self.owner, owner),
                           params=params, status="queued", progress=0.0, message=message, attempts=0,
                           max_attempts=max_attempts, time_limit_s=time_limit_s, cancel_requested=False, version=1)
        self.session.add(record)
        self.session.flush()
        return Job.of(record)

    def _record(self, job_id: str) -> JobRecord | None:
        job = self.session.get(JobRecord, job_id)
        return job if job is not None and sees(self.owner, job.owner) else None

    def get(self, job_id: str) -> Job | None:
        """The job, if this repository's owner may see it: another user's job is not found."""
        record = self._record(job_id)
        return None if record is None else Job.of(record)

    def load(self, job_id: str) -> Job:
        """The job, or :class:`~ecofab.errors.NotFound` (another user's job as much as a missing one)."""
        return existing(self, job_id, "job")

    def list(self, *, tool: str | None = None, status: str | None = None, limit: int = 50) -> builtins.list[Job]:
        q = (select(JobRecord).where(*owner_filter(JobRecord.owner, self.owner))
             .order_by(JobRecord.created_at.desc()).limit(limit))
        if tool:
            q = q.where(JobRecord.tool == tool)
        if status:
            q = q.where(JobRecord.status == status)
        return [Job.of(r) for r in self.session.scalars(q)]

    def versions(self, job_ids: builtins.list[str]) -> dict[str, int]:
        """The current version of each of ``job_ids`` that still exists (of every owner: by id)."""
        q = select(JobRecord.id, JobRecord.version).where(JobRecord.id.in_(job_ids),
                                                           *owner_filter(JobRecord.owner, self.owner))
        return {job_id: int(version) for job_id, version in self.session.execute(q).all()}

    def fail_unqueued(self, job_id: str, reason: str) -> bool:
        """A job whose queue message could not be sent: failed, if it is still queued (nothing took it)."""
        return self._update(job_id, [JobRecord.status == "queued"], status="failed", message="could not be queued",
                            error={"code": "queue_unavailable", "message": reason, "detail": None})

    def _update(self, job_id: str, where: builtins.list[Any], **values: Any) -> bool:
        values.setdefault("updated_at", utcnow())
        stmt = (update(JobRecord).where(JobRecord.id == job_id, *owner_filter(JobRecord.owner, self.owner), *where)
                .values(version=JobRecord.version + 1, **values))
        return cast(CursorResult, self.session.execute(stmt)).rowcount == 1

    def claim(self, job_id: str, worker_id: str) -> str | None:
        """Move a queued job to running for ``worker_id``; the new attempt's token (every later write of this attempt
        names it), or None if the job is not queued any more."""
        now, attempt_id = utcnow(), uuid.uuid4().hex
        if self._update(job_id, [JobRecord.status == "queued"], status="running", worker_id=worker_id,
                        attempt_id=attempt_id, started_at=now, heartbeat_at=now, attempts=JobRecord.attempts + 1,
                        message="started"):
            return attempt_id
        return None

    @staticmethod
    def _ours(attempt_id: str) -> builtins.list[Any]:
        """The fence: the job still runs this attempt (not ended, not handed on, not re-claimed)."""
        return [JobRecord.status == "running", JobRecord.attempt_id == attempt_id]

    def record_progress(self, job_id: str, attempt_id: str, fraction: float, message: str,
                        partial: dict | None = None) -> bool:
        # no heartbeat here: the heartbeat is the supervising worker's alone, so a worker that stopped is seen as
        # stopped even while the job's own process still reports
        values: dict[str, Any] = {"progress": fraction, "message": message}
        if partial is not None:
            values["partial"] = partial
        return self._update(job_id, self._ours(attempt_id), **values)

    def cancel_requested(self, job_id: str) -> bool:
        return bool(self.session.scalar(select(JobRecord.cancel_requested).where(JobRecord.id == job_id)))

    def attempt_state(self, job_id: str) -> tuple[str, str | None, bool] | None:
        """(status, attempt_id, cancel_requested) of a job, or None if it is gone: what a supervisor polls."""
        row = self.session.execute(select(JobRecord.status, JobRecord.attempt_id, JobRecord.cancel_requested)
                                   .where(JobRecord.id == job_id)).first()
        return None if row is None else (row[0], row[1], bool(row[2]))

    def finish(self, job_id: str, attempt_id: str, status: str, *, result: dict | None = None,
               error: dict | None = None, message: str = "", progress: float | None = None) -> bool:
        """End the running attempt ``attempt_id``; False if it was handed on (or ended) meanwhile."""
        assert status in TERMINAL_STATUSES
        values: dict[str, Any] = {"status": status, "result": result, "error": error, "message": message,
                                  "finished_at": utcnow()}
        if progress is not None:
            values["progress"] = progress
        return self._update(job_id, self._ours(attempt_id), **values)

    def requeue(self, job_id: str, attempt_id: str, message: str, refund_attempt: bool = False) -> bool:
        """Back to the queue; ``refund_attempt``: the attempt does not count (its worker was stopped)."""
        extra = {"attempts": JobRecord.attempts - 1} if refund_attempt else {}
        return self._update(job_id, self._ours(attempt_id), status="queued", worker_id=None, attempt_id=None,
                            heartbeat_at=None, message=message, **extra)

    def cancel_queued(self, job_id: str) -> bool:
        return self._update(job_id, [JobRecord.status == "queued"], status="cancelled",
                            finished_at=utcnow(), message="cancelled before it started")

    def request_cancel(self, job_id: str) -> bool:
        return self._update(job_id, [JobRecord.status == "running"], cancel_requested=True,
                            message="cancelling…")

    def fail_stale(self, job_id: str, cutoff: datetime, status: str, error: dict | None, message: str) -> bool:
        return self._update(job_id, [JobRecord.status == "running", JobRecord.heartbeat_at < cutoff],
                            status=status, error=error, message=message, finished_at=utcnow())

    def requeue_stale(self, job_id: str, cutoff: datetime, message: str) -> bool:
        return self._update(job_id, [JobRecord.status == "running", JobRecord.heartbeat_at < cutoff],
                            status="queued", worker_id=None, attempt_id=None, heartbeat_at=None, message=message)

    def stale_running(self, cutoff: datetime, limit: int = 100) -> builtins.list[Job]:
        q = (select(JobRecord).where(JobRecord.status == "running", JobRecord.heartbeat_at < cutoff,
                                     *owner_filter(JobRecord.owner, self.owner)).limit(limit))
        return [Job.of(r) for r in self.session.scalars(q)]

    def note_requeued(self, job_id: str, message: str) -> bool:
        return self._update(job_id, [JobRecord.status == "queued"], message=message)

    def queued_before(self, cutoff: datetime, limit: int = 1000) -> builtins.list[Job]:
        """Jobs waiting in the queue since before ``cutoff`` (unchanged since)."""
        q = (select(JobRecord).where(JobRecord.status == "queued", JobRecord.updated_at < cutoff,
                                     *owner_filter(JobRecord.owner, self.owner))
             .order_by(JobRecord.created_at).limit(limit))
        return [Job.of(r) for r in self.session.scalars(q)]

    def touch(self, job_id: str, attempt_id: str) -> bool:
        """The attempt's heartbeat; False once the attempt is not the job's any more (the supervisor stops it)."""
        # the heartbeat alone does not bump the version: nothing a viewer sees has changed
        stmt = update(JobRecord).where(JobRecord.id == job_id, *self._ours(attempt_id)).values(heartbeat_at=utcnow())
        return cast(CursorResult, self.session.execute(stmt)).rowcount == 1

    def add_file(self, job_id: str, name: str, blob_id: str) -> None:
        self.session.add(JobFile(job_id=job_id, name=name, blob_id=blob_id))

    def files(self, job_id: str) -> dict[str, StoredFile]:
        """The files of a job this owner may see (none of another user's job)."""
        q = (select(JobFile.name, BlobRecord).join(BlobRecord, BlobRecord.id == JobFile.blob_id)
             .join(JobRecord, JobRecord.id == JobFile.job_id)
             .where(JobFile.job_id == job_id, *owner_filter(JobRecord.owner, self.owner)))
        return {name: StoredFile.of(blob) for name, blob in self.session.execute(q)}

    def count_by_status(self) -> dict[str, int]:
        """How many of this owner's jobs are in each status (every user's for SYSTEM)."""
        q = (select(JobRecord.status, func.count()).where(*owner_filter(JobRecord.owner, self.owner))
             .group_by(JobRecord.status))
        return {status: n for status, n in self.session.execute(q)}


@dataclass(frozen=True)
class Worker:
    """A worker process as it last reported itself."""

    id: str
    hostname: str
    pid: int
    queue: str
    started_at: datetime | None
    heartbeat_at: datetime | None = None
    current_job_id: str | None = None


class WorkerRepository:
    def __init__(self, session: Session) -> None:
        self.session = session

    def beat(self, worker: Worker, current_job_id: str | None) -> None:
        now = utcnow()
        found = cast(CursorResult, self.session.execute(update(WorkerRecord).where(WorkerRecord.id == worker.id)
                                     .values(heartbeat_at=now, current_job_id=current_job_id))).rowcount
        if not found:
            self.session.merge(WorkerRecord(id=worker.id, hostname=worker.hostname, pid=worker.pid,
                                            queue=worker.queue, started_at=worker.started_at,
                                            heartbeat_at=now, current_job_id=current_job_id))

    def remove(self, worker_id: str) -> None:
        self.session.execute(delete(WorkerRecord).where(WorkerRecord.id == worker_id))

    def live_count(self, stale_after_s: float) -> int:
        cutoff = utcnow() - timedelta(seconds=stale_after_s)
        return self.session.scalar(select(func.count()).select_from(WorkerRecord)
                                   .where(WorkerRecord.heartbeat_at >= cutoff)) or 0

    def idle_count(self, stale_after_s: float) -> int:
        """Live workers that hold no job (an idle-looking worker while jobs wait is a stalled queue)."""
        cutoff = utcnow() - timedelta(seconds=stale_after_s)
        return self.session.scalar(select(func.count()).select_from(WorkerRecord)
                                   .where(WorkerRecord.heartbeat_at >= cutoff,
                                          WorkerRecord.current_job_id.is_(None))) or 0

    def get(self, worker_id: str) -> Worker | None:
        r = self.session.get(WorkerRecord, worker_id)
        return None if r is None else Worker(id=r.id, hostname=r.hostname, pid=r.pid, queue=r.queue,
                                             started_at=as_utc(r.started_at), heartbeat_at=as_utc(r.heartbeat_at),
                                             current_job_id=r.current_job_id)

    def forget_dead(self, older_than_s: float) -> int:
        cutoff = utcnow() - timedelta(seconds=older_than_s)
        stmt = delete(WorkerRecord).where(WorkerRecord.heartbeat_at < cutoff)
        return cast(CursorResult, self.session.execute(stmt)).rowcount
