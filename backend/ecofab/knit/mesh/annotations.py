"""The annotations of a surface, typed.

What the knitter places on the mesh before it is laid out: composition rules, direction strokes, seams, feature
lines, a symmetry plane and the quad size (seed 4.1.5). A rules document (JSON, the REST body, a rules file) is read
into these by ``knit.schemas`` (its shape checked there); the cores check their meaning (a point on the surface, a
plane the mesh has). Points are cm.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from enum import StrEnum

from .rules import RulePlacement

__all__ = ["Annotations", "DrawnLine", "Point", "Stroke", "StrokeDirection", "SymmetryPlane"]

#: a point or a direction, (x, y, z) cm
Point = tuple[float, float, float]


class StrokeDirection(StrEnum):
    """Which knitting direction a stroke sets along itself: the rows (``course``) or the columns (``wale``)."""

    COURSE = "course"
    WALE = "wale"


@dataclass(frozen=True)
class Stroke:
    """A direction stroke drawn on the surface.

    A polyline of 2 or more points (cm), the direction it sets along it, and whether it is a constraint
    (``hard``) or a preference.
    """

    points: tuple[Point, ...]
    direction: StrokeDirection = StrokeDirection.COURSE
    hard: bool = False


@dataclass(frozen=True)
class DrawnLine:
    """A seam or a feature line drawn on the surface.

    A polyline of 2 or more points (cm), closed back to its first when ``closed``; a feature line with ``seam``
    is cut open too.
    """

    points: tuple[Point, ...]
    closed: bool = False
    seam: bool = False


@dataclass(frozen=True)
class SymmetryPlane:
    """A symmetry plane: through ``point`` (cm) with ``normal`` (not necessarily unit, not zero).

    The other half gets every annotation mirrored.
    """

    point: Point
    normal: Point


@dataclass(frozen=True)
class Annotations:
    """A rules document, typed. ``grid_cm``: the quad size (None: not given)."""

    grid_cm: float | None = None
    rules: tuple[RulePlacement, ...] = ()
    strokes: tuple[Stroke, ...] = ()
    seams: tuple[DrawnLine, ...] = ()
    features: tuple[DrawnLine, ...] = ()
    symmetry: SymmetryPlane | None = None

    def with_grid(self, grid_cm: float | None) -> Annotations:
        """Return the same annotations at another quad size (None keeps this one)."""
        return self if grid_cm is None else replace(self, grid_cm=grid_cm)
