"""The coarse patch layout a knitter edits (seed 4.1.5): the quad mesh cut into patches by the separatrices —
the quad-edge lines that leave every irregular vertex straight ahead until they reach the boundary or another
irregular vertex — with each patch's sides, the number of quads along each side, and its two grid directions.
The quads stay inside their patch, for stitch counts (``pipeline`` keeps it as the stored layout's ``coarse``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..mesh.quad_extraction import QuadMesh
from ..tolerances import NORM_FLOOR

__all__ = ["CoarseKnitMesh", "Patch", "coarse_layout"]


@dataclass
class Patch:
    """One patch of the coarse layout: its quads, its sides (boundary or separatrix runs), its two grid directions
    and its area (cm²)."""

    id: int
    quads: list[int]
    sides: list[dict[str, Any]]  # {"vertices": [...], "quads_along": n, "kind": "boundary" | "separatrix"}
    directions: list[list[float]]  # two unit vectors, the patch's grid directions (course/wale to be chosen)
    area_cm2: float


@dataclass
class CoarseKnitMesh:
    """The quad mesh (``vertices`` (n, 3) cm, ``quads`` (q, 4)) cut into patches by its separatrices."""

    vertices: np.ndarray
    quads: np.ndarray
    patches: list[Patch]
    separatrices: list[list[int]]  # vertex chains
    singularities: list[dict[str, Any]]
    euler_characteristic: int
    notes: list[str] = field(default_factory=list)

    def patch_graph(self) -> set[tuple[int, int]]:
        """Pairs of patches that share a side."""
        owner = {}
        for p in self.patches:
            for q in p.quads:
                owner[q] = p.id
        edge_quads: dict[tuple[int, int], list[int]] = {}
        for qi, quad in enumerate(self.quads):
            for k in range(4):
                a, b = int(quad[k]), int(quad[(k + 1) % 4])
                edge_quads.setdefault((min(a, b), max(a, b)), []).append(qi)
        pairs = set()
        for qs in edge_quads.values():
            if len(qs) == 2 and owner[qs[0]] != owner[qs[1]]:
                pairs.add((min(owner[qs[0]], owner[qs[1]]), max(owner[qs[0]], owner[qs[1]])))
        return pairs


def _halfedges(Q: np.ndarray) -> tuple[dict[tuple[int, int], int], dict[int, list[int]]]:
    """(a, b) → quad that has the halfedge a→b; vertex → its quads."""
    half, around = {}, {}  # type: ignore[var-annotated]
    for qi, quad in enumerate(Q):
        for k in range(4):
            a, b = int(quad[k]), int(quad[(k + 1) % 4])
            half[(a, b)] = qi
            around.setdefault(a, []).append(qi)
    return half, around


def _prev_in(quad: np.ndarray, v: int) -> int:
    k = int(np.flatnonzero(quad == v)[0])
    return int(quad[(k - 1) % 4])


def _fan(v: int, start: int, Q: np.ndarray, half: dict[tuple[int, int], int]) -> list[int]:
    """Neighbours of v counter-clockwise from the outgoing edge v→start (stops at the boundary)."""
    out, w = [start], start
    for _ in range(32):
        q = half.get((v, w))
        if q is None:
            break
        w = _prev_in(Q[q], v)  # next outgoing edge counter-clockwise round v
        if w == start:
            break
        out.append(w)
    return out


def coarse_layout(qm: QuadMesh, singularities: list[dict[str, Any]] | None = None) -> CoarseKnitMesh:
    """Trace the separatrices of ``qm`` and cut it into patches; see the module docstring."""
    V, Q = qm.vertices, qm.quads
    half, _ = _halfedges(Q)
    neighbours: dict[int, set[int]] = {}
    for quad in Q:
        for k in range(4):
            a, b = int(quad[k]), int(quad[(k + 1) % 4])
            neighbours.setdefault(a, set()).add(b)
            neighbours.setdefault(b, set()).add(a)
    boundary = qm.boundary_vertices
    irregular = set(qm.irregular)
    cut_edges: set[tuple[int, int]] = set()
    separatrices = []
    for s in sorted(irregular):
        for w in sorted(neighbours.get(s, ())):
            chain, prev, cur = [s, w], s, w
            for _ in range(len(V)):
                if cur in irregular or boundary[cur]:
                    break
                fan = _fan(cur, prev, Q, half)
                if len(fan) != 4:
                    break
                nxt = fan[2]  # straight on through a regular vertex
                if (min(cur, nxt), max(cur, nxt)) in cut_edges:
                    chain.append(nxt)
                    break
                chain.append(nxt)
                prev, cur = cur, nxt
            separatrices.append(chain)
            for a, b in zip(chain, chain[1:], strict=False):
                cut_edges.add((min(a, b), max(a, b)))
    # patches: quads joined across edges that are neither cut nor boundary
    edge_quads: dict[tuple[int, int], list[int]] = {}
    for qi, quad in enumerate(Q):
        for k in range(4):
            a, b = int(quad[k]), int(quad[(k + 1) % 4])
            edge_quads.setdefault((min(a, b), max(a, b)), []).append(qi)
    # connected components, numbered from the lowest quad up (a patch's id is the order of its first quad)
    pairs = np.array([(qs[0], r) for e, qs in edge_quads.items() if e not in cut_edges for r in qs[1:]],
                     dtype=int).reshape(-1, 2)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(Q), len(Q)))
    _, label = connected_components(graph, directed=False)
    patches = [_patch(pid, np.flatnonzero(label == pid).tolist(), V, Q, edge_quads, cut_edges, irregular, boundary)
               for pid in range(int(label.max()) + 1 if len(Q) else 0)]
    return CoarseKnitMesh(V, Q, patches, separatrices, singularities or [], qm.euler_characteristic, list(qm.notes))


def _patch(pid: int, members: list[int], V: np.ndarray, Q: np.ndarray, edge_quads: dict[tuple[int, int], list[int]],
           cut_edges: set[tuple[int, int]], irregular: set[int], boundary: np.ndarray) -> Patch:
    inside = set(members)
    border = []
    for q in members:
        for k in range(4):
            a, b = int(Q[q][k]), int(Q[q][(k + 1) % 4])
            e = (min(a, b), max(a, b))
            others = [r for r in edge_quads[e] if r != q]
            if not others or e in cut_edges or not all(r in inside for r in others):
                border.append((a, b, "boundary" if not others else "separatrix"))
    # chain the border halfedges into sides, breaking at corners (irregular vertices, or where the kind changes)
    nxt = {a: (b, kind) for a, b, kind in border}
    sides, seen = [], set()
    for a, _b, _kind in border:
        if a in seen:
            continue
        loop, v = [], a
        while v in nxt and v not in seen:
            seen.add(v)
            loop.append((v, nxt[v][1]))
            v = nxt[v][0]
        corners = [i for i, (v, kind) in enumerate(loop) if v in irregular or loop[i - 1][1] != kind]
        if not corners:
            sides.append({"vertices": [v for v, _ in loop], "quads_along": len(loop), "kind": loop[0][1],
                          "closed": True})
            continue
        for c, start in enumerate(corners):
            end = corners[(c + 1) % len(corners)]
            run = loop[start:end] if end > start else loop[start:] + loop[:end]
            verts = [v for v, _ in run] + [loop[end % len(loop)][0]]
            sides.append({"vertices": verts, "quads_along": len(run), "kind": run[0][1], "closed": False})
    # the two grid directions: the mean of each quad's first and second edge, aligned in sign to the first quad
    d1, d2 = np.zeros(3), np.zeros(3)
    ref1 = ref2 = None
    area = 0.0
    for q in members:
        p = V[Q[q]]
        e1, e2 = p[1] - p[0], p[3] - p[0]
        area += 0.5 * (np.linalg.norm(np.cross(p[1] - p[0], p[2] - p[0])) + np.linalg.norm(np.cross(p[2] - p[0],  # type: ignore[assignment]
                                                                                                   p[3] - p[0])))
        if ref1 is None:
            ref1, ref2 = e1, e2
        # quads of one patch may start at different corners: match each edge to the nearer reference direction
        if abs(e1 @ ref1) < abs(e2 @ ref1):
            e1, e2 = e2, e1
        d1 += e1 if e1 @ ref1 >= 0 else -e1
        d2 += e2 if e2 @ ref2 >= 0 else -e2
    dirs = [(d / max(np.linalg.norm(d), NORM_FLOOR)).round(4).tolist() for d in (d1, d2)]  # type: ignore[operator]
    return Patch(pid, members, sides, dirs, area)
