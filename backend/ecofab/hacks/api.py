"""REST resource of FabHacks, under ``/api/hacks/``: the part library, program checks, solves (jobs)."""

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
from .limits import MESH_UNITS_MM
from .schemas import (
    ConnectivitySchema,
    GalleryEntrySchema,
    HackDesignBody,
    HackDesignSchema,
    HackDesignSummary,
    HackDesignUpdate,
    ObjectMeshSchema,
    PartDetailSchema,
    PartSchema,
    ProgramBody,
    ProgramCheck,
    SearchParams,
    SolveParams,
    UserPartsBody,
)

if TYPE_CHECKING:
    from . import design_services as designs
    from . import services
else:  # loaded by the first request or job that needs it (issue 18: the app builds without the tool cores)
    services = lazy_module(f"{__package__}.services")
    designs = lazy_module(f"{__package__}.design_services")

__all__ = ["bp"]

bp = make_tool_blueprint("hacks", __name__, description="FabHacks: fixtures from everyday objects")


def _problems(*codes: int):
    return documents_problems(bp, *codes)


@bp.route("/parts", methods=["GET"])
@bp.response(200, PartSchema(many=True))
def parts():
    """The part library: primitives (type, shape, base frame, connection DoFs), mass, centre of mass."""
    return [p.to_dict() for p in services.library_view()]


@bp.route("/designs", methods=["GET"])
@bp.response(200, HackDesignSummary(many=True))
def list_designs():
    """Saved designs, most recently saved first."""
    return designs.list_designs(request_uow())


@bp.route("/designs", methods=["POST"])
@bp.arguments(HackDesignBody)
@bp.response(201, HackDesignSchema)
@_problems(413, 422)
def create_design(body):
    """Save a new design: its program, owned-part counts and own parts (validated: a bad part says which)."""
    return designs.create_design(request_uow(), body["name"], body["program"], body["owned"], body["parts"])


@bp.route("/designs/<string:design_id>", methods=["GET"])
@bp.response(200, HackDesignSchema)
@_problems(404)
def get_design(design_id: str):
    """One saved design."""
    return designs.get_design(request_uow(), design_id)


@bp.route("/designs/<string:design_id>", methods=["PUT"])
@bp.arguments(HackDesignUpdate)
@bp.response(200, HackDesignSchema)
@_problems(404, 409, 413, 422)
def save_design(body, design_id: str):
    """Save a new version of a design, if it is still at ``version`` (else 409: it was saved elsewhere)."""
    return designs.save_design(request_uow(), design_id, body["version"], body["name"], body["program"],
                               body["owned"], body["parts"])


@bp.route("/designs/<string:design_id>", methods=["DELETE"])
@bp.response(204)
@_problems(404)
def delete_design(design_id: str):
    """Delete a saved design."""
    designs.delete_design(request_uow(), design_id)
    return ""


_MULTIPART_OBJECT_MESH = {"required": True, "content": {"multipart/form-data": {"schema": {
    "type": "object", "required": ["file"],
    "properties": {"file": {"type": "string", "format": "binary", "description": "an .obj, .stl or .ply mesh"},
                   "unit": {"type": "string", "enum": sorted(MESH_UNITS_MM),
                            "description": "what one unit of the file is (default mm)"}}}}}}
OBJECT_MESH_TYPES = {k: KNOWN_TYPES[k] for k in (".obj", ".ply", ".stl")}


@bp.route("/object-meshes", methods=["POST"])
@bp.doc(requestBody=_MULTIPART_OBJECT_MESH)
@bp.response(200, ObjectMeshSchema)
@_problems(413, 415, 422)
def object_mesh():
    """A mesh file of the user's own object, simplified to a display mesh (at most MAX_OWN_MESH_FACES triangles,
    mm) that its part description carries as ``mesh``; nothing is stored."""
    upload, name, _ = accepted_upload(request.files, allowed=OBJECT_MESH_TYPES)
    unit = request.form.get("unit") or "mm"
    if unit not in MESH_UNITS_MM:
        raise ValidationFailed(f"unit is one of {', '.join(sorted(MESH_UNITS_MM))}", errors={"unit": ["unknown unit"]})
    return services.object_mesh(upload.read(), name, MESH_UNITS_MM[unit]).to_dict()


