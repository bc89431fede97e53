"""Quilt-block strategies: which side the next strip goes to, and how long it must be (seed Figure 5.5).

Sizes are finished inches; the patchwork's bounding box is (x0, y0, x1, y1) with y pointing down.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .constants import DEFAULT_START_LENGTH_IN

__all__ = ["RAIL_FENCE_STRIPS", "STRATEGIES", "Side", "Strategy", "next_side"]

Strategy = Literal["log-cabin", "courthouse-steps", "rail-fence"]
STRATEGIES: tuple[str, ...] = ("log-cabin", "courthouse-steps", "rail-fence")
SideName = Literal["left", "top", "right", "bottom"]
RAIL_FENCE_STRIPS = 12

_LOG_CABIN: tuple[SideName, ...] = ("left", "top", "right", "bottom")  # a clockwise spiral
_COURTHOUSE: tuple[SideName, ...] = ("top", "bottom", "left", "right")


@dataclass(frozen=True)
class Side:
    """Where strip ``step`` goes: its side, its finished target length, and any thickness cap (inches)."""

    step: int
    side: SideName
    target_in: float
    thickness_max_in: float | None = None
    #: Rail Fence only: which 3-strip sub-block (0..3) the strip belongs to
    sub_block: int | None = None


def _spiral_side(order: tuple[SideName, ...], step: int, width: float, height: float) -> Side:
    side = order[step % 4]
    return Side(step, side, height if side in ("left", "right") else width)


def next_side(strategy: Strategy, step: int, width_in: float, height_in: float, *,
              start_length_in: float = DEFAULT_START_LENGTH_IN, rail_sizes: tuple[float, ...] = ()) -> Side | None:
    """The side strip ``step`` (0-based) attaches to, or None once the block is complete.

    Parameters
    ----------
    width_in, height_in
        Finished size of the patchwork so far (Log Cabin, Courthouse Steps).
    start_length_in
        Rail Fence: the finished length L_S of the first three strips.
    rail_sizes
        Rail Fence: the finished thicknesses of the strips placed so far, in order.
    """
    if strategy == "log-cabin":
        return _spiral_side(_LOG_CABIN, step, width_in, height_in)
    if strategy == "courthouse-steps":
        return _spiral_side(_COURTHOUSE, step, width_in, height_in)
    if strategy != "rail-fence":
        raise ValueError(f"strategy must be one of {', '.join(STRATEGIES)}, not {strategy!r}")
    if step >= RAIL_FENCE_STRIPS:
        return None
    t = list(rail_sizes)
    block = step // 3
    if block == 0:  # three horizontal strips stacked downwards, each L_S long
        return Side(step, "bottom" if step else "top", start_length_in, sub_block=0)
    h1 = sum(t[0:3])
    if block == 1:  # three vertical strips to the right of block 1, each as long as block 1 is high
        return Side(step, "right", h1, sub_block=1)
    w2 = sum(t[3:6])
    if block == 2:  # three horizontal strips under block 2, each as long as block 2 is wide
        return Side(step, "bottom", w2, sub_block=2)
    h3 = sum(t[6:9])
    # block 4: vertical strips growing leftwards under block 1; together they must not exceed L_S
    # (seed section 5.4.3, "Additional constraints for Rail Fence", steps 10-12)
    cap = start_length_in - sum(t[9:step])
    return Side(step, "left", h3, thickness_max_in=cap, sub_block=3)
