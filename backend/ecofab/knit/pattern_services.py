"""Knit-tool use cases after meshing: labelling a stored layout (check, complete), a pattern request checked at
once and made as a job (``pipeline.pattern``: stitches, hand instructions, knitout checked on the virtual machine,
yarn), and the pattern's downloads. The work is the pipeline's; these load, translate and serialise. The CLI calls
the same functions with a layout read from its ``.layout.json``."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from .defaults import DEFAULT_GAUGE, DEFAULT_METRES_PER_100G
from .pipeline import Layout, labelled, layout_from_document, pattern, pattern_inputs, stitch_graph
from .refusals import translated
from .views import (
    DesignView,
    HandView,
    KnitoutView,
    LabelResultView,
    LayoutSideView,
    MachineSeamView,
    PatchSummaryView,
    PatternView,
    RunView,
    SizeView,
    YarnView,
)

if TYPE_CHECKING:
    from .pipeline import LabelsInput

__all__ = ["DEFAULT_GAUGE", "chart_of_job", "check_pattern_request", "design_view", "knitout_of_job",
           "layout_of_document", "pattern_job", "pattern_of_layout", "pattern_pdf_of_job", "pattern_view",
           "stored_design_view"]


def layout_of_document(doc: Any) -> Layout:
    """A layout from a document (the CLI's ``.layout.json``, a grid result); 422 if it is not one."""
    with translated():
        return layout_from_document(doc)


def _stored(uow: Any, layout_id: str) -> Layout:
    from .services import load_layout  # the storing use cases, with the meshing ones: imported when a layout is read

    return load_layout(uow, layout_id)


def _layout(lay: Layout | dict[str, Any]) -> Layout:
    return lay if isinstance(lay, Layout) else layout_of_document(lay)


def design_view(lay: Layout | dict[str, Any], labels: LabelsInput, complete: bool = True) -> DesignView:
    """Check a (partial) labelling of a layout (or of a layout document) — knittable, or why not, naming patches
    and sides — and, with ``complete``, finish it with the fewest seams (Z3 within its work budget: a 422 saying
    so when it runs out)."""
    lay = _layout(lay)
    with translated():
        result = labelled(lay, labels, complete)
        patches = lay.patches
    return DesignView(result=LabelResultView.of(result), sides=[LayoutSideView.of(s) for s in patches.sides],
                      patches=[PatchSummaryView.of(g) for g in patches.grids])


def stored_design_view(uow: Any, layout_id: str, labels: LabelsInput, complete: bool = True) -> DesignView:
    """:func:`design_view` of a stored layout (404 when there is none)."""
    return design_view(_stored(uow, layout_id), labels, complete)


def check_pattern_request(uow: Any, layout_id: str, labels: LabelsInput, gauge: str) -> None:
    """What a pattern request is refused for at once, before its job: no such layout (404), labels that do not
    fit it or a gauge that does not read (422). Milliseconds: whether the labelling is knittable is the job's
    (its first step, the Z3 completion), as is everything after it."""
    lay = _stored(uow, layout_id)
    with translated():
        pattern_inputs(lay, labels, gauge)


def pattern_view(lay: Layout | dict[str, Any], labels: LabelsInput, gauge: str = DEFAULT_GAUGE,
                 metres_per_100g: float = DEFAULT_METRES_PER_100G, validate: bool = True,
                 progress: Callable[[float, str], None] | None = None,
                 files: dict[str, tuple[bytes, str]] | None = None, sizes: list[float] | None = None
                 ) -> PatternView:
    """The whole pattern (:func:`pipeline.pattern`) as the pattern job's result: the completed labelling, the runs
    with their counts, hand instructions, one knitout program per run (``validated`` only when every one passed
    the virtual machine), the joins the machine leaves to sewing, the yarn. With ``files``, the documents a person
    downloads are added to it — ``chart-<run>.svg`` per part and ``instructions.pdf`` — so the job keeps them and
    nothing is made again per download."""
    report = progress or (lambda f, m: None)
    t0 = time.perf_counter()
    lay = _layout(lay)
    with translated():
        made = pattern(lay, labels, gauge, metres_per_100g, report, validate, sizes)
    if files is not None:
        report(0.96, "drawing the charts and the PDF")
        files.update(made.documents())
    kp = made.knit
    return PatternView(
        labels=LabelResultView.of(kp.labels), gauge=gauge, stitches=kp.stitches,
        runs=[RunView.of(r) for r in kp.runs], hand=HandView.of(made.hand),
        knitout=[KnitoutView.of(p, c) for p, c in zip(made.programs, made.checks, strict=True)],
        validated=made.validated, checked=all(c.ok for c in made.checks),
        machine_seams=[MachineSeamView(run=m["run"], continues=m["continues"]) for m in made.machine_seams],
        yarn=YarnView.of(made.yarn),
        sizes=[SizeView(name=z["name"], measurement_cm=z["measurement_cm"], factor=z["factor"],
                        largest_circumference_cm=z["largest_circumference_cm"], stitches=z["stitches"],
                        yarn=YarnView.of(z["yarn"])) for z in made.sizes],
        notes=kp.notes, seconds=round(time.perf_counter() - t0, 3))


def pattern_of_layout(uow: Any, params: dict[str, Any], progress: Callable[[float, str], None] | None = None,
                      files: dict[str, tuple[bytes, str]] | None = None, sizes: list[float] | None = None
                 ) -> PatternView:
    """The pattern job's use case: its stored layout read, the pattern made (see :func:`pattern_view`)."""
    return pattern_view(_stored(uow, params["layout_id"]), params.get("labels"), params["gauge"],
                        params["metres_per_100g"], params["machine_check"], progress, files, params.get("sizes"))


# --- a finished pattern's downloads ---------------------------------------------------------------------------

def pattern_job(db: Any, job_id: str, owner: Any) -> tuple[dict[str, Any], dict[str, Any]]:
    """A succeeded ``knit.pattern`` job's parameters and result (404 for no such job, 409 while it is not done)."""
    from ..jobs.service import finished_result, job_params

    result = finished_result(db, job_id, "knit", "pattern", "pattern", owner=owner)
    return job_params(db, job_id, owner=owner), result


def _layout_of_params(rt: Any, params: dict[str, Any], owner: Any) -> Layout:
    """The layout a pattern job was made from: stored (``layout_id``), or — a job from before layouts were stored —
    the result of the layout job it named (``layout_job``)."""
    if "layout_id" in params:
        return _stored(rt.uow(owner), params["layout_id"])
    from ..jobs.service import finished_result

    return layout_of_document(finished_result(rt.db, params["layout_job"], "knit", "layout", "layout",
                                                     owner=owner))


def pattern_pdf_of_job(rt: Any, job_id: str, owner: Any) -> bytes:
    """The PDF of a finished pattern job: the one the job kept (or, for an older job, made again)."""
    from ..jobs.service import kept_job_file
    from .pattern.hand_pattern import hand_pattern
    from .pattern.pattern_pdf import pattern_pdf

    params, _ = pattern_job(rt.db, job_id, owner)
    kept = kept_job_file(rt, job_id, "instructions.pdf", owner=owner)  # kept by the job; older jobs kept none
    if kept is not None:
        return kept
    with translated():
        kp = stitch_graph(_layout_of_params(rt, params, owner), params.get("labels"), params["gauge"])
    return pattern_pdf(kp, hand_pattern(kp, metres_per_100g=params["metres_per_100g"]))


def knitout_of_job(db: Any, job_id: str, run: int, owner: Any) -> str:
    """The knitout program that knits part ``run`` of a finished pattern job."""
    from ..errors import NotFound

    _, result = pattern_job(db, job_id, owner)
    # a program knits one piece: it is found by any of its parts (results before issue 31 list one part each)
    programs = {r: p["text"] for p in result["knitout"] for r in p.get("runs") or [p["run"]]}
    if run not in programs:
        raise NotFound(f"the pattern has no part {run}; it has parts {', '.join(map(str, sorted(programs)))}")
    return programs[run]


def chart_of_job(rt: Any, job_id: str, run: int, owner: Any) -> str:
    """One part's chart (SVG) of a finished pattern job: the one the job kept (or, for an older job, made again)."""
    from ..errors import NotFound
    from ..jobs.service import kept_job_file
    from .pattern.charts import chart_svg

    params, result = pattern_job(rt.db, job_id, owner)
    if not 0 <= run < len(result["runs"]):
        raise NotFound(f"the pattern has no part {run}; it has parts 0–{len(result['runs']) - 1}")
    kept = kept_job_file(rt, job_id, f"chart-{run}.svg", owner=owner)
    if kept is not None:
        return kept.decode()
    with translated():
        kp = stitch_graph(_layout_of_params(rt, params, owner), params.get("labels"), params["gauge"])
    return chart_svg(kp, run)
