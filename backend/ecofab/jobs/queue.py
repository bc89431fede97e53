"""The huey instance that carries job ids to workers, built from a queue URL.

``sqlite:///path``  SqliteHuey (embedded default, no server)
``redis://host:port/db``  RedisHuey (scale-out: many ``ecofab worker`` processes on many machines)
``memory://``  MemoryHuey in immediate mode: jobs run inside the submitting call (tests)
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from urllib.parse import parse_qs, urlparse

from huey import Huey, MemoryHuey, RedisHuey, SqliteHuey

__all__ = ["RUN_JOB_TASK", "JobQueue", "make_huey"]

RUN_JOB_TASK = "ecofab.run_job"


def make_huey(queue_url: str, name: str = "ecofab") -> Huey:
    """Build (but do not connect) the huey instance for ``queue_url``.

    A ``?name=`` query parameter overrides the queue name, so several deployments (or test
    runs) can share one Redis server without seeing each other's jobs.
    """
    parsed = urlparse(queue_url)
    name = parse_qs(parsed.query).get("name", [name])[0]
    if parsed.scheme == "sqlite":
        path = queue_url.split("sqlite:///", 1)[-1].split("?", 1)[0]
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        # results=False: results live in the jobs table, huey only carries the job id
        return SqliteHuey(name, filename=path, results=False, timeout=30)
    if parsed.scheme in ("redis", "rediss"):
        url = queue_url.split("?", 1)[0]
        return RedisHuey(name, url=url, results=False)
    if parsed.scheme == "memory":
        return MemoryHuey(name, immediate=True, results=False)
    raise ValueError(f"ECOFAB_QUEUE_URL {queue_url!r}: use sqlite:///path, redis://host:port/db or memory://")


class JobQueue:
    """Enqueues job ids; the same object, in a worker, has the task that runs them."""

    def __init__(self, queue_url: str) -> None:
        self.url = queue_url
        self.huey = make_huey(queue_url)
        self._task = None

    def bind(self, run_job: Callable[[str], None]) -> None:
        """Register the function a worker calls with each job id (done once per process)."""
        self._task = self.huey.task(name=RUN_JOB_TASK, retries=0)(run_job)

    def enqueue(self, job_id: str) -> None:
        if self._task is None:
            raise RuntimeError("JobQueue.bind() was not called")
        self._task(job_id)

    def pending(self) -> int:
        return self.huey.pending_count()

    def pending_job_ids(self, limit: int = 10_000) -> set[str]:
        """The job ids of the messages waiting in the queue (read, not taken)."""
        out = set()
        for task in self.huey.pending(limit=limit):
            if task.args:
                out.add(str(task.args[0]))
        return out

    def ping(self) -> None:
        """Raise if the queue's storage cannot be reached."""
        self.huey.pending_count()

    def flush(self) -> None:
        self.huey.flush()
