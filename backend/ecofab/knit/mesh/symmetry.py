"""A symmetry plane (seed 4.1.5).

The knitter annotates one half and the other half gets the mirror image of every rule, stroke, seam and feature
line, so the layout comes out symmetric on a symmetric mesh. Rules file: ``"symmetry": {"point": [x, y, z],
"normal": [x, y, z]}`` (cm); an annotation lying on the plane is its own image and is kept once.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np
from scipy.spatial import cKDTree

from ..tolerances import UNIT_DIRECTION_MIN
from .surface import Surface

if TYPE_CHECKING:
    from .annotations import Annotations, Point

__all__ = ["SymmetryError", "mirror_points", "parse_symmetry", "with_symmetry"]

#: a mesh is symmetric enough when its mirror image lies within this many mean edge lengths of it everywhere
SYMMETRY_TOLERANCE_EDGES = 2.0


class SymmetryError(ValueError):
    """A symmetry plane that is malformed or that the mesh does not have."""


def parse_symmetry(data: Annotations) -> tuple[np.ndarray, np.ndarray] | None:
    """Read the symmetry plane of a rules document.

    Parameters
    ----------
    data : Annotations
        The rules document, typed.

    Returns
    -------
    (point, normal) or None
        A point on the plane, (3,) cm, and its unit normal, (3,); None when there is no plane.

    Raises
    ------
    SymmetryError
        For a normal of zero length.
    """
    sym = data.symmetry
    if sym is None:
        return None
    normal = np.array(sym.normal, float)
    if not np.isfinite(normal).all() or np.linalg.norm(normal) < UNIT_DIRECTION_MIN:
        raise SymmetryError('symmetry is {"point": [x, y, z], "normal": [x, y, z]} with a non-zero normal (cm)')
    return np.array(sym.point, float), normal / np.linalg.norm(normal)


def mirror_points(points: np.ndarray, point: np.ndarray, normal: np.ndarray) -> np.ndarray:
    """Reflect points in a plane.

    Parameters
    ----------
    points : (k, 3) float
        Points, cm.
    point : (3,) float
        A point on the plane, cm.
    normal : (3,) float
        The plane's unit normal.

    Returns
    -------
    (k, 3) float
        The mirror images, cm.
    """
    P = np.asarray(points, float)
    return P - 2.0 * ((P - point) @ normal)[:, None] * normal


def with_symmetry(surface: Surface, data: Annotations) -> Annotations:
    """Add every annotation's mirror image to a rules document and remove its plane.

    Applying it again changes nothing; an annotation lying on the plane (within half a mean edge) is its own image,
    kept once.

    Parameters
    ----------
    surface : Surface
        The mesh, cm.
    data : Annotations
        The rules document, typed.

    Returns
    -------
    Annotations
        ``data`` itself when it has no plane; else without the plane and with the mirror images after the
        originals (rules, strokes, seams, feature lines).

    Raises
    ------
    SymmetryError
        For a plane the mesh is not symmetric about (naming the farthest point) or a zero normal.
    """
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
    tol = 0.5 * h

    def off_plane(P: np.ndarray) -> bool:
        return not bool((np.abs((P - point) @ normal) <= tol).all())

    def image(points: tuple[Point, ...]) -> tuple[Point, ...]:
        return tuple(tuple(p) for p in mirror_points(np.array(points, float), point, normal).round(6).tolist())

    rules = [*data.rules, *(replace(r, at=image((r.at,))[0]) for r in data.rules
                            if off_plane(np.array([r.at], float)))]
    strokes, seams, features = ([*items, *(replace(x, points=image(x.points)) for x in items
                                           if off_plane(np.array(x.points, float)))]
                                for items in (data.strokes, data.seams, data.features))
    return replace(data, rules=tuple(rules), strokes=tuple(strokes), seams=tuple(seams), features=tuple(features),
                   symmetry=None)
