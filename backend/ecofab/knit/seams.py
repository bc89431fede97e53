"""Seams (seed 4.1.5: feature lines used as seams): a line drawn on the surface along which the knitted pieces
are sewn. The mesh is cut there, so the field and the grid map treat both sides as boundaries — rows run along
the seam and can end there. That is how a torus (a ring) gets knit without a helix: cut once round the tube it
is a tube. Points in cm; the line follows mesh edges (shortest paths between the vertices nearest to them).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from .surface import MeshError, Surface, _with_topology, split_corners

__all__ = ["MAX_SEAM_POINTS", "SeamError", "apply_seams", "cut_along", "parse_seams", "parse_strokes", "seam_edges"]

MAX_SEAM_POINTS = 2000


class SeamError(ValueError):
    """A seam that cannot be drawn (points off the surface, a line that would cut the piece apart)."""


def parse_seams(data: dict[str, Any]) -> list[tuple[np.ndarray, bool]]:
    """``{"seams": [{"points": [[x, y, z], …], "closed": false}]}`` → (points (k, 3), closed) per seam."""
    out = []
    for i, item in enumerate(data.get("seams") or []):
        pts = item.get("points") if isinstance(item, dict) else None
        if not (isinstance(pts, list) and 2 <= len(pts) <= MAX_SEAM_POINTS and all(
                isinstance(p, list) and len(p) == 3 and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                                           for v in p) for p in pts)):
            raise SeamError(f"seam {i + 1}: \"points\" is a list of 2–{MAX_SEAM_POINTS} points [x, y, z] in cm")
        out.append((np.array(pts, float), bool(item.get("closed", False))))
    return out


def seam_edges(surface: Surface, points: np.ndarray, closed: bool, which: int = 0) -> np.ndarray:
    """Edge indices of the mesh path through the vertices nearest to ``points`` (shortest paths between them)."""
    V, E = surface.V, surface.edges
    h = surface.mean_edge_length()
    near = []
    for p in points:
        d = np.linalg.norm(V - p, axis=1)
        v = int(d.argmin())
        if d[v] > 3 * h:
            raise SeamError(f"seam {which + 1}: the point {np.round(p, 2).tolist()} cm is {d[v]:.2f} cm from the "
                            "surface; draw seams on the mesh")
        if not near or near[-1] != v:
            near.append(v)
    if closed and near[0] != near[-1]:
        near.append(near[0])
    length = np.linalg.norm(V[E[:, 0]] - V[E[:, 1]], axis=1)
    graph = coo_matrix((np.r_[length, length], (np.r_[E[:, 0], E[:, 1]], np.r_[E[:, 1], E[:, 0]])),
                       shape=(len(V), len(V))).tocsr()
    index = {(int(a), int(b)): e for e, (a, b) in enumerate(E)}
    out: list[int] = []
    for a, b in zip(near, near[1:], strict=False):
        _, pred = dijkstra(graph, indices=a, return_predecessors=True)
        if pred[b] < 0 and a != b:
            raise SeamError(f"seam {which + 1}: no path on the surface between {V[a].round(2).tolist()} and "
                            f"{V[b].round(2).tolist()} cm")
        v = b
        while v != a:
            u = int(pred[v])
            out.append(index[(min(u, v), max(u, v))])
            v = u
    return np.unique(np.array(out, dtype=int))


def cut_along(surface: Surface, edges: np.ndarray) -> Surface:
    """The surface cut open along ``edges`` (interior edges become two boundary edges; vertices on the cut are
    duplicated per side)."""
    if not len(edges):
        return surface
    cut = np.zeros(len(surface.edges), dtype=bool)
    cut[edges] = True
    cut &= (surface.edge_faces >= 0).all(axis=1)
    ids, to_orig = split_corners(surface, cut)
    try:
        out = _with_topology(surface.V[to_orig], ids, "mesh", list(surface.notes))
    except MeshError as exc:
        raise SeamError(f"the seams leave the surface in a shape that cannot be knit: {exc}") from None
    out.notes.append(f"cut along {int(cut.sum())} seam edges")
    return out


def apply_seams(surface: Surface, rules: dict[str, Any]) -> Surface:
    """The surface cut along the seams of a rules document (unchanged when it has none)."""
    edges = [seam_edges(surface, pts, closed, i) for i, (pts, closed) in enumerate(parse_seams(rules))]
    return cut_along(surface, np.unique(np.concatenate(edges))) if edges else surface


def parse_strokes(surface: Surface, rules: dict[str, Any]) -> list[tuple[np.ndarray, np.ndarray]]:
    """Soft direction strokes of a rules document, ``{"strokes": [{"points": [...], "direction": "course" |
    "wale"}]}``: per stroke the faces under it and the course direction wanted there (unit, (k, 3))."""
    out = []
    centres = surface.V[surface.F].mean(axis=1)
    h = surface.mean_edge_length()
    for i, item in enumerate(rules.get("strokes") or []):
        pts = item.get("points") if isinstance(item, dict) else None
        kind = item.get("direction", "course") if isinstance(item, dict) else None
        if kind not in ("course", "wale") or not (isinstance(pts, list) and 2 <= len(pts) <= MAX_SEAM_POINTS):
            raise SeamError(f"stroke {i + 1}: {{\"points\": [[x, y, z], …], \"direction\": \"course\" or \"wale\"}}")
        P = np.array(pts, float)
        faces, dirs = [], []
        for a, b in zip(P, P[1:], strict=False):
            f = int(np.linalg.norm(centres - (a + b) / 2, axis=1).argmin())
            if np.linalg.norm(centres[f] - (a + b) / 2) > 3 * h:
                raise SeamError(f"stroke {i + 1}: the point {np.round((a + b) / 2, 2).tolist()} cm is off the surface")
            n = np.cross(surface.V[surface.F[f, 1]] - surface.V[surface.F[f, 0]],
                         surface.V[surface.F[f, 2]] - surface.V[surface.F[f, 0]])
            n /= np.linalg.norm(n)
            t = (b - a) - ((b - a) @ n) * n  # the stroke's direction in the face's plane
            if kind == "wale":
                t = np.cross(n, t)  # courses run across the wales
            if np.linalg.norm(t) > 1e-12:
                faces.append(f)
                dirs.append(t / np.linalg.norm(t))
        if faces:
            out.append((np.array(faces), np.array(dirs)))
    return out
