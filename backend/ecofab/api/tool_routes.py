"""The routes every tool has: ``/api/<tool>/health`` and ``/api/<tool>/jobs``.

A tool's ``api.py`` builds its blueprint with :func:`make_tool_blueprint` and adds its own routes.
"""

from __future__ import annotations

from flask.views import MethodView
from flask_smorest import Blueprint

from ..errors import NotFound
from ..jobs import service
from .context import caller, runtime
from .jobs import job_accepted
from .problems import PROBLEM_JSON
from .schemas import JobListQuery, JobSchema, ProblemSchema, SubmitJobSchema, ToolHealthSchema

__all__ = ["make_tool_blueprint"]


def make_tool_blueprint(tool: str, import_name: str, description: str) -> Blueprint:
    bp = Blueprint(tool, import_name, url_prefix=f"/api/{tool}", description=description)

    @bp.route("/health")
    @bp.response(200, ToolHealthSchema)
    def health() -> dict:
        """Whether this tool is loaded, and the job kinds it offers."""
        return {"tool": tool, "status": "ok", "job_kinds": runtime().registry.names(tool)}

    @bp.route("/jobs")
    class ToolJobs(MethodView):
        @bp.arguments(SubmitJobSchema)
        @bp.response(202, JobSchema)
        @bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
        @bp.alt_response(413, schema=ProblemSchema, content_type=PROBLEM_JSON)
        @bp.alt_response(422, schema=ProblemSchema, content_type=PROBLEM_JSON)
        @bp.alt_response(503, schema=ProblemSchema, content_type=PROBLEM_JSON)
        def post(self, body: dict):
            """Developer route (ECOFAB_DEBUG=1 only): submit a job of any of this tool's kinds; 202 with the job and
            its address in ``Location``. The pages and scripts start jobs through each tool's own resources."""
            if not runtime().settings.debug:
                raise NotFound("jobs start from the tool's own resources (docs/api.md lists them); this developer "
                               "route needs ECOFAB_DEBUG=1")
            job = service.submit_job(runtime(), tool, body["kind"], body["params"], owner=caller(),
                                     time_limit_s=body["time_limit_s"])
            return job_accepted(job)

        @bp.arguments(JobListQuery, location="query")
        @bp.response(200, JobSchema(many=True))
        def get(self, query: dict) -> list[dict]:
            """This tool's jobs, newest first."""
            jobs = service.list_jobs(runtime(), owner=caller(), tool=tool, status=query["status"],
                                     limit=query["limit"])
            return [service.job_view(j) for j in jobs]

    return bp
