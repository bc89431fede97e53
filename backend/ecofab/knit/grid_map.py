"""Seamless integer-grid map of a surface from its cross field (mixed-integer quadrangulation, Bommes et al. 2009,
in the reduced form the knit templates need; seed 4.1.5).

1. Comb the field over a spanning tree of the dual graph; the edges left over, pruned of dangling branches, are
   the cut graph: it runs through every singularity (and round handles), and cutting along it opens the surface
   to a disk (:func:`cut_graph`).
2. Cut the mesh there (vertices duplicated along the cut); per face the targets ∇u = course / h, ∇v = wale / h.
3. Least squares on the cut mesh (libigl's gradient, area weights) with the seam transitions
   (u, v)_g = R^r (u, v)_f + t_e for both ends of each cut edge, r the field's quarter-turn mismatch there, and
   the boundary as iso-lines (the coordinate across a boundary edge constant), solved as one sparse KKT system.
4. Integers: each seam translation t_e, the coordinates of every singular vertex and each boundary's constant —
   all rounded at once and solved again; when that is not feasible, rounded one at a time, nearest first,
   keeping the system feasible (greedy rounding).

Centimetres in, grid units out (one unit = h cm). Arrays: ``uv`` is (n_cut, 2); ``cut_faces`` (m, 3) index it;
``to_original`` (n_cut,) maps cut vertices back to the mesh.
"""

from __future__ import annotations

import time
from collections import deque
from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import bmat, coo_matrix, csc_matrix, diags, identity
from scipy.sparse.linalg import splu

from .cross_field import CrossField, _transport
from .rules import Singularity
from .surface import Surface, split_corners

__all__ = ["GridMap", "GridMapError", "cut_graph", "integer_grid_map"]

QUARTER = np.pi / 2
_ROT = np.array([[0.0, 1.0], [-1.0, 0.0]])  # (u, v) in the next chart when the frame turns a quarter


class GridMapError(ValueError):
    """A map that cannot be made (the integer constraints cannot all hold)."""


@dataclass
class Seam:
    edge: int
    rotation: int  # quarter turns from side-0 face to side-1 face
    translation: tuple[float, float] = (0.0, 0.0)


@dataclass
class GridMap:
    uv: np.ndarray
    cut_faces: np.ndarray
    to_original: np.ndarray
    seams: list[Seam]
    grid_cm: float
    flipped: int
    integer_error: float
    residual: float
    rounding: str
    solves: int
    seconds: float
    notes: list[str] = field(default_factory=list)
    #: triangles whose (u, v) image is turned over: where the quads will have holes (to highlight)
    flipped_faces: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))


def _fit_terms(Vc: np.ndarray, Fc: np.ndarray, course: np.ndarray, wale: np.ndarray,
               grid_cm: float) -> tuple[csc_matrix, np.ndarray, np.ndarray]:
    """Normal equations of Σ_f area_f (|∇u − course/h|² + |∇v − wale/h|²) on the cut mesh (libigl's gradient)."""
    import igl

    G = igl.grad(np.ascontiguousarray(Vc, dtype=np.float64), np.ascontiguousarray(Fc, dtype=np.int64))
    area = 0.5 * np.linalg.norm(np.cross(Vc[Fc[:, 1]] - Vc[Fc[:, 0]], Vc[Fc[:, 2]] - Vc[Fc[:, 0]]), axis=1)
    M = diags(np.tile(area, 3))
    return ((G.T @ M @ G).tocsc(), G.T @ M @ (course.T.ravel() / grid_cm),
            G.T @ M @ (wale.T.ravel() / grid_cm))


