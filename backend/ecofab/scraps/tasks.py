"""ScrapPack job kinds: strip options for a session's next side, and the automatic run."""

from __future__ import annotations

from marshmallow import Schema, fields, validate

from ..fields import StrictBoolean
from ..jobs.registry import JobContext, JobKind, JobRegistry, Progress
from . import services
from .constants import DEFAULT_MAX_OPTIONS, DEFAULT_TIME_BUDGET_S
from .ranking import RANK_CRITERIA

__all__ = ["AutoParams", "OptionsParams", "register"]


class OptionsParams(Schema):
    session_id = fields.String(required=True)
    bins = fields.List(fields.String(), load_default=list, metadata={"description": "bin or meta-bin names"})
    thickness_min_in = fields.Float(load_default=None, allow_none=True, validate=validate.Range(min=0))
    thickness_max_in = fields.Float(load_default=None, allow_none=True, validate=validate.Range(min=0))
    fabric_count_min = fields.Integer(load_default=None, allow_none=True, validate=validate.Range(min=1))
    fabric_count_max = fields.Integer(load_default=None, allow_none=True, validate=validate.Range(min=1))
    required_scrap_ids = fields.List(fields.String(), load_default=list)
    rank_by = fields.String(load_default="waste", validate=validate.OneOf(RANK_CRITERIA))
    descending = StrictBoolean(load_default=False)
    colour_mode = fields.String(load_default="dominant", validate=validate.OneOf(["dominant", "average"]))
    max_options = fields.Integer(load_default=DEFAULT_MAX_OPTIONS, validate=validate.Range(min=1, max=200))
    time_budget_s = fields.Float(load_default=DEFAULT_TIME_BUDGET_S, validate=validate.Range(min=0.1, max=30))


class AutoParams(Schema):
    session_id = fields.String(required=True)
    time_budget_s = fields.Float(load_default=DEFAULT_TIME_BUDGET_S, validate=validate.Range(min=0.1, max=30))


def _options(params: dict, progress: Progress, ctx: JobContext) -> dict:
    return services.run_options(ctx.uow(), params, progress)


def _auto(params: dict, progress: Progress, ctx: JobContext) -> dict:
    return services.run_auto(ctx.uow(), params, progress)


def register(registry: JobRegistry) -> None:
    registry.register(JobKind("scraps", "options", _options, OptionsParams, time_limit_s=60, max_attempts=2,
                              with_context=True, description="Strip options for the next side of a session"))
    # an automatic run saves the session at its end, so re-running it after a lost worker is safe
    registry.register(JobKind("scraps", "auto", _auto, AutoParams, time_limit_s=1800, max_attempts=2,
                              with_context=True, description="Least-waste automatic packing to the end"))
