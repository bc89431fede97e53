"""A cross field with exactly the prescribed singularities: trivial connections (Crane, Desbrun, Schröder 2010).

Unknowns: one rotation x_e (radians) per interior edge, added to the discrete Levi-Civita transport between the
two faces of the edge. Around every interior vertex v the modified holonomy must be 2π·index(v): the rows
Σ_{e around v} ±x_e = 2π·index(v) − d(v), d the angle defect. Around every boundary loop the fans of its
vertices together must turn with the boundary — index 0, defect Σ(π − Σ angles) — so the field follows the
boundary and knitting rows run along the brim. On a surface of genus g, 2g generator cycles (tree–cotree) get
the holonomy nearest to their Levi-Civita one that a cross field allows (a multiple of π/2). One row per
surface is implied by the others (Gauss–Bonnet; it holds exactly when the indices sum to χ): it is dropped,
and the smallest x is taken (x = Aᵀ(AAᵀ)⁻¹b). The field is then carried face to face over a spanning tree
of the dual graph; the free global rotation is chosen to align it with the boundary.

Arrays: per-face frames (m, 3) e1, e2, n; the field is one angle θ_f per face in its frame (radians, mod π/2);
``field_vectors`` gives the two directions (m, 3) each (course and wale).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
from scipy.sparse import bmat, coo_matrix, csr_matrix, diags, identity
from scipy.sparse.csgraph import breadth_first_order
from scipy.sparse.linalg import splu

from ..tolerances import KKT_REGULARISER_FIELD
from .rules import Singularity
from .surface import Surface

__all__ = ["CrossField", "FieldError", "field_index", "field_singularities", "trivial_connection_field"]


#: weight of the soft rows that keep the field at one angle to the boundary along each boundary loop (against the
#: unit weight of the connection's smoothness |x|²)
BOUNDARY_STIFFNESS = 100.0
#: the field's holonomy round a handle is a whole number of these (radians)
HANDLE_HOLONOMY = np.pi
#: weight of a soft stroke's rows (each ties one face under the stroke to the reference face)
STROKE_STIFFNESS = 10.0
#: faces per stroke that get a row, at most (evenly along it)
STROKE_SAMPLES = 24


class FieldError(ValueError):
    """A field that cannot be built as asked (indices that do not sum to χ, unsupported topology)."""


@dataclass
class CrossField:
    """A cross field on a mesh: per face an angle in the face's frame (``e1``, ``e2``, ``normal``, each (m, 3))."""

    theta: np.ndarray  # (m,) radians in each face's frame
    e1: np.ndarray
    e2: np.ndarray
    normal: np.ndarray
    rotation: np.ndarray  # (E,) the trivial connection's x_e (0 on boundary edges)
    residual: float  # max |A x − b|

    def field_vectors(self) -> tuple[np.ndarray, np.ndarray]:
        """Unit course and wale directions per face (m, 3) each."""
        c, s = np.cos(self.theta)[:, None], np.sin(self.theta)[:, None]
        u = c * self.e1 + s * self.e2
        return u, np.cross(self.normal, u)


def _frames(surface: Surface) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    V, F = surface.V, surface.F
    a, b, c = V[F[:, 0]], V[F[:, 1]], V[F[:, 2]]
    n = np.cross(b - a, c - a)
    size = np.linalg.norm(n, axis=1, keepdims=True)
    if not (size > 0).all():  # a face of no area has no normal: every angle on it would be NaN
        f = int(np.flatnonzero(~(size[:, 0] > 0))[0])
        raise FieldError(f"{int((~(size > 0)).sum())} faces have no area (e.g. the one at "
                         f"{V[F[f]].mean(axis=0).round(4).tolist()} cm): remove them or repair the mesh")
    n /= size
    e1 = (b - a) / np.linalg.norm(b - a, axis=1, keepdims=True)
    return e1, np.cross(n, e1), n


