"""FabHacks job kinds: solving a program."""

from __future__ import annotations

from ..jobs.registry import JobKind, JobRegistry, Progress
from . import services
from .schemas import SearchParams, SolveParams

__all__ = ["SearchParams", "SolveParams", "register"]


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
