"""A symmetry plane (seed 4.1.5): the knitter annotates one half and the other half gets the mirror image of
every rule, stroke, seam and feature line, so the layout comes out symmetric on a symmetric mesh. Rules file:
``"symmetry": {"point": [x, y, z], "normal": [x, y, z]}`` (cm); an annotation lying on the plane is its own image
and is kept once."""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from ..tolerances import UNIT_DIRECTION_MIN
from .surface import Surface

__all__ = ["SymmetryError", "mirror_points", "parse_symmetry", "with_symmetry"]

#: a mesh is symmetric enough when its mirror image lies within this many mean edge lengths of it everywhere
SYMMETRY_TOLERANCE_EDGES = 2.0


class SymmetryError(ValueError):
    """A symmetry plane that is malformed or that the mesh does not have."""


def parse_symmetry(data: dict[str, Any]) -> tuple[np.ndarray, np.ndarray] | None:
    """The plane of a rules document as (point (3,) cm, unit normal (3,)), or None."""
    sym = data.get("symmetry")
    if sym is None:
        return None
    ok = isinstance(sym, dict) and all(
        isinstance(sym.get(k), list) and len(sym[k]) == 3 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) and np.isfinite(v) for v in sym[k])
        for k in ("point", "normal"))
    normal = np.array(sym["normal"], float) if ok else np.zeros(3)
    if not ok or np.linalg.norm(normal) < UNIT_DIRECTION_MIN:
        raise SymmetryError('symmetry is {"point": [x, y, z], "normal": [x, y, z]} with a non-zero normal (cm)')
    return np.array(sym["point"], float), normal / np.linalg.norm(normal)


def mirror_points(points: np.ndarray, point: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Points (k, 3) reflected in the plane through ``point`` with unit ``normal``."""
    P = np.asarray(points, float)
    return P - 2.0 * ((P - point) @ normal)[:, None] * normal


def with_symmetry(surface: Surface, data: dict[str, Any]) -> dict[str, Any]:
    """The rules document with every annotation's mirror image added and the plane removed (so applying it again
    changes nothing). Refuses a plane the mesh is not symmetric about, naming the farthest point."""
    plane = parse_symmetry(data)
    if plane is None:
        return data
    point, normal = plane
    h = surface.mean_edge_length()
    mirrored = mirror_points(surface.V, point, normal)
    gap, _ = cKDTree(surface.V).query(mirrored)
    worst = int(np.argmax(gap))
    if gap[worst] > SYMMETRY_TOLERANCE_EDGES * h:
        raise SymmetryError(f"the mesh is not symmetric about the plane through {np.round(point, 2).tolist()} with "
                            f"normal {np.round(normal, 3).tolist()}: the point {surface.V[worst].round(2).tolist()} cm "
                            f"has no mirror image within {gap[worst]:.2f} cm; check the plane or remove it")
    out = {k: copy.deepcopy(v) for k, v in data.items() if k != "symmetry"}
    tol = 0.5 * h

    def on_plane(P: np.ndarray) -> bool:
        return bool((np.abs((P - point) @ normal) <= tol).all())

    for i, rule in enumerate(list(out["rules"]) if isinstance(out.get("rules"), list) else []):
        at = _points(rule.get("at") if isinstance(rule, dict) else None, single=True)
        if at is not None and not on_plane(at):
            out["rules"].append({**rule, "at": mirror_points(at, point, normal)[0].round(6).tolist(),
                                 "mirror_of": i + 1})
    for key in ("strokes", "seams", "features"):
        for item in list(out[key]) if isinstance(out.get(key), list) else []:
            pts = _points(item.get("points") if isinstance(item, dict) else None)
            if pts is not None and not on_plane(pts):
                out[key].append({**item, "points": mirror_points(pts, point, normal).round(6).tolist()})
    return out


def _points(value: Any, single: bool = False) -> np.ndarray | None:
    """``value`` as points (k, 3) — one point when ``single`` — or None when it is not that shape (left for the
    rules' own reader to refuse, naming the entry)."""
    try:
        P = np.array([value] if single else value, dtype=float)
    except (TypeError, ValueError):
        return None
    if P.ndim != 2 or P.shape[1] != 3 or not len(P) or not np.isfinite(P).all():
        return None
    return P
