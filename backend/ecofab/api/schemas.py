"""marshmallow schemas of the shared endpoints: they validate requests and generate the OpenAPI document."""

from __future__ import annotations

from marshmallow import INCLUDE, Schema, fields, validate

from ..store.models import JOB_STATUSES

__all__ = ["FileSchema", "HealthSchema", "JobErrorSchema", "JobListQuery", "JobSchema", "JobWaitQuery",
           "ProblemSchema", "SubmitJobSchema", "ToolHealthSchema"]


class ProblemSchema(Schema):
    """RFC 9457 problem details; extension members (``file``, ``line`` …) may be added."""

    class Meta:
        unknown = INCLUDE

    type = fields.String()
    title = fields.String()
    status = fields.Integer()
    detail = fields.String()
    code = fields.String()
    errors = fields.Dict(metadata={"description": "per-field messages, for validation errors"})
    file = fields.String(metadata={"description": "the uploaded file the problem is about"})
    line = fields.Integer(metadata={"description": "the line of that file, where known"})


class JobErrorSchema(Schema):
    # response schemas mark what every answer has as required: the generated TypeScript types then say so
    code = fields.String(required=True)
    message = fields.String(required=True)
    detail = fields.String(allow_none=True)


class JobSchema(Schema):
    id = fields.String(required=True)
    tool = fields.String(required=True)
    kind = fields.String(required=True)
    owner = fields.String(required=True)
    params = fields.Dict(required=True)
    status = fields.String(required=True, validate=validate.OneOf(JOB_STATUSES))
    progress = fields.Float(required=True, metadata={"description": "fraction done, 0..1"})
    message = fields.String(required=True)
    error = fields.Nested(JobErrorSchema, required=True, allow_none=True)
    attempts = fields.Integer(required=True)
    max_attempts = fields.Integer(required=True)
    time_limit_s = fields.Float(required=True)
    cancel_requested = fields.Boolean(required=True)
    worker_id = fields.String(required=True, allow_none=True)
    version = fields.Integer(required=True,
                             metadata={"description": "bumped on every change; use with ?after_version="})
    created_at = fields.String(required=True)
    started_at = fields.String(required=True, allow_none=True)
    finished_at = fields.String(required=True, allow_none=True)
    heartbeat_at = fields.String(required=True, allow_none=True)
    has_result = fields.Boolean(required=True)
    # (not a class attribute named `partial`: that is marshmallow's own partial-loading switch)
    partial_results = fields.Dict(data_key="partial", attribute="partial", allow_none=True,
                                  metadata={"description": "results so far, for jobs that stream them"})


class SubmitJobSchema(Schema):
    kind = fields.String(required=True, validate=validate.Length(min=1, max=64),
                         metadata={"description": "a job kind of this tool, e.g. demo"})
    params = fields.Dict(load_default=dict, metadata={"description": "the kind's parameters"})
    time_limit_s = fields.Float(load_default=None, allow_none=True, validate=validate.Range(min=0.1, max=86400),
                                metadata={"description": "shorten the kind's time limit, seconds"})


class JobWaitQuery(Schema):
    wait = fields.Float(load_default=0.0, validate=validate.Range(min=0, max=30),
                        metadata={"description": "long-poll: wait up to this many seconds for a change"})
    after_version = fields.Integer(load_default=None, allow_none=True, validate=validate.Range(min=0),
                                   metadata={"description": "answer once the job's version is above this"})


class JobListQuery(Schema):
    status = fields.String(load_default=None, allow_none=True, validate=validate.OneOf(JOB_STATUSES))
    limit = fields.Integer(load_default=50, validate=validate.Range(min=1, max=500))


class HealthSchema(Schema):
    status = fields.String(metadata={"description": "ok when database and queue answer and no job waits without "
                                                     "a live worker; degraded otherwise (see problem)"})
    problem = fields.String(metadata={"description": "why degraded, when jobs wait with no worker"})
    version = fields.String()
    database = fields.Dict()
    queue = fields.Dict()
    workers = fields.Integer(metadata={"description": "live worker processes (fresh heartbeats)"})
    jobs = fields.Dict(metadata={"description": "job counts by status"})
    debug = fields.Boolean(metadata={"description": "developer mode (ECOFAB_DEBUG=1): demo jobs and the pages' "
                                                    "developer panel"})
    mode = fields.String(metadata={"description": "local: one user on this machine, no sign-in; the server answers "
                                                  "only to allowed_hosts and refuses cross-site writes"})
    allowed_hosts = fields.List(fields.String(), metadata={"description": "the Host names served (any port)"})


class ToolHealthSchema(Schema):
    tool = fields.String()
    status = fields.String()
    job_kinds = fields.List(fields.String())


class FileSchema(Schema):
    id = fields.String()
    filename = fields.String()
    media_type = fields.String()
    size = fields.Integer()
    sha256 = fields.String()
    owner = fields.String()
    created_at = fields.String()


def json_body_one_of(schema: type, *alternatives: dict) -> dict:
    """A JSON request body of ``schema`` that must also match one of ``alternatives``: the cross-field rule its
    ``validates_schema`` enforces (which fields must come together, or that one must be given), stated in the
    OpenAPI document too, so a body the document calls valid is one the API accepts (OpenAPI 3.0 has no
    dependentRequired; anyOf says it). For ``@bp.doc(requestBody=…)``."""
    body = {"allOf": [schema, {"anyOf": list(alternatives)}]}
    return {"required": True, "content": {"application/json": {"schema": body}}}


def any_present(*names: str) -> dict:
    """The JSON Schema "at least one of ``names`` is given"."""
    return {"anyOf": [{"required": [n]} for n in names]}
