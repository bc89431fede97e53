"""The routes every tool has: ``/api/<tool>/health`` and ``/api/<tool>/jobs``.

A tool's ``api.py`` builds its blueprint with :func:`make_tool_blueprint` and adds its own routes.
"""

from __future__ import annotations

from flask import url_for
from flask.views import MethodView
from flask_smorest import Blueprint
from marshmallow import Schema, fields, validate

from ..jobs import service
from ..jobs.catalog import build_registry
from .context import runtime
from .problems import PROBLEM_JSON
from .schemas import JobListQuery, JobSchema, ProblemSchema, SubmitJobSchema, ToolHealthSchema

__all__ = ["make_tool_blueprint"]


def submit_schema_for(tool: str) -> type[Schema]:
    """The request body of ``POST /api/<tool>/jobs``, naming the tool's kinds (and, for a tool with
    one kind, its parameters), so the OpenAPI document says exactly what is accepted."""
    kinds = build_registry().kinds(tool)
    base = SubmitJobSchema._declared_fields
    declared = {
        "kind": fields.String(required=True, validate=validate.OneOf([k.name for k in kinds]),
                              metadata=base["kind"].metadata),
        "time_limit_s": base["time_limit_s"],
        "params": (fields.Nested(kinds[0].params_schema, load_default=dict, metadata=base["params"].metadata)
                   if len(kinds) == 1 and kinds[0].params_schema else base["params"]),
    }
    return Schema.from_dict(declared, name=f"{tool.title()}SubmitJob")


def make_tool_blueprint(tool: str, import_name: str, description: str) -> Blueprint:
    bp = Blueprint(tool, import_name, url_prefix=f"/api/{tool}", description=description)

    @bp.route("/health")
    @bp.response(200, ToolHealthSchema)
    def health() -> dict:
        """Whether this tool is loaded, and the job kinds it offers."""
        return {"tool": tool, "status": "ok", "job_kinds": runtime().registry.names(tool)}

    @bp.route("/jobs")
    class ToolJobs(MethodView):
        @bp.arguments(submit_schema_for(tool))
        @bp.response(202, JobSchema)
        @bp.alt_response(422, schema=ProblemSchema, content_type=PROBLEM_JSON)
        @bp.alt_response(503, schema=ProblemSchema, content_type=PROBLEM_JSON)
        def post(self, body: dict):
            """Submit a job; answers 202 with the job and its address in ``Location``."""
            job = service.submit_job(runtime(), tool, body["kind"], body["params"],
                                     time_limit_s=body["time_limit_s"])
            return service.job_view(job), 202, {"Location": url_for("jobs.JobResource", job_id=job.id)}

        @bp.arguments(JobListQuery, location="query")
        @bp.response(200, JobSchema(many=True))
        def get(self, query: dict) -> list[dict]:
            """This tool's jobs, newest first."""
            jobs = service.list_jobs(runtime(), tool=tool, status=query["status"], limit=query["limit"])
            return [service.job_view(j) for j in jobs]

    return bp
