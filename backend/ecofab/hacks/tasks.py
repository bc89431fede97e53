"""FabHacks job kinds: solving a program."""

from __future__ import annotations

from marshmallow import Schema, fields, validate

from ..fields import StrictBoolean
from ..jobs.registry import JobKind, JobRegistry, Progress
from . import services
from .fabhal import MAX_PROGRAM_CHARS
from .limits import DEFAULT_SEARCH_STARTS, DEFAULT_STARTS, MAX_STARTS

__all__ = ["SearchParams", "SolveParams", "register"]


class SolveParams(Schema):
    program = fields.String(required=True, validate=validate.Length(min=1, max=MAX_PROGRAM_CHARS),
                            metadata={"description": "FabHaL program text"})
    starts = fields.Integer(load_default=DEFAULT_STARTS, strict=True, validate=validate.Range(min=1, max=MAX_STARTS),
                            metadata={"description": "starting points of step 1 (more are tried before a failure "
                                                     "is reported)"})
    relax = StrictBoolean(load_default=True, metadata={"description": "step 2: relax under gravity"})
    seed = fields.Integer(load_default=0, strict=True, validate=validate.Range(min=0, max=2**31 - 1),
                          metadata={"description": "seed of the start sample (one seed, one answer)"})
    load_g = fields.Float(load_default=None, allow_none=True, validate=validate.Range(min=0, max=100_000),
                          metadata={"description": "the target object's weight in grams (default: the library's)"})
    parts = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=50),
                        metadata={"description": "user-defined parts (the library's JSON shape)"})


class SearchParams(Schema):
    program = fields.String(required=True, validate=validate.Length(min=1, max=MAX_PROGRAM_CHARS),
                            metadata={"description": "FabHaL program text using the parameter names"})
    parameters = fields.Dict(keys=fields.String(validate=validate.Regexp(r"^[A-Za-z_][A-Za-z0-9_]*$")),
                             values=fields.List(fields.Raw(), validate=validate.Length(min=1, max=50)),
                             required=True, validate=validate.Length(min=1, max=6),
                             metadata={"description": "name → values (numbers or part class names); every "
                                                      "combination is solved"})
    starts = fields.Integer(load_default=DEFAULT_SEARCH_STARTS, strict=True,
                            validate=validate.Range(min=1, max=MAX_STARTS))


def _search(params: dict, progress: Progress) -> dict:
    return services.search_programs(params["program"], params["parameters"], params["starts"], progress)


def _solve(params: dict, progress: Progress) -> dict:
    from ..jobs.errors import JobInputError

    try:
        return services.solve_program(params["program"], params["starts"], params["relax"], progress,
                                      params.get("parts") or [], seed=params.get("seed", 0),
                                      load_g=params.get("load_g"))
    except services.ProgramRefused as exc:
        raise JobInputError(exc.detail) from None


def _preload() -> None:
    """What a solve imports lazily (SciPy's optimize and linalg: most of a short solve's cost), and the library."""
    import scipy.linalg  # noqa: F401
    import scipy.optimize  # noqa: F401

    from .library import load_library

    load_library()


def register(registry: JobRegistry) -> None:
    # a solve has no effects outside its result: safe to retry after a lost worker
    registry.register(JobKind("hacks", "solve", _solve, SolveParams, time_limit_s=300, max_attempts=2,
                              description="Solve a FabHaL program (target pose, loops, gravity)", preload=_preload))
    registry.register(JobKind("hacks", "search", _search, SearchParams, time_limit_s=1800, max_attempts=2,
                              description="Solve every variant of a FabHaL program family, ranked by target error"))