# its own path: under /parts/<name> a GET of "check" would be read as a part of that name
@bp.route("/user-parts", methods=["POST"])
@bp.arguments(UserPartsBody)
@bp.response(200, PartSchema(many=True))
@_problems(413, 422)
def check_user_parts(body):
    """Validate the user's own parts (a JSON file of parts in the library's shape) and answer them as library
    entries; a bad part is a 422 that names it and says what is wrong."""
    return [p.to_dict() for p in services.user_parts_view(body["parts"])]


@bp.route("/connectivity", methods=["GET"])
@bp.response(200, ConnectivitySchema)
def connectivity():
    """Which kinds of primitive connect at all (seed Table 4.2); the size checks are the program check's."""
    return {"pairs": services.connectable_pairs()}


@bp.route("/gallery", methods=["GET"])
@bp.response(200, GalleryEntrySchema(many=True))
def gallery():
    """The published gallery's programs (seed Table A.5) and the program families for search."""
    return [g.to_dict() for g in services.gallery_view()]


@bp.route("/parts/<string:name>", methods=["GET"])
@bp.response(200, PartDetailSchema)
@_problems(404)
def part(name: str):
    """One part with its display mesh as JSON arrays (generated from its primitives, mm, part frame)."""
    return services.part_view(name).to_dict()


@bp.route("/parts/<string:name>/mesh.glb", methods=["GET"])
@bp.response(200, content_type="model/gltf-binary")
@_problems(404)
def part_glb(name: str):
    """The part's display mesh as binary glTF (metres, y up)."""
    return Response(services.part_glb(name), mimetype="model/gltf-binary",
                    headers={"Content-Disposition": f'attachment; filename="{name}.glb"'})


@bp.route("/solves/<string:job_id>/scene.glb", methods=["GET"])
@bp.response(200, content_type="model/gltf-binary")
@_problems(404, 409)
def solve_scene(job_id: str):
    """Export of a solved assembly: every part's display mesh at its solved world frame, binary glTF."""
    return Response(services.solve_scene_glb(runtime(), job_id, caller()), mimetype="model/gltf-binary",
                    headers={"Content-Disposition": f'attachment; filename="hack-{job_id}.glb"'})


@bp.route("/solves/<string:job_id>/sheet.pdf", methods=["GET"])
@bp.response(200, content_type="application/pdf")
@_problems(404, 409)
def solve_sheet(job_id: str):
    """The build sheet of a solved assembly (PDF): parts list with weights, numbered steps each with a picture of
    the fixture at rest after it, the positions to set and the connections to fix. 409 while the solve runs, or
    when it found nothing to build."""
    return Response(services.solve_sheet_pdf(runtime(), job_id, caller()), mimetype="application/pdf",
                    headers={"Content-Disposition": f'attachment; filename="hack-{job_id}-build-sheet.pdf"'})


@bp.route("/programs", methods=["POST"])
@bp.arguments(ProgramBody)
@bp.response(200, ProgramCheck)
@_problems(413, 422)
def check_program(body):
    """Read and pre-check a FabHaL program: its JSON form and the diagnostics, each with line and column. The
    quick checks only (milliseconds): whether its loops close is the solve job's work (POST /solves), never a
    web thread's."""
    return services.check_program(body["program"], closure=False, parts=body["parts"],
                                  bindings=body["bindings"]).to_dict()


@bp.route("/solves", methods=["POST"])
@bp.arguments(SolveParams)
@bp.response(202, JobSchema)
@_problems(413, 422)
def start_solve(body):
    """Solve a program as a job: per-part world frames, residuals, fell-off report, timing in its result."""
    # not FabHaL: a 422 now
    services.check_program(body["program"], closure=False, parts=body["parts"], bindings=body["bindings"])
    job = jobs.submit_job(runtime(), "hacks", "solve", body, owner=caller())
    return job_accepted(job)


@bp.route("/searches", methods=["POST"])
@bp.arguments(SearchParams)
@bp.response(202, JobSchema)
@_problems(413, 422)
def start_search(body):
    """Program search as a job: every combination of the parameter values solved, variants ranked by target error."""
    services.validate_search(body["program"], body["parameters"])
    job = jobs.submit_job(runtime(), "hacks", "search", body, owner=caller())
    return job_accepted(job)