def _comb(surface: Surface, fld: CrossField,
          tree: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Combed angles (each face's representative turned by quarters to match its dual-tree parent), the dual
    tree's edges, and the quarter-turn mismatch on every interior edge (side 0 → side 1). ``tree``: comb along
    these dual-tree edges (another variation's) instead of a fresh breadth-first tree."""
    ef = surface.edge_faces
    rho = _transport(surface, fld.e1, fld.e2)
    theta = fld.theta.copy()
    adj: list[list[tuple[int, int, int]]] = [[] for _ in range(len(surface.F))]
    inner = np.flatnonzero((ef >= 0).all(axis=1))
    for e in inner if tree is None else np.flatnonzero(tree):
        a, b = ef[e]
        adj[a].append((int(b), int(e), 1))
        adj[b].append((int(a), int(e), -1))
    done = np.zeros(len(surface.F), dtype=bool)
    in_tree = np.zeros(len(surface.edges), dtype=bool)
    done[0] = True
    q = deque([0])
    while q:
        f = q.popleft()
        for g, e, sign in adj[f]:
            if done[g]:
                continue
            expected = theta[f] + sign * rho[e]
            theta[g] -= QUARTER * np.round((theta[g] - expected) / QUARTER)
            done[g] = True
            in_tree[e] = True
            q.append(g)
    mismatch = np.zeros(len(surface.edges), dtype=int)
    a, b = ef[inner, 0], ef[inner, 1]
    mismatch[inner] = np.mod(np.round((theta[b] - theta[a] - rho[inner]) / QUARTER).astype(int), 4)
    return theta, in_tree, mismatch


def cut_graph(surface: Surface, in_tree: np.ndarray, terminals: set[int]) -> np.ndarray:
    """Interior edges to cut along: those not in the dual tree, with dangling branches pruned away (a branch
    ending at a vertex that is not a singularity carries no mismatch)."""
    keep = ~in_tree.copy()
    E = surface.edges
    degree = np.zeros(len(surface.V), dtype=int)
    np.add.at(degree, E[keep].ravel(), 1)
    incident: list[list[int]] = [[] for _ in range(len(surface.V))]
    for e in np.flatnonzero(keep):
        incident[E[e, 0]].append(int(e))
        incident[E[e, 1]].append(int(e))
    stack = [v for v in range(len(surface.V)) if degree[v] == 1 and v not in terminals]
    while stack:
        v = stack.pop()
        if degree[v] != 1 or v in terminals:
            continue
        e = next(x for x in incident[v] if keep[x])
        keep[e] = False
        for w in E[e]:
            degree[w] -= 1
            if degree[w] == 1 and w not in terminals:
                stack.append(int(w))
    return keep & ~surface.is_boundary_edge


def integer_grid_map(surface: Surface, fld: CrossField, singularities: list[Singularity],
                     grid_cm: float, variations: list[tuple[Surface, CrossField]] = ()) -> GridMap:
    """The seamless integer-grid map: see the module docstring. ``grid_cm`` is the quad size.

    ``variations``: other shapes of a parametric template (same triangles, vertex by vertex in correspondence),
    each with its field (same singular vertices). They are mapped jointly (seed 4.1.5, equation E): one (u, v)
    per vertex for all of them — the correspondence as equality constraints, solved by sharing the unknowns — and
    one integer assignment, the energy summed over the variations; so every variation gets the same quad
    combinatorics.
    """

    t0 = time.perf_counter()
    theta, in_tree, mismatch = _comb(surface, fld)
    singular = {s.vertex for s in singularities}
    cut = cut_graph(surface, in_tree, singular)
    stray = np.flatnonzero(~cut & ~in_tree & (mismatch != 0) & ~surface.is_boundary_edge)
    if len(stray):
        raise GridMapError(f"{len(stray)} edges off the cut still turn the field: the field is not consistent")
    corner, to_orig = split_corners(surface, cut)
    n = len(to_orig)
    Vc = surface.V[to_orig]
    Fc = corner
    course = np.cos(theta)[:, None] * fld.e1 + np.sin(theta)[:, None] * fld.e2
    wale = np.cross(fld.normal, course)
    L, bu, bv = _fit_terms(Vc, Fc, course, wale, grid_cm)
    for other, ofld in variations:
        if other.F.shape != surface.F.shape or not np.array_equal(other.F, surface.F):
            raise GridMapError("template variations must have the same triangles, vertex for vertex")
        otheta, _, omismatch = _comb(other, ofld, in_tree)
        if (omismatch[cut] != mismatch[cut]).any():
            raise GridMapError("a variation's field turns differently across the seams: its singularities or "
                               "directions do not correspond to the first shape's")
        ocourse = np.cos(otheta)[:, None] * ofld.e1 + np.sin(otheta)[:, None] * ofld.e2
        dl, du, dv = _fit_terms(other.V[to_orig], Fc, ocourse, np.cross(ofld.normal, ocourse), grid_cm)
        L, bu, bv = L + dl, bu + du, bv + dv
    # unknowns: u (n), v (n), then t (2 per seam edge)
    seam_edges = np.flatnonzero(cut)
    seams = [Seam(int(e), int(mismatch[e])) for e in seam_edges]
    nt = 2 * len(seams)
    rows: list[dict[int, float]] = []
    rhs: list[float] = []

    def uvar(c: int) -> int:
        return c

    def vvar(c: int) -> int:
        return n + c

    corner_index = {}
    for f in range(len(surface.F)):
        for i in range(3):
            corner_index[(f, int(surface.F[f, i]))] = int(Fc[f, i])
    for k, s in enumerate(seams):
        f, g = (int(x) for x in surface.edge_faces[s.edge])
        R = np.linalg.matrix_power(_ROT, s.rotation % 4)
        for v in surface.edges[s.edge]:
            cf, cg = corner_index[(f, int(v))], corner_index[(g, int(v))]
            for comp in range(2):  # X_g[comp] − Σ R[comp, j] X_f[j] − t[comp] = 0
                row = {(uvar if comp == 0 else vvar)(cg): 1.0}
                for j in range(2):
                    if R[comp, j]:
                        key = (uvar if j == 0 else vvar)(cf)
                        row[key] = row.get(key, 0.0) - R[comp, j]
                row[2 * n + 2 * k + comp] = -1.0
                rows.append(row)
                rhs.append(0.0)
    # boundary edges are iso-lines: the coordinate across them does not change along them
    boundary_runs: list[list[int]] = []  # variables that must share one integer value
    for e in np.flatnonzero(surface.is_boundary_edge):
        f = int(surface.edge_faces[e].max())
        a, b = (int(x) for x in surface.edges[e])
        d = surface.V[b] - surface.V[a]
        along_u = abs(d @ course[f]) >= abs(d @ wale[f])
        var = vvar if along_u else uvar
        ca, cb = corner_index[(f, a)], corner_index[(f, b)]
        rows.append({var(ca): 1.0, var(cb): -1.0})
        rhs.append(0.0)
        boundary_runs.append([var(ca), var(cb)])
    # fix the translation freedom at one vertex
    rows.append({uvar(0): 1.0})
    rhs.append(0.0)
    rows.append({vvar(0): 1.0})
    rhs.append(0.0)
    nx = 2 * n + nt
    C = _sparse_rows(rows, nx)
    H = bmat([[2 * L, None, None], [None, 2 * L, None], [None, None, 1e-9 * identity(max(nt, 0))]]).tocsc() \
        if nt else bmat([[2 * L, None], [None, 2 * L]]).tocsc()
    g = np.concatenate([2 * bu, 2 * bv, np.zeros(nt)])
    # rounded in this order: singular vertices first (a seam's translation follows from them), then each
    # boundary's constant, then the seam translations
    groups = [sorted({v for c in range(n) if to_orig[c] in singular for v in (uvar(c), vvar(c))}),
              sorted({run[0] for run in boundary_runs}),
              [2 * n + j for j in range(nt)]]
    integers = [i for grp in groups for i in grp]
    solves = 0

    def solve(fixed: dict[int, float]) -> tuple[np.ndarray, float]:
        nonlocal solves
        solves += 1
        extra = _sparse_rows([{i: 1.0} for i in fixed], nx)
        A = C if not fixed else _stack(C, extra)
        d = np.array(rhs + list(fixed.values()))
        K = bmat([[H, A.T], [A, -1e-10 * identity(A.shape[0])]]).tocsc()
        sol = splu(K).solve(np.concatenate([g, d]))
        x = sol[:nx]
        return x, float(np.abs(A @ x - d).max()) if len(d) else 0.0

    x, res = solve({})
    fixed = {i: float(np.round(x[i])) for i in integers}
    y, res = solve(fixed)
    rounding = "direct"
    if res > 1e-6:
        rounding = "greedy"
        fixed = {}
        y = x
        for grp in groups:
            # the whole group at once first (one solve); one at a time only when that is not feasible
            trial = {**fixed, **{i: float(np.round(y[i])) for i in grp}}
            z, r = solve(trial)
            if r <= 1e-6:
                fixed, y = trial, z
                continue
            remaining = [i for i in grp if abs(y[i] - np.round(y[i])) > 1e-9 or i not in fixed]
            while remaining:
                remaining.sort(key=lambda i: abs(y[i] - np.round(y[i])))
                i = remaining.pop(0)
                if abs(y[i] - np.round(y[i])) < 1e-9:  # already integral, implied by what is fixed
                    continue
                trial = {**fixed, i: float(np.round(y[i]))}
                z, r = solve(trial)
                if r <= 1e-6:
                    fixed, y = trial, z
                # otherwise the value follows from the others: left as the system implies it
        res = float(np.abs(C @ y - np.array(rhs)).max())
    uv = np.stack([y[:n], y[n:2 * n]], axis=1)
    for k, s in enumerate(seams):
        s.translation = (float(y[2 * n + 2 * k]), float(y[2 * n + 2 * k + 1]))
    ints = np.array([y[i] for i in integers]) if integers else np.zeros(0)
    int_err = float(np.abs(ints - np.round(ints)).max()) if len(ints) else 0.0
    p0, p1, p2 = uv[Fc[:, 0]], uv[Fc[:, 1]], uv[Fc[:, 2]]
    signed = (p1[:, 0] - p0[:, 0]) * (p2[:, 1] - p0[:, 1]) - (p1[:, 1] - p0[:, 1]) * (p2[:, 0] - p0[:, 0])
    flipped_faces = np.flatnonzero(signed <= 0)
    return GridMap(uv, Fc, to_orig, seams, grid_cm, len(flipped_faces), int_err, res, rounding, solves,
                   time.perf_counter() - t0, flipped_faces=flipped_faces)


def _sparse_rows(rows: list[dict[int, float]], ncols: int) -> csc_matrix:
    r, c, v = [], [], []
    for i, row in enumerate(rows):
        for j, val in row.items():
            r.append(i)
            c.append(j)
            v.append(val)
    return coo_matrix((v, (r, c)), shape=(len(rows), ncols)).tocsc()


def _stack(a: csc_matrix, b: csc_matrix) -> csc_matrix:
    return bmat([[a], [b]]).tocsc()
