"""The routes every tool has: ``/api/<tool>/health`` and ``/api/<tool>/jobs``.

A tool's ``api.py`` builds its blueprint with :func:`make_tool_blueprint` and adds its own routes.
"""

from __future__ import annotations

from flask.views import MethodView
from flask_smorest import Blueprint
from marshmallow import Schema, fields, validate

from ..jobs import service
from ..jobs.catalog import build_registry
from .context import runtime
from .jobs import job_accepted
from .problems import PROBLEM_JSON
from .schemas import JobListQuery, JobSchema, ProblemSchema, SubmitJobSchema, ToolHealthSchema

__all__ = ["make_tool_blueprint"]


def submit_schema_for(tool: str) -> type[Schema]:
    """The request body of ``POST /api/<tool>/jobs`` as validated: the tool's kinds, and parameters that
    each kind's own schema checks in the service (a 422 names the field)."""
    base = SubmitJobSchema._declared_fields
    declared = {
        "kind": fields.String(required=True, validate=validate.OneOf(build_registry().names(tool)),
                              metadata=base["kind"].metadata),
        "time_limit_s": base["time_limit_s"],
        "params": base["params"],
    }
    return Schema.from_dict(declared, name=f"{tool.title()}SubmitJob")


def submit_body_doc(tool: str) -> dict:
    """The same body as documented: one alternative per kind, with that kind's parameter schema."""
    base = SubmitJobSchema._declared_fields
    alternatives = []
    for kind in build_registry().kinds(tool):
        declared = {"kind": fields.String(required=True, validate=validate.OneOf([kind.name]),
                                          metadata={"description": kind.description}),
                    "time_limit_s": base["time_limit_s"]}
        if kind.params_schema is not None:
            declared["params"] = fields.Nested(kind.params_schema)
        name = f"{tool.title()}{kind.name.title().replace('-', '').replace('_', '')}Job"
        alternatives.append(Schema.from_dict(declared, name=name))
    return {"required": True, "content": {"application/json": {"schema": {"oneOf": alternatives}}}}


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
        @bp.doc(requestBody=submit_body_doc(tool))
        @bp.response(202, JobSchema)
        @bp.alt_response(413, schema=ProblemSchema, content_type=PROBLEM_JSON)
        @bp.alt_response(422, schema=ProblemSchema, content_type=PROBLEM_JSON)
        @bp.alt_response(503, schema=ProblemSchema, content_type=PROBLEM_JSON)
        def post(self, body: dict):
            """Submit a job; answers 202 with the job and its address in ``Location``."""
            job = service.submit_job(runtime(), tool, body["kind"], body["params"],
                                     time_limit_s=body["time_limit_s"])
            return job_accepted(job)

        @bp.arguments(JobListQuery, location="query")
        @bp.response(200, JobSchema(many=True))
        def get(self, query: dict) -> list[dict]:
            """This tool's jobs, newest first."""
            jobs = service.list_jobs(runtime(), tool=tool, status=query["status"], limit=query["limit"])
            return [service.job_view(j) for j in jobs]

    return bp
