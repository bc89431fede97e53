"""The sizes the instructions print: on the ruler's 1/8-inch grid, and adding up.

The design is computed in exact inches (a strip cut 1.92 in wide). Each printed value rounded on its own did not add
up: pieces printed 1 7/8 in wide, then the block's size printed from 1.92 in. The printed plan instead cuts every
strip to the 1/8 inch at or below the design's cut width (never wider than the fabric allows) and derives every later
size from the printed ones — each side's length from the printed block, the block from the printed strips — so a
quilter who follows the numbers gets the block the numbers say. The block ends at most 1/8 in per strip smaller than
the design; the pieces chosen for each side still reach it, as a printed side is never longer than the design's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .blocks import RAIL_FENCE_STRIPS, next_side
from .session import PackingSession
from .tolerances import ON_GRID_EPS
from .units import print_grid_in

__all__ = ["PRINT_GRID_IN", "PrintedPlan", "PrintedStrip", "on_grid", "printed_plan"]

#: a quilting ruler's finest common marking, inches
PRINT_GRID_IN = 0.125


def on_grid(value_in: float, grid_in: float = PRINT_GRID_IN) -> float:
    """A length down to a multiple of the ruler's grid (a cut the ruler measures, never wider than the fabric).

    Parameters
    ----------
    value_in : float
        Inches.
    grid_in : float
        The grid step, inches.

    Returns
    -------
    float
        Inches.
    """
    return math.floor(value_in / grid_in + ON_GRID_EPS) * grid_in


_on_grid = on_grid


@dataclass(frozen=True)
class PrintedStrip:
    """One strip as printed (inches)."""

    step: int
    #: every piece is cut to this width (seam allowances included)
    cut_width_in: float
    #: the strip's finished thickness once sewn: the cut width minus two seam allowances
    thickness_in: float
    #: the finished side it is sewn to; the sewn strip is trimmed to this plus two seam allowances
    side_in: float
    #: the block's finished width and height once it is sewn on
    size_after_in: tuple[float, float]


@dataclass(frozen=True)
class PrintedPlan:
    """A design's sizes as printed: on the ruler's grid, each following from the ones before it."""

    #: the centre piece's cut size (Log Cabin, Courthouse Steps), or None
    centre_cut_in: tuple[float, float] | None
    strips: tuple[PrintedStrip, ...]
    #: the finished block (after the Rail Fence crop)
    size_in: tuple[float, float]
    #: Rail Fence: how much the top half is trimmed to match the bottom half, else 0
    crop_in: float = 0.0


def printed_plan(session: PackingSession, units: str | None = None) -> PrintedPlan:
    """The printed sizes of the session's current design, on the ruler grid of a unit.

    See the module docstring: every size is on the grid and follows from the ones before it.

    Parameters
    ----------
    session : PackingSession
    units : {"in", "cm"} or None
        1/8 in, or 0.5 cm (None: the session's own).

    Returns
    -------
    PrintedPlan
        Inches.
    """
    settings, state = session.settings, session.state
    grid = print_grid_in(units or settings.units)

    def on_grid(value_in: float) -> float:
        return _on_grid(value_in, grid)

    sa = settings.seam_allowance_in
    cut = [on_grid(s.cut_width_in) for s in state.strips]
    ts = [c - 2 * sa for c in cut]
    strips: list[PrintedStrip] = []
    if settings.strategy == "rail-fence":
        ls = on_grid(settings.start_length_in)
        for k in range(len(state.strips)):
            side = next_side("rail-fence", k, 0.0, 0.0, start_length_in=ls, rail_sizes=tuple(ts[:k]))
            assert side is not None
            strips.append(PrintedStrip(k, cut[k], ts[k], side.target_in, _rail_size(ls, ts[: k + 1])))
        crop = ls - sum(ts[9:12]) if len(ts) == RAIL_FENCE_STRIPS else 0.0
        size = _rail_size(ls, ts, crop) if ts else (0.0, 0.0)
        return PrintedPlan(None, tuple(strips), size, max(0.0, crop))
    centre = session.states[0].placed[0] if session.states[0].placed else None
    if centre is None:
        return PrintedPlan(None, (), (0.0, 0.0))
    scrap = next(s for s in session.scraps if s.id == centre.scrap_id)
    centre_cut = (on_grid(scrap.width_in), on_grid(scrap.height_in))
    w, h = centre_cut[0] - 2 * sa, centre_cut[1] - 2 * sa
    for k in range(len(state.strips)):
        side = next_side(settings.strategy, k, w, h)
        assert side is not None
        if side.side in ("left", "right"):
            w += ts[k]
        else:
            h += ts[k]
        strips.append(PrintedStrip(k, cut[k], ts[k], side.target_in, (w, h)))
    return PrintedPlan(centre_cut, tuple(strips), (w, h))


def _rail_size(ls: float, ts: list[float], crop: float = 0.0) -> tuple[float, float]:
    """The Rail Fence's finished bounding size after the strips ``ts``: block 1 (three strips L_S long, stacked),
    block 2 to its right, block 3 under block 2, block 4 under block 1 (``session._rail_origin``); the crop narrows
    the top half once all twelve are on."""
    h1, w2, h3 = sum(ts[0:3]), sum(ts[3:6]), sum(ts[6:9])
    n = len(ts)
    if n <= 3:
        return ls, h1
    if n <= 6:
        return ls + w2, h1
    return ls + w2 - crop, h1 + h3
