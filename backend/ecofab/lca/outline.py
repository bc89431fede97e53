"""Board outlines: edge segments (lines and arcs, mm) chained into closed loops, and the enclosed area.

Arcs are flattened to polylines (at most 2° per step) so areas come out of the shoelace formula; holes
(loops inside another loop) are subtracted.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from .tolerances import COLLINEAR_EPS_MM2, STRAIGHT_ARC_RAD

__all__ = ["arc_from_center", "arc_through", "arc_with_angle", "chain_loops", "circle", "loops_area",
           "point_in_polygon", "polygon_area"]

Point = tuple[float, float]
TOL_MM = 0.05  # ends closer than this are the same point (outlines drawn by hand rarely meet exactly)


def polygon_area(loop: Sequence[Point]) -> float:
    """The absolute shoelace area of a closed polygon.

    Parameters
    ----------
    loop : sequence of n (x, y)
        The corners, mm (the last joins the first).

    Returns
    -------
    float
        mm².
    """
    if len(loop) < 3:
        return 0.0
    p = np.asarray(loop, dtype=float)
    x, y = p[:, 0], p[:, 1]
    return float(abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))) / 2)


def _arc(cx: float, cy: float, r: float, a0: float, sweep: float) -> list[Point]:
    steps = max(2, int(math.ceil(abs(math.degrees(sweep)) / 2.0)))
    return [(cx + r * math.cos(a0 + sweep * k / steps), cy + r * math.sin(a0 + sweep * k / steps))
            for k in range(steps + 1)]


def arc_with_angle(p1: Point, p2: Point, curve_deg: float) -> list[Point]:
    """EAGLE's arc, flattened: from ``p1`` to ``p2`` turning ``curve_deg`` counter-clockwise.

    Parameters
    ----------
    p1, p2 : (x, y)
        The ends, mm.
    curve_deg : float
        The turn, degrees (negative: clockwise).

    Returns
    -------
    list of (x, y)
        The polyline from ``p1`` to ``p2``, at most 2° per step, mm; the chord alone for no turn.
    """
    theta = math.radians(curve_deg)
    if abs(theta) < STRAIGHT_ARC_RAD:
        return [p1, p2]
    (x1, y1), (x2, y2) = p1, p2
    chord = math.hypot(x2 - x1, y2 - y1)
    r = chord / (2 * math.sin(abs(theta) / 2))
    mx, my = (x1 + x2) / 2, (y1 + y2) / 2
    # the centre sits on the chord's perpendicular bisector, on the left for a counter-clockwise turn
    d = math.sqrt(max(r * r - (chord / 2) ** 2, 0.0))
    nx, ny = -(y2 - y1) / chord, (x2 - x1) / chord
    sign = 1.0 if (theta > 0) == (abs(theta) < math.pi) else -1.0
    cx, cy = mx + sign * d * nx, my + sign * d * ny
    a0 = math.atan2(y1 - cy, x1 - cx)
    return _arc(cx, cy, r, a0, theta)


def arc_from_center(center: Point, start: Point, angle_deg: float) -> list[Point]:
    """KiCad 5's arc, flattened: around ``center`` from ``start`` by ``angle_deg``.

    Parameters
    ----------
    center, start : (x, y)
        mm.
    angle_deg : float
        Degrees, positive clockwise on screen (counter-clockwise in y-down coordinates, which is how KiCad stores
        them).

    Returns
    -------
    list of (x, y)
        The polyline, at most 2° per step, mm.
    """
    cx, cy = center
    r = math.hypot(start[0] - cx, start[1] - cy)
    a0 = math.atan2(start[1] - cy, start[0] - cx)
    return _arc(cx, cy, r, a0, math.radians(angle_deg))


def arc_through(start: Point, mid: Point, end: Point) -> list[Point]:
    """KiCad 6+'s arc, flattened: the circle through three points, from ``start`` via ``mid`` to ``end``.

    Parameters
    ----------
    start, mid, end : (x, y)
        mm.

    Returns
    -------
    list of (x, y)
        The polyline, at most 2° per step, mm; the straight line ``[start, end]`` when the points are collinear.
    """
    (ax, ay), (bx, by), (cx_, cy_) = start, mid, end
    d = 2 * (ax * (by - cy_) + bx * (cy_ - ay) + cx_ * (ay - by))
    if abs(d) < COLLINEAR_EPS_MM2:
        return [start, end]
    ux = ((ax * ax + ay * ay) * (by - cy_) + (bx * bx + by * by) * (cy_ - ay) + (cx_ * cx_ + cy_ * cy_) * (ay - by)) / d
    uy = ((ax * ax + ay * ay) * (cx_ - bx) + (bx * bx + by * by) * (ax - cx_) + (cx_ * cx_ + cy_ * cy_) * (bx - ax)) / d
    r = math.hypot(ax - ux, ay - uy)
    a0, am, a1 = (math.atan2(p[1] - uy, p[0] - ux) for p in (start, mid, end))

    def ccw(a: float, b: float) -> float:
        return (b - a) % (2 * math.pi)

    sweep = ccw(a0, a1) if ccw(a0, am) < ccw(a0, a1) else -ccw(a1, a0)
    return _arc(ux, uy, r, a0, sweep)


def circle(center: Point, radius: float) -> list[Point]:
    """A circle, flattened.

    Parameters
    ----------
    center : (x, y)
        mm.
    radius : float
        mm.

    Returns
    -------
    list of (x, y)
        The closed polyline, at most 2° per step, mm.
    """
    return _arc(center[0], center[1], radius, 0.0, 2 * math.pi)


def _close(a: Point, b: Point) -> bool:
    return math.hypot(a[0] - b[0], a[1] - b[1]) <= TOL_MM


def chain_loops(segments: Sequence[Sequence[Point]]) -> tuple[list[list[Point]], int]:
    """Join segments end to end into closed loops.

    Ends closer than ``TOL_MM`` are the same point (outlines drawn by hand rarely meet exactly); a segment may be
    reversed to join.

    Parameters
    ----------
    segments : sequence of polylines
        Each a sequence of (x, y), mm.

    Returns
    -------
    loops : list of list of (x, y)
        The closed loops, without the repeated first point.
    open_count : int
        Segments (or chains of them) left open.
    """
    pending = [list(s) for s in segments if len(s) >= 2]
    loops: list[list[Point]] = []
    open_count = 0
    while pending:
        loop = pending.pop(0)
        if _close(loop[0], loop[-1]) and len(loop) > 3:
            loops.append(loop[:-1])
            continue
        grew = True
        while grew and not _close(loop[0], loop[-1]):
            grew = False
            for k, s in enumerate(pending):
                if _close(loop[-1], s[0]):
                    loop += s[1:]
                elif _close(loop[-1], s[-1]):
                    loop += s[-2::-1]
                elif _close(loop[0], s[-1]):
                    loop = s[:-1] + loop
                elif _close(loop[0], s[0]):
                    loop = s[:0:-1] + loop
                else:
                    continue
                pending.pop(k)
                grew = True
                break
        if _close(loop[0], loop[-1]) and len(loop) > 3:
            loops.append(loop[:-1])
        else:
            open_count += 1
    return loops, open_count


def point_in_polygon(p: Point, loop: Sequence[Point]) -> bool:
    """Whether a point is inside a polygon (even-odd rule).

    Parameters
    ----------
    p : (x, y)
    loop : sequence of (x, y)
        The polygon's corners, same units.

    Returns
    -------
    bool
    """
    x, y = p
    inside = False
    n = len(loop)
    for i in range(n):
        (x1, y1), (x2, y2) = loop[i], loop[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def loops_area(loops: Sequence[Sequence[Point]]) -> float:
    """The area enclosed by the outer loops minus the holes (loops inside another).

    Parameters
    ----------
    loops : sequence of loops
        Closed loops of (x, y), mm (:func:`chain_loops`).

    Returns
    -------
    float
        mm².
    """
    order = sorted(range(len(loops)), key=lambda k: -polygon_area(loops[k]))
    total = 0.0
    for rank, k in enumerate(order):
        depth = sum(1 for j in order[:rank] if point_in_polygon(loops[k][0], loops[j]))
        total += polygon_area(loops[k]) * (1 if depth % 2 == 0 else -1)
    return total
