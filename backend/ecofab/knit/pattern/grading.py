"""Graded sizes: one layout and one labelling knit at several sizes. A size is the shape scaled — the layout's
quads, their patches and seams the same, every length times a factor — so the parts, markers and seams of every
size are the same and only the numbers change, as in a designer's graded pattern ("CO 110 (120, 132) sts").

Sizes are given as measurements: the largest circumference of the shape (its widest round; for a shape knit only
flat, its widest row), e.g. head circumferences 50, 54 and 58 cm for a hat. Each size's factor is its
measurement over the shape's own, measured on its stitches at the gauge (to within half a stitch). The same
holds for the template variations of one layout (same quads, scaled meshes): the factor is then the variation's.
"""

from __future__ import annotations

import dataclasses

from ..layout.labelling import LabelResult
from ..layout.patch_grid import PatchLayout
from .grading_limits import MAX_SCALE, MAX_SIZES, MIN_SCALE, MIN_SIZES, SIZE_CM
from .stitches import Gauge, KnitPattern, knit_pattern

__all__ = ["MAX_SCALE", "MAX_SIZES", "MIN_SCALE", "MIN_SIZES", "SIZE_CM", "GradingError", "graded_patterns",
           "largest_circumference_cm", "scaled_layout", "size_name"]

class GradingError(ValueError):
    """Sizes that cannot be made from this shape (too many, too few, or too far from its own size)."""


def scaled_layout(layout: PatchLayout, factor: float) -> PatchLayout:
    """The layout with every length times ``factor``: the same quads, patches and sides."""
    sides = [dataclasses.replace(s, length_cm=s.length_cm * factor) for s in layout.sides]
    return dataclasses.replace(layout, V=layout.V * factor, sides=sides)


def largest_circumference_cm(kp: KnitPattern) -> float:
    """The widest round of the stitch graph (the widest row if no part is worked in the round), cm."""
    closed = [r for r in kp.runs if r.closed] or kp.runs
    return max(row.count for run in closed for row in run.full_rows) / kp.gauge.stitches_per_cm


def size_name(cm: float) -> str:
    """Name a size as the text does: its measurement, '54 cm'."""
    return f"{cm:g} cm"


def graded_patterns(layout: PatchLayout, labels: LabelResult, gauge: Gauge, sizes_cm: list[float]
                    ) -> list[KnitPattern]:
    """The stitch graph of each size (in the order given), the labelling the same for all (``labels``: a completed
    knittable labelling of ``layout``). Raises :class:`GradingError` for sizes out of bounds, ``StitchError`` where
    a size's shaping is too steep for the gauge."""
    if not MIN_SIZES <= len(sizes_cm) <= MAX_SIZES:
        raise GradingError(f"sizes: give {MIN_SIZES}–{MAX_SIZES} sizes, not {len(sizes_cm)}")
    lo, hi = SIZE_CM
    for cm in sizes_cm:
        if not lo <= cm <= hi:
            raise GradingError(f"sizes: {cm:g} cm is not a size; give each size's measurement in {lo:g}–{hi:g} cm")
    if len(set(sizes_cm)) != len(sizes_cm):
        raise GradingError("sizes: each size must be different")
    base = knit_pattern(layout, labels, gauge)
    own = largest_circumference_cm(base)
    out = []
    for cm in sizes_cm:
        factor = cm / own
        if not MIN_SCALE <= factor <= MAX_SCALE:
            raise GradingError(f"sizes: {cm:g} cm is {factor:.2g} times the shape's own {own:.1f} cm; a size may be "
                               f"{MIN_SCALE:g}–{MAX_SCALE:g} times it (mesh the shape nearer that size)")
        out.append(knit_pattern(scaled_layout(layout, factor), labels, gauge))
    return out
