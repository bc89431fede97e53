"""Periods of the integer-grid map round each rule (helix-free by construction).

Walk once round a loop of faces enclosing one rule's singularities (their indices add up to ±1, so the field
comes back to itself): the chart a point is written in comes back turned by R = identity and moved by a
translation T, the loop's period. A row that runs round the rule closes exactly when T has no component across
the rows — otherwise it comes back one or more rows higher: a helix (seed 4.1.6). T is a linear combination of
the seam translations the loop crosses, so "T across the rows = 0" is one more linear constraint of the map,
held exactly (it is integer with integer seams).

Arrays: ``T`` coefficients (2, 2·n_seams) over the seam translation unknowns (t_0u, t_0v, t_1u, …).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from .cross_field import _vertex_fans
from .rules import Singularity
from .surface import Surface

__all__ = ["LoopPeriod", "face_loop_through", "loop_period", "rule_loops"]

_ROT = np.array([[0.0, 1.0], [-1.0, 0.0]])  # the grid map's quarter turn (see grid_map._ROT)


@dataclass
class LoopPeriod:
    """A loop of faces round one rule and the map's period round it, linear in the seam translations."""

    rule: int
    faces: list[int]  # the loop of faces walked, in order (closed: the last is next to the first)
    coefficients: np.ndarray  # (2, 2·n_seams): T = coefficients @ t

    def period(self, t: np.ndarray) -> np.ndarray:
        """The loop's translation (grid units) for seam translations ``t`` (2·n_seams,)."""
        return self.coefficients @ t


def rule_loops(surface: Surface, singularities: list[Singularity], seams: list[tuple[int, int]],
               grid_cm: float) -> list[LoopPeriod]:
    """For every rule whose singularities can be ringed by a disk of faces holding no other singularity and not
    touching the boundary, the loop round that disk and its period as a linear form. ``seams``: (edge, quarter
    turns from side 0 to side 1) in the order of the map's translation unknowns."""
    seam_of = {e: (k, r) for k, (e, r) in enumerate(seams)}
    fans = _vertex_fans(surface)
    singular = {s.vertex for s in singularities}
    by_rule: dict[int, list[int]] = {}
    for s in singularities:
        by_rule.setdefault(s.rule, []).append(s.vertex)
    out = []
    for rule, verts in sorted(by_rule.items()):
        total = sum(s.index for s in singularities if s.rule == rule)
        if total.denominator != 1 or total == 0:
            continue  # the field comes back turned: no period to speak of
        centre = surface.V[verts].mean(axis=0)
        reach = float(np.linalg.norm(surface.V[verts] - centre, axis=1).max())
        for grow in (1.0, 2.0, 3.0):
            loop = _ring(surface, fans, verts, singular - set(verts), centre, reach + grow * grid_cm)
            if loop is not None:
                out.append(LoopPeriod(rule, loop, _period_form(surface, loop, seam_of, len(seams))))
                break
    return out


def loop_period(surface: Surface, faces: list[int], seams: list[tuple[int, int]]) -> LoopPeriod | None:
    """The period form of a closed loop of faces (each next to the next, the last next to the first), or None
    when the chart comes back turned (the loop encloses a fractional index)."""
    seam_of = {e: (k, r) for k, (e, r) in enumerate(seams)}
    M = _period_form(surface, faces, seam_of, len(seams))
    return LoopPeriod(-1, faces, M) if np.abs(M).sum() > 0 else None


def face_loop_through(surface: Surface, points: np.ndarray, avoid: list[int] = ()) -> list[int] | None:  # type: ignore[assignment]
    """A closed loop of faces through the faces nearest to ``points`` (k, 3) cm, in order — each next to the
    next, joined by breadth-first dual paths — e.g. the centre line of a quad strip. The faces round the
    vertices ``avoid`` (singularities) are not used: a path through a singular vertex's fan could pass it on the
    wrong side, and the loop would ring another set of singularities. None if two points cannot be joined within
    a few rings."""
    from scipy.spatial import cKDTree

    allowed = ~np.isin(surface.F, list(avoid)).any(axis=1) if len(avoid) else np.ones(len(surface.F), dtype=bool)
    centres = surface.V[surface.F].mean(axis=1)
    pool = np.flatnonzero(allowed)
    _, near_in_pool = cKDTree(centres[pool]).query(np.asarray(points, float))
    near = pool[near_in_pool]
    seq = [int(f) for i, f in enumerate(near) if i == 0 or f != near[i - 1]]
    if len(seq) > 1 and seq[-1] == seq[0]:
        seq.pop()
    if len(seq) < 3:
        return None
    ef = surface.edge_faces
    out: list[int] = []
    for a, b in zip(seq, seq[1:] + seq[:1], strict=True):
        path = _dual_bfs(surface, ef, a, b, limit=400, allowed=allowed)  # type: ignore[arg-type]
        if path is None:
            return None
        out.extend(path[:-1])
    return out


