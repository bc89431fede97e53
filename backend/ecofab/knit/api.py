"""REST resource of the knit tool, under ``/api/knit/``: meshes (upload, validate), composition checks, fields."""

from __future__ import annotations

from flask import request

from ..api.context import runtime
from ..api.jobs import job_accepted
from ..api.problems import documents_problems
from ..api.schemas import JobSchema
from ..api.tool_routes import make_tool_blueprint
from ..api.uploads import KNOWN_TYPES, accepted_upload
from ..errors import ValidationFailed
from ..jobs import service as jobs
from . import services
from .schemas import (
    ANNOTATION_KEYS,
    GridBody,
    LayoutParams,
    MeshSummary,
    RulesBody,
    RulesCheck,
    TemplateBody,
)

__all__ = ["bp"]

bp = make_tool_blueprint("knit", __name__, description="Knit templates: mesh to knittable pattern")

MESH_TYPES = {k: KNOWN_TYPES[k] for k in (".obj", ".ply", ".stl", ".off")}
_MULTIPART_MESH = {"required": True, "content": {"multipart/form-data": {"schema": {
    "type": "object", "required": ["file"],
    "properties": {"file": {"type": "string", "format": "binary"},
                   "scale": {"type": "number", "minimum": 0.001, "maximum": 1000,
                             "description": "multiply coordinates by this to get centimetres (default 1)"}}}}}}


def _problems(*codes: int):
    return documents_problems(bp, *codes)


def _scale() -> float:
    raw = request.form.get("scale")
    if raw in (None, ""):
        return 1.0
    try:
        value = float(raw)
    except ValueError:
        raise ValidationFailed("scale is a number (coordinates × scale = cm)", errors={"scale": ["not a number"]}) \
            from None
    if not 0.001 <= value <= 1000:
        raise ValidationFailed("scale is 0.001–1000 (coordinates × scale = cm)", errors={"scale": ["out of range"]})
    return value


@bp.route("/meshes", methods=["POST"])
@bp.doc(requestBody=_MULTIPART_MESH)
@bp.response(201, MeshSummary)
@_problems(413, 415, 422)
def upload_mesh():
    """Upload a triangle mesh (.obj, .ply, .stl, .off): cleaned and checked; χ, genus, boundaries, bounding box."""
    upload, name, _ = accepted_upload(request.files, allowed=MESH_TYPES)
    return services.create_mesh(runtime().uow(), upload.read(), name, _scale())


@bp.route("/meshes/<string:mesh_id>", methods=["GET"])
@bp.response(200, MeshSummary)
@_problems(404)
def get_mesh(mesh_id: str):
    """A stored mesh's summary."""
    return services.get_mesh(runtime().uow(), mesh_id)


@bp.route("/meshes/<string:mesh_id>/rules/check", methods=["POST"])
@bp.arguments(RulesBody)
@bp.response(200, RulesCheck)
@_problems(404, 422)
def check_rules(body, mesh_id: str):
    """Check a composition on a mesh: the indices against χ (what to add if they do not match), placement."""
    return services.check_rules(services.mesh_surface(runtime().uow(), mesh_id), body)


def _checked(mesh_id: str, body: dict) -> None:
    """What can be refused at once is a 422 now, not a failed job: an unknown mesh (404), a composition whose
    indices cannot work on it."""
    check = services.check_rules(services.mesh_surface(runtime().uow(), mesh_id),
                                 {k: body.get(k) for k in ANNOTATION_KEYS})
    if not check["ok"]:
        raise ValidationFailed(check["problems"][0], errors={"rules": check["problems"]})


@bp.route("/meshes/<string:mesh_id>/field", methods=["POST"])
@bp.arguments(RulesBody)
@bp.response(202, JobSchema)
@_problems(404, 422)
def field(body, mesh_id: str):
    """The cross field with exactly the composition's singularities (stage 1 of meshing), verified, with its
    course and wale directions per face for drawing — as a job (``knit.field``; its result is FieldResult)."""
    _checked(mesh_id, body)
    return job_accepted(jobs.submit_job(runtime(), "knit", "field", {**body, "mesh_id": mesh_id}))


@bp.route("/meshes/<string:mesh_id>/grid", methods=["POST"])
@bp.arguments(GridBody)
@bp.response(202, JobSchema)
@_problems(404, 422)
def grid(body, mesh_id: str):
    """Stages 1–3: the field, the seamless integer-grid map at grid_cm (seams, fold-overs, helices) and the quad
    mesh extracted from it — as a ``knit.layout`` job (its result is GridResult); the same as POST /layouts."""
    if not body.get("grid_cm"):
        raise ValidationFailed("give the quad size grid_cm (in the body or the rules file)",
                               errors={"grid_cm": ["missing"]})
    _checked(mesh_id, body)
    return job_accepted(jobs.submit_job(runtime(), "knit", "layout", {**body, "mesh_id": mesh_id}))


@bp.route("/layouts", methods=["POST"])
@bp.arguments(LayoutParams)
@bp.response(202, JobSchema)
@_problems(404, 413, 422)
def start_layout(body):
    """Mesh a stored surface as a job (``knit.layout``): progress through the stages; the result is the grid
    endpoint's answer (field, integer-grid map, seams, helices, quad mesh, stage times)."""
    _checked(body["mesh_id"], body)
    job = jobs.submit_job(runtime(), "knit", "layout", body)
    return job_accepted(job)


@bp.route("/templates", methods=["POST"])
@bp.arguments(TemplateBody)
@bp.response(202, JobSchema)
@_problems(404, 422)
def template(body):
    """Mesh a parametric template — several stored meshes with the same triangles, vertex for vertex — with one
    quad layout: the composition placed on the first, the grid map solved jointly, the same quads on each; as a
    ``knit.template`` job (its result is TemplateResult)."""
    if not body.get("grid_cm"):
        raise ValidationFailed("give the quad size grid_cm", errors={"grid_cm": ["missing"]})
    services.check_template(runtime().uow(), body["mesh_ids"], {k: body.get(k) for k in ANNOTATION_KEYS})
    return job_accepted(jobs.submit_job(runtime(), "knit", "template", body))