def _corner_angles(surface: Surface) -> np.ndarray:
    V, F = surface.V, surface.F
    out = np.zeros(F.shape)
    for i in range(3):
        p, q, r = V[F[:, i]], V[F[:, (i + 1) % 3]], V[F[:, (i + 2) % 3]]
        u, w = q - p, r - p
        out[:, i] = np.arctan2(np.linalg.norm(np.cross(u, w), axis=1), (u * w).sum(axis=1))
    return out


def _transport(surface: Surface, e1: np.ndarray, e2: np.ndarray) -> np.ndarray:
    """ρ_e: a direction at angle φ in the edge's side-0 face is at φ + ρ_e in its side-1 face (interior edges)."""
    E = surface.edges
    d = surface.V[E[:, 1]] - surface.V[E[:, 0]]
    rho = np.zeros(len(E))
    inner = (surface.edge_faces >= 0).all(axis=1)
    f, g = surface.edge_faces[inner, 0], surface.edge_faces[inner, 1]
    dd = d[inner]
    af = np.arctan2((dd * e2[f]).sum(1), (dd * e1[f]).sum(1))
    ag = np.arctan2((dd * e2[g]).sum(1), (dd * e1[g]).sum(1))
    rho[inner] = ag - af
    return rho


def _vertex_fans(surface: Surface) -> list[list[tuple[int, int]]]:
    """For each vertex, the interior edges crossed going counter-clockwise round it, each with the sign of the
    crossing (+1 from side 0 to side 1). For a boundary vertex the open fan from one boundary edge to the other."""
    F, fe, ef = surface.F, surface.face_edges, surface.edge_faces
    # next face round v counter-clockwise from face f (v at corner i): across the edge {v, F[f, i+2]}
    corner = {}
    for f in range(len(F)):
        for i in range(3):
            corner[(f, int(F[f, i]))] = i
    fans: list[list[tuple[int, int]]] = [[] for _ in range(len(surface.V))]
    vert_faces: list[list[int]] = [[] for _ in range(len(surface.V))]
    for f in range(len(F)):
        for v in F[f]:
            vert_faces[v].append(f)
    boundary = surface.is_boundary_vertex
    for v in range(len(surface.V)):
        faces = vert_faces[v]
        if not faces:
            continue
        start = faces[0]
        if boundary[v]:  # start at the face whose clockwise neighbour round v is missing
            for f in faces:
                i = corner[(f, v)]
                e_prev = fe[f, i]  # halfedge v → F[f, i+1]: the edge clockwise of f round v
                if (ef[e_prev] < 0).any():
                    start = f
                    break
        f, seen = start, 0
        while seen <= len(faces):
            i = corner[(f, v)]
            e = fe[f, (i + 2) % 3]  # halfedge F[f, i+2] → v
            a, b = ef[e]
            if a < 0 or b < 0:
                break  # reached the other boundary edge
            sign, g = (1, b) if a == f else (-1, a)
            fans[v].append((int(e), sign))
            f = int(g)
            seen += 1
            if f == start:
                break
    return fans


