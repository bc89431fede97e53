"""REST resource of FabHacks, under ``/api/hacks/``: the part library, program checks, solves (jobs)."""

from __future__ import annotations

from flask import Response

from ..api.context import runtime
from ..api.jobs import job_accepted
from ..api.problems import documents_problems
from ..api.schemas import JobSchema
from ..api.tool_routes import make_tool_blueprint
from ..jobs import service as jobs
from . import services
from .schemas import (
    PartDetailSchema,
    PartSchema,
    ProgramBody,
    ProgramCheck,
    SearchParams,
    SolveParams,
)

__all__ = ["bp"]

bp = make_tool_blueprint("hacks", __name__, description="FabHacks: fixtures from everyday objects")


def _problems(*codes: int):
    return documents_problems(bp, *codes)


@bp.route("/parts", methods=["GET"])
@bp.response(200, PartSchema(many=True))
def parts():
    """The part library: primitives (type, shape, base frame, connection DoFs), mass, centre of mass."""
    return services.library_view()


@bp.route("/parts/<string:name>", methods=["GET"])
@bp.response(200, PartDetailSchema)
@_problems(404)
def part(name: str):
    """One part with its display mesh as JSON arrays (generated from its primitives, mm, part frame)."""
    return services.part_view(name)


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
    return Response(services.solve_scene_glb(runtime(), job_id), mimetype="model/gltf-binary",
                    headers={"Content-Disposition": f'attachment; filename="hack-{job_id}.glb"'})


@bp.route("/programs", methods=["POST"])
@bp.arguments(ProgramBody)
@bp.response(200, ProgramCheck)
@_problems(413, 422)
def check_program(body):
    """Read and pre-check a FabHaL program: its JSON form and the diagnostics, each with line and column. The
    quick checks only (milliseconds): whether its loops close is the solve job's work (POST /solves), never a
    web thread's."""
    return services.check_program(body["program"], closure=False, parts=body["parts"])


@bp.route("/solves", methods=["POST"])
@bp.arguments(SolveParams)
@bp.response(202, JobSchema)
@_problems(413, 422)
def start_solve(body):
    """Solve a program as a job: per-part world frames, residuals, fell-off report, timing in its result."""
    services.check_program(body["program"], closure=False, parts=body["parts"])  # not FabHaL: a 422 now
    job = jobs.submit_job(runtime(), "hacks", "solve", body)
    return job_accepted(job)


@bp.route("/searches", methods=["POST"])
@bp.arguments(SearchParams)
@bp.response(202, JobSchema)
@_problems(413, 422)
def start_search(body):
    """Program search as a job: every combination of the parameter values solved, variants ranked by target error."""
    services.validate_search(body["program"], body["parameters"])
    job = jobs.submit_job(runtime(), "hacks", "search", body)
    return job_accepted(job)
