"""FabHacks job kinds: solving a program."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..jobs.registry import JobKind, JobRegistry, Progress
from ..lazy import lazy_module
from .limits import SEARCH_TIME_LIMIT_S, SOLVE_TIME_LIMIT_S
from .schemas import SearchParams, SolveParams

if TYPE_CHECKING:
    from . import services
else:  # loaded by the first request or job that needs it (issue 18: the app builds without the tool cores)
    services = lazy_module(f"{__package__}.services")

__all__ = ["SearchParams", "SolveParams", "register"]


def _search(params: dict, progress: Progress) -> dict:
    return services.search_programs(params["program"], params["parameters"], params["starts"], progress,
                                    owned=params.get("owned") or {}).to_dict()


def _solve(params: dict, progress: Progress) -> dict:
    from ..jobs.errors import JobInputError

    try:
        return services.solve_program(params["program"], params["starts"], params["relax"], progress,
                                      params.get("parts") or [], seed=params.get("seed", 0),
                                      load_g=params.get("load_g"), bindings=params.get("bindings")).to_dict()
    except services.ProgramRefused as exc:
        raise JobInputError(exc.detail) from None


def register(registry: JobRegistry) -> None:
    # a solve has no effects outside its result: safe to retry after a lost worker
    registry.register(JobKind("hacks", "solve", _solve, SolveParams, time_limit_s=SOLVE_TIME_LIMIT_S, max_attempts=2,
                              description="Solve a FabHaL program (target pose, loops, gravity)"))
    registry.register(JobKind("hacks", "search", _search, SearchParams, time_limit_s=SEARCH_TIME_LIMIT_S,
                              max_attempts=2,
                              description="Solve every variant of a FabHaL program family, ranked by target error"))