def _bfs_tree(n: int, links: list[tuple[int, int, int]], n_links: int,
              root: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Breadth-first spanning tree from ``root`` over ``links`` (node, node, link id): which links are in it, and
    each node's parent and the link to it (−1 at the root and for nodes not reached).

    Parameters
    ----------
    n : int
        The number of nodes (vertices, or faces for the dual graph).
    links : list of (int, int, int)
        Undirected links ``(a, b, link id)``; of several between one pair, the first is the tree's.
    n_links : int
        The size of the link id range (``in_tree`` is indexed by link id).
    root : int, optional
        Where the search starts.

    Returns
    -------
    in_tree : (n_links,) bool
    parent : (n,) int
    parent_link : (n,) int
    """
    in_tree = np.zeros(n_links, dtype=bool)
    parent = -np.ones(n, dtype=int)
    parent_link = -np.ones(n, dtype=int)
    if not links:
        return in_tree, parent, parent_link
    ab = np.array([(a, b) for a, b, _ in links], dtype=int)
    graph = coo_matrix((np.ones(len(ab)), (ab[:, 0], ab[:, 1])), shape=(n, n)).tocsr()
    _, pred = breadth_first_order(graph, root, directed=False, return_predecessors=True)
    link_of: dict[tuple[int, int], int] = {}
    for a, b, e in links:
        link_of.setdefault((min(a, b), max(a, b)), e)
    reached = np.flatnonzero(pred >= 0)
    parent[reached] = pred[reached]
    parent_link[reached] = [link_of[(min(v, p), max(v, p))] for v, p in zip(reached.tolist(), pred[reached].tolist(),
                                                                              strict=True)]
    in_tree[parent_link[reached]] = True
    return in_tree, parent, parent_link


def _generator_cycles(surface: Surface) -> list[list[tuple[int, int]]]:
    """2g dual cycles not bounding anything (tree–cotree), as signed interior-edge crossings."""
    E, ef = surface.edges, surface.edge_faces
    # primal spanning tree over all edges, then a dual spanning tree over the interior edges not in it
    in_tree, _, _ = _bfs_tree(len(surface.V), [(int(a), int(b), e) for e, (a, b) in enumerate(E)], len(E))
    dual = [(int(ef[e, 0]), int(ef[e, 1]), int(e)) for e in np.flatnonzero(~in_tree & (ef >= 0).all(axis=1))]
    in_cotree, parent, parent_edge = _bfs_tree(len(surface.F), dual, len(E))

    def path_to_root(f: int) -> list[int]:
        out = [f]
        while parent[out[-1]] >= 0:
            out.append(int(parent[out[-1]]))
        return out

    cycles = []
    for e in np.flatnonzero(~in_tree & ~in_cotree & (ef >= 0).all(axis=1)):
        a, b = (int(x) for x in ef[e])
        pa, pb = path_to_root(a), path_to_root(b)
        common = set(pa) & set(pb)
        # a → … → common, crossing each tree edge from child to parent; then common → … → b; then b → a over e
        cyc: list[tuple[int, int]] = []
        for f in pa:
            if f in common:
                break
            pe = int(parent_edge[f])
            cyc.append((pe, 1 if ef[pe, 0] == f else -1))
        down = []
        for f in pb:
            if f in common:
                break
            pe = int(parent_edge[f])
            down.append((pe, 1 if ef[pe, 0] == parent[f] else -1))
        cyc += down[::-1]
        cyc.append((int(e), 1 if ef[e, 0] == b else -1))
        cycles.append(cyc)
    return cycles


def trivial_connection_field(surface: Surface, singularities: list[Singularity],
                             strokes: list[tuple[np.ndarray, np.ndarray]] | None = None,
                             hard_strokes: list[tuple[np.ndarray, np.ndarray]] | None = None) -> CrossField:
    """The cross field with exactly ``singularities`` and no others, aligned to the boundary.

    Each constrained face is tied to a reference face (on the first boundary loop, or the first stroke's) by a
    dual path whose holonomy must bring the field onto the stroke there — as a weighted least-squares row (soft:
    the field bends towards the stroke as far as smoothness allows) or an exact row (hard: the field runs along
    it). Either way the singularities stay exactly where the composition puts them; on a closed surface the
    field's one free turn then follows the strokes.

    Parameters
    ----------
    surface : Surface
        The mesh, ``V`` (n, 3) cm, ``F`` (m, 3); genus 0 with boundaries, or closed.
    singularities : list of Singularity
        (vertex, index) pairs; their indices must add up to χ.
    strokes, hard_strokes : list of (faces (k,) int, directions (k, 3) unit), optional
        Per stroke the faces under it and the course direction wanted on each.

    Returns
    -------
    CrossField
        ``theta`` (m,) radians in each face's frame ``e1``, ``e2`` (m, 3), the connection's edge angles and the
        constraints' residual.

    Raises
    ------
    FieldError
        For indices that do not add up to χ, a surface with both handles and boundaries, or equations without a
        solution.
    """
    chi = surface.euler_characteristic
    total = sum((s.index for s in singularities), Fraction(0))
    if total != chi:
        raise FieldError(f"the singularity indices add up to {total}, the surface's χ is {chi}")
    if surface.genus > 0 and surface.boundary_loops:
        raise FieldError("surfaces with both handles and boundaries are not supported yet: cut the handle with a seam")
    e1, e2, n = _frames(surface)
    defect = _angle_defects(surface)
    rho = _transport(surface, e1, e2)
    fans = _vertex_fans(surface)
    system = _connection_rows(surface, singularities, fans, defect)
    if surface.genus > 0:
        _handle_rows(surface, system, rho)
    x, residual = system.solve()
    theta = _propagate(surface, rho + x)
    loops = surface.boundary_loops
    strokes, hard_strokes = list(strokes or []), list(hard_strokes or [])
    if len(loops) > 1 or strokes or hard_strokes:
        _alignment_rows(surface, system, x, theta, e1, e2, strokes, hard_strokes)
        x, residual = system.solve()
        theta = _propagate(surface, rho + x)
    theta = (_align_to_boundary(surface, theta, e1, e2) if loops
             else _align_to_strokes(theta, e1, e2, hard_strokes or strokes) if strokes or hard_strokes
             else _align_to_boundary(surface, theta, e1, e2))
    if not np.isfinite(theta).all():
        raise FieldError("the cross field came out undefined on some faces (NaN): repair the mesh")
    return CrossField(theta, e1, e2, n, x, residual)


def _angle_defects(surface: Surface) -> np.ndarray:
    """Per vertex (n,) the angle defect, radians: 2π (π on the boundary) less the angles of its corners."""
    angles = _corner_angles(surface)
    angle_sum = np.zeros(len(surface.V))
    for i in range(3):
        np.add.at(angle_sum, surface.F[:, i], angles[:, i])
    return np.where(surface.is_boundary_vertex, np.pi - angle_sum, 2 * np.pi - angle_sum)


@dataclass
class _ConnectionRows:
    """The connection's equations over the edge angles x (one per mesh edge): exact rows A x = b and weighted
    soft rows B x ≈ t (weights w), as coordinate lists that the phases append to."""

    n_edges: int
    rows: list[int] = field(default_factory=list)
    cols: list[int] = field(default_factory=list)
    vals: list[float] = field(default_factory=list)
    b: list[float] = field(default_factory=list)
    soft_r: list[int] = field(default_factory=list)
    soft_c: list[int] = field(default_factory=list)
    soft_v: list[float] = field(default_factory=list)
    soft_t: list[float] = field(default_factory=list)
    soft_w: list[float] = field(default_factory=list)

    def exact(self, crossings: list[tuple[int, int]], value: float) -> None:
        """One exact row: Σ sign · x_e over ``crossings`` (edge, sign) = ``value``."""
        for e, sign in crossings:
            self.rows.append(len(self.b))
            self.cols.append(e)
            self.vals.append(float(sign))
        self.b.append(value)

    def soft(self, crossings: list[tuple[int, int]], value: float, weight: float) -> None:
        """One soft row: Σ sign · x_e over ``crossings`` ≈ ``value``, with ``weight``."""
        for e, sign in crossings:
            self.soft_r.append(len(self.soft_t))
            self.soft_c.append(e)
            self.soft_v.append(float(sign))
        self.soft_t.append(value)
        self.soft_w.append(weight)

    def solve(self) -> tuple[np.ndarray, float]:
        """Minimise |x|² + Σ w_i (B_i x − t_i)² subject to A x = b (the first row dropped: Gauss–Bonnet implies it);
        the edge angles (E,) and the exact rows' largest residual."""
        A = csr_matrix((self.vals, (self.rows, self.cols)), shape=(len(self.b), self.n_edges))
        bvec = np.array(self.b)
        keep = np.arange(1, len(self.b))
        Ak = A[keep]
        if not self.soft_t:
            x = Ak.T @ splu((Ak @ Ak.T).tocsc()).solve(bvec[keep])
        else:
            m = self.n_edges
            B = csr_matrix((self.soft_v, (self.soft_r, self.soft_c)), shape=(len(self.soft_t), m))
            W = diags(np.array(self.soft_w))
            H = (identity(m) + B.T @ W @ B).tocsc()
            K = bmat([[H, Ak.T], [Ak, -KKT_REGULARISER_FIELD * identity(len(keep))]]).tocsc()
            rhs = np.concatenate([B.T @ (W @ np.array(self.soft_t)), bvec[keep]])
            x = splu(K).solve(rhs)[:m]
        if not np.isfinite(x).all():  # a singular system (a surface the checks let through): say so, never NaN
            raise FieldError("the cross field's equations have no solution on this surface: repair the mesh")
        return x, float(np.abs(A @ x - bvec).max())


def _connection_rows(surface: Surface, singularities: list[Singularity], fans: list[list[tuple[int, int]]],
                     defect: np.ndarray) -> _ConnectionRows:
    """Phase 1: the rows that put the singularities where they are — each interior vertex's fan turns by its
    index less its defect, each boundary loop as a whole with its boundary — and, softly, each boundary vertex's
    fan with the boundary there."""
    boundary = surface.is_boundary_vertex
    index = np.zeros(len(surface.V))
    for s in singularities:
        index[s.vertex] += float(s.index)
    target = 2 * np.pi * index - defect
    system = _ConnectionRows(len(surface.edges))
    for v, fan in enumerate(fans):
        if fan and not boundary[v]:
            system.exact(fan, target[v])
    # each boundary loop as a whole turns with its boundary (index 0): one row, the fans of all its vertices.
    # Row by row per boundary vertex forced every zigzag of a cut rim into single edges and made spurious
    # quarter singularities one ring inside it
    for loop in surface.boundary_loops:
        crossing: dict[int, int] = {}
        for v in loop:
            for e, sign in fans[v]:
                crossing[e] = crossing.get(e, 0) + sign  # a chord between two loop vertices cancels
        system.exact([(e, sign) for e, sign in crossing.items() if sign], float(target[loop].sum()))
    # softly, each boundary vertex's fan turns with the boundary there too, so that the field keeps one angle to
    # the boundary all along it (the loop row alone lets it wander ±45° along a leg opening); soft, because
    # hard rows force every zigzag of a rough rim into single edges and make spurious singularities inside it
    for loop in surface.boundary_loops:
        for v in loop:
            system.soft(fans[v], float(-defect[v]), BOUNDARY_STIFFNESS)
    return system


def _handle_rows(surface: Surface, system: _ConnectionRows, rho: np.ndarray) -> None:
    """Phase 2 (a closed surface with handles): round each handle loop the field's holonomy is a whole number of
    half turns, the one nearest to that of the smoothest field without these rows (rows come back as rows; a
    quarter turn would bring them back as columns). Rounding the Levi-Civita holonomy of the loop as traced
    instead depends on which loop the tree–cotree step happened to pick — a thick tube's loops cross its rims'
    ±24° corners. (With boundaries, genus 0 here, the boundary fans already fix the holonomy round every loop)."""
    generators = _generator_cycles(surface)
    if not generators:
        return
    x0, _ = system.solve()
    for cyc in generators:
        lc = sum(sign * rho[e] for e, sign in cyc)
        turn = lc + sum(sign * x0[e] for e, sign in cyc)
        system.exact(cyc, np.round(turn / HANDLE_HOLONOMY) * HANDLE_HOLONOMY - lc)


def _alignment_rows(surface: Surface, system: _ConnectionRows, x: np.ndarray, theta: np.ndarray, e1: np.ndarray,
                    e2: np.ndarray, strokes: list[tuple[np.ndarray, np.ndarray]],
                    hard_strokes: list[tuple[np.ndarray, np.ndarray]]) -> None:
    """Phase 3: the field's free angles set — to each boundary loop after the first, and to the strokes — as rows
    on dual paths from a reference face, measured on the first field (``x``, ``theta``)."""
    loops = surface.boundary_loops
    offset = _loop_offsets(surface, theta, e1, e2) if loops else np.zeros(0)
    # the rows above make each boundary loop turn with its boundary, but leave the field's angle to each loop
    # after the first free: the smallest x sets it at random (a leg opening 30° off its rows, which the map then
    # folds to follow). A dual path from loop 0 to each other loop gets the holonomy that lines the loop up (its
    # mean offset, measured on this first field, taken off)
    for k, path in enumerate(_paths_between_loops(surface), start=1):
        system.exact(path, sum(sign * x[e] for e, sign in path) + (offset[k] - offset[0]))
    # each stroke face: the path from the reference face gets the holonomy that turns the field onto it
    constrained = [(f, d, True) for faces, dirs in hard_strokes for f, d in _sampled(faces, dirs)] + \
                  [(f, d, False) for faces, dirs in strokes for f, d in _sampled(faces, dirs)]
    if not constrained:
        return
    if loops:  # the reference: a face on loop 0, which the final turn lines up with its boundary
        root, ref_turn = int(np.flatnonzero(_faces_on_loops(surface) == 0)[0]), offset[0]
    else:  # the first stroke's first face, which the final turn lines up with it
        f0, d0, _ = constrained[0]
        root, ref_turn = f0, _angle_in(d0, e1, e2, f0) - theta[f0]
    path_to = _dual_paths_from(surface, int(root))
    for f, d, hard in constrained:
        path = path_to(int(f))
        if not path:
            continue
        turn = _wrap_quarter(_angle_in(d, e1, e2, f) - theta[f] - ref_turn)
        want = sum(sign * x[e] for e, sign in path) + turn
        if hard:
            system.exact(path, want)
        else:
            system.soft(path, want, STROKE_STIFFNESS)


def _sampled(faces: np.ndarray, dirs: np.ndarray, most: int = STROKE_SAMPLES) -> list[tuple[int, np.ndarray]]:
    """At most ``most`` of a stroke's faces, evenly along it, with their directions."""
    pick = np.unique(np.linspace(0, len(faces) - 1, min(most, len(faces))).round().astype(int))
    return [(int(faces[i]), dirs[i]) for i in pick]


def _angle_in(d: np.ndarray, e1: np.ndarray, e2: np.ndarray, f: int) -> float:
    """The angle of direction ``d`` in face ``f``'s frame (radians)."""
    return float(np.arctan2(d @ e2[f], d @ e1[f]))


def _wrap_quarter(a: float) -> float:
    """An angle difference between crosses, reduced to (−π/4, π/4]."""
    return float(a - (np.pi / 2) * np.round(a / (np.pi / 2)))


def _dual_paths_from(surface: Surface, root: int):  # noqa: ANN202 - returns a closure
    """A breadth-first tree of the dual graph from face ``root``; the returned function gives the path from the
    root to a face as signed interior-edge crossings (+1 from side 0 to side 1)."""
    ef = surface.edge_faces
    _, parent, parent_edge = _bfs_tree(len(surface.F), [(int(a), int(b), int(e)) for e, (a, b) in enumerate(ef)
                                                        if a >= 0 and b >= 0], len(surface.edges), root=root)

    def path_to(f: int) -> list[tuple[int, int]]:
        back: list[tuple[int, int]] = []
        while parent[f] >= 0:  # climbing to the root crosses each edge from f to its parent: reversed below
            e = int(parent_edge[f])
            back.append((e, 1 if ef[e, 0] == parent[f] else -1))
            f = int(parent[f])
        return back[::-1]

    return path_to


def _boundary_edge_angles(surface: Surface, e1: np.ndarray, e2: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each boundary edge's face and its direction's angle in that face's frame (radians)."""
    be = np.flatnonzero(surface.is_boundary_edge)
    E = surface.edges[be]
    f = surface.edge_faces[be].max(axis=1)
    d = surface.V[E[:, 1]] - surface.V[E[:, 0]]
    return f, np.arctan2((d * e2[f]).sum(1), (d * e1[f]).sum(1))


def _loop_offsets(surface: Surface, theta: np.ndarray, e1: np.ndarray, e2: np.ndarray) -> np.ndarray:
    """Per boundary loop: the angle (radians, in (−π/4, π/4]) to add to the field to line it up with that loop's
    edges (circular mean of the 4-fold angle)."""
    be = np.flatnonzero(surface.is_boundary_edge)
    f, alpha = _boundary_edge_angles(surface, e1, e2)
    loop_of = np.full(len(surface.V), -1)
    for k, loop in enumerate(surface.boundary_loops):
        loop_of[loop] = k
    which = loop_of[surface.edges[be, 0]]
    w = np.exp(4j * (alpha - theta[f]))
    return np.array([np.angle(w[which == k].sum()) / 4 for k in range(len(surface.boundary_loops))])


def _faces_on_loops(surface: Surface) -> np.ndarray:
    """Per face, the boundary loop one of its edges lies on (−1: none)."""
    ef = surface.edge_faces
    on_loop = np.full(len(surface.F), -1)
    loop_of = np.full(len(surface.V), -1)
    for k, loop in enumerate(surface.boundary_loops):
        loop_of[loop] = k
    for e in np.flatnonzero(surface.is_boundary_edge):
        on_loop[ef[e].max()] = loop_of[surface.edges[e, 0]]
    return on_loop


def _paths_between_loops(surface: Surface) -> list[list[tuple[int, int]]]:
    """For each boundary loop after the first, a dual path (signed interior-edge crossings, +1 from side 0 to
    side 1) from a face on loop 0 to a face on it."""
    if len(surface.boundary_loops) < 2:
        return []
    on_loop = _faces_on_loops(surface)
    path_to = _dual_paths_from(surface, int(np.flatnonzero(on_loop == 0)[0]))
    return [path_to(int(np.flatnonzero(on_loop == k)[0])) for k in range(1, len(surface.boundary_loops))]


def _propagate(surface: Surface, connection: np.ndarray) -> np.ndarray:
    """θ over a dual spanning tree: θ_g = θ_f + connection_e going from side 0 to side 1."""
    ef = surface.edge_faces
    n_f = len(surface.F)
    adj: list[list[tuple[int, int, int]]] = [[] for _ in range(n_f)]
    for e in np.flatnonzero((ef >= 0).all(axis=1)):
        a, b = ef[e]
        adj[a].append((int(b), int(e), 1))
        adj[b].append((int(a), int(e), -1))
    theta = np.full(n_f, np.nan)
    theta[0] = 0.0
    q = deque([0])
    while q:
        f = q.popleft()
        for g, e, sign in adj[f]:  # type: ignore[assignment]
            if np.isnan(theta[g]):
                theta[g] = theta[f] + sign * connection[e]
                q.append(g)
    if np.isnan(theta).any():
        # faces no edge path reaches: pieces that touch at vertices only, or do not touch (the loader keeps one
        # edge-connected piece; this is for surfaces made otherwise). Left NaN, they crashed the index count
        lost = np.flatnonzero(np.isnan(theta))
        at = surface.V[surface.F[lost[0]]].mean(axis=0).round(4).tolist()
        raise FieldError(f"the surface falls apart into pieces that share no edge ({len(lost)} of {n_f} faces cannot "
                         f"be reached from the first, e.g. at {at} cm): lay each piece out on its own")
    return theta


def _align_to_boundary(surface: Surface, theta: np.ndarray, e1: np.ndarray, e2: np.ndarray) -> np.ndarray:
    """Turn the whole field (the one freedom left) so that it lines up with the boundary edges, by the
    circular mean of the 4-fold angle between them."""
    be = np.flatnonzero(surface.is_boundary_edge)
    if not len(be):
        return _align_to_curvature(surface, theta, e1, e2)
    E = surface.edges[be]
    f = surface.edge_faces[be].max(axis=1)
    d = surface.V[E[:, 1]] - surface.V[E[:, 0]]
    alpha = np.arctan2((d * e2[f]).sum(1), (d * e1[f]).sum(1))
    w = np.exp(4j * (alpha - theta[f]))
    return theta + np.angle(w.mean()) / 4


def _align_to_strokes(theta: np.ndarray, e1: np.ndarray, e2: np.ndarray,
                      strokes: list[tuple[np.ndarray, np.ndarray]]) -> np.ndarray:
    """The global turn that best lines the courses up with the strokes (circular mean of the 4-fold angle)."""
    w = 0j
    for faces, dirs in strokes:
        alpha = np.arctan2((dirs * e2[faces]).sum(1), (dirs * e1[faces]).sum(1))
        w += np.exp(4j * (alpha - theta[faces])).sum()
    return theta + np.angle(w) / 4 if abs(w) > 0 else theta


def _align_to_curvature(surface: Surface, theta: np.ndarray, e1: np.ndarray, e2: np.ndarray) -> np.ndarray:
    """A closed surface has no boundary to follow: turn the whole field towards the principal curvature
    directions (libigl), weighted by how distinct the two curvatures are."""
    import igl

    try:
        pd1, _, k1, k2 = igl.principal_curvature(surface.V.astype(np.float64), surface.F.astype(np.int64))[:4]
    except Exception:  # noqa: BLE001 - libigl refuses some meshes (too few neighbours); keep the field as is
        return theta
    d = pd1[surface.F].mean(axis=1)
    weight = np.abs(k1 - k2)[surface.F].mean(axis=1)
    alpha = np.arctan2((d * e2).sum(1), (d * e1).sum(1))
    w = (weight * np.exp(4j * (alpha - theta))).sum()
    return theta + np.angle(w) / 4 if abs(w) > 0 else theta


def field_singularities(surface: Surface, field: CrossField) -> dict[int, Fraction]:
    """Singular interior vertices of the field and their indices, as libigl finds them (comb, mismatch,
    singularities): an independent check of the construction."""
    import igl

    u, w = field.field_vectors()
    V, F = surface.V.astype(np.float64), surface.F.astype(np.int64)
    c1, c2 = igl.comb_cross_field(V, F, u, w)
    mismatch = igl.cross_field_mismatch(V, F, c1, c2, True)
    is_singular, index = igl.find_cross_field_singularities(V, F, mismatch)
    out = {}
    boundary = surface.is_boundary_vertex  # libigl's index of an open fan says nothing: interior vertices only
    for v in np.flatnonzero(np.asarray(is_singular).ravel() & ~boundary):
        k = int(np.asarray(index).ravel()[v]) % 4
        out[int(v)] = Fraction(k if k <= 2 else k - 4, 4)
    return out


def field_index(surface: Surface, field: CrossField) -> dict[int, Fraction]:
    """Index of the field at every interior vertex where it is not 0: (Σ δ_e + d(v)) / 2π round the vertex, δ_e
    the field's turn across each edge relative to transport, reduced to (−π/4, π/4]. Unlike a count of
    mismatches modulo 4 (libigl's), it sees whole turns — the −1 of a seamless split (E1)."""
    e1, e2, _ = field.e1, field.e2, field.normal
    rho = _transport(surface, e1, e2)
    angles = _corner_angles(surface)
    angle_sum = np.zeros(len(surface.V))
    for i in range(3):
        np.add.at(angle_sum, surface.F[:, i], angles[:, i])
    ef, th = surface.edge_faces, field.theta
    out: dict[int, Fraction] = {}
    boundary = surface.is_boundary_vertex
    quarter = np.pi / 2
    for v, fan in enumerate(_vertex_fans(surface)):
        if boundary[v] or not fan:
            continue
        total = 2 * np.pi - angle_sum[v]
        for e, sign in fan:
            a, b = ef[e]
            step = (th[b] - th[a] - rho[e]) if sign > 0 else (th[a] - th[b] + rho[e])
            total += step - quarter * np.round(step / quarter)
        k = int(np.round(total / quarter))
        if k:
            out[v] = Fraction(k, 4)
    return out
