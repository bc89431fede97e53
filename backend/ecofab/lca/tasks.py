"""DeltaLCA job kinds: running a comparison (both inventories rebuilt, the integer program solved)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from marshmallow import Schema, fields

from ..jobs.registry import JobContext, JobKind, JobRegistry, Progress
from ..lazy import lazy_module

if TYPE_CHECKING:
    from . import services
else:  # loaded by the first request or job that needs it (issue 18: the app builds without the tool cores)
    services = lazy_module(f"{__package__}.services")

__all__ = ["CompareParams", "register"]


class CompareParams(Schema):
    comparison_id = fields.String(required=True)


def _compare(params: dict, progress: Progress, ctx: JobContext) -> dict:
    return services.run_comparison(ctx.uow(), params["comparison_id"], progress, job_id=ctx.job_id)


def register(registry: JobRegistry) -> None:
    # re-running a comparison only overwrites its result: safe to retry after a lost worker
    registry.register(JobKind("lca", "compare", _compare, CompareParams, time_limit_s=300, max_attempts=2,
                              with_context=True, description="Compare two designs' carbon footprints"))
