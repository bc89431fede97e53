"""Seams (seed 4.1.5: feature lines used as seams).

A seam is a line drawn on the surface along which the knitted pieces are sewn. The mesh is cut there, so the field
and the grid map treat both sides as boundaries — rows run along the seam and can end there. That is how a torus (a
ring) gets knit without a helix: cut once round the tube it is a tube. Points in cm; the line follows mesh edges
(shortest paths between the vertices nearest to them).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from ..tolerances import UNIT_DIRECTION_MIN
from .surface import MeshError, Surface, _with_topology, split_corners

if TYPE_CHECKING:
    from .annotations import Annotations

__all__ = ["MAX_SEAM_POINTS", "SeamError", "apply_seams", "cut_along", "feature_lines", "parse_features", "parse_seams",
           "parse_strokes", "seam_edges"]

MAX_SEAM_POINTS = 2000


class SeamError(ValueError):
    """A seam that cannot be drawn (points off the surface, a line that would cut the piece apart)."""


def parse_seams(annotations: Annotations) -> list[tuple[np.ndarray, bool]]:
    """Read the seams of a rules document, feature lines marked ``seam`` among them.

    Parameters
    ----------
    annotations : Annotations
        The rules document, typed.

    Returns
    -------
    list of (points, closed)
        Per seam its points, (k, 3) cm, and whether it closes back to its first point.
    """
    return [(np.array(line.points, float), line.closed) for line in annotations.seams] + \
        [(pts, closed) for pts, closed, seam in parse_features(annotations) if seam]


def parse_features(annotations: Annotations) -> list[tuple[np.ndarray, bool, bool]]:
    """Read the feature lines of a rules document.

    Lines the rows or columns must follow (a neckline, a colour change), cut open when ``seam``.

    Parameters
    ----------
    annotations : Annotations
        The rules document, typed.

    Returns
    -------
    list of (points, closed, seam)
        Per line its points, (k, 3) cm, whether it is closed and whether it is a seam too.
    """
    return [(np.array(line.points, float), line.closed, line.seam) for line in annotations.features]


def feature_lines(surface: Surface,
                  annotations: Annotations) -> tuple[np.ndarray, list[tuple[np.ndarray, np.ndarray]]]:
    """Draw the feature lines of a rules document that are not seams on ``surface``.

    Parameters
    ----------
    surface : Surface
        The mesh, cm.
    annotations : Annotations
        The rules document, typed.

    Returns
    -------
    edges : (k,) int
        The lines' mesh edges, into ``surface.edges``.
    strokes : list of (faces (f,) int, directions (f, 3) unit)
        Per line the faces beside it with the line's direction there (soft strokes: the field runs along them).
    """
    edges, strokes = [], []
    features = [(pts, closed) for pts, closed, seam in parse_features(annotations) if not seam]
    for i, (pts, closed) in enumerate(features):
        path = seam_edges(surface, pts, closed, i, "feature line")
        edges.append(path)
        faces, dirs = [], []
        for e in path:
            a, b = surface.edges[e]
            for f in surface.edge_faces[e]:
                if f >= 0:
                    faces.append(int(f))
                    d = surface.V[b] - surface.V[a]
                    dirs.append(d / np.linalg.norm(d))
        if faces:
            strokes.append((np.array(faces), np.array(dirs)))
    return (np.unique(np.concatenate(edges)) if edges else np.zeros(0, dtype=int)), strokes


def seam_edges(surface: Surface, points: np.ndarray, closed: bool, which: int = 0, label: str = "seam") -> np.ndarray:
    """Find the mesh path through the vertices nearest to ``points``.

    Shortest paths between consecutive ones, back to the first when ``closed``.

    Parameters
    ----------
    surface : Surface
        The mesh, cm.
    points : (p, 3) float
        The drawn line, cm.
    closed : bool
        Back to the first point.
    which : int, optional
        The line's index, for messages.
    label : str, optional
        What the line is, for messages.

    Returns
    -------
    (k,) int
        Edge indices into ``surface.edges``.

    Raises
    ------
    SeamError
        For a point more than three mean edge lengths off the surface, or two points no path joins.
    """
    V, E = surface.V, surface.edges
    h = surface.mean_edge_length()
    near = []  # type: ignore[var-annotated]
    for p in points:
        d = np.linalg.norm(V - p, axis=1)
        v = int(d.argmin())
        if d[v] > 3 * h:
            raise SeamError(f"{label} {which + 1}: the point {np.round(p, 2).tolist()} cm is {d[v]:.2f} cm from the "
                            "surface; draw it on the mesh")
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
            raise SeamError(f"{label} {which + 1}: no path on the surface between {V[a].round(2).tolist()} and "
                            f"{V[b].round(2).tolist()} cm")
        v = b
        while v != a:
            u = int(pred[v])
            out.append(index[(min(u, v), max(u, v))])
            v = u
    return np.unique(np.array(out, dtype=int))


def cut_along(surface: Surface, edges: np.ndarray) -> Surface:
    """Cut the surface open along ``edges``.

    Interior edges become two boundary edges; vertices on the cut are duplicated per side.

    Parameters
    ----------
    surface : Surface
        The mesh, cm.
    edges : (k,) int
        Indices into ``surface.edges``.

    Returns
    -------
    Surface
        The cut surface (``surface`` itself when ``edges`` is empty).

    Raises
    ------
    SeamError
        When the cut leaves a shape that cannot be knit, or more than one piece.
    """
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
    pieces = _pieces(out)
    if pieces > 1:
        raise SeamError(f"the seams cut the surface into {pieces} separate pieces; lay each piece out on its own "
                        "(export it as its own mesh), or stop a seam short so the pieces stay joined")
    out.notes.append(f"cut along {int(cut.sum())} seam edges")
    return out


def _pieces(surface: Surface) -> int:
    """Count the surface's edge-connected pieces."""
    from scipy.sparse.csgraph import connected_components

    ef = surface.edge_faces[(surface.edge_faces >= 0).all(axis=1)]
    graph = coo_matrix((np.ones(len(ef)), (ef[:, 0], ef[:, 1])), shape=(len(surface.F), len(surface.F)))
    return int(connected_components(graph, directed=False)[0])


