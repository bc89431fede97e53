"""Solving an assembly: step 1 reaches the target with every loop closed, step 2 relaxes it under gravity.

Step 1: least squares on [target residual, w·loop residuals] with the exact Jacobian of the kinematic chain,
Levenberg–Marquardt on sine-mapped bounded parameters, from several starts (the defaults hung under gravity
first, then the defaults, then a scrambled Sobol sample of the parameter box); every start is projected onto
the loop manifold (loop residuals alone), so a reported success always has its loops closed to tolerance.
Step 2 minimises the potential energy (mass × height of each centre of mass) with independent loop rows as
equality constraints (SLSQP) and the parameter boxes as bounds, then closes the loops exactly; static
friction holds connectors on gentle slopes; an OPEN parameter that ends on its bound down a steeper slope
means that part falls off.
Millimetres, degrees; masses are the library's volume units.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.linalg import qr
from scipy.optimize import least_squares, minimize
from scipy.stats import qmc

from .kinematics import Kinematics
from .primitives import Dof, Primitive
from .transforms import DEG, matrix_to_euler_xyz

__all__ = ["LOOP_TOLERANCE_MM", "SolveResult", "solve"]

LOOP_TOLERANCE_MM = 1e-6
LOOP_WEIGHT = 100.0
#: a start that meets the target this closely ends step 1 (far below what a hand-made fixture can tell apart)
TARGET_EXACT_MM, TARGET_EXACT_DEG = 0.01, 0.01
#: a start this close ends the search for starts (a hand-placed target frame is not more exact than this)
TARGET_GOOD_MM, TARGET_GOOD_DEG = 0.5, 0.5
#: rounds of "hang the best under gravity, fit again" after the starts, while that improves it
HANG_AND_REFIT = 1
#: evaluations: a start screened, a start run in full, the best one polished
SCREEN_NFEV, FULL_NFEV, POLISH_NFEV = 40, 400, 800


@dataclass
class SolveResult:
    success: bool
    message: str
    x: np.ndarray
    max_residual_mm: float
    target_error_mm: float
    target_error_deg: float
    fell_off: list[str]
    parts: dict[str, dict[str, Any]]
    seconds: float
    starts_tried: int
    relaxed: bool
    history: list[str] = field(default_factory=list)
    #: the target error at the end of step 1 (the designed pose, before gravity moves it) and that state
    designed_error_mm: float = 0.0
    designed_error_deg: float = 0.0
    x_designed: np.ndarray | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"success": self.success, "message": self.message, "max_residual_mm": self.max_residual_mm,
                "target_error_mm": self.target_error_mm, "target_error_deg": self.target_error_deg,
                "designed_error_mm": self.designed_error_mm, "designed_error_deg": self.designed_error_deg,
                "fell_off": self.fell_off, "parts": self.parts, "seconds": round(self.seconds, 4),
                "starts_tried": self.starts_tried, "relaxed": self.relaxed, "parameters": self.x.tolist()}


def _bounds(k: Kinematics) -> tuple[np.ndarray, np.ndarray]:
    lo = np.where(k.unbounded, -np.inf, k.lo)
    hi = np.where(k.unbounded, np.inf, k.hi)
    return lo, hi


def _starts(k: Kinematics, n: int, seed: int) -> list[np.ndarray]:
    out = [np.clip(k.x0, k.lo, k.hi)]
    if n > 1 and len(k.x0):
        sample = qmc.Sobol(d=len(k.x0), scramble=True, seed=seed).random_base2(int(np.ceil(np.log2(n - 1))))[: n - 1]
        out += [k.lo + s * (k.hi - k.lo) for s in sample]
    return out


class _BoxMap:
    """Bounded parameters as x = lo + (hi − lo)·(1 + sin z)/2, so an unconstrained method sees no bounds.

    Levenberg–Marquardt on z reached the clip-light targets to 1e-7 mm where the bounded trust-region method
    stalled at 1–50 mm after 200 evaluations (bounds active on many hook angles at once).
    """

    def __init__(self, k: Kinematics) -> None:
        self.lo, self.span = k.lo, k.hi - k.lo
        self.free = k.unbounded | (self.span <= 0)

    def x(self, z: np.ndarray) -> np.ndarray:
        return np.where(self.free, z, self.lo + self.span * (1 + np.sin(z)) / 2)

    def dx_dz(self, z: np.ndarray) -> np.ndarray:
        return np.where(self.free, 1.0, self.span * np.cos(z) / 2)

    def z(self, x: np.ndarray) -> np.ndarray:
        u = 2 * (x - self.lo) / np.where(self.span > 0, self.span, 1.0) - 1
        # a start exactly on a bound would have a zero derivative there: nudge it inside
        return np.where(self.free, x, np.arcsin(np.clip(u, -1 + 1e-9, 1 - 1e-9)))


def _fit_target(k: Kinematics, x0: np.ndarray, max_nfev: int = 400) -> np.ndarray:
    """Step 1 from one start: Levenberg–Marquardt on [target residual, w·loop residuals], bounds via _BoxMap."""
    box = _BoxMap(k)
    n = len(x0)
    last: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}

    def both(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # LM asks for the Jacobian at the point it just evaluated: one chain pass serves both
        key = z.tobytes()
        if key not in last:
            x = box.x(z)
            (t, jt), (lp, jl) = k.target_residual(x, True), k.loop_residual(x, True)
            r = np.concatenate([t, LOOP_WEIGHT * lp])
            j = np.vstack([jt, LOOP_WEIGHT * jl]) * box.dx_dz(z)
            # MINPACK's LM wants at least as many residuals as unknowns; zero rows change nothing
            pad = max(0, n - len(r))
            last.clear()
            last[key] = (np.concatenate([r, np.zeros(pad)]), np.vstack([j, np.zeros((pad, n))]))
        return last[key]

    r = least_squares(lambda z: both(z)[0], box.z(np.asarray(x0, dtype=float)), jac=lambda z: both(z)[1],
                      method="lm", x_scale="jac", max_nfev=max_nfev)
    return _wrap(k, box.x(r.x))


def _close_loops(k: Kinematics, x: np.ndarray, movable: np.ndarray | None = None) -> np.ndarray:
    """Project x onto the loop-closure manifold (loop residuals alone, from x), moving only ``movable``
    parameters (all by default); bounds via _BoxMap.

    The bounded trust-region method stopped the paper-towel holder's fixed tube loop at 1.4e-6 mm; LM on the
    mapped parameters closes it in three evaluations.
    """
    box = _BoxMap(k)
    free = np.ones(len(x), dtype=bool) if movable is None else movable
    n = int(free.sum())
    if not n:
        return x

    def full(z: np.ndarray) -> np.ndarray:
        out = x.copy()
        out[free] = box.x(_expand(z, free, box.z(x)))[free]
        return out

    def fun(z: np.ndarray) -> np.ndarray:
        r = k.loop_residual(full(z))[0]
        return np.concatenate([r, np.zeros(max(0, n - len(r)))])

    def jac(z: np.ndarray) -> np.ndarray:
        zz = _expand(z, free, box.z(x))
        j = (k.loop_residual(full(z), True)[1] * box.dx_dz(zz))[:, free]
        return np.vstack([j, np.zeros((max(0, n - len(j)), n))])

    r = least_squares(fun, box.z(x)[free], jac=jac, method="lm", xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=150)
    return _wrap(k, full(r.x))


def _expand(z_free: np.ndarray, free: np.ndarray, z_all: np.ndarray) -> np.ndarray:
    out = z_all.copy()
    out[free] = z_free
    return out


def _wrap(k: Kinematics, x: np.ndarray) -> np.ndarray:
    """Periodic angles back into [0°, 360°) (a direction the residuals do not see can drift far), the rest clipped."""
    return np.where(k.unbounded, np.mod(x, 360.0), np.clip(x, k.lo, k.hi))


def _errors(k: Kinematics, x: np.ndarray) -> tuple[float, float, float]:
    loop, _ = k.loop_residual(x)
    max_res = float(np.abs(loop[: len(loop)]).reshape(-1, 12)[:, :3].max()) if len(loop) else 0.0
    rot = float(np.abs(loop).reshape(-1, 12)[:, 3:].max()) / 20.0 if len(loop) else 0.0
    t, _ = k.target_residual(x)
    if not len(t):
        return max(max_res, rot), 0.0, 0.0
    pos_err = float(np.linalg.norm(t[:3]))
    # the rotation part is ROTATION_SCALE·(R1 − R2) (9 numbers) or ROTATION_SCALE·(a1 − a2) for an axis (3):
    # recover the angle from the chord
    chord = np.linalg.norm(t[3:]) / 20.0
    if len(t) == 6:
        ang = float(np.degrees(2 * np.arcsin(min(1.0, chord / 2))))
    else:
        ang = float(np.degrees(2 * np.arcsin(min(1.0, chord / (2 * np.sqrt(2))))))
    return max(max_res, rot), pos_err, ang


def solve(k: Kinematics, *, starts: int = 24, seed: int = 0, relax: bool = True,
          progress: Callable[[float, str], None] | None = None) -> SolveResult:
    """Solve the assembly: see the module docstring. ``progress(fraction, message)`` is called per start."""
    t0 = time.perf_counter()
    lo, hi = _bounds(k)
    has_loops = any(e.loop for e in k.edges)

    best, best_cost, history = None, np.inf, []
    candidates = _starts(k, starts, seed)
    if len(k.x0):
        # hanging the defaults under gravity first is the best start for chains (the clip lights reach their
        # targets to 1e-6 mm from it, and from none of 8 box samples); the paper's chain initialiser does the same
        # (each chain hung on its own, loops open; with loops, also hung with them closed)
        hung = [_relax(k, candidates[0], with_loops=False)[0]]
        closed = _close_loops(k, candidates[0]) if has_loops else None
        if closed is not None and np.abs(k.loop_residual(closed)[0]).max() <= LOOP_TOLERANCE_MM:
            hung.insert(0, _relax(k, closed)[0])
        candidates[:0] = hung
    for i, x0 in enumerate(candidates):
        if not len(x0):
            best = x0
            break
        # the first start (hung under gravity) runs in full; the others are screened with a few evaluations
        # and continued only when they are already doing better than the best so far
        x = _fit_target(k, x0, max_nfev=POLISH_NFEV if i < len(hung) else SCREEN_NFEV)
        if i >= len(hung):
            _, pos, ang = _errors(k, x)
            if pos + ang >= best_cost:
                history.append(f"start {i + 1}: screened out at {pos:.1f} mm / {ang:.1f}°")
                continue
            x = _fit_target(k, x, max_nfev=FULL_NFEV)
        if has_loops:  # close the loops exactly from there
            x = _close_loops(k, x)
        res, pos, ang = _errors(k, x)
        cost = pos + ang + (1e6 if res > LOOP_TOLERANCE_MM else 0.0)
        history.append(f"start {i + 1}: loop {res:.2e} mm, target {pos:.3f} mm / {ang:.3f}°")
        if progress:
            progress(0.8 * (i + 1) / len(candidates), f"start {i + 1} of {len(candidates)}: loops within {res:.1e} mm, "
                     f"target {pos:.2f} mm / {ang:.2f}° off (best {min(cost, best_cost):.2f})")
        if cost < best_cost:
            best, best_cost = x, cost
        if res <= LOOP_TOLERANCE_MM and pos < TARGET_GOOD_MM and ang < TARGET_GOOD_DEG:
            break
    assert best is not None
    for _ in range(HANG_AND_REFIT):
        if not len(best) or best_cost <= TARGET_GOOD_MM + TARGET_GOOD_DEG:
            break
        # hang the best configuration under gravity and fit again from there (step 2 then step 1, as the
        # paper's chain initialiser): a target placed where the object hangs — the bird feeder — is found so
        y = _fit_target(k, _relax(k, best)[0], max_nfev=FULL_NFEV)
        if has_loops:
            y = _close_loops(k, y)
        res, pos, ang = _errors(k, y)
        history.append(f"hung and refitted: loop {res:.2e} mm, target {pos:.3f} mm / {ang:.3f}°")
        if res > LOOP_TOLERANCE_MM or pos + ang >= best_cost - 1e-6:
            break
        best, best_cost = y, pos + ang
    x = best
    if len(x) and best_cost > TARGET_EXACT_MM + TARGET_EXACT_DEG:  # polish the best start (loops stay closed)
        y = _fit_target(k, x, max_nfev=POLISH_NFEV)
        if has_loops:
            y = _close_loops(k, y)
        res, pos, ang = _errors(k, y)
        if res <= LOOP_TOLERANCE_MM and pos + ang < best_cost:
            x = y
            history.append(f"polished: loop {res:.2e} mm, target {pos:.3f} mm / {ang:.3f}°")
    fell_off: list[str] = []
    relaxed = False
    _, designed_mm, designed_deg = _errors(k, x)
    x_designed = x
    if relax and len(x):
        if progress:
            progress(0.85, "relaxing under gravity")
        x, fell_off = _relax(k, x)
        relaxed = True
    res, pos, ang = _errors(k, x)
    ok = res <= LOOP_TOLERANCE_MM and not fell_off
    pose, _ = k.poses(x)
    parts = {pid: {"position_mm": p[:3, 3].round(6).tolist(),
                   "rotation_deg": [round(v, 6) for v in matrix_to_euler_xyz(p)], "matrix": p.round(9).tolist()}
             for pid, p in pose.items()}
    if fell_off:
        message = f"{', '.join(fell_off)} would fall off under gravity"
    elif res > LOOP_TOLERANCE_MM:
        message = f"the loops do not close (largest residual {res:.3g} mm)"
    else:
        message = "solved: loops closed" if has_loops else "solved"
    return SolveResult(ok, message, x, res, pos, ang, fell_off, parts, time.perf_counter() - t0,
                       len(history), relaxed, history, designed_mm, designed_deg, x_designed)


#: SLSQP iterations of one relaxation
RELAX_MAXITER = 500
#: static friction coefficient: a connector at the end of its range slides off only on a steeper slope than this
#: (wood, steel, cardboard on each other: 0.2–0.6; the low end, so a design that needs grip is still flagged).
#: The published solver has no friction: a paper roll on a rod 0.1° off level "falls off" there.
FRICTION = 0.2


def _relax(k: Kinematics, x: np.ndarray, with_loops: bool = True) -> tuple[np.ndarray, list[str]]:
    """Minimise gravitational energy with loops held closed; report OPEN parameters pushed off their ends.

    Energy: Σ mass × height of each part's centre of mass, over the total mass (a mean height, mm). SLSQP on
    the parameter boxes with the loops as equality constraints — only an independent subset of the loop rows
    (see _independent_loop_rows: with all twelve rows per loop SLSQP stopped at once as singular and left loop
    assemblies where step 1 put them) — then the loops are closed exactly by moving the free parameters
    only. Static friction: a connector that slid to the end of its range down a slope gentler than
    FRICTION would not have started sliding, so it is held where step 1 put it and the relaxation runs again.
    A part falls off when an OPEN parameter rests on its bound and the slope there is steeper (seed 4.2.4).
    """
    movable = [n for n, node in k.nodes.items() if not node.fixed and node.mass > 0]
    if not movable:
        return x, []
    frozen = np.zeros(len(x), dtype=bool)
    for e in k.edges:
        if e.fixed_joint:
            frozen[e.sl_first] = frozen[e.sl_second] = True
        # a clip holds by friction: its position and its partner's stay where step 1 put them
        if any(k.nodes[end[0]].prims[end[1]].type == "Clip" for end in (e.first, e.second)):
            frozen[e.sl_first] = frozen[e.sl_second] = True
    for _ in range(4):
        z, slopes = _relax_once(k, x, frozen, movable, with_loops)
        # only what slid there: a connector that started on its stop simply rests on it
        held = [i for i, (slope, _) in slopes.items() if slope <= FRICTION and abs(x[i] - z[i]) > 1e-9
                and not frozen[i]]
        if not held:
            break
        frozen[held] = True
    fell = [name for i, (slope, name) in slopes.items() if slope > FRICTION and k.dofs[i].kind == "open"]
    return z, fell


def _relax_once(k: Kinematics, x: np.ndarray, frozen: np.ndarray, movable: list[str],
                with_loops: bool = True) -> tuple[np.ndarray, dict[int, tuple[float, str]]]:
    """One relaxation with ``frozen`` parameters held; the slope (height lost per mm of travel, outward) of
    every free bounded sliding parameter that ended on a bound, by parameter index, with its name."""
    free = ~frozen
    if not free.any():
        return x, {}
    scale = max(sum(k.nodes[n].mass for n in movable), 1.0)
    has_loops = with_loops and any(e.loop for e in k.edges)

    def full(y: np.ndarray) -> np.ndarray:
        z = x.copy()
        z[free] = y
        return z

    def energy(y: np.ndarray) -> tuple[float, np.ndarray]:
        z = full(y)
        pose, jac = k.poses(z, True)
        e, g = 0.0, np.zeros(len(z))
        for n in movable:
            node = k.nodes[n]
            p, d = pose[n], jac[n]
            e += node.mass * (p[2, :3] @ node.com + p[2, 3])
            g += node.mass * (d[:, 2, :3] @ node.com + d[:, 2, 3])
        return e / scale, g[free] / scale

    lo, hi = _bounds(k)
    bounds = [(None if not np.isfinite(a) else a, None if not np.isfinite(b) else b)
              for a, b in zip(lo[free], hi[free], strict=True)]
    rows = _independent_loop_rows(k, x, free) if has_loops else np.zeros(0, dtype=int)
    cons = []
    if len(rows):
        cons = [{"type": "eq", "fun": lambda y: k.loop_residual(full(y))[0][rows],
                 "jac": lambda y: k.loop_residual(full(y), True)[1][rows][:, free]}]
    r = minimize(energy, x[free], jac=True, method="SLSQP", bounds=bounds, constraints=cons,
                 options={"maxiter": RELAX_MAXITER, "ftol": 1e-10})
    y = np.clip(r.x, lo[free], hi[free])
    z = full(y)
    if has_loops:
        # the rows left out follow to first order; close every row exactly, from nearer the start if need be
        start_closed = np.abs(k.loop_residual(x)[0]).max() <= LOOP_TOLERANCE_MM
        for f in (1.0, 0.75, 0.5, 0.25, 0.0) if start_closed else (1.0,):
            z = _close_loops(k, full(x[free] + f * (y - x[free])), free)
            if np.abs(k.loop_residual(z)[0]).max() <= LOOP_TOLERANCE_MM:
                break
    y = z[free]
    _, grad = energy(y)
    if len(rows):
        # the force on each parameter after the loops take their share: ∇E − Jᵀλ with λ fitted on the
        # parameters that are off their bounds (KKT); what is left on a bound is what pushes against it
        jl = k.loop_residual(z, True)[1][rows][:, free]
        inside = (y > lo[free] + 1e-6) & (y < hi[free] - 1e-6)
        lam = np.linalg.lstsq(jl[:, inside].T, grad[inside], rcond=None)[0] if inside.any() else np.zeros(len(rows))
        grad = grad - jl.T @ lam
    _, jac = k.poses(z, True)
    slopes: dict[int, tuple[float, str]] = {}
    for j, i in enumerate(np.flatnonzero(free)):
        d = k.dofs[i]
        if d.kind == "unbounded" or d.name == "phi":  # a tilt rests on its stop, it does not slide
            continue
        at_lo = z[i] <= d.lo + 1e-6 * max(1.0, d.hi - d.lo)
        at_hi = z[i] >= d.hi - 1e-6 * max(1.0, d.hi - d.lo)
        outward = grad[j] if at_lo else -grad[j] if at_hi else 0.0
        if outward <= 0:
            continue
        side = k.dof_owner(i)
        carried = sum(k.nodes[n].mass for n in movable if np.abs(jac[n][i]).max() > 1e-12) / scale
        if carried > 0:
            slopes[int(i)] = (outward / (carried * _travel_mm(k.nodes[side[0]].prims[side[1]], d)),
                              f"{side[0]}.{side[1]} ({d.name})")
    return z, slopes


def _independent_loop_rows(k: Kinematics, x: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Indices of loop-residual rows that are independent at x over the free parameters (QR with column
    pivoting of Jᵀ). The 12 rows per loop repeat themselves (9 rotation entries hold 3 angles; a fixed joint
    leaves fewer freedoms than equations): SLSQP refuses such a set as singular, a subset it accepts."""
    j = k.loop_residual(x, True)[1][:, free]
    if not j.size:
        return np.zeros(0, dtype=int)
    _, r, piv = qr(j.T, pivoting=True, mode="economic")
    d = np.abs(np.diag(r))
    rank = int((d > 1e-8 * d[0]).sum()) if len(d) and d[0] > 0 else 0
    return np.sort(piv[:rank])


