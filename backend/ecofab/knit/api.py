"""REST resource of the knit tool, under ``/api/knit/``: meshes (upload, validate), composition checks, fields,
layouts (made by a job, then a resource), labelling checks, patterns (a job) and saved designs."""

from __future__ import annotations

from typing import TYPE_CHECKING

from flask import Response, request

from ..api.context import caller, request_uow, runtime
from ..api.jobs import job_accepted
from ..api.problems import documents_problems
from ..api.schemas import JobSchema
from ..api.tool_routes import make_tool_blueprint
from ..api.uploads import KNOWN_TYPES, accepted_upload
from ..errors import ValidationFailed
from ..jobs import service as jobs
from ..lazy import lazy_module
from .schemas import (
    DesignBody,
    DesignResult,
    FixtureMeshBody,
    FixtureMeshResult,
    GridBody,
    KnitDesignBody,
    KnitDesignSchema,
    KnitDesignSummary,
    KnitDesignUpdate,
    KnitLayout,
    LayoutParams,
    MeshGeometry,
    MeshSummary,
    PatternParams,
    RulesBody,
    RulesCheck,
    TemplateBody,
    VocabularySchema,
    annotations_of,
    labels_of,
)

if TYPE_CHECKING:
    from . import design_services, document_services, pattern_services, services
else:  # loaded by the first request or job that needs it (issue 18: the app builds without the tool cores)
    services = lazy_module(f"{__package__}.services")
    document_services = lazy_module(f"{__package__}.document_services")
    design_services = lazy_module(f"{__package__}.design_services")
    pattern_services = lazy_module(f"{__package__}.pattern_services")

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
    return services.create_mesh(request_uow(), upload.read(), name, _scale()).to_dict()


@bp.route("/meshes/<string:mesh_id>", methods=["GET"])
@bp.response(200, MeshSummary)
@_problems(404)
def get_mesh(mesh_id: str):
    """A stored mesh's summary."""
    return services.get_mesh(request_uow(), mesh_id).to_dict()


@bp.route("/meshes/<string:mesh_id>/surface", methods=["GET"])
@bp.response(200, MeshGeometry)
@_problems(404)
def mesh_geometry(mesh_id: str):
    """A stored mesh's vertices (cm) and triangles, for drawing it and placing rules on it."""
    return services.mesh_geometry(request_uow(), mesh_id).to_dict()


@bp.route("/vocabulary", methods=["GET"])
@bp.response(200, VocabularySchema)
def vocabulary():
    """The composition rules (a knitter's names, their singularities), the texture library and the fixtures."""
    return services.vocabulary_view().to_dict()


@bp.route("/fixture-meshes", methods=["POST"])
@bp.arguments(FixtureMeshBody)
@bp.response(201, FixtureMeshResult)
@_problems(404, 422)
def fixture_mesh(body):
    """Store a generated fixture (a hat, a tube, …) as a mesh, with the composition it is meant for."""
    return services.create_fixture_mesh(request_uow(), body["name"]).to_dict()


@bp.route("/meshes/<string:mesh_id>/rules/check", methods=["POST"])
@bp.arguments(RulesBody)
@bp.response(200, RulesCheck)
@_problems(404, 422)
def check_rules(body, mesh_id: str):
    """Check a composition on a mesh: the indices against χ (what to add if they do not match), placement."""
    return services.check_rules(services.mesh_surface(request_uow(), mesh_id), annotations_of(body)).to_dict()


def _checked(mesh_id: str, body: dict) -> None:
    """What can be refused at once is a 422 now, not a failed job: an unknown mesh (404), a composition whose
    indices cannot work on it."""
    services.require_composition(request_uow(), mesh_id, annotations_of(body))


@bp.route("/meshes/<string:mesh_id>/field", methods=["POST"])
@bp.arguments(RulesBody)
@bp.response(202, JobSchema)
@_problems(404, 422)
def field(body, mesh_id: str):
    """The cross field with exactly the composition's singularities (stage 1 of meshing), verified, with its
    course and wale directions per face for drawing — as a job (``knit.field``; its result is FieldResult)."""
    _checked(mesh_id, body)
    return job_accepted(jobs.submit_job(runtime(), "knit", "field", {**body, "mesh_id": mesh_id}, owner=caller()))


