"""Finding jobs whose worker died, and deciding their fate: re-queue or fail, never "running" forever."""

from __future__ import annotations

import logging
import os
import signal
from datetime import timedelta
from typing import TYPE_CHECKING

from ..store.job_repository import Job
from ..store.models import utcnow
from ..store.owner import SYSTEM

if TYPE_CHECKING:
    from ..runtime import Runtime

__all__ = ["reap_stale_jobs", "requeue_lost_jobs", "sweep_storage"]

log = logging.getLogger(__name__)


def reap_stale_jobs(rt: Runtime) -> dict[str, list[str]]:
    """Re-queue (attempts left) or fail (none left) every running job with a stale heartbeat.

    Several workers may reap at once: each decision is a conditional UPDATE on the stale
    heartbeat, so exactly one of them wins per job. Before a job goes back to the queue, its old
    worker is stopped when it runs on this host (SIGKILL: a stopped or hung process, and with it the
    job's own process); on another host it cannot be, and the attempt fence refuses whatever it
    still writes.

    Returns
    -------
    dict
        ``{"requeued": [job ids], "failed": [...], "cancelled": [...]}``
    """
    stale_after = rt.settings.stale_after_s
    cutoff = utcnow() - timedelta(seconds=stale_after)
    outcome: dict[str, list[str]] = {"requeued": [], "failed": [], "cancelled": []}
    with rt.uow(SYSTEM) as uow:
        stale = uow.jobs.stale_running(cutoff)
    for job in stale:
        _stop_old_worker(rt, job)
        with rt.uow(SYSTEM) as uow:
            repo = uow.jobs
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
            uow.commit()
    for job_id in outcome["requeued"]:
        rt.queue.enqueue(job_id)
    if any(outcome.values()):
        log.warning("stale jobs: %s", outcome)
    return outcome


def _stop_old_worker(rt: Runtime, job: Job) -> bool:
    """SIGKILL the worker process that ran ``job`` if it is on this host and still there; True if one was."""
    from .worker import host_name

    if not job.worker_id:
        return False
    with rt.uow(SYSTEM) as uow:
        worker = uow.workers.get(job.worker_id)
    if worker is None or worker.hostname != host_name(rt.settings) or worker.pid in (os.getpid(), os.getppid()):
        return False
    try:  # the pid is that worker's only while its command line is an ecofab one (pids are reused)
        with open(f"/proc/{worker.pid}/cmdline", "rb") as f:
            if b"ecofab" not in f.read():
                return False
        os.kill(worker.pid, signal.SIGKILL)  # its job's process dies with it (PR_SET_PDEATHSIG)
    except OSError:
        return False
    log.warning("job %s: its worker %s stopped responding; its process %d was ended before the job is handed on",
                job.id, job.worker_id, worker.pid)
    return True


def sweep_storage(rt: Runtime) -> dict[str, int]:
    """Left-over temporary uploads and unreferenced stored files deleted (a killed upload left 11 files, 239 MB);
    run when the workers start and every few minutes by their heartbeat."""
    try:
        with rt.uow(SYSTEM) as uow:
            out = uow.blobs.sweep()
    except Exception:  # noqa: BLE001 — housekeeping must never stop the service
        log.exception("storage sweep failed")
        return {}
    if out.get("temporary") or out.get("orphans"):
        log.warning("storage sweep: %s", out)
    return out


def requeue_lost_jobs(rt: Runtime) -> list[str]:
    """Enqueue again every job that has waited as ``queued`` for longer than ``lost_queued_after_s`` with no message
    in the queue: its submission's message was lost (a kill between the commit and the enqueue, a Redis restart
    without persistence) and no worker would ever take it. Returns their ids."""
    cutoff = utcnow() - timedelta(seconds=rt.settings.lost_queued_after_s)
    try:
        with rt.uow(SYSTEM) as uow:
            waiting = [j.id for j in uow.jobs.queued_before(cutoff)]
        if not waiting:
            return []
        in_queue = rt.queue.pending_job_ids()
    except Exception:  # noqa: BLE001 — the queue down: health says so; try again at the next beat
        log.exception("could not look for lost queued jobs")
        return []
    lost = [job_id for job_id in waiting if job_id not in in_queue]
    for job_id in lost:
        rt.queue.enqueue(job_id)
        with rt.uow(SYSTEM) as uow:  # mark it, so the next look waits another period before trying again
            uow.jobs.note_requeued(job_id, "re-queued: its queue message was lost")
            uow.commit()
    if lost:
        log.warning("re-enqueued %d queued jobs whose messages were lost: %s", len(lost), lost)
    return lost