def _travel_mm(prim: Primitive, dof: Dof) -> float:
    """How far (mm) a connector moves along its primitive per unit of the parameter."""
    s = prim.shape
    if dof.name == "t":
        return float(s.get("length", s.get("height", 1.0)))
    if dof.name in ("t1", "t2"):
        return float(s["width"] if dof.name == "t1" else s["length"])
    radius = s.get("arc_radius", s.get("radius", 1.0)) - s.get("thickness", 0.0)
    return max(float(radius), 1.0) * DEG


def loop_feasibility(k: Kinematics, tries: int = 4, seed: int = 0) -> list[str]:
    """The cycle-closure pre-check: can every loop close (target ignored)? Messages naming the loops that
    stayed open from ``tries`` starts (defaults, then Sobol samples); empty when all loops closed."""
    loops = [e for e in k.edges if e.loop]
    if not loops or not len(k.x0):
        return []
    best, best_res = None, np.inf
    for x0 in _starts(k, tries, seed):
        x = _close_loops(k, x0)
        r = np.abs(k.loop_residual(x)[0]).reshape(-1, 12)
        worst = float(r.max())
        if worst < best_res:
            best, best_res = r, worst
        if worst <= LOOP_TOLERANCE_MM:
            return []
    assert best is not None
    out = []
    for e, row in zip(loops, best, strict=True):
        gap = float(np.linalg.norm(row[:3]))
        turn = float(np.abs(row[3:]).max()) / 20.0
        if max(gap, turn) > LOOP_TOLERANCE_MM:
            out.append(f"line {e.line}: connect({e.first[0]}.{e.first[1]}, {e.second[0]}.{e.second[1]}) closes a loop "
                       f"that stayed open from {tries} starts: {gap:.1f} mm apart"
                       + (f", frames {np.degrees(2 * np.arcsin(min(1.0, turn / 2))):.0f}° apart" if turn > 1e-3 else "")
                       + "; try alignment=\"flip\", other primitives, or parts that reach further")
    return out
