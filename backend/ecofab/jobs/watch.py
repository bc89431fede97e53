"""Following jobs for open progress streams and long-polls: one reader per web process, however many watch.

Each open stream used to read its job itself, every 50 ms to 1 s: 500 streams were 500+ queries a second, and
each held a web thread that spun. Here one daemon thread per process reads the versions of every watched job in
one query per tick, loads the rows that changed, and wakes only the watchers of those jobs; a watcher sleeps on
a condition in between, so an open stream costs a parked thread and no database work.
"""

from __future__ import annotations

import logging
import threading
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from ..store.job_repository import Job
from ..store.models import TERMINAL_STATUSES
from ..store.owner import SYSTEM
from ..store.unit_of_work import SqlUnitOfWork

if TYPE_CHECKING:
    from ..store.database import Database

__all__ = ["JobWatch", "TICK_BUSY_S", "TICK_IDLE_S"]

_log = logging.getLogger(__name__)

#: how often the watched jobs are read: every TICK_BUSY_S for a second after any of them changed (progress bars
#: stay live), otherwise every TICK_IDLE_S (a queued job waiting for a worker costs two reads a second for
#: all of its watchers together)
TICK_BUSY_S, TICK_IDLE_S = 0.1, 0.5
#: ids per ``IN (…)`` query (SQLite's bound-parameter limit is far above; this keeps one statement small)
_CHUNK = 500


@dataclass
class _Entry:
    job: Job | None
    changed: threading.Condition
    watchers: int = 0


@dataclass
class JobWatch:
    """The jobs one process's watchers follow.

    Parameters
    ----------
    db
        The runtime's :class:`~ecofab.store.database.Database`; the reader opens its own short sessions.
    """

    db: Database
    _lock: threading.Lock = field(default_factory=threading.Lock)
    _entries: dict[str, _Entry] = field(default_factory=dict)
    _wake: threading.Condition | None = None
    _thread: threading.Thread | None = None
    _pid: int = 0
    reads: int = 0  # queries issued by the reader (the benchmark and the tests count them)

    def wait(self, job: Job, after_version: int, timeout_s: float) -> Job | None:
        """Block until ``job`` has a version above ``after_version`` or has ended, or ``timeout_s`` passed.

        Returns the newest record seen (``job`` itself if nothing changed), or None once the job was deleted.
        """
        if job.version > after_version or job.status in TERMINAL_STATUSES:
            return job
        deadline = time.monotonic() + timeout_s
        entry = self._watch(job)
        try:
            with entry.changed:
                while True:
                    seen = entry.job
                    if seen is None or seen.version > after_version or seen.status in TERMINAL_STATUSES:
                        return seen
                    left = deadline - time.monotonic()
                    if left <= 0:
                        return seen
                    entry.changed.wait(left)
        finally:
            self._unwatch(job.id)

    def watching(self) -> int:
        """How many watchers are waiting now (over all jobs)."""
        with self._lock:
            return sum(e.watchers for e in self._entries.values())

    # -- the reader ------------------------------------------------------------------------------------------

    def _watch(self, job: Job) -> _Entry:
        import os

        with self._lock:
            if self._pid != os.getpid():  # first use in this process (gunicorn forks after import): a new reader
                self._pid, self._entries, self._thread = os.getpid(), {}, None
                self._wake = threading.Condition(self._lock)
            entry = self._entries.get(job.id)
            if entry is None:
                entry = self._entries[job.id] = _Entry(job=job, changed=threading.Condition(self._lock))
            elif entry.job is not None and job.version > entry.job.version:
                entry.job = job
            entry.watchers += 1
            if self._thread is None or not self._thread.is_alive():
                self._thread = threading.Thread(target=self._run, name="ecofab-job-watch", daemon=True)
                self._thread.start()
            assert self._wake is not None
            self._wake.notify()
            return entry

    def _unwatch(self, job_id: str) -> None:
        with self._lock:
            entry = self._entries.get(job_id)
            if entry is not None:
                entry.watchers -= 1
                if entry.watchers <= 0:
                    del self._entries[job_id]

    def _run(self) -> None:
        busy_until = 0.0
        while True:
            with self._lock:
                assert self._wake is not None
                while not self._entries:
                    self._wake.wait()
                known = {jid: e.job.version for jid, e in self._entries.items() if e.job is not None}
            try:
                changed = self._read_changed(known)
            except Exception:  # a database hiccup: the watchers keep their last state; try again next tick
                _log.exception("reading the watched jobs failed; trying again")
                changed = {}
            if changed:
                busy_until = time.monotonic() + 1.0
                with self._lock:
                    for jid, record in changed.items():
                        entry = self._entries.get(jid)
                        if entry is not None:
                            entry.job = record
                            entry.changed.notify_all()
            time.sleep(TICK_BUSY_S if time.monotonic() < busy_until else TICK_IDLE_S)

    def _read_changed(self, known: dict[str, int]) -> dict[str, Job | None]:
        """The watched jobs whose version moved (their new rows) or that are gone (None)."""
        ids = list(known)
        changed: dict[str, Job | None] = {}
        # rows by id, of jobs each watcher was allowed to open
        with SqlUnitOfWork(self.db, owner=SYSTEM) as uow:
            for i in range(0, len(ids), _CHUNK):
                chunk = ids[i:i + _CHUNK]
                versions = uow.jobs.versions(chunk)
                self.reads += 1
                moved = [jid for jid in chunk if versions.get(jid) != known[jid]]
                for jid in moved:
                    changed[jid] = uow.jobs.get(jid) if jid in versions else None
        return changed
