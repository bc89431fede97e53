"""``/api/health``: is the service usable, and how many workers are there."""

from __future__ import annotations

import time

from flask_smorest import Blueprint

from .. import __version__
from ..store.job_repository import JobRepository, WorkerRepository
from .context import runtime
from .schemas import HealthSchema

__all__ = ["bp"]

bp = Blueprint("health", __name__, url_prefix="/api", description="Service health")


def _probe(check) -> dict:  # noqa: ANN001
    started = time.perf_counter()
    try:
        check()
    except Exception as exc:  # reachability is the question; the reason goes to the caller
        return {"ok": False, "error": f"{type(exc).__name__}: {exc}"[:300]}
    return {"ok": True, "latency_ms": round(1000 * (time.perf_counter() - started), 2)}


@bp.route("/health")
@bp.response(200, HealthSchema)
def health() -> dict:
    """Version, database and queue reachability, live workers and job counts."""
    rt = runtime()
    database = {"backend": rt.db.engine.dialect.name, **_probe(rt.db.ping)}
    queue = {"backend": rt.queue.url.split(":", 1)[0], **_probe(rt.queue.ping)}
    workers, jobs = 0, {}
    if database["ok"]:
        with rt.db.session() as s:
            workers = WorkerRepository(s).live_count(rt.settings.stale_after_s)
            jobs = JobRepository(s).count_by_status()
        if queue["ok"]:
            queue["pending"] = rt.queue.pending()
    status = "ok" if database["ok"] and queue["ok"] else "degraded"
    return {"status": status, "version": __version__, "database": database, "queue": queue,
            "workers": workers, "jobs": jobs, "debug": rt.settings.debug}
