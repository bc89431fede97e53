"""FabHacks job kinds: solving a program."""

from __future__ import annotations

from marshmallow import Schema, fields, validate

from ..api.fields import StrictBoolean
from ..jobs.registry import JobKind, JobRegistry, Progress
from . import services
from .fabhal import MAX_PROGRAM_CHARS

__all__ = ["SolveParams", "register"]


class SolveParams(Schema):
    program = fields.String(required=True, validate=validate.Length(min=1, max=MAX_PROGRAM_CHARS),
                            metadata={"description": "FabHaL program text"})
    starts = fields.Integer(load_default=8, strict=True, validate=validate.Range(min=1, max=64),
                            metadata={"description": "starting points of step 1"})
    relax = StrictBoolean(load_default=True, metadata={"description": "step 2: relax under gravity"})


def _solve(params: dict, progress: Progress) -> dict:
    return services.solve_program(params["program"], params["starts"], params["relax"], progress)


def register(registry: JobRegistry) -> None:
    # a solve has no effects outside its result: safe to retry after a lost worker
    registry.register(JobKind("hacks", "solve", _solve, SolveParams, time_limit_s=300, max_attempts=2,
                              description="Solve a FabHaL program (target pose, loops, gravity)"))
