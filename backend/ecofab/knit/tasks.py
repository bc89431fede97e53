"""Knit job kinds: meshing a stored mesh with a composition (field, integer-grid map, quads, helix check)."""

from __future__ import annotations

from marshmallow import Schema, fields, validate

from ..jobs.registry import JobContext, JobKind, JobRegistry, Progress
from . import services

__all__ = ["LayoutParams", "register"]


class LayoutParams(Schema):
    mesh_id = fields.String(required=True, validate=validate.Length(min=1, max=64))
    grid_cm = fields.Float(required=True, validate=validate.Range(min=0.01, max=1000),
                           metadata={"description": "quad size, cm"})
    rules = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=200),
                        metadata={"description": '[{"rule": "C1"…"E6", "at": [x, y, z] cm, "spread_cm": 3}]'})
    strokes = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=50),
                          metadata={"description": '[{"points": [[x, y, z], …] cm, "direction": "course"}]: soft'})
    seams = fields.List(fields.Dict(), load_default=list, validate=validate.Length(max=50),
                        metadata={"description": '[{"points": [[x, y, z], …] cm, "closed": false}]'})


def _layout(params: dict, progress: Progress, ctx: JobContext) -> dict:
    surface = services.mesh_surface(ctx.db, params["mesh_id"])
    return services.build_grid_map(surface, {"rules": params["rules"], "seams": params["seams"],
                                                "strokes": params["strokes"]}, params["grid_cm"],
                                   progress)


def register(registry: JobRegistry) -> None:
    # a layout has no effects outside its result: safe to retry after a lost worker
    registry.register(JobKind("knit", "layout", _layout, LayoutParams, time_limit_s=600, max_attempts=2,
                              with_context=True, description="Mesh a surface: field, integer-grid map, quads"))