@bp.route("/meshes/<string:mesh_id>/grid", methods=["POST"])
@bp.arguments(GridBody)
@bp.response(202, JobSchema)
@_problems(404, 422)
def grid(body, mesh_id: str):
    """Stages 1–3: the field, the seamless integer-grid map at grid_cm (seams, fold-overs, helices) and the quad
    mesh extracted from it — as a ``knit.layout`` job (its result is LayoutJobResult: the id of the layout it
    stored); the same as POST /layouts."""
    if not body.get("grid_cm"):
        raise ValidationFailed("give the quad size grid_cm (in the body or the rules file)",
                               errors={"grid_cm": ["missing"]})
    _checked(mesh_id, body)
    return job_accepted(jobs.submit_job(runtime(), "knit", "layout", {**body, "mesh_id": mesh_id}, owner=caller()))


@bp.route("/layouts", methods=["POST"])
@bp.arguments(LayoutParams)
@bp.response(202, JobSchema)
@_problems(404, 413, 422)
def start_layout(body):
    """Mesh a stored surface as a job (``knit.layout``): progress through the stages; it stores the layout and its
    result (LayoutJobResult) names it: read it with GET /layouts/<layout_id>."""
    _checked(body["mesh_id"], body)
    job = jobs.submit_job(runtime(), "knit", "layout", body, owner=caller())
    return job_accepted(job)


@bp.route("/layouts/<string:layout_id>", methods=["GET"])
@bp.response(200, KnitLayout)
@_problems(404)
def get_layout(layout_id: str):
    """A stored layout: the grid map (seams, fold-overs, helices), the quad mesh and its patches, stage times."""
    return services.get_layout(request_uow(), layout_id).to_dict()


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
    services.check_template(request_uow(), body["mesh_ids"], annotations_of(body))
    return job_accepted(jobs.submit_job(runtime(), "knit", "template", body, owner=caller()))


# --- labelling and patterns ------------------------------------------------------------------------------------

@bp.route("/designs", methods=["POST"])
@bp.arguments(DesignBody)
@bp.response(200, DesignResult)
@_problems(404, 422)
def check_design(body):
    """Check a labelling of a layout (orientations, seams, shaping, textures, equal counts): knittable, or the
    contradicting rules in words naming patches and sides; with ``complete`` (default) finished with the fewest
    seams. Z3 on the patch graph, within a work budget (well under a second for a layout of tens of patches; a
    422 saying it is too complex when the budget runs out)."""
    return pattern_services.stored_design_view(request_uow(), body["layout_id"], labels_of(body["labels"]),
                                               body["complete"]).to_dict()


@bp.route("/patterns", methods=["POST"])
@bp.arguments(PatternParams)
@bp.response(202, JobSchema)
@_problems(404, 422)
def start_pattern(body):
    """Generate the pattern of a labelled layout as a ``knit.pattern`` job (its result is PatternResult): stitches,
    hand instructions, knitout per part run on the virtual knitting machine, yarn. Refused at once: no such layout
    (404), labels that do not fit it, a gauge that does not read (422); a labelling that is not knittable fails the
    job, with the explanation."""
    pattern_services.check_pattern_request(request_uow(), body["layout_id"], labels_of(body["labels"]), body["gauge"])
    return job_accepted(jobs.submit_job(runtime(), "knit", "pattern", body, owner=caller()))


@bp.route("/patterns/<string:job_id>/instructions.pdf", methods=["GET"])
@bp.response(200, content_type="application/pdf")
@_problems(404, 409)
def pattern_pdf(job_id: str):
    """The hand instructions of a finished pattern job with a chart per part, as PDF."""
    return Response(pattern_services.pattern_pdf_of_job(runtime(), job_id, caller()), mimetype="application/pdf",
                    headers={"Content-Disposition": f'attachment; filename="knit-pattern-{job_id}.pdf"'})


