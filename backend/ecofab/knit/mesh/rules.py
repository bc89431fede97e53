"""Knitting composition rules (seed 4.1.5, Figure 4.5) as groups of cross-field singularities, placed on a mesh.

Contractions sum to +1: C1 a line seam (2 × +1/2), C2 a flap (4 × +1/4), C3 a flat patch (4 × +1/4). Expansions
sum to −1: E1 a split without seams (1 × −1), E2 a split with a seam (2 × −1/2), E3 and E4 a split with a change of
direction (2 × −1/2, 4 × −1/4), E5 and E6 a hole (2 × −1/2, 4 × −1/4). The indices of all singularities must add
up to the Euler characteristic χ = 2 − 2g − b (Poincaré–Hopf), which is what :func:`check_composition` explains in
knitter's terms. Rules file (JSON): ``{"grid_cm": 2.0, "rules": [{"rule": "C3", "at": [x, y, z], "spread_cm": 3}],
"seams": [{"points": [[x, y, z], …], "closed": false}]}`` (seams: see ``seams.py``).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING

import numpy as np

from ..tolerances import AXIS_ALONG_NORMAL, NORM_FLOOR
from .surface import Surface

if TYPE_CHECKING:
    from .annotations import Annotations

__all__ = ["RULES", "RULE_TITLES", "RuleError", "RulePlacement", "Singularity", "check_composition",
           "fine_fan_vertices",
           "parse_rules", "place_singularities"]

#: rule → (indices of its singularities, what it makes)
RULES: dict[str, tuple[tuple[Fraction, ...], str]] = {
    "C1": ((Fraction(1, 2),) * 2, "close a tube with a line seam"),
    "C2": ((Fraction(1, 4),) * 4, "close a tube with a flap knitted as a sheet"),
    "C3": ((Fraction(1, 4),) * 4, "a flat patch"),
    "E1": ((Fraction(-1),), "split a tube in two without seams"),
    "E2": ((Fraction(-1, 2),) * 2, "split a tube in two with a seam"),
    "E3": ((Fraction(-1, 2),) * 2, "join tubes with a change of knitting direction (two corners)"),
    "E4": ((Fraction(-1, 4),) * 4, "join tubes with a change of knitting direction (four corners)"),
    "E5": ((Fraction(-1, 2),) * 2, "a hole (two corners)"),
    "E6": ((Fraction(-1, 4),) * 4, "a hole (four corners)"),
}
MAX_RULES = 200
#: what the menu calls each rule, in a knitter's words (seed Fig. 4.5); RULES says what it makes
RULE_TITLES: dict[str, str] = {
    "C1": "Close a tube with a slit seam",
    "C2": "Close a tube with a flap",
    "C3": "Close with a flat patch (a crown)",
    "E1": "Split into two legs",
    "E2": "Split into two legs with a seam",
    "E3": "Branch, turning the rows (two corners)",
    "E4": "Branch, turning the rows (four corners)",
    "E5": "Knit a hole (two corners)",
    "E6": "Knit a hole (four corners)",
}


class RuleError(ValueError):
    """Rules that cannot be used as given; ``rule`` is the index of the rule in the file when one is to blame."""

    def __init__(self, message: str, rule: int | None = None) -> None:
        super().__init__(message)
        self.rule = rule


@dataclass(frozen=True)
class RulePlacement:
    """A composition rule placed on the surface: its code (``RULES``), where, how far its singularities spread."""

    rule: str
    at: tuple[float, float, float]  # cm, a point on (or next to) the surface
    spread_cm: float = 0.0  # radius of the ring its singularities sit on (0: the mesh's own scale)
    axis: tuple[float, float, float] | None = None  # the direction a pair lies along, a patch's sides run along


@dataclass(frozen=True)
class Singularity:
    """A cross-field singularity on a mesh vertex: its index (±1/4, ±1/2, −1) and the placement it comes from."""

    vertex: int
    index: Fraction
    rule: int  # which placement it comes from


def parse_rules(annotations: Annotations) -> tuple[list[RulePlacement], float | None]:
    """Check the placements of a composition in meaning and return them with its grid size.

    The document's shape is the schema's (``knit.schemas.AnnotationsSchema``).

    Parameters
    ----------
    annotations : Annotations
        The rules document, typed.

    Returns
    -------
    placements : list of RulePlacement
        In the document's order (a symmetry plane's mirror images after the rules placed).
    grid_cm : float or None
        The quad size, cm, when the document gives one.

    Raises
    ------
    RuleError
        Naming the entry (``rule``: its index) of an unknown rule or an axis of zero length.
    """
    if len(annotations.rules) > MAX_RULES:
        raise RuleError(f"rules is a list of at most {MAX_RULES} placements")
    for i, p in enumerate(annotations.rules):
        if p.rule not in RULES:
            raise RuleError(f"rule {i + 1}: \"rule\" is one of {', '.join(RULES)}", i)
        if p.spread_cm < 0:
            raise RuleError(f"rule {i + 1} ({p.rule}): spread_cm is a distance ≥ 0 in cm", i)
        if p.axis is not None and not any(p.axis):
            raise RuleError(f"rule {i + 1} ({p.rule}): \"axis\" is a direction [x, y, z] along the surface", i)
    return list(annotations.rules), annotations.grid_cm


def check_composition(surface: Surface, placements: list[RulePlacement]) -> list[str]:
    """Say the problems of a composition as a whole, in knitter's terms.

    Parameters
    ----------
    surface : Surface
        The mesh (its χ, genus and boundaries).
    placements : list of RulePlacement
        The composition.

    Returns
    -------
    list of str
        Empty when the singularities' indices sum to χ; else what to add (or remove).
    """
    total = sum((sum(RULES[p.rule][0]) for p in placements), Fraction(0))
    chi = surface.euler_characteristic
    if total == chi:
        return []
    gap = chi - total
    kind = "contraction (C1–C3, +1 each)" if gap > 0 else "expansion (E1–E6, −1 each)"
    count = abs(gap)
    shape = (f"genus {surface.genus}, {len(surface.boundary_loops)} boundar"
             f"{'y' if len(surface.boundary_loops) == 1 else 'ies'}")
    return [f"the rules add up to {_fmt(total)} but this surface ({shape}) has Euler characteristic χ = {chi}: "  # type: ignore[arg-type]
            f"add {_fmt(count)} more {kind} rule{'s' if count != 1 else ''}"  # type: ignore[arg-type]
            + (" or remove that many of the other kind" if placements else "")]


def _fmt(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def place_singularities(surface: Surface, placements: list[RulePlacement]) -> list[Singularity]:
    """Place each rule's singularities on mesh vertices.

    One at the nearest vertex, or n evenly round a ring of radius ``spread_cm`` (default three mean edge lengths)
    in the tangent plane there.

    Parameters
    ----------
    surface : Surface
        The mesh, ``V`` (n, 3) cm.
    placements : list of RulePlacement
        The composition, its shape and meaning checked (:func:`parse_rules`).

    Returns
    -------
    list of Singularity
        In the placements' order, each rule's in order round its ring.

    Raises
    ------
    RuleError
        For a point more than three mean edge lengths off the surface, a singularity on the boundary, or rules so
        close that two singularities would share a vertex (``rule``: the placement's index).
    """
    V = surface.V
    h = surface.mean_edge_length()
    normals = _vertex_normals(surface)
    boundary = surface.is_boundary_vertex
    taken: dict[int, int] = {}
    out = []
    for i, p in enumerate(placements):
        indices, _ = RULES[p.rule]
        at = np.array(p.at)
        d = np.linalg.norm(V - at, axis=1)
        centre = int(d.argmin())
        if d[centre] > 3 * h:
            raise RuleError(f"rule {i + 1} ({p.rule}) at {list(p.at)} cm is {d[centre]:.2f} cm from the surface "
                            f"(the mesh's edges are {h:.2f} cm): place it on the mesh", i)
        if len(indices) == 1:
            verts = [centre]
        else:
            radius = p.spread_cm or 3 * h
            n = normals[centre]
            t1, half = _rule_axis(p, n, i)
            t2 = np.cross(n, t1)
            verts = []
            for k in range(len(indices)):
                a = 2 * np.pi * (k + half) / len(indices)
                target = V[centre] + radius * (np.cos(a) * t1 + np.sin(a) * t2)
                verts.append(int(np.linalg.norm(V - target, axis=1).argmin()))
        for v, idx in zip(verts, indices, strict=True):
            if boundary[v]:
                raise RuleError(f"rule {i + 1} ({p.rule}) puts a singularity on the boundary at "
                                f"{V[v].round(2).tolist()} cm; move it inside or make spread_cm smaller", i)
            if v in taken:
                other = taken[v]
                who = "its own singularities" if other == i else f"rule {other + 1}"
                raise RuleError(f"rule {i + 1} ({p.rule}) is too close to {who}: two singularities would meet at "
                                f"{V[v].round(2).tolist()} cm; spread them (spread_cm) or move the rule", i)
            taken[v] = i
            out.append(Singularity(v, idx, i))
    return out


def _rule_axis(p: RulePlacement, n: np.ndarray, i: int) -> tuple[np.ndarray, float]:
    """Find a rule's axis at its centre and where round the ring its first singularity sits.

    The axis is unit, in the tangent plane of normal ``n``; the start in turns of 1/len. By default a pair lies
    across the axis and a patch's corners on the diagonals; with ``axis`` given a pair lies along it (a patch's
    sides still run along it).
    """
    t1 = np.cross(n, [1.0, 0, 0] if abs(n[0]) < 0.9 else [0, 1.0, 0])
    half = 0.5
    if p.axis is not None:
        ax = np.array(p.axis, float)
        t1 = ax - (ax @ n) * n
        if np.linalg.norm(t1) < AXIS_ALONG_NORMAL * max(np.linalg.norm(ax), NORM_FLOOR):  # type: ignore[operator]
            raise RuleError(f"rule {i + 1} ({p.rule}): its axis {list(p.axis)} is perpendicular to the "
                            "surface there; give a direction along the surface", i)
        half = 0.0 if len(RULES[p.rule][0]) == 2 else 0.5
    return t1 / np.linalg.norm(t1), half


def fine_fan_vertices(singularities: list[Singularity]) -> list[int]:
    """Choose the singular vertices whose fans are refined before the field (``surface.split_faces_around``).

    Every negative one and every half turn or more: the field turns 30° or more per edge round them on a usual
    fan, and the map must wind 450–720° (or only 180°) round them on few triangles.

    Parameters
    ----------
    singularities : list of Singularity
        The composition's, placed.

    Returns
    -------
    list of int
        Vertex ids.
    """
    return [s.vertex for s in singularities if s.index < 0 or abs(s.index) >= Fraction(1, 2)]


def _vertex_normals(surface: Surface) -> np.ndarray:
    V, F = surface.V, surface.F
    fn = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    vn = np.zeros_like(V)
    for c in range(3):
        np.add.at(vn, F[:, c], fn)
    return vn / np.maximum(np.linalg.norm(vn, axis=1, keepdims=True), NORM_FLOOR)
