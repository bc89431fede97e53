"""The wired-up platform for one process: settings, database, blob store, job kinds and queue."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from .config import Settings
from .job_kinds import build_registry
from .jobs.queue import JobQueue
from .jobs.registry import JobRegistry
from .jobs.runner import execute_job
from .store.blobs import BlobStore
from .store.database import Database
from .store.owner import Owner
from .store.unit_of_work import SqlUnitOfWork

if TYPE_CHECKING:
    from .jobs.runner import RunningJob

__all__ = ["Runtime", "build_runtime"]


@dataclass
class Runtime:
    settings: Settings
    db: Database
    blobs: BlobStore
    registry: JobRegistry
    queue: JobQueue
    #: set in a worker process at start; an inline id when jobs run in the submitting process
    worker_id: str = field(default_factory=lambda: f"inline:{os.getpid()}")
    running: RunningJob | None = None
    #: a worker process's heartbeat thread (set when the worker starts)
    heartbeat: Any = None
    #: run each job in a child process this one supervises (worker processes); else in the calling process
    supervise: bool = False

    def uow(self, owner: Owner) -> SqlUnitOfWork:
        """A unit of work for one use case over this process's database and blob store, seeing ``owner``'s rows (a
        user name, or ``store.owner.SYSTEM`` for every row: there is no default)."""
        return SqlUnitOfWork(self.db, self.blobs, owner=owner)

    def close(self) -> None:
        self.db.dispose()


def build_runtime(settings: Settings, registry: JobRegistry | None = None) -> Runtime:
    """Build everything a web or worker process needs. Connects lazily, on first use."""
    settings.data_dir.mkdir(parents=True, exist_ok=True)
    rt = Runtime(settings=settings, db=Database(settings.database_url),
                 blobs=BlobStore(settings.blob_dir, settings.upload_sweep_age_s),
                 registry=registry or build_registry(settings.debug), queue=JobQueue(settings.queue_url))
    rt.queue.bind(lambda job_id: execute_job(rt, job_id))
    return rt