@bp.route("/patterns/<string:job_id>/charts/<int:run>.svg", methods=["GET"])
@bp.response(200, content_type="image/svg+xml")
@_problems(404, 409)
def pattern_chart(job_id: str, run: int):
    """One part's chart as SVG: a square per stitch from the bottom, row numbers as the instructions count them
    (right-side rows at the right, wrong-side rows at the left, every round at the right), stitch numbers along the
    bottom, texture repeats boxed, a legend of every symbol used."""
    return Response(pattern_services.chart_of_job(runtime(), job_id, run, caller()), mimetype="image/svg+xml")


@bp.route("/patterns/<string:job_id>/schematic.svg", methods=["GET"])
@bp.response(200, content_type="image/svg+xml")
@_problems(404, 409)
def pattern_schematic(job_id: str):
    """The schematic of a finished pattern: each part drawn flat with its widths (stitches ÷ gauge) and height
    (rows ÷ gauge) in cm and inches, cast-on and bound-off edges, the seams lettered as the instructions letter
    them; SVG."""
    return Response(document_services.schematic_of_job(runtime(), job_id, owner=caller()), mimetype="image/svg+xml")


@bp.route("/patterns/<string:job_id>/sizes/<int:size>/schematic.svg", methods=["GET"])
@bp.response(200, content_type="image/svg+xml")
@_problems(404, 409)
def pattern_size_schematic(job_id: str, size: int):
    """The schematic of one graded size (from 0) of a finished pattern, as SVG (a pattern of one size has size 0)."""
    svg = document_services.schematic_of_job(runtime(), job_id, size, owner=caller())
    return Response(svg, mimetype="image/svg+xml")


@bp.route("/patterns/<string:job_id>/sizes/<int:size>/charts/<int:run>.svg", methods=["GET"])
@bp.response(200, content_type="image/svg+xml")
@_problems(404, 409)
def pattern_size_chart(job_id: str, size: int, run: int):
    """One part's chart of one graded size (from 0) of a finished pattern, as SVG, numbered and with its legend as
    ``charts/<run>.svg`` (a pattern of one size has size 0)."""
    svg = document_services.size_chart_of_job(runtime(), job_id, size, run, caller())
    return Response(svg, mimetype="image/svg+xml")


@bp.route("/patterns/<string:job_id>/knitout/<int:run>.k", methods=["GET"])
@bp.response(200, content_type="text/plain")
@_problems(404, 409)
def pattern_knitout(job_id: str, run: int):
    """One part's knitout program (``;!knitout-2``) of a finished pattern job."""
    return Response(pattern_services.knitout_of_job(runtime().db, job_id, run, caller()), mimetype="text/plain",
                    headers={"Content-Disposition": f'attachment; filename="knit-{job_id}-part{run}.k"'})


# --- saved designs ---------------------------------------------------------------------------------------------

@bp.route("/saved-designs", methods=["GET"])
@bp.response(200, KnitDesignSummary(many=True))
def list_saved_designs():
    """Saved knit designs, newest first (names and versions only)."""
    return [d.to_dict() for d in design_services.list_designs(request_uow())]


@bp.route("/saved-designs", methods=["POST"])
@bp.arguments(KnitDesignBody)
@bp.response(201, KnitDesignSchema)
@_problems(422)
def create_saved_design(body):
    """Save a knit design: mesh, composition, layout, labels, pattern settings."""
    return design_services.create_design(request_uow(), body.pop("name"), body).to_dict()


@bp.route("/saved-designs/<string:design_id>", methods=["GET"])
@bp.response(200, KnitDesignSchema)
@_problems(404)
def get_saved_design(design_id: str):
    """One saved knit design."""
    return design_services.get_design(request_uow(), design_id).to_dict()


@bp.route("/saved-designs/<string:design_id>", methods=["PUT"])
@bp.arguments(KnitDesignUpdate)
@bp.response(200, KnitDesignSchema)
@_problems(404, 409, 422)
def save_saved_design(body, design_id: str):
    """Store a new version of a design loaded at ``version`` (409 when another tab saved it meanwhile)."""
    version, name = body.pop("version"), body.pop("name")
    return design_services.save_design(request_uow(), design_id, version, name, body).to_dict()


@bp.route("/saved-designs/<string:design_id>", methods=["DELETE"])
@bp.response(204)
@_problems(404)
def delete_saved_design(design_id: str):
    """Delete a saved knit design."""
    design_services.delete_design(request_uow(), design_id)
    return ""