def _dual_bfs(surface: Surface, ef: np.ndarray, a: int, b: int, limit: int,
              allowed: np.ndarray) -> list[int] | None:
    """Faces from a to b (both included) by a breadth-first search over edge neighbours among the ``allowed``
    faces, visiting at most ``limit`` faces."""
    if a == b:
        return [a]
    parent = {a: -1}
    frontier = [a]
    while frontier and len(parent) < limit:
        nxt = []
        for f in frontier:
            for e in surface.face_edges[f]:
                for g in ef[e]:
                    g = int(g)
                    if g >= 0 and allowed[g] and g not in parent:
                        parent[g] = f
                        if g == b:
                            path = [b]
                            while parent[path[-1]] >= 0:
                                path.append(parent[path[-1]])
                            return path[::-1]
                        nxt.append(g)
        frontier = nxt
    return None


def _ring(surface: Surface, fans: list[list[tuple[int, int]]], inside: list[int], avoid: set[int],
          centre: np.ndarray, radius: float) -> list[int] | None:
    """The faces just inside the rim of the disk of faces within ``radius`` of ``centre`` (connected to the rule's
    vertices), in order round it — or None when that disk is not a clean disk round ``inside`` alone."""
    V, F = surface.V, surface.F
    near = (np.linalg.norm(V - centre, axis=1) <= radius)
    region = near[F].all(axis=1)
    # the piece of the region that holds the rule's vertices
    seed = np.flatnonzero(region & np.isin(F, inside).any(axis=1))
    if not len(seed):
        return None
    ef = surface.edge_faces
    inner = ef[(ef >= 0).all(axis=1)]
    inner = inner[region[inner].all(axis=1)]  # edges between two faces of the region
    _, piece = connected_components(coo_matrix((np.ones(len(inner)), (inner[:, 0], inner[:, 1])),
                                               shape=(len(F), len(F))), directed=False)
    keep = region & (piece == piece[seed[0]])
    verts = np.unique(F[keep])
    if surface.is_boundary_vertex[verts].any() or avoid & set(verts.tolist()):
        return None
    # rim halfedges: edges with the region on one side only, oriented with the region on their left
    nxt, face_of = {}, {}
    for f in np.flatnonzero(keep):
        for i in range(3):
            e = surface.face_edges[f, i]
            a, b = ef[e]
            other = b if a == f else a
            if other < 0 or not keep[other]:
                u, v = int(F[f, i]), int(F[f, (i + 1) % 3])
                if u in nxt:
                    return None  # the rim touches itself: not a disk
                nxt[u], face_of[u] = v, int(f)
    if not nxt or set(inside) & set(nxt):
        return None
    n_e = len(np.unique(np.sort(np.stack([F[keep], np.roll(F[keep], -1, axis=1)], axis=2).reshape(-1, 2), axis=1),
                        axis=0))
    if len(verts) - n_e + int(keep.sum()) != 1:
        return None  # not a disk (a hole, or a handle)
    start = next(iter(nxt))
    rim = [start]
    while nxt[rim[-1]] != start:
        rim.append(nxt[rim[-1]])
        if len(rim) > len(nxt):
            return None
    if len(rim) != len(nxt):
        return None  # more than one rim loop
    # faces in order: along each rim edge its face; round each rim vertex, the faces inside between them
    faces: list[int] = []
    for i, v in enumerate(rim):
        f_in, f_out = face_of[rim[i - 1]], face_of[v]  # arriving along rim[i−1]→v, leaving along v→next
        around = _fan_faces(fans[v], ef)
        path = _arc_inside(around, f_in, f_out, keep)
        if path is None:
            return None
        faces.extend(path[:-1])
    return faces


def _fan_faces(fan: list[tuple[int, int]], ef: np.ndarray) -> list[int]:
    """The faces round an interior vertex in counter-clockwise order (from its fan of crossings)."""
    return [int(ef[e, 0] if sign > 0 else ef[e, 1]) for e, sign in fan]


def _arc_inside(around: list[int], a: int, b: int, keep: np.ndarray) -> list[int] | None:
    """Faces from ``a`` to ``b`` round a vertex, the way that stays inside the region (both ends included)."""
    if a == b:
        return [a]
    n = len(around)
    ia, ib = around.index(a), around.index(b)
    for step in (1, -1):
        path, i = [a], ia
        while i != ib:
            i = (i + step) % n
            path.append(around[i])
        if all(keep[f] for f in path):
            return path
    return None


def _period_form(surface: Surface, faces: list[int], seam_of: dict[int, tuple[int, int]], n_seams: int) -> np.ndarray:
    """The loop's translation as coefficients over the seam translations: crossing seam k from its side 0 to
    side 1 maps X → R X + t_k, the other way X → Rᵀ X − Rᵀ t_k; composed once round."""
    ef = surface.edge_faces
    R = np.eye(2)
    M = np.zeros((2, 2 * n_seams))
    for a, b in zip(faces, faces[1:] + faces[:1], strict=True):
        if a == b:
            continue
        e = next(int(x) for x in surface.face_edges[a] if b in ef[x])
        if e not in seam_of:
            continue
        k, r = seam_of[e]
        Rk = np.linalg.matrix_power(_ROT, r % 4)
        if ef[e, 0] == a:
            R, M = Rk @ R, Rk @ M
            M[:, 2 * k:2 * k + 2] += np.eye(2)
        else:
            R, M = Rk.T @ R, Rk.T @ M
            M[:, 2 * k:2 * k + 2] -= Rk.T
    if not np.allclose(R, np.eye(2)):
        return np.zeros((2, 2 * n_seams))  # should not happen for an integer total index; no constraint then
    return M
