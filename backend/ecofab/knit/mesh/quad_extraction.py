"""Quad mesh from an integer-grid map (in the spirit of Ebke et al. 2013, by local tracing): vertices at the
integer points of the map, edges along its unit steps, faces the closed four-step walks turning left.

Every integer point of every (cut) triangle is a candidate vertex; candidates are merged by their position on
the surface, so a point on an edge, a vertex or a seam is one vertex. An edge from a vertex is found by walking
the unit step through the triangles in parameter space, carrying the point and the direction across seams with
the seam's transition; the walk is nudged a little to one side so that it does not run exactly through mesh
vertices, and tried on the other side at a boundary. Millimetre-exactness is not claimed: the quad corners are
interpolated on the triangles. Arrays: ``vertices`` (k, 3) cm, ``quads`` (q, 4) counter-clockwise.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..tolerances import (
    BARYCENTRIC_INSIDE,
    BARYCENTRIC_ON_CORNER,
    BARYCENTRIC_ON_EDGE,
    DEGENERATE_DETERMINANT,
    GRID_POINT_MERGE,
    LENGTH_MIN,
    WALK_NUDGE,
    WALK_SLACK,
)
from .grid_map import _ROT, GridMap
from .surface import Surface

__all__ = ["QuadMesh", "extract_quads"]

_EPS = WALK_SLACK
_NUDGE = WALK_NUDGE  # grid units
_MAX_FACES_PER_STEP = 200


@dataclass
class QuadMesh:
    """The quads of an integer-grid map: ``vertices`` (n, 3) cm, ``quads`` (q, 4), boundary flags and valences."""

    vertices: np.ndarray
    quads: np.ndarray
    boundary_vertices: np.ndarray  # bool per vertex
    valence: np.ndarray
    irregular: list[int]  # interior vertices of valence ≠ 4
    euler_characteristic: int
    failed_steps: int
    #: per vertex: the cut face and the (u, v) it was found at, to place the same quads on another variation
    anchors: list[tuple[int, float, float]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def placed_on(self, surface: Surface, gm: GridMap) -> np.ndarray:
        """The quad vertices on another shape of the template (same triangles), cm."""
        P = surface.V[gm.to_original]
        out = np.zeros((len(self.anchors), 3))
        for k, (f, u, v) in enumerate(self.anchors):
            out[k] = _barycentric(gm.uv[gm.cut_faces[f]], np.array([u, v])) @ P[gm.cut_faces[f]]
        return out


def _barycentric(tri: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Barycentric coordinates (3,) of the point ``p`` (2,) in the triangle ``tri`` (3, 2); all −1 for a degenerate
    triangle. Cramer's rule on plain floats: this runs for every step of every walk."""
    (ax, ay), (bx, by), (cx, cy) = tri.tolist()
    px, py = float(p[0]) - ax, float(p[1]) - ay
    ux, uy, vx, vy = bx - ax, by - ay, cx - ax, cy - ay
    det = ux * vy - vx * uy
    if abs(det) < DEGENERATE_DETERMINANT:
        return np.array([-1.0, -1.0, -1.0])
    l1 = (px * vy - vx * py) / det
    l2 = (ux * py - px * uy) / det
    return np.array([1.0 - l1 - l2, l1, l2])


