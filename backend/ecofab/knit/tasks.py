"""Knit job kinds: the cross field of a composition, meshing a stored mesh into a stored layout (field,
integer-grid map, quads, helix check: ``pipeline.layout``), its pattern (``pipeline.pattern``) and meshing a
parametric template. Each takes seconds to minutes, so none runs on a web thread."""

from __future__ import annotations

from typing import TYPE_CHECKING, cast

from ..jobs.registry import JobContext, JobKind, JobOutput, JobRegistry, Progress
from ..lazy import lazy_module
from .schemas import ANNOTATION_KEYS, FieldParams, LayoutParams, PatternParams, TemplateParams, annotations_of

if TYPE_CHECKING:
    from . import services
    from .views import RulesDocument
else:  # loaded by the first request or job that needs it (issue 18: the app builds without the tool cores)
    services = lazy_module(f"{__package__}.services")

__all__ = ["FieldParams", "LayoutParams", "PatternParams", "TemplateParams", "register"]


def _annotations(params: dict) -> RulesDocument:
    """The rules document of a job's parameters (loaded by its schema), as it was sent."""
    return cast("RulesDocument", {k: params[k] for k in ANNOTATION_KEYS if params.get(k) is not None})


def _field(params: dict, progress: Progress, ctx: JobContext) -> dict:
    progress(0.05, "building the cross field")
    return services.build_field(services.mesh_surface(ctx.uow(), params["mesh_id"]),
                                annotations_of(_annotations(params))).to_dict()


def _template(params: dict, progress: Progress, ctx: JobContext) -> dict:
    progress(0.05, f"meshing {len(params['mesh_ids'])} variations with one layout")
    return services.template_layout_view(ctx.uow(), params["mesh_ids"], annotations_of(_annotations(params)),
                                         params["grid_cm"]).to_dict()


def _layout(params: dict, progress: Progress, ctx: JobContext) -> dict:
    # the layout is stored under this job's id: a run again after a lost worker finds what the first stored (its
    # result only was lost) instead of storing a second; otherwise it meshes from the start (nothing else written)
    done = services.stored_layout(ctx.uow(), ctx.job_id)
    if done is not None:
        return done.to_dict()
    annotations = _annotations(params)
    surface = services.mesh_surface(ctx.uow(), params["mesh_id"])
    # a refusal (a 422 on a request) ends the job as failed with its message: the runner does not try it again
    layout = services.make_layout(surface, annotations_of(annotations), params["grid_cm"], progress)
    progress(0.98, "storing the layout")
    return services.store_layout(ctx.uow(), params["mesh_id"], annotations, layout, layout_id=ctx.job_id).to_dict()


def _pattern(params: dict, progress: Progress, ctx: JobContext) -> JobOutput:
    from . import pattern_services

    files: dict[str, tuple[bytes, str]] = {}  # the charts and the PDF, kept with the job (served as they are)
    view = pattern_services.pattern_of_layout(ctx.uow(), params, progress, files)
    return JobOutput(data=view.to_dict(), files=files)


def register(registry: JobRegistry) -> None:
    # a layout's one effect, the stored layout, is keyed by the job: safe to retry after a lost worker
    registry.register(JobKind("knit", "layout", _layout, LayoutParams, time_limit_s=600, max_attempts=2,
                              with_context=True, description="Mesh a surface: field, integer-grid map, quads"))
    registry.register(JobKind("knit", "field", _field, FieldParams, time_limit_s=300, max_attempts=2,
                              with_context=True, description="The cross field of a composition on a surface"))
    registry.register(JobKind("knit", "pattern", _pattern, PatternParams, time_limit_s=900, max_attempts=2,
                              with_context=True, description="Stitches, hand instructions and checked knitout"))
    registry.register(JobKind("knit", "template", _template, TemplateParams, time_limit_s=900, max_attempts=2,
                              with_context=True, description="Mesh a parametric template with one quad layout"))
