"""Knit job kinds: the cross field of a composition, meshing a stored mesh (field, integer-grid map, quads, helix
check), and meshing a parametric template. Each takes seconds to minutes, so none runs on a web thread."""

from __future__ import annotations

from ..jobs.registry import JobContext, JobKind, JobRegistry, Progress
from . import services
from .schemas import ANNOTATION_KEYS, FieldParams, LayoutParams, TemplateParams

__all__ = ["FieldParams", "LayoutParams", "TemplateParams", "register"]


def _annotations(params: dict) -> dict:
    return {k: params.get(k) for k in ANNOTATION_KEYS}


def _field(params: dict, progress: Progress, ctx: JobContext) -> dict:
    progress(0.05, "building the cross field")
    return services.build_field(services.mesh_surface(ctx.uow(), params["mesh_id"]), _annotations(params))


def _template(params: dict, progress: Progress, ctx: JobContext) -> dict:
    progress(0.05, f"meshing {len(params['mesh_ids'])} variations with one layout")
    return services.template_layout_view(ctx.uow(), params["mesh_ids"], _annotations(params), params["grid_cm"])


def _layout(params: dict, progress: Progress, ctx: JobContext) -> dict:
    surface = services.mesh_surface(ctx.uow(), params["mesh_id"])
    return services.build_grid_map(surface, {k: params.get(k) for k in ANNOTATION_KEYS}, params["grid_cm"],
                                   progress)


def register(registry: JobRegistry) -> None:
    # a layout has no effects outside its result: safe to retry after a lost worker
    registry.register(JobKind("knit", "layout", _layout, LayoutParams, time_limit_s=600, max_attempts=2,
                              with_context=True, description="Mesh a surface: field, integer-grid map, quads"))
    registry.register(JobKind("knit", "field", _field, FieldParams, time_limit_s=300, max_attempts=2,
                              with_context=True, description="The cross field of a composition on a surface"))
    registry.register(JobKind("knit", "template", _template, TemplateParams, time_limit_s=900, max_attempts=2,
                              with_context=True, description="Mesh a parametric template with one quad layout"))