class _Walker:
    def __init__(self, surface: Surface, gm: GridMap) -> None:
        self.s, self.gm = surface, gm
        self.uv = gm.uv
        self.Fc = gm.cut_faces
        self.P = surface.V[gm.to_original]
        seam = {s.edge: s for s in gm.seams}
        self.cross: dict[tuple[int, int], tuple[int, np.ndarray, np.ndarray] | None] = {}
        for f in range(len(surface.F)):
            for i in range(3):
                e = int(surface.face_edges[f, i])
                a, b = surface.edge_faces[e]
                g = int(b if a == f else a)
                if g < 0:
                    self.cross[(f, i)] = None
                    continue
                if e in seam:
                    R = np.linalg.matrix_power(_ROT, seam[e].rotation % 4)
                    t = np.array(seam[e].translation)
                    if a == f:  # X_g = R X_f + t
                        self.cross[(f, i)] = (g, R, t)
                    else:  # X_f = R X_g + t  →  X_g = Rᵀ (X_f − t)
                        self.cross[(f, i)] = (g, R.T, -R.T @ t)
                else:
                    self.cross[(f, i)] = (g, np.eye(2), np.zeros(2))
        self._tris: list | None = None
        self._hops: dict | None = None

    def tri(self, f: int) -> np.ndarray:
        return self.uv[self.Fc[f]]

    def point3d(self, f: int, p: np.ndarray) -> np.ndarray:
        return _barycentric(self.tri(f), p) @ self.P[self.Fc[f]]

    def step(self, f: int, p: np.ndarray, d: np.ndarray, side: float) -> tuple[int, np.ndarray, np.ndarray] | None:
        """Walk from p (in f's chart) to p + d; returns (face, target in its chart, d in its chart). Plain floats
        throughout: this is the extractor's inner loop."""
        if self._tris is None:
            self._tris = self.uv[self.Fc].tolist()
            self._hops = {k: None if v is None else (v[0], v[1].ravel().tolist(), v[2].tolist())
                          for k, v in self.cross.items()}
        dx, dy = float(d[0]), float(d[1])
        px, py = -side * _NUDGE * dy, side * _NUDGE * dx
        ax, ay = float(p[0]) + px, float(p[1]) + py
        qx, qy = ax + dx, ay + dy
        cur = f
        for _ in range(_MAX_FACES_PER_STEP):
            (x0, y0), (x1, y1), (x2, y2) = tri = self._tris[cur]
            ux, uy, vx, vy = x1 - x0, y1 - y0, x2 - x0, y2 - y0
            det = ux * vy - vx * uy
            if abs(det) >= DEGENERATE_DETERMINANT:
                wx, wy = qx - x0, qy - y0
                l1 = (wx * vy - vx * wy) / det
                l2 = (ux * wy - wx * uy) / det
                if l1 >= -_EPS and l2 >= -_EPS and 1.0 - l1 - l2 >= -_EPS:
                    return cur, np.array([qx - px, qy - py]), np.array([dx, dy])
            best, best_s = -1, -1.0
            sx, sy = qx - ax, qy - ay
            for i in range(3):
                (ex, ey), (fx, fy) = tri[i], tri[(i + 1) % 3]
                tx, ty = fx - ex, fy - ey
                den = sx * ty - sy * tx
                if abs(den) < DEGENERATE_DETERMINANT:
                    continue
                wx, wy = ex - ax, ey - ay
                s_ = (wx * ty - wy * tx) / den
                r_ = (wx * sy - wy * sx) / den
                if -_EPS <= s_ <= 1 + _EPS and s_ > best_s and -_EPS <= r_ <= 1 + _EPS:
                    best, best_s = i, s_
            if best < 0 or best_s <= _EPS:
                return None
            hop = self._hops[(cur, best)]  # type: ignore[index]
            if hop is None:
                return None  # left the surface over its boundary
            g, (r00, r01, r10, r11), (t0, t1) = hop
            ex, ey = ax + best_s * sx, ay + best_s * sy
            ax, ay = r00 * ex + r01 * ey + t0, r10 * ex + r11 * ey + t1
            qx, qy = r00 * qx + r01 * qy + t0, r10 * qx + r11 * qy + t1
            dx, dy = r00 * dx + r01 * dy, r10 * dx + r11 * dy
            px, py = r00 * px + r01 * py, r10 * px + r11 * py
            cur = g
        return None


