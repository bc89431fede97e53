"""Solving an assembly: step 1 reaches the target with every loop closed, step 2 relaxes it under gravity.

Step 1 is bounded nonlinear least squares (SciPy's trust-region reflective method) on [target residual,
w·loop residuals] with the exact Jacobian of the kinematic chain, from several starting points (the defaults
first, then a scrambled Sobol sample of the parameter box); the best start is then projected onto the loop
manifold (loop residuals alone), so a reported success always has its loops closed to tolerance. Step 2
minimises the potential energy (mass × height of each centre of mass) with the loops as equality constraints
(SLSQP) and the parameter boxes as bounds; an OPEN parameter that ends on its bound with the energy
falling outward means that part falls off. Millimetres, degrees; masses are the library's volume units.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import least_squares, minimize
from scipy.stats import qmc

from .kinematics import Kinematics
from .transforms import matrix_to_euler_xyz

__all__ = ["LOOP_TOLERANCE_MM", "SolveResult", "solve"]

LOOP_TOLERANCE_MM = 1e-6
LOOP_WEIGHT = 100.0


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

    def to_dict(self) -> dict[str, Any]:
        return {"success": self.success, "message": self.message, "max_residual_mm": self.max_residual_mm,
                "target_error_mm": self.target_error_mm, "target_error_deg": self.target_error_deg,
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


def solve(k: Kinematics, *, starts: int = 8, seed: int = 0, relax: bool = True,
          progress: Callable[[float, str], None] | None = None) -> SolveResult:
    """Solve the assembly: see the module docstring. ``progress(fraction, message)`` is called per start."""
    t0 = time.perf_counter()
    lo, hi = _bounds(k)
    has_loops = any(e.loop for e in k.edges)

    def fun(x: np.ndarray) -> np.ndarray:
        t, _ = k.target_residual(x)
        loop, _ = k.loop_residual(x)
        return np.concatenate([t, LOOP_WEIGHT * loop])

    def jac(x: np.ndarray) -> np.ndarray:
        _, jt = k.target_residual(x, True)
        _, jl = k.loop_residual(x, True)
        return np.vstack([jt, LOOP_WEIGHT * jl])

    best, best_cost, history = None, np.inf, []
    candidates = _starts(k, starts, seed)
    for i, x0 in enumerate(candidates):
        if progress:
            progress(0.8 * i / len(candidates), f"start {i + 1} of {len(candidates)}")
        if not len(x0):
            best = x0
            break
        r = least_squares(fun, x0, jac=jac, bounds=(lo, hi), method="trf", x_scale="jac", max_nfev=200)
        x = r.x
        if has_loops:  # close the loops exactly from there
            r2 = least_squares(lambda y: k.loop_residual(y)[0], x, jac=lambda y: k.loop_residual(y, True)[1],
                               bounds=(lo, hi), method="trf", xtol=1e-14, ftol=1e-14, gtol=1e-14, max_nfev=200)
            x = r2.x
        res, pos, ang = _errors(k, x)
        cost = pos + ang + (1e6 if res > LOOP_TOLERANCE_MM else 0.0)
        history.append(f"start {i + 1}: loop {res:.2e} mm, target {pos:.3f} mm / {ang:.3f}°")
        if cost < best_cost:
            best, best_cost = x, cost
        if res <= LOOP_TOLERANCE_MM and pos < 1e-3 and ang < 1e-3:
            break
    assert best is not None
    x = best
    fell_off: list[str] = []
    relaxed = False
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
                       len(history), relaxed, history)


def _relax(k: Kinematics, x: np.ndarray) -> tuple[np.ndarray, list[str]]:
    """Minimise gravitational energy with loops held closed; report OPEN parameters pushed off their ends."""
    movable = [n for n, node in k.nodes.items() if not node.fixed and node.mass > 0]
    if not movable:
        return x, []
    frozen = np.zeros(len(x), dtype=bool)
    for e in k.edges:
        if e.fixed_joint:
            frozen[e.sl_first] = frozen[e.sl_second] = True
        for side in ("first", "second"):
            prim = k.nodes[getattr(e, side)[0]].prims[getattr(e, side)[1]]
            if prim.type == "Clip":
                frozen[getattr(e, f"sl_{side}")] = True
    free = ~frozen
    scale = max(sum(k.nodes[n].mass for n in movable), 1.0)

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

    cons = []
    if any(e.loop for e in k.edges):
        cons = [{"type": "eq", "fun": lambda y: k.loop_residual(full(y))[0],
                 "jac": lambda y: k.loop_residual(full(y), True)[1][:, free]}]
    lo, hi = _bounds(k)
    bounds = [(None if not np.isfinite(a) else a, None if not np.isfinite(b) else b) for a, b in zip(lo[free], hi[free],
                                                                                                    strict=True)]
    r = minimize(energy, x[free], jac=True, method="SLSQP", bounds=bounds, constraints=cons,
                 options={"maxiter": 500, "ftol": 1e-12})
    z = full(r.x)
    if cons and np.abs(k.loop_residual(z)[0]).max() > LOOP_TOLERANCE_MM:
        # SLSQP stops at its tolerance: finish the closure without moving what gravity chose more than needed
        fixr = least_squares(lambda y: k.loop_residual(full(y))[0], r.x,
                             jac=lambda y: k.loop_residual(full(y), True)[1][:, free],
                             bounds=(lo[free], hi[free]), method="trf", xtol=1e-14, ftol=1e-14, gtol=1e-14)
        z = full(fixr.x)
    _, grad = energy(z[free])
    fell = []
    free_idx = np.flatnonzero(free)
    for j, i in enumerate(free_idx):
        d = k.dofs[i]
        if d.kind != "open":
            continue
        at_lo = z[i] <= d.lo + 1e-6
        at_hi = z[i] >= d.hi - 1e-6
        # energy still falls outward (negative gradient points out of the range): it slides off
        if (at_lo and grad[j] > 1e-9) or (at_hi and grad[j] < -1e-9):
            owner = next(e for e in k.edges if e.sl_first.start <= i < e.sl_first.stop or
                         e.sl_second.start <= i < e.sl_second.stop)
            side = owner.first if owner.sl_first.start <= i < owner.sl_first.stop else owner.second
            fell.append(f"{side[0]}.{side[1]} ({d.name})")
    return z, fell