def apply_seams(surface: Surface, rules: Annotations) -> Surface:
    """Cut the surface along the seams of a rules document (unchanged when it has none).

    Parameters
    ----------
    surface : Surface
        The mesh, cm.
    rules : Annotations
        The rules document, typed.

    Returns
    -------
    Surface
    """
    edges = [seam_edges(surface, pts, closed, i) for i, (pts, closed) in enumerate(parse_seams(rules))]
    return cut_along(surface, np.unique(np.concatenate(edges))) if edges else surface


def parse_strokes(surface: Surface, rules: Annotations) -> tuple[list[tuple[np.ndarray, np.ndarray]],
                                                                list[tuple[np.ndarray, np.ndarray]]]:
    """Lay the direction strokes of a rules document on ``surface``.

    Per stroke the faces under it (the polyline followed every half edge length) and the course direction wanted
    on each; soft strokes first, then hard ones.

    Parameters
    ----------
    surface : Surface
        The mesh, cm.
    rules : Annotations
        The rules document, typed (its ``strokes``).

    Returns
    -------
    soft, hard : list of (faces (f,) int, directions (f, 3) unit)

    Raises
    ------
    SeamError
        When a stroke leaves the surface (more than three mean edge lengths off it).
    """
    soft, hard = [], []  # type: ignore[var-annotated]
    centres = surface.V[surface.F].mean(axis=1)
    h = surface.mean_edge_length()
    for i, stroke in enumerate(rules.strokes):
        kind = stroke.direction.value
        P = np.array(stroke.points, float)
        faces: list[int] = []
        dirs: list[np.ndarray] = []
        for a, b in zip(P, P[1:], strict=False):
            steps = max(1, min(200, int(np.ceil(np.linalg.norm(b - a) / (0.5 * h)))))
            for t in (np.arange(steps) + 0.5) / steps:
                q = a + t * (b - a)
                f = int(np.linalg.norm(centres - q, axis=1).argmin())
                if np.linalg.norm(centres[f] - q) > 3 * h:
                    raise SeamError(f"stroke {i + 1}: the point {np.round(q, 2).tolist()} cm is off the surface; "
                                    "draw strokes on the mesh")
                if faces and faces[-1] == f:
                    continue
                n = np.cross(surface.V[surface.F[f, 1]] - surface.V[surface.F[f, 0]],
                             surface.V[surface.F[f, 2]] - surface.V[surface.F[f, 0]])
                n /= np.linalg.norm(n)
                d = (b - a) - ((b - a) @ n) * n  # the stroke's direction in the face's plane
                if kind == "wale":
                    d = np.cross(n, d)  # courses run across the wales
                if np.linalg.norm(d) > UNIT_DIRECTION_MIN:
                    faces.append(f)
                    dirs.append(d / np.linalg.norm(d))
        if faces:
            (hard if stroke.hard else soft).append((np.array(faces), np.array(dirs)))
    return soft, hard