def extract_quads(surface: Surface, gm: GridMap) -> QuadMesh:
    """Quads of the integer-grid map: see the module docstring."""
    w = _Walker(surface, gm)
    scale = max(gm.grid_cm, LENGTH_MIN)
    key_of: dict[tuple[Any, ...], int] = {}
    positions: list[np.ndarray] = []
    anchors: list[tuple[int, float, float]] = []
    occurrences: list[tuple[int, np.ndarray, int]] = []

    bverts = surface.is_boundary_vertex
    bedges = {(int(a), int(b)) for a, b in surface.edges[surface.is_boundary_edge]}

    def side_tag(f: int, p: np.ndarray) -> tuple[int, ...]:
        """Which side of a seam a point on the boundary is on: the boundary vertex or edge of the (cut) mesh it
        lies on — the two sides of a seam are at the same place but are different vertices and edges."""
        if f < 0:
            return ()
        bary = _barycentric(w.tri(f), p)
        corners = surface.F[f]
        at = [int(corners[i]) for i in range(3) if bary[i] > 1 - BARYCENTRIC_ON_CORNER]
        if at:
            return (at[0],) if bverts[at[0]] else ()
        for i in range(3):
            if abs(bary[i]) < BARYCENTRIC_ON_EDGE:  # on the edge opposite corner i
                a, b = sorted((int(corners[(i + 1) % 3]), int(corners[(i + 2) % 3])))
                return (a, b) if (a, b) in bedges else ()
        return ()

    def vertex_id(pos: np.ndarray, f: int = -1, p: np.ndarray | None = None) -> int:
        # positions hashed on a 1/1000-grid-unit lattice; a point near a cell border finds its twin next door
        tag = side_tag(f, p) if p is not None else ()
        k = (*np.round(pos / (GRID_POINT_MERGE * scale)).astype(int), tag)
        if k in key_of:
            return key_of[k]
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    kk = (k[0] + dx, k[1] + dy, k[2] + dz, tag)
                    if kk in key_of:
                        key_of[k] = key_of[kk]
                        return key_of[kk]
        key_of[k] = len(positions)
        positions.append(pos)
        anchors.append((f, float(p[0]), float(p[1])) if p is not None else (-1, 0.0, 0.0))
        return key_of[k]

    for f in range(len(gm.cut_faces)):
        tri = w.tri(f)
        lo, hi = np.floor(tri.min(axis=0) - _EPS).astype(int), np.ceil(tri.max(axis=0) + _EPS).astype(int)
        for i in range(lo[0], hi[0] + 1):
            for j in range(lo[1], hi[1] + 1):
                p = np.array([i, j], dtype=float)
                if (_barycentric(tri, p) >= -BARYCENTRIC_INSIDE).all():
                    occurrences.append((f, p, vertex_id(w.point3d(f, p), f, p)))
    quads: set[tuple[int, ...]] = set()
    failed = 0
    units = [np.array(v, dtype=float) for v in ((1, 0), (0, 1), (-1, 0), (0, -1))]
    def unit_step(f: int, p: np.ndarray, d: np.ndarray) -> tuple[int, np.ndarray, np.ndarray, int] | None:
        for side in (1.0, -1.0):
            res = w.step(f, p, d, side)
            if res is not None:
                g, q, dd = res
                q = np.round(q)  # an integer point of the new chart
                return g, q, dd, vertex_id(w.point3d(g, q), g, q)
        return None

    def left(d: np.ndarray) -> np.ndarray:
        return np.array([-d[1], d[0]])

    # a quad c→a→b→x (counter-clockwise) from its corner c: three steps turning left, and the fourth corner
    # checked by one step from c the other way round (c→x). No walk leaves x: a singular vertex is only arrived
    # at, never left, by the walk that finds its quad from the corner after it — leaving a singular vertex in the
    # right sector is where tracing is fragile (a cone of 4π covers every direction twice)
    for f, p, vid in occurrences:
        for d in units:
            ids = [vid]
            cur = (f, p, d)
            for _k in range(3):
                res = unit_step(*cur)
                if res is None:
                    break
                g, q, dd, nid = res
                ids.append(nid)
                cur = (g, q, left(dd))
            back = unit_step(f, p, left(d)) if len(ids) == 4 else None
            if back is None or back[3] != ids[3] or len(set(ids)) != 4:
                failed += 1
                continue
            q = ids  # type: ignore[assignment]
            m = q.index(min(q))  # type: ignore[attr-defined]
            quads.add(tuple(q[m:] + q[:m]))
    V = np.array(positions) if positions else np.zeros((0, 3))
    Q = np.array(sorted(quads), dtype=int) if quads else np.zeros((0, 4), dtype=int)
    return _finish(V, Q, failed, anchors)


def _finish(V: np.ndarray, Q: np.ndarray, failed: int, anchors: list[tuple[int, float, float]]) -> QuadMesh:
    used = np.unique(Q) if len(Q) else np.zeros(0, dtype=int)
    anchors = [anchors[i] for i in used]
    remap = -np.ones(len(V), dtype=int)
    remap[used] = np.arange(len(used))
    V, Q = V[used], remap[Q] if len(Q) else Q
    edges = np.sort(np.stack([Q, np.roll(Q, -1, axis=1)], axis=2).reshape(-1, 2), axis=1) if len(Q) else \
        np.zeros((0, 2), dtype=int)
    uniq, counts = np.unique(edges, axis=0, return_counts=True) if len(edges) else (edges, np.zeros(0))
    boundary = np.zeros(len(V), dtype=bool)
    if len(uniq):
        boundary[uniq[counts == 1].ravel()] = True
    valence = np.bincount(uniq.ravel(), minlength=len(V)) if len(uniq) else np.zeros(len(V), dtype=int)
    irregular = [int(v) for v in np.flatnonzero(~boundary & (valence != 4))]
    chi = int(len(V) - len(uniq) + len(Q))
    notes = []
    if len(uniq) and (counts > 2).any():
        notes.append(f"{int((counts > 2).sum())} quad edges are shared by more than two quads (fold-overs)")
    return QuadMesh(V, Q, boundary, valence, irregular, chi, failed, anchors, notes)
