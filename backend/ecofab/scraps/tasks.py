"""ScrapPack job kinds: strip options for a session's next side, and the automatic run."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..jobs.registry import JobContext, JobKind, JobRegistry, Progress
from ..lazy import lazy_module
from .schemas import AutoParams, OptionsParams, RailFenceLengthsParams

if TYPE_CHECKING:
    from . import services
else:  # loaded by the first request or job that needs it (issue 18: the app builds without the tool cores)
    services = lazy_module(f"{__package__}.services")

__all__ = ["AutoParams", "OptionsParams", "RailFenceLengthsParams", "register"]


def _options(params: dict, progress: Progress, ctx: JobContext) -> dict:
    return services.run_options(ctx.uow(), params, progress).to_dict()


def _auto(params: dict, progress: Progress, ctx: JobContext) -> dict:
    return services.run_auto(ctx.uow(), params, progress).to_dict()


def _rail_fence_lengths(params: dict, progress: Progress, ctx: JobContext) -> dict:
    return services.run_rail_fence_lengths(ctx.uow(), params, progress).to_dict()


def register(registry: JobRegistry) -> None:
    registry.register(JobKind("scraps", "options", _options, OptionsParams, time_limit_s=60, max_attempts=2,
                              with_context=True, description="Strip options for the next side of a session"))
    # an automatic run saves the session at its end, so re-running it after a lost worker is safe
    registry.register(JobKind("scraps", "auto", _auto, AutoParams, time_limit_s=1800, max_attempts=2,
                              with_context=True, description="Least-waste automatic packing to the end"))
    # reads only: safe to retry
    registry.register(JobKind("scraps", "rail_fence_lengths", _rail_fence_lengths, RailFenceLengthsParams,
                              time_limit_s=1800, max_attempts=2, with_context=True,
                              description="Rail Fence start lengths tried on a set: which complete the block"))
