"""A finished pattern's drawings as downloads: the schematic (each part drawn flat with its measurements) of the
pattern, or of one of its graded sizes, as SVG. Read the way the pattern's other downloads are
(:func:`pattern_services.pattern_pdf_of_job`): the file the job kept when it kept one, else made again from the
job's stored layout, labels and gauge. 404 for no such job or size, 409 while the job is not done."""

from __future__ import annotations

from typing import Any

from .pipeline import stitch_graph
from .refusals import translated

__all__ = ["schematic_of_job"]


def _sizes_of(params: dict[str, Any], result: dict[str, Any]) -> list[str]:
    """The names of a pattern's graded sizes (none for a pattern of one size): the result's, else the request's."""
    for where in (result, params):
        sizes = where.get("sizes")
        if isinstance(sizes, list) and sizes:
            return [str(s.get("name", k + 1)) if isinstance(s, dict) else str(s) for k, s in enumerate(sizes)]
    return []


def schematic_of_job(rt: Any, job_id: str, size: int | None = None) -> str:
    """The schematic (SVG) of a finished ``knit.pattern`` job; with ``size`` (from 0), of that graded size."""
    from ..errors import NotFound
    from ..jobs.service import kept_job_file
    from .pattern.schematic import schematic_svg
    from .pattern_services import _layout_of_params, pattern_job

    params, result = pattern_job(rt.db, job_id)
    names = _sizes_of(params, result)
    if size is not None:
        count = max(len(names), 1)
        if not 0 <= size < count:
            raise NotFound(f"the pattern has no size {size}; it has size"
                           f"{'s' if count > 1 else ''} 0{f'–{count - 1}' if count > 1 else ''}")
        kept = kept_job_file(rt, job_id, f"schematic-{size}.svg")
        if kept is not None:
            return kept.decode()
        if size > 0:  # a graded size is made by the job that grades; nothing to make it again from here
            raise NotFound(f"the pattern job {job_id} kept no schematic for size {size}")
    kept = kept_job_file(rt, job_id, "schematic.svg")
    if kept is not None:
        return kept.decode()
    with translated():
        kp = stitch_graph(_layout_of_params(rt, params), params.get("labels"), params["gauge"])
    return schematic_svg(kp, size_name=names[0] if names and size is not None else None)
