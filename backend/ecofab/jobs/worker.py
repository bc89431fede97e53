"""Worker processes: the huey consumer, per-process heartbeats and the reaper.

A worker process supervises each job in a child process of its own (``runner``): the heartbeat thread here beats
for the job whatever the job's code does, and the supervisor ends the child on cancel or past the hard limit.
"""

from __future__ import annotations

import logging
import os
import signal
import socket
import threading
import time
import uuid
from dataclasses import dataclass, field
from datetime import datetime
from typing import TYPE_CHECKING

from ..store.job_repository import Worker
from ..store.models import utcnow
from ..store.owner import SYSTEM
from .reaper import reap_stale_jobs, requeue_lost_jobs, sweep_storage
from .runner import FORK_LOCK

if TYPE_CHECKING:
    from ..config import Settings
    from ..runtime import Runtime

__all__ = ["WorkerIdentity", "host_name", "run_consumer", "start_worker_process"]

log = logging.getLogger(__name__)

#: how often a worker's heartbeat sweeps left-over uploads (each worker; the sweep is idempotent)
SWEEP_EVERY_S = 600.0


@dataclass(frozen=True)
class WorkerIdentity:
    id: str
    hostname: str
    pid: int
    queue: str
    started_at: datetime = field(default_factory=utcnow)

    @classmethod
    def new(cls, queue: str, settings: Settings) -> WorkerIdentity:
        host, pid = host_name(settings), os.getpid()
        return cls(id=f"{host}:{pid}:{uuid.uuid4().hex[:6]}", hostname=host, pid=pid, queue=queue)

    def record(self) -> Worker:
        return Worker(id=self.id, hostname=self.hostname, pid=self.pid, queue=self.queue, started_at=self.started_at)


def host_name(settings: Settings) -> str:
    """The name this machine's workers go by: a stale job's process is stopped by a reaper on the same host only
    (elsewhere its pid means nothing). ``Settings.worker_host`` (ECOFAB_WORKER_HOST) overrides the machine's name."""
    return (settings.worker_host or socket.gethostname()).replace(":", "-")


class _Heartbeat(threading.Thread):
    """Keeps this worker (and its running job) visibly alive; reaps jobs of workers that are not."""

    def __init__(self, rt: Runtime, identity: WorkerIdentity) -> None:
        super().__init__(name="ecofab-heartbeat", daemon=True)
        self.rt, self.identity = rt, identity
        self.stopped = threading.Event()
        self.swept = time.monotonic()  # the consumer swept as it started
        self.looked = time.monotonic()
        #: since when this heartbeat has reached the database without a failure (None: its last beat failed)
        self.healthy_since: float | None = None

    def run(self) -> None:
        interval = self.rt.settings.heartbeat_interval_s
        while not self.stopped.wait(interval):
            try:
                with FORK_LOCK:  # no job's process is forked while this thread is in the database
                    self.beat()
            except Exception:  # a database hiccup must not kill the heartbeat for good
                self.healthy_since = None
                log.exception("heartbeat failed; trying again in %.1f s", interval)

    def beat(self) -> None:
        running = self.rt.running
        with self.rt.uow(SYSTEM) as uow:
            uow.workers.beat(self.identity.record(), running.job_id if running else None)
            if running and running.attempt_id:
                # fenced by the attempt: a worker resumed after its job was handed on beats for nothing (its
                # supervisor sees the hand-over and stops the job's process)
                uow.jobs.touch(running.job_id, running.attempt_id)
            uow.commit()
        if self.healthy_since is None:
            self.healthy_since = time.monotonic()
        # reap only after a whole stale bound of beats that landed: after a database outage every worker's beats
        # are stale at once, and the first one back would otherwise take the others (which it now ends, on its
        # own host) for dead before they had a chance to beat again
        if time.monotonic() - self.healthy_since >= self.rt.settings.stale_after_s:
            reap_stale_jobs(self.rt)
        if time.monotonic() - self.looked > self.rt.settings.lost_queued_after_s / 2:
            self.looked = time.monotonic()
            requeue_lost_jobs(self.rt)
        with self.rt.uow(SYSTEM) as uow:
            uow.workers.forget_dead(older_than_s=max(60.0, 20 * self.rt.settings.stale_after_s))
            uow.commit()
        if time.monotonic() - self.swept > SWEEP_EVERY_S:
            self.swept = time.monotonic()
            sweep_storage(self.rt)


def _die_with_parent() -> None:
    """A worker process ends (SIGTERM: its job is handed back) when its consumer dies, even by SIGKILL: no orphan
    worker keeps running a job into a database its service no longer holds."""
    import ctypes

    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except OSError:
        pass


def start_worker_process(rt: Runtime) -> _Heartbeat:
    """Set up a freshly forked worker process: own DB connections, an identity, a heartbeat; its jobs run in
    supervised child processes."""
    rt.db.engine.dispose(close=False)  # never share the parent's pooled connections after fork
    _die_with_parent()
    identity = WorkerIdentity.new(rt.queue.url.split("?", 1)[0], rt.settings)
    rt.worker_id = identity.id
    rt.supervise = True
    beat = _Heartbeat(rt, identity)
    beat.beat()
    beat.start()
    rt.heartbeat = beat
    # no tool core is imported here: each is imported by the first job that needs it, once per process
    # (ecofab.lazy), so a worker is ready in a fraction of a second instead of after every tool's libraries
    return beat


def stop_worker_process(rt: Runtime) -> None:
    beat = getattr(rt, "heartbeat", None)
    if beat is None:
        return
    beat.stopped.set()
    with rt.uow(SYSTEM) as uow:
        uow.workers.remove(beat.identity.id)
        uow.commit()


def run_consumer(rt: Runtime, processes: int = 1) -> None:
    """Run the huey consumer with ``processes`` worker processes until SIGINT / SIGTERM.

    SIGINT lets running jobs finish; SIGTERM interrupts them, and they are re-queued.
    """
    huey = rt.queue.huey
    huey.on_startup("ecofab-worker")(lambda: start_worker_process(rt))
    huey.on_shutdown("ecofab-worker")(lambda: stop_worker_process(rt))
    consumer = huey.create_consumer(
        workers=processes, worker_type="process", periodic=False,
        initial_delay=0.02, backoff=1.3, max_delay=rt.settings.queue_max_delay_s,
        check_worker_health=True, health_check_interval=2)
    reap_stale_jobs(rt)  # jobs lost while no worker was up are picked up at once
    requeue_lost_jobs(rt)
    sweep_storage(rt)
    consumer.run()
