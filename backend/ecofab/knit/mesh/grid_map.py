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

from ..tolerances import AREA_FLOOR, CONSTRAINT_RESIDUAL, INTEGRAL, KKT_REGULARISER_MAP, TRANSLATION_WEIGHT
from .cross_field import CrossField, _transport
from .loop_periods import LoopPeriod, loop_period, rule_loops
from .rules import Singularity
from .surface import Surface, split_corners

__all__ = ["GridMap", "GridMapError", "cut_graph", "integer_grid_map"]

QUARTER = np.pi / 2
STIFFENING_ROUNDS = 20  # re-solves against fold-overs, at most
STIFFENING_STEP = 1.0  # weight growth per unit of distortion ‖J − I‖ per round
STIFFENING_RINGS = 3  # how far round a fold-over the triangles are stiffened
CONE_WEIGHT = 100.0  # a negative singularity's fan faces, each as heavy as this many average faces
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
    """An integer-grid map: ``uv`` (n_cut, 2) grid units per cut vertex, ``cut_faces`` (m, 3) into it,
    ``to_original`` (n_cut,) each cut vertex's mesh vertex, the seams and how the map was made."""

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


@dataclass
class _FitShape:
    """One shape's Poisson terms on the cut mesh: gradient operator (3m × n, libigl), triangle areas (cm²) and
    the combed targets course/h, wale/h (m, 3) in grid units per cm."""

    G: csc_matrix
    area: np.ndarray
    course: np.ndarray
    wale: np.ndarray

    @classmethod
    def of(cls, Vc: np.ndarray, Fc: np.ndarray, course: np.ndarray, wale: np.ndarray, grid_cm: float) -> _FitShape:
        import igl

        G = igl.grad(np.ascontiguousarray(Vc, dtype=np.float64), np.ascontiguousarray(Fc, dtype=np.int64))
        area = 0.5 * np.linalg.norm(np.cross(Vc[Fc[:, 1]] - Vc[Fc[:, 0]], Vc[Fc[:, 2]] - Vc[Fc[:, 0]]), axis=1)
        return cls(G.tocsc(), area, course / grid_cm, wale / grid_cm)

    def terms(self, weight: np.ndarray) -> tuple[csc_matrix, np.ndarray, np.ndarray]:
        """Normal equations of Σ_f w_f area_f (|∇u − course/h|² + |∇v − wale/h|²)."""
        M = diags(np.tile(self.area * weight, 3))
        GM = self.G.T @ M
        return (GM @ self.G).tocsc(), GM @ self.course.T.ravel(), GM @ self.wale.T.ravel()

    def distortion(self, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Per face ‖J − I‖ (J the map's Jacobian in the combed frame, 1 = one grid unit per h): 0 where the map
        follows the field exactly; large where it is squeezed, stretched or turned over."""
        m = len(self.area)
        gu, gv = (self.G @ u).reshape(3, m).T, (self.G @ v).reshape(3, m).T
        cn = self.course / np.linalg.norm(self.course, axis=1, keepdims=True)
        wn = self.wale / np.linalg.norm(self.wale, axis=1, keepdims=True)
        s = np.linalg.norm(self.course, axis=1)  # 1/h
        J = np.stack([(gu * cn).sum(1), (gu * wn).sum(1), (gv * cn).sum(1), (gv * wn).sum(1)], axis=1) / s[:, None]
        return np.linalg.norm(J - np.array([1.0, 0.0, 0.0, 1.0]), axis=1)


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
        for g, e, sign in adj[f]:  # type: ignore[assignment]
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
    ending at a vertex that is not a singularity carries no mismatch).

    ``in_tree``: ``(E,)`` bool over ``surface.edges``; ``terminals``: vertex ids (singularities) a branch may end
    at. Returns an ``(E,)`` bool mask of the cut edges."""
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
        e = next(x for x in incident[v] if keep[x])  # type: ignore[misc]
        keep[e] = False
        for w in E[e]:
            degree[w] -= 1
            if degree[w] == 1 and w not in terminals:
                stack.append(int(w))
    return keep & ~surface.is_boundary_edge


def integer_grid_map(surface: Surface, fld: CrossField, singularities: list[Singularity],
                     grid_cm: float, variations: list[tuple[Surface, CrossField]] = (),  # type: ignore[assignment]
                     feature_edges: np.ndarray | list[int] = (), close_rows: bool = True,  # type: ignore[assignment]
                     close_loops: list[list[int]] = (), turn_free: bool = True) -> GridMap:  # type: ignore[assignment]
    """The seamless integer-grid map of a surface from its cross field (see the module docstring).

    Parameters
    ----------
    surface : Surface
        The mesh, ``V`` (n, 3) cm and ``F`` (m, 3), cut at its seams already.
    fld : CrossField
        The cross field on ``surface`` with exactly ``singularities``.
    singularities : list of Singularity
        The composition's singular vertices and their indices.
    grid_cm : float
        The quad size, cm (one grid unit).
    variations : list of (Surface, CrossField), optional
        Other shapes of a parametric template (same triangles, vertex by vertex in correspondence), each with its
        field (same singular vertices). They are mapped jointly (seed 4.1.5, equation E): one (u, v) per vertex
        for all of them and one integer assignment, the energy summed over the variations; so every variation
        gets the same quad combinatorics.
    feature_edges : (k,) int, optional
        Edges (into ``surface.edges``) of feature lines the quads must follow: each becomes an integer iso-line
        (a row or a column boundary runs exactly along it), like the boundary.
    close_rows : bool, optional
        Hold the period of the map round each rule across the rows at 0, so rows round it close (see
        :mod:`loop_periods`); on a closed surface the field's free turn is chosen for it too.
    close_loops : list of list of int, optional
        More loops of faces (each next to the next) whose periods are held closed the same way — a helix found
        in a first layout, traced on the triangles.
    turn_free : bool, optional
        False when strokes set the field's turn (it is then not chosen for closing rows).

    Returns
    -------
    GridMap
        ``uv`` (n_cut, 2) grid units, ``cut_faces`` (m, 3) into it, ``to_original`` (n_cut,), the seams with
        their transitions, fold-overs, the integer error and how the integers were rounded.

    Raises
    ------
    GridMapError
        When the field is inconsistent off the cut, or a variation does not correspond to the first shape.
    """
    t0 = time.perf_counter()
    singular = {s.vertex for s in singularities}
    cut = _cut_and_comb(surface, fld, singular)
    shapes = _fit_shapes(surface, fld, cut, grid_cm, variations)
    weight = _cone_weights(surface, shapes[0].area, [s.vertex for s in singularities if s.index < 0])
    system = _map_constraints(surface, cut, singular, feature_edges)
    solver = _MapSolver(system, *_summed_terms(shapes, weight))
    x, _ = solver.solve({})
    x, shapes, turn, closed_loops = _close_rows(surface, singularities, grid_cm, system, solver, shapes, weight, x,
                                                close_loops if close_rows else None, turn_free)
    integers = [i for grp in system.groups for i in grp]
    fixed, y, res, rounding = _round_integers(solver, system, x, integers)
    y, flipped_faces, stiffened = _stiffen_fold_overs(surface, cut.Fc, solver, shapes, weight, singular, fixed, y)
    notes = [f"stiffened {stiffened} times against fold-overs"] if stiffened else []
    if turn:
        notes.append(f"the field turned {np.degrees(turn):.1f}° so that the rows round the rules close")
    if closed_loops:
        notes.append(f"rows held closed round {closed_loops} loops (rules and spirals found before)")
    n = system.n
    uv = np.stack([y[:n], y[n:2 * n]], axis=1)
    for k, s in enumerate(system.seams):
        s.translation = (float(y[2 * n + 2 * k]), float(y[2 * n + 2 * k + 1]))
    ints = np.array([y[i] for i in integers]) if integers else np.zeros(0)
    int_err = float(np.abs(ints - np.round(ints)).max()) if len(ints) else 0.0
    return GridMap(uv, cut.Fc, cut.to_orig, system.seams, grid_cm, len(flipped_faces), int_err, res, rounding,
                   solver.solves, time.perf_counter() - t0, notes=notes, flipped_faces=flipped_faces)


@dataclass
class _Cut:
    """Phase 1: the field combed over a dual tree and the mesh cut to a disk along the rest. ``theta`` (m,) the
    combed angles, ``in_tree`` and ``cut`` (E,) bool, ``mismatch`` (E,) quarter turns, ``Fc`` (m, 3) the cut
    triangles over ``to_orig`` (n_cut,) original vertices, ``course``/``wale`` (m, 3) unit combed directions."""

    theta: np.ndarray
    in_tree: np.ndarray
    mismatch: np.ndarray
    cut: np.ndarray
    Fc: np.ndarray
    to_orig: np.ndarray
    course: np.ndarray
    wale: np.ndarray


def _cut_and_comb(surface: Surface, fld: CrossField, singular: set[int]) -> _Cut:
    theta, in_tree, mismatch = _comb(surface, fld)
    cut = cut_graph(surface, in_tree, singular)
    stray = np.flatnonzero(~cut & ~in_tree & (mismatch != 0) & ~surface.is_boundary_edge)
    if len(stray):
        raise GridMapError(f"{len(stray)} edges off the cut still turn the field: the field is not consistent")
    corner, to_orig = split_corners(surface, cut)
    course = np.cos(theta)[:, None] * fld.e1 + np.sin(theta)[:, None] * fld.e2
    return _Cut(theta, in_tree, mismatch, cut, corner, to_orig, course, np.cross(fld.normal, course))


def _fit_shapes(surface: Surface, fld: CrossField, cut: _Cut, grid_cm: float,
                variations: list[tuple[Surface, CrossField]]) -> list[_FitShape]:
    """Phase 2: the Poisson terms of the first shape and of each variation (combed along the first's tree, which
    must turn the same way across the seams)."""
    shapes = [_FitShape.of(surface.V[cut.to_orig], cut.Fc, cut.course, cut.wale, grid_cm)]
    for other, ofld in variations:
        if other.F.shape != surface.F.shape or not np.array_equal(other.F, surface.F):
            raise GridMapError("template variations must have the same triangles, vertex for vertex")
        otheta, _, omismatch = _comb(other, ofld, cut.in_tree)
        if (omismatch[cut.cut] != cut.mismatch[cut.cut]).any():
            raise GridMapError("a variation's field turns differently across the seams: its singularities or "
                               "directions do not correspond to the first shape's")
        ocourse = np.cos(otheta)[:, None] * ofld.e1 + np.sin(otheta)[:, None] * ofld.e2
        shapes.append(_FitShape.of(other.V[cut.to_orig], cut.Fc, ocourse, np.cross(ofld.normal, ocourse), grid_cm))
    return shapes


@dataclass
class _Constraints:
    """Phase 3: the map's linear constraints over x = (u (n), v (n), t (2 per seam)): sparse rows and their right
    sides, the integer groups in rounding order (singular vertices first — a seam's translation follows from
    them —, then each boundary's constant, then the seam translations) and whether there is any boundary."""

    n: int
    seams: list[Seam]
    rows: list[dict[int, float]]
    rhs: list[float]
    groups: list[list[int]]
    has_boundary: bool

    @property
    def nt(self) -> int:
        return 2 * len(self.seams)

    @property
    def nx(self) -> int:
        return 2 * self.n + self.nt


def _map_constraints(surface: Surface, cut: _Cut, singular: set[int],
                     feature_edges: np.ndarray | list[int]) -> _Constraints:
    n = len(cut.to_orig)
    seams = [Seam(int(e), int(cut.mismatch[e])) for e in np.flatnonzero(cut.cut)]
    rows: list[dict[int, float]] = []
    rhs: list[float] = []
    corner_index = {(f, int(surface.F[f, i])): int(cut.Fc[f, i]) for f in range(len(surface.F)) for i in range(3)}
    # seam transitions: X_g[comp] − Σ_j R[comp, j] X_f[j] − t[comp] = 0 at both ends of each cut edge
    for k, s in enumerate(seams):
        f, g = (int(x) for x in surface.edge_faces[s.edge])
        R = np.linalg.matrix_power(_ROT, s.rotation % 4)
        for v in surface.edges[s.edge]:
            cf, cg = corner_index[(f, int(v))], corner_index[(g, int(v))]
            for comp in range(2):
                row = {comp * n + cg: 1.0}
                for j in range(2):
                    if R[comp, j]:
                        row[j * n + cf] = row.get(j * n + cf, 0.0) - R[comp, j]
                row[2 * n + 2 * k + comp] = -1.0
                rows.append(row)
                rhs.append(0.0)
    # boundary edges are iso-lines: the coordinate across them does not change along them; so are feature lines
    # (on each side: a feature on a seam is an iso-line in both charts), and their constants become integers
    boundary_runs: list[list[int]] = []  # variables that must share one integer value
    feature = np.zeros(len(surface.edges), dtype=bool)
    feature[np.asarray(feature_edges, dtype=int)] = True
    iso_sides = [(int(e), int(surface.edge_faces[e].max())) for e in np.flatnonzero(surface.is_boundary_edge)]
    iso_sides += [(int(e), int(f)) for e in np.flatnonzero(feature & ~surface.is_boundary_edge)
                  for f in (surface.edge_faces[e] if cut.cut[e] else surface.edge_faces[e][:1])]
    for e, f in iso_sides:
        a, b = (int(x) for x in surface.edges[e])
        d = surface.V[b] - surface.V[a]
        offset = n if abs(d @ cut.course[f]) >= abs(d @ cut.wale[f]) else 0  # along u: v is constant
        ca, cb = offset + corner_index[(f, a)], offset + corner_index[(f, b)]
        rows.append({ca: 1.0, cb: -1.0})
        rhs.append(0.0)
        boundary_runs.append([ca, cb])
    # fix the translation freedom at one vertex
    rows += [{0: 1.0}, {n: 1.0}]
    rhs += [0.0, 0.0]
    singular_corners = [c for c in range(n) if cut.to_orig[c] in singular]
    groups = [sorted({v for c in singular_corners for v in (int(c), n + int(c))}),
              sorted({run[0] for run in boundary_runs}),
              [2 * n + j for j in range(2 * len(seams))]]
    return _Constraints(n, seams, rows, rhs, groups, bool(boundary_runs))


class _MapSolver:
    """The map's KKT system, min ½ xᵀHx − gᵀx subject to C x = d (and the fixed integers), solved with a small
    negative regulariser (the constraints are dependent round every cut vertex); counts its solves."""

    def __init__(self, system: _Constraints, L: csc_matrix, bu: np.ndarray, bv: np.ndarray) -> None:
        self.system = system
        self.solves = 0
        self.set_energy(L, bu, bv)
        self.rebuild()

    def set_energy(self, L: csc_matrix, bu: np.ndarray, bv: np.ndarray) -> None:
        """The energy Σ_f w_f area_f (|∇u − course/h|² + |∇v − wale/h|²) from its normal equations."""
        self.H, self.g = self.hessian(L), self.gradient(bu, bv)

    def hessian(self, L: csc_matrix) -> csc_matrix:
        nt = self.system.nt
        if not nt:
            return bmat([[2 * L, None], [None, 2 * L]]).tocsc()
        return bmat([[2 * L, None, None], [None, 2 * L, None],
                     [None, None, TRANSLATION_WEIGHT * identity(nt)]]).tocsc()

    def gradient(self, bu: np.ndarray, bv: np.ndarray) -> np.ndarray:
        return np.concatenate([2 * bu, 2 * bv, np.zeros(self.system.nt)])

    def rebuild(self) -> None:
        """Re-read the constraint rows (after rows were added)."""
        self.C = _sparse_rows(self.system.rows, self.system.nx)

    def solve(self, fixed: dict[int, float], g: np.ndarray | None = None) -> tuple[np.ndarray, float]:
        """The minimiser with the variables in ``fixed`` held at their values (and the energy's gradient ``g``
        instead of the set one), and its largest constraint residual (grid units)."""
        self.solves += 1
        nx = self.system.nx
        A = self.C if not fixed else _stack(self.C, _sparse_rows([{i: 1.0} for i in fixed], nx))
        d = np.array(self.system.rhs + list(fixed.values()))
        K = bmat([[self.H, A.T], [A, -KKT_REGULARISER_MAP * identity(A.shape[0])]]).tocsc()
        sol = splu(K).solve(np.concatenate([self.g if g is None else g, d]))
        x = sol[:nx]
        return x, float(np.abs(A @ x - d).max()) if len(d) else 0.0


def _close_rows(surface: Surface, singularities: list[Singularity], grid_cm: float, system: _Constraints,
                solver: _MapSolver, shapes: list[_FitShape], weight: np.ndarray, x: np.ndarray,
                close_loops: list[list[int]] | None,
                turn_free: bool) -> tuple[np.ndarray, list[_FitShape], float, int]:
    """Phase 4: the loops round the rules (and ``close_loops``) made to close — on a closed surface by turning the
    field (its one free turn), then by holding each loop's period across its strips at 0. ``close_loops`` None:
    not asked. Returns the continuous solution, the (turned) shapes, the turn (radians) and the loops held."""
    n, nt, nx = system.n, system.nt, system.nx
    if close_loops is None or not nt:
        return x, shapes, 0.0, 0
    seam_list = [(sm.edge, sm.rotation) for sm in system.seams]
    loops = rule_loops(surface, singularities, seam_list, grid_cm)
    loops += [lp for lp in (loop_period(surface, fl, seam_list) for fl in close_loops) if lp is not None]
    loops = [lp for lp in loops if np.abs(lp.coefficients).sum() > 0]
    if not loops:
        return x, shapes, 0.0, 0
    t_of = np.arange(2 * n, nx)
    turn = 0.0
    if not system.has_boundary and turn_free:
        turn, xb = _free_turn(surface, solver, shapes, weight, loops, x, t_of)
        c, s_ = np.cos(turn), np.sin(turn)
        shapes = [_FitShape(sh.G, sh.area, c * sh.course + s_ * sh.wale, c * sh.wale - s_ * sh.course)
                  for sh in shapes]
        solver.set_energy(*_summed_terms(shapes, weight))
        x = c * x + s_ * xb
    # each loop's period across the strips that run along it is held at 0: those strips close
    closed = 0
    for lp in loops:
        T = lp.period(x[t_of])
        if np.abs(T).max() < 0.5:
            continue  # a loop with no period (it crosses no seam that moves it)
        minor = _across_loop(surface, lp, shapes[0].course, shapes[0].wale, T)
        system.rows.append({2 * n + j: float(cf) for j, cf in enumerate(lp.coefficients[minor]) if cf})
        system.rhs.append(0.0)
        closed += 1
    solver.rebuild()
    x, _ = solver.solve({})
    return x, shapes, turn, closed


def _free_turn(surface: Surface, solver: _MapSolver, shapes: list[_FitShape], weight: np.ndarray,
               loops: list[LoopPeriod], x: np.ndarray, t_of: np.ndarray) -> tuple[float, np.ndarray]:
    """A closed surface: the field's one free turn decides whether the rows round each rule close or spiral. The
    continuous map is linear in it, x(φ) = cos φ x(course, wale) + sin φ x(wale, −course): one more solve gives
    every φ; the one (radians, in [−π/4, π/4]) that lines the loops' periods up with a grid axis, and the solve
    of the quarter-turned field."""
    turned = [_FitShape(sh.G, sh.area, sh.wale, -sh.course) for sh in shapes]
    _, tbu, tbv = _summed_terms(turned, weight)
    xb, _ = solver.solve({}, solver.gradient(tbu, tbv))
    Ta = np.array([lp.period(x[t_of]) for lp in loops])
    Tb = np.array([lp.period(xb[t_of]) for lp in loops])
    phis = np.linspace(-np.pi / 4, np.pi / 4, 721)
    T = np.cos(phis)[:, None, None] * Ta + np.sin(phis)[:, None, None] * Tb
    across = np.array([[_across_loop(surface, lp, np.cos(p) * shapes[0].course + np.sin(p) * shapes[0].wale,
                                     np.cos(p) * shapes[0].wale - np.sin(p) * shapes[0].course,
                                     np.cos(p) * Ta[i] + np.sin(p) * Tb[i])
                        for i, lp in enumerate(loops)] for p in phis[::20]]).repeat(20, axis=0)[:len(phis)]
    miss = np.take_along_axis(T, across[:, :, None], axis=2)[:, :, 0]
    return float(phis[int((miss ** 2).sum(axis=1).argmin())]), xb


def _round_integers(solver: _MapSolver, system: _Constraints, x: np.ndarray,
                    integers: list[int]) -> tuple[dict[int, float], np.ndarray, float, str]:
    """Phase 5: the integer variables rounded — all at once (``direct``) when that is feasible, else group by
    group and within a group one at a time, nearest first, keeping the system feasible (``greedy``). Returns the
    fixed values, the solution, its residual (grid units) and how it was rounded."""
    fixed = {i: float(np.round(x[i])) for i in integers}
    y, res = solver.solve(fixed)
    if res <= CONSTRAINT_RESIDUAL:
        return fixed, y, res, "direct"
    fixed, y = {}, x
    for grp in system.groups:
        # the whole group at once first (one solve); one at a time only when that is not feasible
        trial = {**fixed, **{i: float(np.round(y[i])) for i in grp}}
        z, r = solver.solve(trial)
        if r <= CONSTRAINT_RESIDUAL:
            fixed, y = trial, z
            continue
        remaining = [i for i in grp if abs(y[i] - np.round(y[i])) > INTEGRAL or i not in fixed]
        while remaining:
            remaining.sort(key=lambda i: abs(y[i] - np.round(y[i])))
            i = remaining.pop(0)
            if abs(y[i] - np.round(y[i])) < INTEGRAL:  # already integral, implied by what is fixed
                continue
            trial = {**fixed, i: float(np.round(y[i]))}
            z, r = solver.solve(trial)
            if r <= CONSTRAINT_RESIDUAL:
                fixed, y = trial, z
            # otherwise the value follows from the others: left as the system implies it
    return fixed, y, float(np.abs(solver.C @ y - np.array(system.rhs)).max()), "greedy"


def _stiffen_fold_overs(surface: Surface, Fc: np.ndarray, solver: _MapSolver, shapes: list[_FitShape],
                        weight: np.ndarray, singular: set[int], fixed: dict[int, float],
                        y: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """Phase 6: fold-overs — the triangles distorted most stiffened and the map solved again with the integers
    kept (MIQ's local stiffening, Bommes et al. 2009 §5): the error spreads to the better-shaped neighbours.
    ``weight`` (m,) grows in place. Returns the best map seen, its flipped triangles and the rounds made."""
    n = solver.system.n
    flipped_faces = _flipped(y[:n], y[n:2 * n], Fc)
    near_cone = _rings_around(surface, np.flatnonzero(np.isin(surface.F, list(singular)).any(axis=1)), 1)
    stiffened = stale = 0
    best = (y, flipped_faces)
    while len(flipped_faces) and stiffened < STIFFENING_ROUNDS:
        stiffened += 1
        dist = np.max([sh.distortion(y[:n], y[n:2 * n]) for sh in shapes], axis=0)
        # only round the fold-overs: stiffening far away (and the cones' fans, distorted by nature) lets the
        # fit unwind a cone of 4π instead
        region = _rings_around(surface, flipped_faces, STIFFENING_RINGS) & ~near_cone
        grow = np.where(region, 1.0 + STIFFENING_STEP * np.minimum(dist, 10.0), 1.0)
        grow[near_cone] = grow.max()  # a cone's fan stays as stiff as the stiffest face round it
        grow[flipped_faces] *= 2.0
        weight *= grow
        solver.set_energy(*_summed_terms(shapes, weight))
        z, r = solver.solve(fixed)
        if r > CONSTRAINT_RESIDUAL:
            break
        # a round may make things worse before they get better: go on from it, but keep the best map seen
        y, flipped_faces = z, _flipped(z[:n], z[n:2 * n], Fc)
        stale = 0 if len(flipped_faces) < len(best[1]) else stale + 1
        if len(flipped_faces) <= len(best[1]):
            best = (y, flipped_faces)
        if stale >= 6:
            break
    return best[0], best[1], stiffened


def _cone_weights(surface: Surface, area: np.ndarray, cones: list[int], strength: float = CONE_WEIGHT) -> np.ndarray:
    """Per-face weights of the fit: 1, except on the fans of negative singularities, where each face counts as
    ``strength`` average faces. There the map has to wind twice round its vertex (a cone of 4π); by area alone those
    small faces weigh nothing against the ring outside, and the fit untwists them (winding 0, folded) instead."""
    weight = np.ones(len(surface.F))
    if not cones:
        return weight
    fan = np.isin(surface.F, cones).any(axis=1)
    weight[fan] = strength * area.mean() / np.maximum(area[fan], AREA_FLOOR)
    return weight


def _across_loop(surface: Surface, loop: LoopPeriod, course: np.ndarray, wale: np.ndarray,
                 period: np.ndarray | None = None) -> int:
    """Which coordinate stays constant along the strips that follow ``loop`` at its first face: 1 (v) when the
    loop runs along the course there (rows, iso-v), 0 (u) when along the wale; its period in that coordinate is
    what makes those strips spiral. Where the loop runs near a diagonal (within 20°), the smaller component of
    ``period`` is taken instead."""
    f = loop.faces
    k = max(1, len(f) // 24)
    centre = surface.V[surface.F[[f[-k], f[k]]]].mean(axis=1)
    t = centre[1] - centre[0]
    a, b = abs(t @ course[f[0]]), abs(t @ wale[f[0]])
    if period is not None and max(a, b) < np.cos(np.radians(20)) * np.hypot(a, b):
        return int(np.argmin(np.abs(period)))
    return 1 if a >= b else 0


def _rings_around(surface: Surface, faces: np.ndarray, rings: int) -> np.ndarray:
    """Faces within ``rings`` vertex-neighbourhoods of ``faces`` (bool per face)."""
    inside = np.zeros(len(surface.F), dtype=bool)
    inside[faces] = True
    for _ in range(rings):
        touched = np.zeros(len(surface.V), dtype=bool)
        touched[surface.F[inside].ravel()] = True
        inside = touched[surface.F].any(axis=1)
    return inside


def _summed_terms(shapes: list[_FitShape], weight: np.ndarray) -> tuple[csc_matrix, np.ndarray, np.ndarray]:
    parts = [sh.terms(weight) for sh in shapes]
    return sum(p[0] for p in parts), sum(p[1] for p in parts), sum(p[2] for p in parts)  # type: ignore[return-value]


def _flipped(u: np.ndarray, v: np.ndarray, Fc: np.ndarray) -> np.ndarray:
    """Triangles whose (u, v) image is turned over or degenerate (signed area ≤ 0)."""
    a, b, c = Fc[:, 0], Fc[:, 1], Fc[:, 2]
    signed = (u[b] - u[a]) * (v[c] - v[a]) - (v[b] - v[a]) * (u[c] - u[a])
    return np.flatnonzero(signed <= 0)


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
