"""``/api/jobs``: status, long-poll, progress events, result, files and cancellation of any job."""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Iterator
from typing import Any

from flask import Response, current_app, send_file, url_for
from flask.views import MethodView
from flask_smorest import Blueprint

from ..errors import Conflict, NotFound, ServiceUnavailable
from ..jobs import service
from ..jobs.watch import JobWatch
from ..store.job_repository import Job
from ..store.models import TERMINAL_STATUSES
from .context import caller, runtime
from .problems import PROBLEM_JSON
from .schemas import JobSchema, JobWaitQuery, ProblemSchema

__all__ = ["bp", "job_accepted"]

bp = Blueprint("jobs", __name__, url_prefix="/api/jobs", description="Background jobs of every tool")

#: an event stream ends after this long; EventSource reconnects by itself
STREAM_MAX_S = 300.0
#: an open stream with nothing to say sends a comment this often (proxies close silent connections)
KEEP_ALIVE_S = 15.0
#: the fields every event carries, changed or not
EVENT_KEYS = ("id", "version", "status")


class _Watchers:
    """The open streams and long-polls of one app (one web process): counted, so they stay under the limit."""

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.count = 0


def _watchers() -> _Watchers:
    return current_app.extensions.setdefault("ecofab_watchers", _Watchers())


def _job_watch() -> JobWatch:
    """This app's reader of watched jobs (one per process: see :mod:`ecofab.jobs.watch`)."""
    watch = current_app.extensions.get("ecofab_job_watch")
    if watch is None:
        watch = current_app.extensions.setdefault("ecofab_job_watch", JobWatch(runtime().db))
    return watch


def _watch_slot() -> _Watchers:
    """Take one of this process's watcher slots (a stream or a long-poll), or refuse with 503 and Retry-After."""
    watchers, limit = _watchers(), runtime().settings.max_watchers
    with watchers.lock:
        if watchers.count >= limit:
            raise ServiceUnavailable(f"this server is already following {limit} jobs for others; poll "
                                     "GET /api/jobs/<id> (without wait) or try again in a few seconds",
                                     retry_after=2)
        watchers.count += 1
    return watchers


def _release_slot(watchers: _Watchers) -> None:
    with watchers.lock:
        watchers.count = max(0, watchers.count - 1)


def job_delta(previous: dict[str, Any] | None, view: dict[str, Any]) -> dict[str, Any]:
    """What an event sends: the whole view first, then only the fields that changed (a job streaming its strip
    options would otherwise resend its parameters and every option found so far on each progress step)."""
    if previous is None:
        return view
    return {k: v for k, v in view.items() if k in EVENT_KEYS or previous.get(k) != v}


@bp.route("/<string:job_id>")
class JobResource(MethodView):
    @bp.arguments(JobWaitQuery, location="query")
    @bp.response(200, JobSchema)
    @bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
    def get(self, query: dict, job_id: str) -> dict:
        """A job's status and progress; with ``wait`` and ``after_version``, a long-poll."""
        rt = runtime()
        job = service.get_job(rt, job_id, owner=caller())
        after = query["after_version"]
        if after is None or job.version > after or job.status in TERMINAL_STATUSES or not query["wait"]:
            return service.job_view(job)
        slot = _watch_slot()
        try:
            seen = _job_watch().wait(job, after, query["wait"])
        finally:
            _release_slot(slot)
        if seen is None:
            raise NotFound(f"job {job_id} was deleted while you waited")
        job = seen
        return service.job_view(job)

    @bp.response(202, JobSchema)
    @bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
    @bp.alt_response(409, schema=ProblemSchema, content_type=PROBLEM_JSON)
    def delete(self, job_id: str) -> dict:
        """Cancel: a queued job is cancelled at once; a running one within about a second (its worker ends the
        job's process)."""
        return service.job_view(service.cancel_job(runtime(), job_id, owner=caller()))


@bp.route("/<string:job_id>/result")
@bp.response(200)
@bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
@bp.alt_response(409, schema=ProblemSchema, content_type=PROBLEM_JSON)
def job_result(job_id: str) -> dict:
    """The result of a succeeded job (409 while it runs, or if it failed or was cancelled)."""
    job = service.get_job(runtime(), job_id, owner=caller())
    if job.status != "succeeded":
        why = (job.error or {}).get("message") if job.status == "failed" else None
        raise Conflict(f"job {job_id} has no result: it is {job.status}" + (f" ({why})" if why else ""),
                       job_status=job.status)
    return {"job_id": job.id, "tool": job.tool, "kind": job.kind, "result": job.result}


@bp.route("/<string:job_id>/files/<string:name>")
@bp.response(200, content_type="application/octet-stream")
@bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
def job_file(job_id: str, name: str) -> Response:
    """Download a file a job produced (``result.files`` lists them)."""
    rt = runtime()
    blob = service.job_file(rt, job_id, name, owner=caller())
    return send_file(rt.blobs.path_for(blob.sha256), mimetype=blob.media_type, download_name=blob.filename,
                     as_attachment=True)


@bp.route("/<string:job_id>/events")
@bp.response(200, content_type="text/event-stream",
             description="Server-Sent Events: `progress` on each change, `end` once the job has ended")
@bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
def job_events(job_id: str) -> Response:
    """Stream a job's progress as Server-Sent Events until it ends."""
    rt = runtime()
    first = service.get_job(rt, job_id, owner=caller())  # a 404 before the stream opens
    watch = _job_watch()
    slot = _watch_slot()
    released = False

    def release() -> None:
        nonlocal released
        if not released:
            released = True
            _release_slot(slot)

    def stream() -> Iterator[str]:
        try:
            yield from follow()
        finally:
            release()

    def follow() -> Iterator[str]:
        yield "retry: 1000\n\n"
        started = time.monotonic()
        job: Job | None = first
        previous: dict[str, Any] | None = None
        while job is not None:
            view = service.job_view(job)
            ended = job.status in TERMINAL_STATUSES
            if previous is None or job.version != previous["version"]:
                # the end event is whole: a client that missed a delta still ends with the true state
                body = view if ended else job_delta(previous, view)
                previous = view
                yield f"event: {'end' if ended else 'progress'}\nid: {job.version}\ndata: {json.dumps(body)}\n\n"
            if ended:
                return
            left = STREAM_MAX_S - (time.monotonic() - started)
            if left <= 0:
                return
            seen = watch.wait(job, job.version, min(KEEP_ALIVE_S, left))
            if seen is not None and seen.version == job.version:
                yield ": keep-alive\n\n"  # proxies close a silent connection
            job = seen  # None: the job was deleted; the stream closes and the reconnect is a 404

    response = Response(stream(), mimetype="text/event-stream",
                        headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"})
    response.call_on_close(release)  # a client gone before the first event
    return response


def job_accepted(job: Job) -> tuple[dict, int, dict[str, str]]:
    """The answer to a request that queued a job: its view, 202, and where to follow it."""
    return service.job_view(job), 202, {"Location": url_for("jobs.JobResource", job_id=job.id)}
