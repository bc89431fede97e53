"""Knit job kinds: meshing a stored mesh with a composition (field, integer-grid map, quads, helix check)."""

from __future__ import annotations

from marshmallow import fields, validate

from ..jobs.registry import JobContext, JobKind, JobRegistry, Progress
from . import services
from .schemas import ANNOTATION_KEYS, AnnotationsSchema

__all__ = ["LayoutParams", "register"]


class LayoutParams(AnnotationsSchema):
    mesh_id = fields.String(required=True, validate=validate.Length(min=1, max=64))
    grid_cm = fields.Float(required=True, validate=validate.Range(min=0.01, max=1000),
                           metadata={"description": "quad size, cm"})


def _layout(params: dict, progress: Progress, ctx: JobContext) -> dict:
    surface = services.mesh_surface(ctx.uow(), params["mesh_id"])
    return services.build_grid_map(surface, {k: params.get(k) for k in ANNOTATION_KEYS}, params["grid_cm"],
                                   progress)


def register(registry: JobRegistry) -> None:
    # a layout has no effects outside its result: safe to retry after a lost worker
    registry.register(JobKind("knit", "layout", _layout, LayoutParams, time_limit_s=600, max_attempts=2,
                              with_context=True, description="Mesh a surface: field, integer-grid map, quads"))
