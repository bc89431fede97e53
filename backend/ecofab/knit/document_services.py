"""A finished pattern's drawings as downloads: the schematic (each part drawn flat with its measurements) of the
pattern or of one of its graded sizes, and a graded size's charts, as SVG. Read the way the pattern's other
downloads are (:func:`pattern_services.pattern_pdf_of_job`): the file the job kept when it kept one, else made
again from the job's stored layout, labels, gauge and sizes. 404 for no such job, size or part, 409 while the job
is not done."""

from __future__ import annotations

from typing import Any

from .pipeline import stitch_graph
from .refusals import translated

__all__ = ["schematic_of_job", "size_chart_of_job"]


def _sizes_of(params: dict[str, Any], result: dict[str, Any]) -> list[tuple[str, float | None]]:
    """A pattern's graded sizes, (name, measurement cm), none for a pattern of one size: the result's (each size's
    ``name`` and ``measurement_cm``), else the request's list of measurements."""
    for where in (result, params):
        sizes = where.get("sizes") or where.get("sizes_cm")
        if isinstance(sizes, list) and sizes:
            out: list[tuple[str, float | None]] = []
            for k, s in enumerate(sizes):
                if isinstance(s, dict):
                    cm = s.get("measurement_cm")
                    out.append((str(s.get("name", k + 1)), float(cm) if cm is not None else None))
                else:
                    out.append((f"{float(s):g} cm", float(s)))
            return out
    return []


def _size_pattern(rt: Any, job_id: str, params: dict[str, Any], sizes: list[tuple[str, float | None]],
                  size: int | None, owner: Any) -> tuple[Any, str | None]:
    """The stitch graph of the job's pattern (``size`` None: the shape at its own size) or of one graded size, made
    again from the job's stored layout, labels, gauge and sizes (the grading the job did), with the size's name."""
    from ..errors import NotFound
    from .pattern_services import _layout_of_params

    lay = _layout_of_params(rt, params, owner)
    with translated():
        kp = stitch_graph(lay, params.get("labels"), params["gauge"])
    if size is None or not sizes:
        return kp, None
    name, cm = sizes[size]
    if cm is None:
        raise NotFound(f"the pattern job {job_id} does not say the measurement of size {size}")
    from .pattern.grading import graded_patterns

    with translated():
        graded = graded_patterns(lay.patches, kp.labels, kp.gauge, [c for _, c in sizes if c is not None])
    return graded[size], name


def _checked_size(sizes: list[tuple[str, float | None]], size: int) -> None:
    from ..errors import NotFound

    count = max(len(sizes), 1)
    if not 0 <= size < count:
        raise NotFound(f"the pattern has no size {size}; it has size"
                       f"{'s' if count > 1 else ''} 0{f'–{count - 1}' if count > 1 else ''}")


def schematic_of_job(rt: Any, job_id: str, size: int | None = None, *, owner: Any) -> str:
    """The schematic (SVG) of a finished ``knit.pattern`` job; with ``size`` (from 0), of that graded size."""
    from ..jobs.service import kept_job_file
    from .pattern.schematic import schematic_svg
    from .pattern_services import pattern_job

    params, result = pattern_job(rt.db, job_id, owner)
    sizes = _sizes_of(params, result)
    if size is not None:
        _checked_size(sizes, size)
        kept = kept_job_file(rt, job_id, f"schematic-{size}.svg", owner=owner)
    else:
        kept = kept_job_file(rt, job_id, "schematic.svg", owner=owner)
    if kept is not None:
        return kept.decode()
    kp, name = _size_pattern(rt, job_id, params, sizes, size, owner)
    return schematic_svg(kp, size_name=name)


def size_chart_of_job(rt: Any, job_id: str, size: int, run: int, owner: Any) -> str:
    """Part ``run``'s chart (SVG) of graded size ``size`` (from 0) of a finished pattern job (a pattern of one size
    has size 0: its own charts)."""
    from ..errors import NotFound
    from ..jobs.service import kept_job_file
    from .pattern.charts import chart_svg
    from .pattern_services import pattern_job

    params, result = pattern_job(rt.db, job_id, owner)
    sizes = _sizes_of(params, result)
    _checked_size(sizes, size)
    if not 0 <= run < len(result["runs"]):
        raise NotFound(f"the pattern has no part {run}; it has parts 0–{len(result['runs']) - 1}")
    kept = kept_job_file(rt, job_id, f"size-{size}-chart-{run}.svg" if sizes else f"chart-{run}.svg", owner=owner)
    if kept is not None:
        return kept.decode()
    kp, _ = _size_pattern(rt, job_id, params, sizes, size, owner)
    return chart_svg(kp, run)
