"""The ``progress(fraction, message)`` callback handed to every job function."""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import TYPE_CHECKING

from ..store.owner import SYSTEM
from ..store.unit_of_work import SqlUnitOfWork
from .errors import JobCancelled, JobTimeLimitExceeded

if TYPE_CHECKING:
    from ..store.database import Database

__all__ = ["ProgressReporter"]


class ProgressReporter:
    """Writes throttled progress to the job row, and is where cancellation and time limits bite.

    Calls closer together than ``throttle_s`` only keep the newest value in memory, so a job may
    report on every iteration without flooding the database. Every write also reads the job's
    cancel flag; a cancelled job gets :class:`JobCancelled` raised from its own ``progress()`` call.
    Every write names the attempt (``attempt_id``): once the job was handed on, nothing more is written.
    """

    def __init__(self, db: Database, job_id: str, attempt_id: str, *, deadline: float, time_limit_s: float,
                 throttle_s: float = 0.25, clock: Callable[[], float] = time.monotonic) -> None:
        self.db, self.job_id, self.attempt_id = db, job_id, attempt_id
        self.deadline, self.time_limit_s = deadline, time_limit_s
        self.throttle_s, self.clock = throttle_s, clock
        self._last_write = -math.inf
        # the newest partial result not yet written (a throttled call must not lose it)
        self._partial: dict | None = None
        self._partial_written = False
        self.writes = 0

    def __call__(self, fraction: float, message: str = "", partial: dict | None = None) -> None:
        fraction = float(fraction)
        if not 0.0 <= fraction <= 1.0:
            raise ValueError(f"progress fraction must be within 0..1, got {fraction!r}")
        now = self.clock()
        if now > self.deadline:
            raise JobTimeLimitExceeded(f"ran past its time limit of {self.time_limit_s:g} s")
        first_partial = partial is not None and not self._partial_written
        if partial is not None:
            self._partial = partial
        # the first partial result goes out at once: it is what a waiting user sees first
        if now - self._last_write < self.throttle_s and not first_partial:
            return
        self._partial_written = self._partial_written or self._partial is not None
        self._last_write = now
        partial, self._partial = self._partial, None
        with SqlUnitOfWork(self.db, owner=SYSTEM) as uow:  # the job's own row, by id: the attempt is the fence
            still_ours = uow.jobs.record_progress(self.job_id, self.attempt_id, fraction, str(message)[:500], partial)
            cancelled = uow.jobs.cancel_requested(self.job_id)
            uow.commit()
        self.writes += 1
        if cancelled:
            raise JobCancelled("cancelled on request")
        if not still_ours:
            # the reaper judged this attempt's worker dead and handed the job on: the write was refused; stop doing
            # the work twice
            raise JobCancelled("this attempt was handed on to another worker (its write was refused)")
