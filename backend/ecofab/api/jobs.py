"""``/api/jobs``: status, long-poll, progress events, result, files and cancellation of any job."""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from typing import Any

from flask import Response, send_file, url_for
from flask.views import MethodView
from flask_smorest import Blueprint

from ..errors import Conflict
from ..jobs import service
from ..store.models import TERMINAL_STATUSES, JobRecord
from .context import runtime
from .problems import PROBLEM_JSON
from .schemas import JobSchema, JobWaitQuery, ProblemSchema

__all__ = ["bp", "job_accepted"]

bp = Blueprint("jobs", __name__, url_prefix="/api/jobs", description="Background jobs of every tool")

#: an event stream ends after this long; EventSource reconnects by itself
STREAM_MAX_S = 300.0
#: how often an open stream or long-poll reads its job: every POLL_MIN_S while it changes (progress bars stay
#: live), doubling while it does not, up to POLL_MAX_S (a queued job waiting for a worker costs one
#: primary-key read a second per watcher, not twenty)
POLL_MIN_S, POLL_MAX_S = 0.05, 1.0
#: the fields every event carries, changed or not
EVENT_KEYS = ("id", "version", "status")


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
        job = service.get_job(rt, job_id)
        deadline = time.monotonic() + query["wait"]
        after = query["after_version"]
        wait = POLL_MIN_S
        while (after is not None and job.version <= after and job.status not in TERMINAL_STATUSES
               and time.monotonic() < deadline):
            time.sleep(min(wait, max(0.0, deadline - time.monotonic())))
            wait = min(2 * wait, POLL_MAX_S)
            job = service.get_job(rt, job_id)
        return service.job_view(job)

    @bp.response(202, JobSchema)
    @bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
    @bp.alt_response(409, schema=ProblemSchema, content_type=PROBLEM_JSON)
    def delete(self, job_id: str) -> dict:
        """Cancel: a queued job is cancelled at once, a running one at its next progress report."""
        return service.job_view(service.cancel_job(runtime(), job_id))


@bp.route("/<string:job_id>/result")
@bp.response(200)
@bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
@bp.alt_response(409, schema=ProblemSchema, content_type=PROBLEM_JSON)
def job_result(job_id: str) -> dict:
    """The result of a succeeded job (409 while it runs, or if it failed or was cancelled)."""
    job = service.get_job(runtime(), job_id)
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
    blob = service.job_file(rt, job_id, name)
    return send_file(rt.blobs.path_for(blob.sha256), mimetype=blob.media_type, download_name=blob.filename,
                     as_attachment=True)


@bp.route("/<string:job_id>/events")
@bp.response(200, content_type="text/event-stream",
             description="Server-Sent Events: `progress` on each change, `end` once the job has ended")
@bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
def job_events(job_id: str) -> Response:
    """Stream a job's progress as Server-Sent Events until it ends."""
    rt = runtime()
    service.get_job(rt, job_id)  # a 404 before the stream opens

    def stream() -> Iterator[str]:
        yield "retry: 1000\n\n"
        started = last_sent = time.monotonic()
        previous: dict[str, Any] | None = None
        wait = POLL_MIN_S
        while time.monotonic() - started < STREAM_MAX_S:
            job = service.get_job(rt, job_id)
            ended = job.status in TERMINAL_STATUSES
            if previous is None or job.version != previous["version"]:
                view = service.job_view(job)
                # the end event is whole: a client that missed a delta still ends with the true state
                body = view if ended else job_delta(previous, view)
                previous, last_sent, wait = view, time.monotonic(), POLL_MIN_S
                yield f"event: {'end' if ended else 'progress'}\nid: {job.version}\ndata: {json.dumps(body)}\n\n"
            else:
                wait = min(2 * wait, POLL_MAX_S)
            if ended:
                return
            if time.monotonic() - last_sent > 15:
                last_sent = time.monotonic()
                yield ": keep-alive\n\n"
            time.sleep(wait)

    return Response(stream(), mimetype="text/event-stream",
                    headers={"Cache-Control": "no-cache", "X-Accel-Buffering": "no"})


def job_accepted(job: JobRecord) -> tuple[dict, int, dict[str, str]]:
    """The answer to a request that queued a job: its view, 202, and where to follow it."""
    return service.job_view(job), 202, {"Location": url_for("jobs.JobResource", job_id=job.id)}
