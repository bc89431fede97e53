"""Exceptions a job function (or its progress callback) raises to end a job in a named way."""

from __future__ import annotations

__all__ = ["JobCancelled", "JobError", "JobInputError", "JobTimeLimitExceeded", "RetryableJobError"]


class JobError(Exception):
    """Base of the job system's own exceptions. ``code`` goes into the job's ``error.code``."""

    code = "job_error"


class JobCancelled(JobError):
    """Raised by ``progress()`` once somebody has asked to cancel the running job."""

    code = "cancelled"


class JobTimeLimitExceeded(JobError):
    """The job ran past its kind's time limit."""

    code = "time_limit"


class JobInputError(JobError):
    """The job's input cannot be processed (a bad file, an infeasible request); retrying won't help."""

    code = "invalid_input"


class RetryableJobError(JobError):
    """A passing failure (a lock, a lost connection); the job is re-queued while attempts remain."""

    code = "transient"
