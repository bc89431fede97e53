"""Which primitives can connect (seed Table 4.2 with its dimension checks), and how their frames align.

``check_connection`` answers with a reason a person can act on, naming the parts and primitives.
``alignment`` is the offset A in P1·C1·A = P2·C2 for a pair (first, second), optionally flipped.
Sources: shared/reference/fabhacks.md §5.1 (checks), §5.3 (offsets), §5.2 (closed primitives).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cache

import numpy as np

from .primitives import Primitive
from .transforms import euler_xyz

__all__ = ["CONNECTABLE", "Verdict", "alignment", "check_connection", "remaining_length"]

#: the kinds of primitive that connect at all (seed Table 4.2), as sorted pairs; check_connection adds the
#: dimension checks. The page makes only these clickable.
CONNECTABLE: frozenset[tuple[str, str]] = frozenset({
    ("Hook", "Rod"), ("Ring", "Rod"), ("Clip", "Rod"), ("Rod", "Tube"), ("Hook", "Hook"), ("Hook", "Ring"),
    ("Hook", "Tube"), ("Ring", "Tube"), ("Clip", "Tube"), ("Clip", "Edge"), ("Tube", "Tube"),
    ("Surface", "Surface"), ("Hemisphere", "Surface")})


@dataclass(frozen=True)
class Verdict:
    """Whether two primitives may connect, and why not in words."""

    ok: bool
    reason: str = ""


def _label(p: Primitive, part: str) -> str:
    if p.name and part == p.name:  # a lone primitive is its own part (no kind in its label): its name once
        return f"the {p.type.lower()}" if p.name.lower() == p.type.lower() else f"the {p.type.lower()} {p.name}"
    return f"the {p.type.lower()} {p.name or ''} of {part}".replace("  ", " ")


def _room(host: str, left: float, guest: str, needed: float) -> str:
    """The remaining-length refusal; at the exact limit "10 mm left, needs 10 mm" read as if it fitted."""
    return f"{host} has only {left:g} mm left and {guest} needs more than {needed:g} mm (its width and some play)"


def remaining_length(host: Primitive, used: list[Primitive]) -> float:
    """What is left of a rod, tube or edge after earlier connections used some of it.

    Parameters
    ----------
    host : Primitive
        The primitive connected to.
    used : list of Primitive
        The primitives already connected to it.

    Returns
    -------
    float
        The free length, mm (never below 0).
    """
    if host.critical_dim is None:
        return math.inf
    return host.critical_dim - sum(u.connector_dim for u in used)


def check_connection(a: Primitive, b: Primitive, part_a: str = "A", part_b: str = "B",
                     used_a: list[Primitive] | None = None, used_b: list[Primitive] | None = None) -> Verdict:
    """Whether ``a`` (of ``part_a``) may connect to ``b`` (of ``part_b``).

    Seed Table 4.2 with its dimension checks: the pair's kinds must connect, and their sizes fit (a hook's opening
    around a rod's radius, a ring's hole, the length left on a rod).

    Parameters
    ----------
    a, b : Primitive
        The two primitives.
    part_a, part_b : str
        Their parts' names, for the message.
    used_a, used_b : list of Primitive or None
        The primitives already connected to each.

    Returns
    -------
    Verdict
        Whether they connect, and why not in words.
    """
    used_a, used_b = used_a or [], used_b or []
    la, lb = _label(a, part_a), _label(b, part_b)
    for p, lab, used in ((a, la, used_a), (b, lb, used_b)):
        if p.single_connection and used:
            return Verdict(False, f"{lab} takes one connection only and already has one")
    pair = {a.type, b.type}
    key = tuple(sorted((a.type, b.type)))
    # order so that the checks below read (first, second) in the table's order
    x, y, ux, uy, lx, ly = (a, b, used_a, used_b, la, lb)
    order = ["Rod", "Hook", "Ring", "Clip", "Tube", "Edge", "Surface", "Hemisphere"]
    if order.index(a.type) > order.index(b.type):
        x, y, ux, uy, lx, ly = (b, a, used_b, used_a, lb, la)
    sx, sy = x.shape, y.shape

    def need(cond: bool, why: str) -> Verdict | None:
        return None if cond else Verdict(False, why)

    checks: list[Verdict | None]
    if key not in CONNECTABLE:
        names = " and ".join(sorted(pair)) if len(pair) > 1 else f"two {a.type.lower()}s"
        return Verdict(False, f"{la} cannot connect to {lb}: {names} do not connect (Table 4.2)")
    if key == ("Hook", "Rod"):
        left = remaining_length(x, ux)
        checks = [need(x.is_open_for_connect or y.is_open_for_connect,
                       f"{lx} and {ly} are both closed: neither can be slipped onto the other"),
                  need(sx["radius"] < sy["arc_radius"], f"{lx} (radius {sx['radius']:g} mm) does not fit in {ly} "
                                                        f"(arc radius {sy['arc_radius']:g} mm)"),
                  need(left > 2 * sy["thickness"], _room(lx, left, ly, 2 * sy["thickness"]))]
    elif key == ("Ring", "Rod"):
        checks = [need(x.is_open_for_connect, f"{lx} is closed at its ends: {ly} cannot be threaded onto it"),
                  need(sx["radius"] < sy["arc_radius"], f"{lx} (radius {sx['radius']:g} mm) does not fit through "
                                                        f"{ly} (arc radius {sy['arc_radius']:g} mm)")]
    elif key == ("Clip", "Rod"):
        checks = [need(2 * sx["radius"] < sy["open_gap"], f"{lx} ({2 * sx['radius']:g} mm thick) does not fit in the "
                                                          f"{sy['open_gap']:g} mm gap of {ly}")]
    elif key == ("Rod", "Tube"):
        left = remaining_length(x, ux)
        checks = [need(x.is_open_for_connect, f"{lx} is closed at its ends: {ly} cannot slide onto it"),
                  need(sx["radius"] < sy["inner_radius"], f"{lx} (radius {sx['radius']:g} mm) does not fit in {ly} "
                                                          f"(inner radius {sy['inner_radius']:g} mm)"),
                  need(left > sy["length"], _room(lx, left, ly, sy["length"]))]
    elif key == ("Hook", "Hook"):
        checks = [need(x.is_open_for_connect or y.is_open_for_connect, f"{lx} and {ly} are both closed"),
                  need(sx["thickness"] < sy["arc_radius"] and sy["thickness"] < sx["arc_radius"],
                       f"{lx} and {ly} are too thick for each other's arcs")]
    elif key == ("Hook", "Ring"):
        checks = [need(x.is_open_for_connect, f"{lx} is closed: it cannot be slipped through {ly}"),
                  need(sx["thickness"] < sy["arc_radius"] and sy["thickness"] < sx["arc_radius"],
                       f"{lx} and {ly} are too thick for each other's arcs")]
    elif key == ("Hook", "Tube"):
        outer = sy["inner_radius"] + sy["thickness"]
        left = remaining_length(y, uy)
        checks = [need(y.is_open or x.is_open_for_connect, f"{ly} and {lx} are both closed"),
                  need(sx["arc_radius"] > outer, f"{lx} (arc radius {sx['arc_radius']:g} mm) cannot go round {ly} "
                                                 f"(outer radius {outer:g} mm)"),
                  need(left > 2 * sx["thickness"], _room(ly, left, lx, 2 * sx["thickness"]))]
    elif key == ("Ring", "Tube"):
        outer = sy["inner_radius"] + sy["thickness"]
        checks = [need(sx["arc_radius"] > outer, f"{lx} (arc radius {sx['arc_radius']:g} mm) cannot go round {ly} "
                                                 f"(outer radius {outer:g} mm)"),
                  need(y.is_open, f"{ly} is closed at its ends: {lx} cannot be threaded onto it")]
    elif key == ("Clip", "Tube"):
        outer = sy["inner_radius"] + sy["thickness"]
        left = remaining_length(y, uy)
        checks = [need(sx["open_gap"] > outer, f"{ly} (outer radius {outer:g} mm) does not fit in the "
                                               f"{sx['open_gap']:g} mm gap of {lx}"),
                  need(left > sx["width"], _room(ly, left, lx, sx["width"]))]
    elif key == ("Clip", "Edge"):
        left = remaining_length(y, uy)
        checks = [need(sx["open_gap"] > sy["height"], f"{ly} ({sy['height']:g} mm) does not fit in the "
                                                      f"{sx['open_gap']:g} mm gap of {lx}"),
                  need(left > sx["width"], _room(ly, left, lx, sx["width"]))]
    elif key == ("Tube", "Tube"):
        ox, oy = sx["inner_radius"] + sx["thickness"], sy["inner_radius"] + sy["thickness"]
        checks = [need(ox < sy["inner_radius"] or oy < sx["inner_radius"], f"neither of {lx} and {ly} fits inside "
                                                                           "the other")]
    elif key == ("Surface", "Surface"):
        smaller = (sx["width"] < sy["width"] and sx["length"] < sy["length"]) or (
            sy["width"] < sx["width"] and sy["length"] < sx["length"])
        checks = [need(smaller, f"{lx} and {ly}: one surface must be smaller than the other both ways")]
    elif key == ("Hemisphere", "Surface"):
        R = sy["radius"]
        checks = [need(sx["width"] > math.pi * R and sx["length"] > math.pi * R,
                       f"{lx} ({sx['width']:g} × {sx['length']:g} mm) is too small for {ly} (radius {R:g} mm)")]
    else:  # unreachable: every pair of CONNECTABLE has its checks above
        raise AssertionError(f"no checks for {key}")
    for c in checks:
        if c is not None:
            return c
    return Verdict(True)


# alignment offsets (XYZ Euler, degrees) and the axes "flip" turns over, keyed by (first kind, second kind)
_RING_LIKE = ("Hook", "HookFlex", "Ring", "RingFlex")


def _offset_table() -> dict[tuple[str, str], tuple[tuple[float, float, float], str]]:
    t: dict[tuple[str, str], tuple[tuple[float, float, float], str]] = {}
    for rod in ("Rod", "RodCtl"):
        for other in _RING_LIKE:
            t[(rod, other)] = t[(other, rod)] = ((180, 0, 90), "z")
    t[("Rod", "RingCtl")] = t[("RingCtl", "Rod")] = ((180, 0, 90), "z")
    for h in ("Hook", "HookFlex"):
        for other in _RING_LIKE + ("RingCtl",):
            t[(h, other)] = t[(other, h)] = ((180, 0, 90), "z")
    t[("RodCtl", "RingCtl")] = t[("RingCtl", "RodCtl")] = ((0, 0, 90), "z")
    t[("Rod", "Tube")] = t[("Tube", "Rod")] = ((0, 90, 0), "")
    t[("Rod", "TubeCtl")] = t[("TubeCtl", "Rod")] = ((0, 0, 0), "")
    for other in _RING_LIKE:
        t[("Tube", other)] = t[(other, "Tube")] = ((0, 0, 90), "z")
    for h in ("Hook", "HookFlex"):
        t[(h, "Edge")] = ((90, 0, -90), "z")
        t[("Edge", h)] = ((-90, 0, 90), "z")
    t[("Edge", "Clip")] = ((0, -90, -90), "yz")
    t[("Clip", "Edge")] = ((0, 90, 90), "yz")
    for rod in ("Rod", "RodCtl"):
        t[("Clip", rod)] = t[(rod, "Clip")] = ((0, 180, 0), "y")
    t[("Surface", "Surface")] = ((0, 0, 0), "x")
    return t


_OFFSETS = _offset_table()


def _flip(angles: tuple[float, float, float], axes: str) -> tuple[float, float, float]:
    out = list(angles)
    for axis in axes:
        k = "xyz".index(axis)
        out[k] = 180.0 if out[k] == 0 else 0.0 if abs(out[k]) == 180 else -out[k]
    return tuple(out)  # type: ignore[return-value]


def alignment(first: Primitive, second: Primitive, flip: bool = False) -> np.ndarray:
    """The alignment A in P1·C1·A = P2·C2 of two connected primitives.

    Pairs without an entry align with the identity; "flip" on a pair with no flip axis is an error rather than the
    original's silent no-op. Constant per pair: cached.

    Parameters
    ----------
    first, second : Primitive
        The two primitives, in the connection's order.
    flip : bool
        The connection's flipped alignment.

    Returns
    -------
    (4, 4) float ndarray
        A rotation, cached per pair of kinds (shared: do not modify it).
    """
    return _alignment(first.kind_name, second.kind_name, flip)


@cache
def _alignment(first_kind: str, second_kind: str, flip: bool) -> np.ndarray:
    angles, axes = _OFFSETS.get((first_kind, second_kind), ((0.0, 0.0, 0.0), ""))
    if flip:
        if not axes:
            raise ValueError(f"alignment='flip' has no meaning for {first_kind}–{second_kind}")
        angles = _flip(angles, axes)
    m = euler_xyz(*angles)
    m.flags.writeable = False  # shared by every caller
    return m
