"""Finding jobs whose worker died, and deciding their fate: re-queue or fail, never "running" forever."""

from __future__ import annotations

import logging
from datetime import timedelta
from typing import TYPE_CHECKING

from ..store.job_repository import JobRepository
from ..store.models import utcnow

if TYPE_CHECKING:
    from ..runtime import Runtime

__all__ = ["reap_stale_jobs"]

log = logging.getLogger(__name__)


def reap_stale_jobs(rt: Runtime) -> dict[str, list[str]]:
    """Re-queue (attempts left) or fail (none left) every running job with a stale heartbeat.

    Several workers may reap at once: each decision is a conditional UPDATE on the stale
    heartbeat, so exactly one of them wins per job.

    Returns
    -------
    dict
        ``{"requeued": [job ids], "failed": [...], "cancelled": [...]}``
    """
    stale_after = rt.settings.stale_after_s
    cutoff = utcnow() - timedelta(seconds=stale_after)
    outcome: dict[str, list[str]] = {"requeued": [], "failed": [], "cancelled": []}
    with rt.db.session() as s:
        stale = JobRepository(s).stale_running(cutoff)
    for job in stale:
        with rt.db.session() as s:
            repo = JobRepository(s)
            if job.cancel_requested:
                if repo.fail_stale(job.id, cutoff, "cancelled", None, "cancelled (its worker had stopped)"):
                    outcome["cancelled"].append(job.id)
            elif job.attempts < job.max_attempts:
                msg = (f"re-queued: worker {job.worker_id} stopped responding "
                       f"(attempt {job.attempts} of {job.max_attempts})")
                if repo.requeue_stale(job.id, cutoff, msg):
                    outcome["requeued"].append(job.id)
            else:
                error = {"code": "worker_lost",
                         "message": (f"The worker running this job stopped responding (crashed or was killed) "
                                     f"on attempt {job.attempts} of {job.max_attempts}, so it was given up. "
                                     "Submit it again; if this repeats, the input may need more memory or "
                                     "time than a worker has."),
                         "detail": f"last heartbeat {job.heartbeat_at}, worker {job.worker_id}"}
                if repo.fail_stale(job.id, cutoff, "failed", error, "worker lost"):
                    outcome["failed"].append(job.id)
    for job_id in outcome["requeued"]:
        rt.queue.enqueue(job_id)
    if any(outcome.values()):
        log.warning("stale jobs: %s", outcome)
    return outcome
