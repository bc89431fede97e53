"""All SQL on the ``jobs``, ``job_files`` and ``workers`` tables.

State changes are conditional UPDATEs (``... WHERE status = 'running' AND worker_id = :me``), so
a web process, several workers and the stale-job reaper can race without double-running a job or
overwriting each other's decision.
"""

from __future__ import annotations

import builtins
from datetime import datetime, timedelta
from typing import Any, cast

from sqlalchemy import CursorResult, delete, func, select, update
from sqlalchemy.orm import Session

from .models import TERMINAL_STATUSES, BlobRecord, JobFile, JobRecord, WorkerRecord, utcnow
from .owner import current_owner, visible

__all__ = ["JobRepository", "WorkerRepository"]


class JobRepository:
    def __init__(self, session: Session) -> None:
        self.session = session

    def add(self, job: JobRecord) -> JobRecord:
        self.session.add(job)
        self.session.flush()
        return job

    def get(self, job_id: str) -> JobRecord | None:
        """The job, if the current owner (``store.owner``) may see it: another user's job is not found."""
        job = self.session.get(JobRecord, job_id)
        return job if job is not None and visible(job.owner) else None

    def list(self, *, tool: str | None = None, status: str | None = None, limit: int = 50) -> builtins.list[JobRecord]:
        q = select(JobRecord).order_by(JobRecord.created_at.desc()).limit(limit)
        if current_owner() is not None:
            q = q.where(JobRecord.owner == current_owner())
        if tool:
            q = q.where(JobRecord.tool == tool)
        if status:
            q = q.where(JobRecord.status == status)
        return list(self.session.scalars(q))

    def _update(self, job_id: str, where: builtins.list[Any], **values: Any) -> bool:
        values.setdefault("updated_at", utcnow())
        stmt = (update(JobRecord).where(JobRecord.id == job_id, *where)
                .values(version=JobRecord.version + 1, **values))
        return cast(CursorResult, self.session.execute(stmt)).rowcount == 1

    def claim(self, job_id: str, worker_id: str) -> bool:
        """Move a queued job to running for ``worker_id``; False if it is not queued any more."""
        now = utcnow()
        return self._update(job_id, [JobRecord.status == "queued"], status="running", worker_id=worker_id,
                            started_at=now, heartbeat_at=now, attempts=JobRecord.attempts + 1,
                            message="started")

    def record_progress(self, job_id: str, worker_id: str, fraction: float, message: str,
                        partial: dict | None = None) -> bool:
        values: dict[str, Any] = {"progress": fraction, "message": message, "heartbeat_at": utcnow()}
        if partial is not None:
            values["partial"] = partial
        return self._update(job_id, [JobRecord.status == "running", JobRecord.worker_id == worker_id], **values)

    def cancel_requested(self, job_id: str) -> bool:
        return bool(self.session.scalar(select(JobRecord.cancel_requested).where(JobRecord.id == job_id)))

    def finish(self, job_id: str, worker_id: str, status: str, *, result: dict | None = None,
               error: dict | None = None, message: str = "", progress: float | None = None) -> bool:
        """End a running job owned by ``worker_id``; False if the reaper took it away meanwhile."""
        assert status in TERMINAL_STATUSES
        values: dict[str, Any] = {"status": status, "result": result, "error": error, "message": message,
                                  "finished_at": utcnow()}
        if progress is not None:
            values["progress"] = progress
        return self._update(job_id, [JobRecord.status == "running", JobRecord.worker_id == worker_id], **values)

    def requeue(self, job_id: str, worker_id: str | None, message: str, refund_attempt: bool = False) -> bool:
        """Back to the queue; ``refund_attempt``: the attempt does not count (its worker was stopped)."""
        where = [JobRecord.status == "running"]
        if worker_id is not None:
            where.append(JobRecord.worker_id == worker_id)
        extra = {"attempts": JobRecord.attempts - 1} if refund_attempt else {}
        return self._update(job_id, where, status="queued", worker_id=None, heartbeat_at=None,
                            message=message, **extra)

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
                            status="queued", worker_id=None, heartbeat_at=None, message=message)

    def stale_running(self, cutoff: datetime, limit: int = 100) -> builtins.list[JobRecord]:
        q = (select(JobRecord).where(JobRecord.status == "running", JobRecord.heartbeat_at < cutoff)
             .limit(limit))
        return list(self.session.scalars(q))

    def note_requeued(self, job_id: str, message: str) -> bool:
        return self._update(job_id, [JobRecord.status == "queued"], message=message)

    def queued_before(self, cutoff: datetime, limit: int = 1000) -> builtins.list[JobRecord]:
        """Jobs waiting in the queue since before ``cutoff`` (unchanged since)."""
        q = (select(JobRecord).where(JobRecord.status == "queued", JobRecord.updated_at < cutoff)
             .order_by(JobRecord.created_at).limit(limit))
        return list(self.session.scalars(q))

    def touch(self, job_id: str, worker_id: str) -> None:
        # the heartbeat alone does not bump the version: nothing a viewer sees has changed
        self.session.execute(update(JobRecord).where(JobRecord.id == job_id, JobRecord.worker_id == worker_id,
                                                     JobRecord.status == "running")
                             .values(heartbeat_at=utcnow()))

    def add_file(self, job_id: str, name: str, blob: BlobRecord) -> None:
        self.session.add(JobFile(job_id=job_id, name=name, blob_id=blob.id))

    def files(self, job_id: str) -> dict[str, BlobRecord]:
        q = select(JobFile.name, BlobRecord).join(BlobRecord, BlobRecord.id == JobFile.blob_id).where(
            JobFile.job_id == job_id)
        return {name: blob for name, blob in self.session.execute(q)}

    def count_by_status(self) -> dict[str, int]:
        q = select(JobRecord.status, func.count()).group_by(JobRecord.status)
        return {status: n for status, n in self.session.execute(q)}


class WorkerRepository:
    def __init__(self, session: Session) -> None:
        self.session = session

    def beat(self, worker: WorkerRecord, current_job_id: str | None) -> None:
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

    def forget_dead(self, older_than_s: float) -> int:
        cutoff = utcnow() - timedelta(seconds=older_than_s)
        stmt = delete(WorkerRecord).where(WorkerRecord.heartbeat_at < cutoff)
        return cast(CursorResult, self.session.execute(stmt)).rowcount
