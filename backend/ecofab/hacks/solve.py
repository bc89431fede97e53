"""Solving an assembly: step 1 reaches the target with every loop closed, step 2 relaxes it under gravity.

Step 1: least squares on [target residual, w·loop residuals] with the exact Jacobian of the kinematic chain,
Levenberg–Marquardt (our own, repeatable bit for bit) on sine-mapped bounded parameters, from the defaults hung
under gravity, then a seeded scrambled Halton sample of the parameter box; every start is projected onto the loop
manifold (loop residuals alone), so a reported success always has its loops closed to tolerance.
Step 2 minimises the potential energy (grams × height of each centre of mass) with independent loop rows as
equality constraints (SLSQP, in short rounds) and the parameter boxes as bounds, then closes the loops exactly;
static friction holds connectors on gentle slopes; an OPEN parameter that ends on its bound, pushed outward down
a steeper slope by every balance of the loop forces, means that part falls off.
The search: the first designed pose within the target tolerance that stands is the answer; when none does after
DEFAULT_STARTS starts, the search goes on to ESCALATED_STARTS; then a named verdict (VERDICTS) says what happened.
Millimetres, degrees, grams; forces in newtons.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .kinematics import Kinematics
from .limits import DEFAULT_STARTS, DEFAULT_TOLERANCE_DEG, DEFAULT_TOLERANCE_MM, ESCALATED_STARTS
from .primitives import Dof, Primitive
from .quick_reject import target_out_of_reach
from .rest import Rest, fit_settings, fix_set, glued_by_program, maker_set, rest_fit, set_apart, settle, stable
from .tolerances import (
    BOX_STOP_EPS,
    DISTINCT_POSE_EPS,
    LM_DAMPING_START,
    LM_SCALE_FLOOR,
    LM_STEP_ACCEPT,
    MIN_TRAVEL_MM,
    ON_STOP_FRACTION,
    QR_RANK_RTOL,
    REFIT_GAIN_MM,
    SLID_EPS,
    WOLFE_C1,
)
from .transforms import DEG, matrix_to_euler_xyz

__all__ = ["DEFAULT_STARTS", "DEFAULT_TOLERANCE_DEG", "DEFAULT_TOLERANCE_MM", "ESCALATED_STARTS",
           "LOOP_TOLERANCE_MM", "SHORTFALLS", "VERDICTS", "SolveResult", "connection_forces", "halton", "solve"]

LOOP_TOLERANCE_MM = 1e-6
LOOP_WEIGHT = 100.0
#: a start that meets the target this closely ends step 1 (far below what a hand-made fixture can tell apart)
TARGET_EXACT_MM, TARGET_EXACT_DEG = 0.01, 0.01
#: how many of the best distinct designed poses are hung under gravity and fitted again after a round of starts
HANG_AND_REFIT = 3
#: evaluations: a start screened, a start run in full, the best one polished
SCREEN_NFEV, FULL_NFEV, POLISH_NFEV = 12, 400, 800
#: a screened start goes on while its error is below this many times the best so far: after the screening a
#: start is often still on its way (the toothbrush holder's best basin looked 3× worse than a poorer one there)
SCREEN_MARGIN = 3.0
#: a new best designed pose that misses is polished only when it misses by less than this many times the tolerance
#: (mm + degrees): one that missed the toothbrush holder's by 4 mm / 31° crawled on for 800 evaluations, half a solve
POLISH_MARGIN = 3.0
#: the last resort's starts: so many round each of the so many best designed poses
HOP_BASES, HOP_STARTS = 3, 8
#: ... and only when the best designed pose misses by less than this many times the tolerance (mm + degrees): the
#: hops find a rare basin next to a near miss (the toothbrush holder's 1.6° or 5.5°); round a pose 190 mm / 60°
#: short (a clip-light variant with too few links) they are 24 full fits that cannot help, 60 % of its solve
HOP_MARGIN = 10.0


#: designed poses within tolerance relaxed under gravity per round before the search for starts goes on
MAX_RELAXED = 8
#: designed poses whose maker's settings are fitted so the rest pose meets the target, per solve (each is up to
#: rest.REST_FIT_ROUNDS + 1 rest poses)
REST_FITS = 3
#: designed poses let go under gravity per solve, at most: a work budget (a rest pose of the reading nook, 65
#: unknowns and two loops, is a constrained minimisation of a second or two; the hops alone let go 24)
MAX_LET_GO = 24
#: start numbers of the poses ``try_apart`` makes (its start's number plus this): never a sampled start's
APART_ORDER = 30_000
#: standard gravity, N per gram
NEWTONS_PER_GRAM = 9.80665e-3

#: the named outcomes of a solve, judged at rest (the pose the fixture holds when let go); ``success`` is true for
#: the first two only. held_if_fixed: the target is held at rest only with named connections glued/taped/clipped
VERDICTS = ("reached", "stands", "held_if_fixed", "short", "falls", "open")
#: why a target was missed: the chain too short or too long, turned, blocked by a range or loop, or it reaches the
#: target only while held there (sags when let go)
SHORTFALLS = ("too_short", "too_long", "turned", "blocked", "sags")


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
    #: reached | stands (no target given) | short | falls | open — see VERDICTS
    verdict: str = "reached"
    #: why a target was missed: one of SHORTFALLS (None when reached)
    shortfall: str | None = None
    tolerance_mm: float = DEFAULT_TOLERANCE_MM
    tolerance_deg: float = DEFAULT_TOLERANCE_DEG
    #: what falls: [{part, primitive, host, host_primitive, parameter, where_mm, advice}]
    falls: list[dict[str, Any]] = field(default_factory=list)
    #: the force each connection carries in the relaxed pose: [{a, b, newtons, loop}]
    forces: list[dict[str, Any]] = field(default_factory=list)
    total_mass_g: float = 0.0
    #: held_if_fixed: the connections to glue, tape or clip [{a, b, line}], and the rest error without them
    fix: list[dict[str, Any]] = field(default_factory=list)
    unfixed_error_mm: float = 0.0
    unfixed_error_deg: float = 0.0
    #: how the orientation error is measured up to the end primitive's symmetry (None: the whole frame)
    symmetry: str | None = None
    nearest_rest_x: np.ndarray | None = None
    #: the rest pose with nothing fixed (x itself unless held_if_fixed)
    x_unfixed: np.ndarray | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"success": self.success, "verdict": self.verdict, "shortfall": self.shortfall,
                "message": self.message, "max_residual_mm": self.max_residual_mm,
                "target_error_mm": self.target_error_mm, "target_error_deg": self.target_error_deg,
                "designed_error_mm": self.designed_error_mm, "designed_error_deg": self.designed_error_deg,
                "tolerance_mm": self.tolerance_mm, "tolerance_deg": self.tolerance_deg,
                "fell_off": self.fell_off, "falls": self.falls, "forces": self.forces,
                "total_mass_g": self.total_mass_g, "fix": self.fix, "unfixed_error_mm": self.unfixed_error_mm,
                "unfixed_error_deg": self.unfixed_error_deg, "symmetry": self.symmetry, "parts": self.parts,
                "seconds": round(self.seconds, 4),
                "starts_tried": self.starts_tried, "relaxed": self.relaxed, "parameters": self.x.tolist()}


def _bounds(k: Kinematics) -> tuple[np.ndarray, np.ndarray]:
    lo = np.where(k.unbounded, -np.inf, k.lo)
    hi = np.where(k.unbounded, np.inf, k.hi)
    return lo, hi


_PRIMES = (2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53, 59, 61, 67, 71, 73, 79, 83, 89, 97)


def _primes(n: int) -> list[int]:
    out = list(_PRIMES[:n])
    c = out[-1] + 2 if out else 2
    while len(out) < n:
        if all(c % p for p in out if p * p <= c):
            out.append(c)
        c += 2
    return out


#: the sample is prefix-stable up to this many points: 64 starts extend the 24 rather than replace them
_MAX_SAMPLE = 4096


def halton(n: int, d: int, seed: int) -> np.ndarray:
    """``(n, d)``: n points of a scrambled Halton sequence in [0, 1)^d (random digit permutations per base and digit,
    seeded): a low-discrepancy sample of the parameter box without importing scipy.stats (a third of SciPy's
    import time). The first n points do not depend on how many are asked for later."""
    rng = np.random.default_rng(seed)
    out = np.zeros((n, d))
    idx = np.arange(1, n + 1)
    for j, p in enumerate(_primes(d)):
        levels = max(1, int(np.ceil(np.log(_MAX_SAMPLE) / np.log(p))))
        perms = [rng.permutation(p) for _ in range(levels)]
        i, f, x = idx.copy(), 1.0 / p, np.zeros(n)
        for perm in perms:
            x += perm[i % p] * f
            i //= p
            f /= p
        out[:, j] = x
    return out


def _starts(k: Kinematics, n: int, seed: int) -> list[np.ndarray]:
    out = [np.clip(k.x0, k.lo, k.hi)]
    if n > 1 and len(k.x0):
        out += [k.lo + s * (k.hi - k.lo) for s in halton(n - 1, len(k.x0), seed)]
    return out


def _lm(fun: Callable[[np.ndarray], np.ndarray], jac: Callable[[np.ndarray], np.ndarray], z0: np.ndarray,
        max_nfev: int = 400, xtol: float = 1e-8, ftol: float = 1e-8, gtol: float = 1e-8) -> np.ndarray:
    """Levenberg–Marquardt with Nielsen's damping update and MINPACK's column scaling, in numpy.

    Why not SciPy's (MINPACK's lmder): with SciPy 1.17.1 it took different steps from identical residuals and
    Jacobians in one run in eight (a 4 160-unit jump at the 13th evaluation of the paper-towel holder, the
    same start), so one seed gave different answers between runs and processes — our Jacobians are rank
    deficient (a loop's 12 rows hold 6 freedoms), the path where it misbehaves. Here every step is a damped
    normal-equation solve, repeatable bit for bit.
    """
    z = np.array(z0, dtype=float)
    r = np.asarray(fun(z), dtype=float)
    cost = float(r @ r)
    nfev = 1
    if not len(z):
        return z
    j = np.asarray(jac(z), dtype=float)
    scale = np.maximum(np.linalg.norm(j, axis=0), LM_SCALE_FLOOR)
    g = j.T @ r
    jtj = j.T @ j
    mu = LM_DAMPING_START * float(np.max(np.diag(jtj) / scale**2, initial=LM_SCALE_FLOOR))
    nu = 2.0
    while nfev < max_nfev:
        if np.max(np.abs(g) / scale, initial=0.0) <= gtol * max(np.sqrt(cost), 1e-300) or cost == 0.0:
            break
        a = jtj + mu * np.diag(scale**2)
        try:
            step = -np.linalg.solve(a, g)
        except np.linalg.LinAlgError:
            mu *= nu
            nu *= 2
            continue
        if not np.all(np.isfinite(step)):
            mu *= nu
            nu *= 2
            continue
        z_new = z + step
        r_new = np.asarray(fun(z_new), dtype=float)
        nfev += 1
        cost_new = float(r_new @ r_new)
        predicted = cost - float(np.sum((r + j @ step) ** 2))
        rho = (cost - cost_new) / predicted if predicted > 0 else -1.0
        small_step = np.linalg.norm(scale * step) <= xtol * (np.linalg.norm(scale * z) + xtol)
        if rho > LM_STEP_ACCEPT and np.isfinite(cost_new):
            small_gain = cost - cost_new <= ftol * cost
            z, r, cost = z_new, r_new, cost_new
            j = np.asarray(jac(z), dtype=float)
            scale = np.maximum(scale, np.linalg.norm(j, axis=0))
            g, jtj = j.T @ r, j.T @ j
            mu *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
            nu = 2.0
            if small_gain or small_step:
                break
        else:
            if small_step and mu > 1e12:
                break
            mu *= nu
            nu *= 2.0
    return z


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
            j = np.vstack([jt, LOOP_WEIGHT * jl]) * box.dx_dz(z)  # type: ignore[list-item, operator]
            # (zero rows for short residuals, kept from MINPACK days: they change nothing)
            pad = max(0, n - len(r))
            last.clear()
            last[key] = (np.concatenate([r, np.zeros(pad)]), np.vstack([j, np.zeros((pad, n))]))
        return last[key]

    z = _lm(lambda z: both(z)[0], lambda z: both(z)[1], box.z(np.asarray(x0, dtype=float)), max_nfev=max_nfev)
    return _wrap(k, box.x(z))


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

    z = _lm(fun, jac, box.z(x)[free], xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=150)
    return _wrap(k, full(z))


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
        ang = float(np.degrees(2 * np.arcsin(min(1.0, chord / 2))))  # type: ignore[call-overload]
    else:
        ang = float(np.degrees(2 * np.arcsin(min(1.0, chord / (2 * np.sqrt(2))))))
    return max(max_res, rot), pos_err, ang


def _fitted(k: Kinematics, x: np.ndarray, has_loops: bool) -> tuple[np.ndarray, float, float, float]:
    if has_loops:  # close the loops exactly from there
        x = _close_loops(k, x)
    res, pos, ang = _errors(k, x)
    return x, res, pos, ang


@dataclass
class _Candidate:
    x: np.ndarray
    pos: float
    ang: float
    order: int  # the start it came from: ties are broken by it, never by arrival or hashing

    @property
    def cost(self) -> float:
        return self.pos + self.ang


class _Search:
    """One solve's search: the starts tried, the designed poses found (``pool``), the rest poses found
    (``relaxed_of``) and the answer so far (``standing``), with the phases of ``solve`` as methods — hung starts,
    screened samples, letting go (``try_standing``), setting apart (``try_apart``), fitting at rest
    (``fit_rests``), hanging and refitting, hops round the best — and ``run`` the order they go in."""

    def __init__(
        self,
        k: Kinematics,
        *,
        starts: int,
        seed: int,
        relax: bool,
        escalate_to: int,
        tolerance_mm: float | None,
        tolerance_deg: float | None,
        progress: Callable[[float, str], None] | None,
        screening: bool,
    ) -> None:
        self.k, self.seed, self.relax, self.progress, self.screening = k, seed, relax, progress, screening
        self.t0 = time.perf_counter()
        self.tol_mm = (
            tolerance_mm
            if tolerance_mm is not None
            else (self.k.tolerance_mm if self.k.tolerance_mm is not None else DEFAULT_TOLERANCE_MM)
        )
        self.tol_deg = (
            tolerance_deg
            if tolerance_deg is not None
            else (self.k.tolerance_deg if self.k.tolerance_deg is not None else DEFAULT_TOLERANCE_DEG)
        )
        self.has_loops = any(e.loop for e in self.k.edges)
        self.has_target = self.k.target is not None and self.k.end is not None
        self.history: list[str] = []
        self.pool: list[_Candidate] = []  # designed poses with their loops closed
        self.relaxed_of: dict[int, tuple[np.ndarray, list[str], bool]] = {}  # start → (relaxed x, falls, loop opened)
        self.standing: _Candidate | None = None
        self.held = maker_set(self.k)
        self.fits_allowed = 1 if self.screening else REST_FITS
        self.fitted: set[int] = set()  # starts whose maker's settings were fitted at rest
        self.unstable: set[int] = set()  # starts whose rest pose did not come back from a push
        self.apart_tried: set[int] = set()  # starts whose coincident connections were set apart
        self.best_open: tuple[float, np.ndarray] | None = None
        self.budget = max(1, starts)
        self.final_budget = max(self.budget, escalate_to)
        # a target metres beyond what the chain can span is a verdict, not a search: one start finds the pose that
        # says by how much it misses (the demo 2 m out of reach: 30 CPU s over 64 starts and the hops, 0.4 s so)
        self.hopeless = target_out_of_reach(self.k) if self.has_target else None
        if self.hopeless:
            self.history.append(f"{self.hopeless}: one start, no escalation")
            self.budget = self.final_budget = 1
        self.done = 0  # starts of the sample used so far
        self.hung: list[np.ndarray] = []
        if len(self.k.x0):
            # hanging the defaults under gravity first is the best start for chains (the clip lights reach their
            # targets to 1e-6 mm from it, and from none of 8 box samples); the paper's chain initialiser does the same
            # (each chain hung on its own, loops open; with loops, also hung with them closed)
            x_default = np.clip(self.k.x0, self.k.lo, self.k.hi)
            self.hung = [_relax(self.k, x_default, with_loops=False)[0]]
            closed = _close_loops(self.k, x_default) if self.has_loops else None
            if closed is not None and np.abs(self.k.loop_residual(closed)[0]).max() <= LOOP_TOLERANCE_MM:
                self.hung.insert(0, _relax(self.k, closed)[0])
        else:
            self.budget = self.final_budget = 0
        self.total = len(self.hung) + self.final_budget
        self.units = [0.0]  # work done for the progress bar: a start screened counts a half, run in full one

    def within(self, c: _Candidate) -> bool:
        return not self.has_target or (c.pos <= self.tol_mm and c.ang <= self.tol_deg)

    def falls(self, c: _Candidate) -> bool:
        relaxed = self.relaxed_of.get(c.order)
        return relaxed is not None and bool(relaxed[1] or relaxed[2])

    def rest_within(self, x: np.ndarray) -> bool:
        if not self.has_target:
            return True
        _, pos, ang = _errors(self.k, x)
        return pos <= self.tol_mm and ang <= self.tol_deg

    def rest_cost(self, c: _Candidate) -> float:
        _, pos, ang = _errors(self.k, self.relaxed_of[c.order][0])
        return pos + ang

    def try_standing(self, c: _Candidate) -> bool:
        """Let a designed pose within tolerance go: true when its rest pose holds (nothing falls, loops closed),
        is within tolerance of the target and is stable (and it is the best such so far)."""
        if self.relax and c.order not in self.relaxed_of and self.try_apart(c):
            return True  # held connections in one place: set apart first (that designed pose no one can build)
        if not self.relax:
            ok = True
        else:
            if c.order not in self.relaxed_of:
                if len(self.relaxed_of) >= MAX_LET_GO:
                    return False  # the work budget of rest poses is spent: the verdict comes from those found
                r = settle(self.k, c.x, self.held)
                self.relaxed_of[c.order] = (r.x, r.fell, not r.closed)
            z, fell, opened = self.relaxed_of[c.order]
            ok = not fell and not opened and self.rest_within(z)
            if ok:
                ok = stable(self.k, Rest(z, fell), self.held, self.tol_mm, self.tol_deg, self.seed)
                if not ok:
                    self.unstable.add(c.order)
            _, pos, ang = _errors(self.k, z)
            self.history.append(
                f"start {c.order + 1}: let go — "
                + (
                    f"{', '.join(fell)} fall"
                    if fell
                    else "a loop opens"
                    if opened
                    else f"rests {pos:.1f} mm / {ang:.1f}° from the target"
                    + ("" if ok or not self.rest_within(z) else ", but a push does not return")
                )
            )
            if not ok and self.try_apart(c):
                return True
        if ok and (
            self.standing is None
            or (self.rest_cost(c) if self.relax else c.cost)
            < (self.rest_cost(self.standing) if self.relax else self.standing.cost)
        ):
            self.standing = c
        return ok

    def try_apart(self, c: _Candidate) -> bool:
        """A designed pose that puts two held connections in one place (identical chains from identical
        defaults) does not hang as designed: set them apart, let go, and fit the settings through rest poses
        (``fit_settings``); true when that rest pose is within tolerance and stands. The rest pose is then also
        the designed one (it is on the target, loops closed)."""
        if not self.has_target or c.order in self.apart_tried or c.order >= APART_ORDER:
            return False
        self.apart_tried.add(c.order)
        y = set_apart(self.k, c.x, self.held)
        if y is None:
            return False
        r0 = settle(self.k, y, self.held)
        if not r0.holds:
            return False
        if self.progress:
            self.progress(
                0.9 * self.units[0] / self.total, "setting apart hooks placed in one spot, then fitting where they sit"
            )
        r = fit_settings(self.k, r0, self.held, self.tol_mm, self.tol_deg)
        _, pos, ang = _errors(self.k, r.x)
        self.history.append(
            f"start {c.order + 1}: connections in one place set apart and the settings fitted at rest — "
            f"{pos:.2f} mm / {ang:.2f}° from the target"
        )
        if not r.holds or not self.rest_within(r.x):
            return False
        apart = _Candidate(r.x, pos, ang, APART_ORDER + c.order)
        self.relaxed_of[apart.order] = (r.x, r.fell, not r.closed)
        self.pool.append(apart)
        return self.try_standing(apart)

    def fit_rests(self) -> bool:
        """The maker's settings fitted so the rest pose meets the target, from the REST_FITS designed poses
        whose rest poses come nearest; true when one is within tolerance and stable."""
        if not (self.relax and self.has_target) or self.hopeless:
            return False
        if min((c.pos for c in self.pool), default=np.inf) > HOP_MARGIN * self.tol_mm:
            return False  # no designed pose comes near: settings cannot bring the rest pose there
        # the designed poses nearest the target (a near miss too: the fit at rest moves it onto the target), and
        # those let go that came to rest nearest it
        nearest = sorted((c for c in self.pool if c.order not in self.fitted), key=lambda c: (c.cost, c.order))[
            : self.fits_allowed
        ]
        for c in nearest:
            if c.order not in self.relaxed_of:
                r0 = settle(self.k, c.x, self.held)
                self.relaxed_of[c.order] = (r0.x, r0.fell, not r0.closed)
        fits = sorted(
            (
                c
                for c in self.pool
                if c.order in self.relaxed_of
                and c.order not in self.fitted
                and not self.relaxed_of[c.order][1]
                and not self.relaxed_of[c.order][2]
            ),
            key=lambda c: (self.rest_cost(c), c.order),
        )[: max(0, self.fits_allowed - len(self.fitted))]
        for c in fits:
            self.fitted.add(c.order)
            if self.progress:
                self.progress(
                    0.9 * self.units[0] / self.total, "setting the hooks and clips so that it hangs on the target"
                )
            z, fell, opened = self.relaxed_of[c.order]
            r = rest_fit(self.k, Rest(z, fell, closed=not opened), self.held, self.tol_mm, self.tol_deg, designed=c.x)
            _, pos, ang = _errors(self.k, r.x)
            self.history.append(
                f"start {c.order + 1}: settings fitted at rest — {pos:.2f} mm / {ang:.2f}° from the target"
            )
            if r.holds and pos + ang < self.rest_cost(c):
                self.relaxed_of[c.order] = (r.x, r.fell, not r.closed)
                if self.rest_within(r.x) and self.try_standing(c):
                    return True
        return False

    def hang_and_refit(self, tag: int) -> bool:
        """Hang the best designed pose under gravity and fit again from there (step 2 then step 1, as the
        paper's chain initialiser): a target placed where the object hangs — the bird feeder, the clip lights
        — is found so. True when the refitted pose is within tolerance and stands."""
        if not self.pool:
            return False
        # the few best designed poses so far (distinct ones: another basin may hang into the target's)
        chosen: list[_Candidate] = []
        for c in sorted(self.pool, key=lambda c: (c.cost, c.order)):
            if all(np.abs(c.x - o.x).max() > DISTINCT_POSE_EPS for o in chosen):
                chosen.append(c)
            if len(chosen) == HANG_AND_REFIT:
                break
        for n, best in enumerate(chosen):
            y = _fit_target(self.k, _relax(self.k, best.x)[0], max_nfev=FULL_NFEV)
            y, res, pos, ang = _fitted(self.k, y, self.has_loops)
            self.history.append(
                f"start {best.order + 1} hung and refitted: loop {res:.2e} mm, target {pos:.3f} mm / {ang:.3f}°"
            )
            if res > LOOP_TOLERANCE_MM or pos + ang >= best.cost - REFIT_GAIN_MM:
                continue
            c = _Candidate(y, pos, ang, tag + n)
            self.pool.append(c)
            if self.within(c) and self.try_standing(c):
                return True
        return False

    def hop_near_the_best(self) -> None:
        """Last resort before a verdict other than reached: starts scattered round the best designed poses
        (a tenth of each range, seeded), each fitted in full — a rare basin next to a common one (the
        toothbrush holder's clip turns the brush 1.6° or 5.5° from its target) is found so."""
        rng = np.random.default_rng(self.seed + 7919)
        span = np.where(self.k.unbounded, 360.0, self.k.hi - self.k.lo)
        for n, base in enumerate(sorted(self.pool, key=lambda c: (c.cost, c.order))[:HOP_BASES]):
            for m in range(HOP_STARTS):
                x0 = _wrap(self.k, base.x + 0.1 * span * rng.uniform(-1, 1, len(base.x)))
                y, res, pos, ang = _fitted(self.k, _fit_target(self.k, x0, max_nfev=FULL_NFEV), self.has_loops)
                if res > LOOP_TOLERANCE_MM:
                    continue
                c = _Candidate(y, pos, ang, 20_000 + HOP_STARTS * n + m)
                self.pool.append(c)
                if self.within(c):
                    self.history.append(f"a start near start {base.order + 1}: target {pos:.3f} mm / {ang:.3f}°")
                    if self.try_standing(c):
                        return

    # the hung starts run in full, first; then (only if they did not stand) the sampled ones are all screened
    # with a few evaluations and continued best screened first, while they do better than the best so far:
    # one start in ten reaches the toothbrush holder's target, and after 20 evaluations those rank near the top
    def queue(
        self, candidates: list[np.ndarray], offset: int, n_sampled: int
    ) -> Iterator[tuple[int, np.ndarray, bool]]:
        screened: list[tuple[float, int, np.ndarray]] = []
        for j, x0 in enumerate(candidates):
            i = offset + j
            if i < len(self.hung):
                yield i, x0, False
                continue
            x = _fit_target(self.k, x0, max_nfev=SCREEN_NFEV)
            _, pos, ang = _errors(self.k, x)
            screened.append((pos + ang if self.has_target else 0.0, i, x))
            self.units[0] += 0.5
            if self.progress:
                self.progress(0.9 * self.units[0] / self.total, f"trying start {i + 1} of {len(self.hung) + n_sampled}")
        for _, i, x in sorted(screened, key=lambda e: (e[0], e[1])):
            yield i, x, True

    def run(self) -> SolveResult:
        """The search, in order (see ``solve``)."""
        round_no = 0
        tried = 0
        while True:
            round_no += 1
            sample = _starts(self.k, self.budget, self.seed) if self.budget else []
            candidates = (self.hung + sample) if round_no == 1 else sample[self.done :]
            offset = 0 if round_no == 1 else len(self.hung) + self.done
            self.done = len(sample)
            stop = False
            for i, x, was_screened in self.queue(candidates, offset, self.budget):
                tried = max(tried, i + 1)
                self.units[0] += 0.5 if was_screened else 1.0
                if not was_screened:
                    x = _fit_target(self.k, x, max_nfev=POLISH_NFEV)
                # the best so far that is not known to fall: a start that cannot beat it is dropped early
                best_cost = min((c.cost for c in self.pool if not self.falls(c)), default=np.inf)
                if was_screened:
                    _, pos, ang = _errors(self.k, x)
                    if self.has_target and pos + ang >= SCREEN_MARGIN * best_cost:
                        self.history.append(f"start {i + 1}: screened out at {pos:.1f} mm / {ang:.1f}°")
                        continue
                    x = _fit_target(self.k, x, max_nfev=FULL_NFEV)
                x, res, pos, ang = _fitted(self.k, x, self.has_loops)
                self.history.append(f"start {i + 1}: loop {res:.2e} mm, target {pos:.3f} mm / {ang:.3f}°")
                if self.progress:
                    far = f"; it comes within {pos:.0f} mm of the target" if self.has_target else ""
                    self.progress(
                        0.9 * self.units[0] / self.total, f"trying start {i + 1} of {len(self.hung) + self.budget}{far}"
                    )
                if res > LOOP_TOLERANCE_MM:
                    if self.best_open is None or res < self.best_open[0]:
                        self.best_open = (res, x)
                    continue
                c = _Candidate(x, pos, ang, i)
                near = c.cost < POLISH_MARGIN * (self.tol_mm + self.tol_deg)
                if (
                    self.has_target
                    and c.cost > TARGET_EXACT_MM + TARGET_EXACT_DEG
                    and (self.within(c) or (near and c.cost < best_cost))
                ):
                    # polish a pose about to be relaxed (it reaches its local optimum first), or a new best that
                    # misses by little (it may polish into tolerance); loops stay closed
                    y, res2, pos2, ang2 = _fitted(self.k, _fit_target(self.k, x, max_nfev=POLISH_NFEV), self.has_loops)
                    if res2 <= LOOP_TOLERANCE_MM and pos2 + ang2 < c.cost:
                        c = _Candidate(y, pos2, ang2, i)
                self.pool.append(c)
                # the first designed pose within tolerance that stands under gravity is the answer
                if self.within(c) and len(self.relaxed_of) < MAX_RELAXED * round_no and self.try_standing(c):
                    stop = True
                    break
                if round_no == 1 and i == len(self.hung) - 1 and self.standing is None and self.hang_and_refit(5_000):
                    stop = True  # the chain initialiser's answer, before any sampled start
                    break
            if not stop and self.pool and self.standing is None:
                self.hang_and_refit(10_000 * round_no)
                # every other designed pose within tolerance, best first, before more starts
                for c in sorted(self.pool, key=lambda c: (c.cost, c.order)):
                    if len(self.relaxed_of) >= MAX_RELAXED * round_no:
                        break
                    if self.within(c) and c.order not in self.relaxed_of:
                        self.try_standing(c)
                if self.standing is None:
                    self.fit_rests()
            if (
                self.standing is None
                and self.budget >= self.final_budget
                and self.pool
                and self.has_target
                and not self.hopeless
                and not self.screening
                and min(c.cost for c in self.pool) < HOP_MARGIN * (self.tol_mm + self.tol_deg)
            ):
                self.hop_near_the_best()
                if self.standing is None:
                    self.fit_rests()
            if self.standing is not None or self.budget >= self.final_budget:
                break
            self.history.append(
                f"no designed pose stands on the target after {self.budget} starts: trying {self.final_budget}"
            )
            self.budget = self.final_budget
        return _verdict(
            self.k,
            self.t0,
            self.history,
            self.pool,
            self.standing,
            self.relaxed_of,
            self.best_open,
            self.relax,
            self.has_target,
            self.has_loops,
            self.tol_mm,
            self.tol_deg,
            tried,
            self.held,
        )


def solve(k: Kinematics, *, starts: int = DEFAULT_STARTS, seed: int = 0, relax: bool = True,
          escalate_to: int = ESCALATED_STARTS, tolerance_mm: float | None = None, tolerance_deg: float | None = None,
          progress: Callable[[float, str], None] | None = None, screening: bool = False) -> SolveResult:
    """Solve the assembly: see the module docstring. ``progress(fraction, message)`` is called per start.
    ``screening`` (a program search ranking its variants): one fit at rest and no hops round the best poses —
    the ranking is settled by the first few; the variant a person opens is solved in full.

    The search runs ``starts`` starts; every designed pose within tolerance of the target (loops closed) is
    relaxed under gravity, best first, until one stands. When none stands — or none reaches the target —
    the search goes on to ``escalate_to`` starts before it reports a verdict other than "reached".
    """
    return _Search(k, starts=starts, seed=seed, relax=relax, escalate_to=escalate_to, tolerance_mm=tolerance_mm,
                   tolerance_deg=tolerance_deg, progress=progress, screening=screening).run()


def _verdict(k: Kinematics, t0: float, history: list[str], pool: list[_Candidate], standing: _Candidate | None,
             relaxed_of: dict[int, tuple[np.ndarray, list[str], bool]], best_open: tuple[float, np.ndarray] | None,
             relax: bool, has_target: bool, has_loops: bool, tol_mm: float, tol_deg: float,
             tried: int, held: np.ndarray | None = None) -> SolveResult:
    """The named outcome of a search, judged at rest: reached / stands, else held if fixed, short, falls or
    open (see VERDICTS)."""
    falls: list[dict[str, Any]] = []
    shortfall = None
    fix: list[dict[str, Any]] = []
    unfixed: tuple[float, float] | None = None
    x_unfixed: np.ndarray | None = None
    held = maker_set(k) if held is None else held

    def rest_of(c: _Candidate) -> tuple[np.ndarray, list[str], bool]:
        if c.order not in relaxed_of:
            r = settle(k, c.x, held)
            relaxed_of[c.order] = (r.x, r.fell, not r.closed)
        return relaxed_of[c.order]

    def within_at(x: np.ndarray) -> bool:
        _, pos, ang = _errors(k, x)
        return pos <= tol_mm and ang <= tol_deg

    if not len(k.x0):
        x_designed = x = k.x0
        verdict = "reached" if has_target else "stands"
    elif standing is not None:
        x_designed = standing.x
        x = relaxed_of[standing.order][0] if relax else standing.x
        verdict = ("reached" if has_target else "stands") if not has_target or within_at(x) else "short"
    elif pool:
        # nothing held the target at rest: the best designed pose says why (it falls, it misses, or it holds the
        # target only with some connections fixed)
        best = min(pool, key=lambda c: (c.cost, c.order))
        reached = not has_target or (best.pos <= tol_mm and best.ang <= tol_deg)
        x_designed = best.x
        x, fell_names, _ = rest_of(best) if relax else (best.x, [], False)
        if not reached:  # out of reach is the first thing to say, whatever a stretched pose does when let go
            verdict = "short"
        elif fell_names:
            verdict = "falls"
        elif not relax:
            verdict = "reached" if has_target else "stands"
        else:
            _, p0, a0 = _errors(k, x)
            unfixed = (p0, a0)
            x_unfixed = x
            edges, answer = fix_set(k, best.x, held, within_at)
            if answer is not None and not edges:
                # it holds the target let go from this pose after all (a rest pose the search's budget did not
                # reach): an answer if a push does not find it a lower rest
                verdict = "reached" if stable(k, answer, held, tol_mm, tol_deg) else "short"
                x = answer.x
            elif answer is not None:
                verdict, x = "held_if_fixed", answer.x
                fix = [{"a": f"{k.edges[n].first[0]}.{k.edges[n].first[1]}",
                        "b": f"{k.edges[n].second[0]}.{k.edges[n].second[1]}", "line": k.edges[n].line}
                       for n in edges]
            else:
                verdict = "short"
    else:
        x_designed = x = best_open[1] if best_open is not None else np.clip(k.x0, k.lo, k.hi)
        verdict = "open"
    fell_off: list[str] = []
    if relax and verdict == "falls":
        fell_off = relaxed_of[min(pool, key=lambda c: (c.cost, c.order)).order][1]
        falls = [_fall_report(k, x, name) for name in fell_off]
    res, pos, ang = _errors(k, x)
    _, d_mm, d_deg = _errors(k, x_designed)
    tol = f"tolerance {tol_mm:g} mm / {tol_deg:g}°"
    sym = _symmetry_note(k) if has_target else None
    sym_text = f"; {sym}" if sym else ""
    designed = f"; the designed pose is {d_mm:.1f} mm / {d_deg:.1f}° from it" if relax else ""
    if verdict == "short" and (d_mm > tol_mm or d_deg > tol_deg or not relax):
        shortfall, why = _shortfall(k, x_designed, d_mm, d_deg, tol_mm, tol_deg)
    elif verdict == "short":
        shortfall, why = "sags", ("it reaches the target only while held there, and no connection fixed "
                                  "within the search holds it: shorten the chain or set the target where it hangs")
    if verdict == "reached":
        message = ((f"reached: at rest it hangs {pos:.1f} mm / {ang:.1f}° from the target ({tol}), and comes back "
                    "from a push" if relax else
                    f"reached (not let go under gravity): the target within {d_mm:.2f} mm / {d_deg:.2f}° ({tol})")
                   + (", loops closed" if has_loops else "") + sym_text + designed)
    elif verdict == "held_if_fixed":
        assert unfixed is not None
        names = ", ".join(f"{_name(*f['a'].split('.', 1))} to {_name(*f['b'].split('.', 1))}"
                          + (f" (line {f['line']})" if f["line"] else "") for f in fix)
        message = (f"held only if fixed: glue, tape or clip {names}, and at rest it hangs {pos:.1f} mm / {ang:.1f}° "
                   f"from the target ({tol}); left free it settles {unfixed[0]:.1f} mm / {unfixed[1]:.1f}° away"
                   + sym_text)
    elif verdict == "stands":
        message = "assembled: it stands under gravity" + (", loops closed" if has_loops else "")
    elif verdict == "short":
        at_rest = f"at rest it is {pos:.1f} mm / {ang:.1f}° from the target" if relax else ""
        message = (f"short of the target: {at_rest}{' and ' if at_rest else ''}the designed pose {d_mm:.1f} mm / "
                   f"{d_deg:.1f}° ({tol}): {why}")
    elif verdict == "falls":
        message = "falls apart: " + "; ".join(f["message"] for f in falls)
    else:
        gap = best_open[0] if best_open is not None else float("nan")
        message = (f"cannot close: a loop stays {gap:.1f} mm open from {tried} starts; try alignment=\"flip\", "
                   "other primitives, or parts that reach further")
    pose, _ = k.poses(x)
    pose = {n: m.copy() for n, m in pose.items()}
    designed_pose, _ = k.poses(x_designed) if x_designed is not None else (pose, None)
    # the page shows each part where gravity leaves it, with its designed frame (step 1) as a ghost
    parts = {pid: {"position_mm": p[:3, 3].round(6).tolist(),
                   "rotation_deg": [round(v, 6) for v in matrix_to_euler_xyz(p)], "matrix": p.round(9).tolist(),
                   "designed_matrix": designed_pose[pid].round(9).tolist(), "mass_g": round(k.nodes[pid].mass, 3)}
             for pid, p in pose.items()}
    success = verdict in ("reached", "stands")
    result = SolveResult(success, message, x, res, pos, ang, fell_off, parts, time.perf_counter() - t0,
                         tried, relax and len(k.x0) > 0, history, d_mm, d_deg, x_designed, verdict, shortfall,
                         tol_mm, tol_deg, falls, connection_forces(k, x) if verdict != "open" else [],
                         round(sum(n.mass for n in k.nodes.values() if not n.fixed), 3))
    result.fix = fix
    result.unfixed_error_mm, result.unfixed_error_deg = unfixed if unfixed else (pos, ang)
    result.symmetry = sym
    result.x_unfixed = x_unfixed if x_unfixed is not None else x
    # the rest pose nearest the target among those that hold (for a program's author moving its target to a
    # place gravity can hold; not part of the answer)
    holding = [z for z, fell, opened in relaxed_of.values() if not fell and not opened]
    result.nearest_rest_x = min(holding, key=lambda z: sum(_errors(k, z)[1:])) if holding else None
    return result


#: what the target's orientation leaves free, by the end primitive's type (kinematics.target_residual)
_SYMMETRY = {"Ring": "a ring's turn about its own axis is not counted (turned so it is the same ring)",
             "Rod": "a rod's turn about its axis is not counted, nor which end is which",
             "Tube": "a tube's turn about its axis is not counted, nor which end is which",
             "Hemisphere": "a dome's turn about its axis is not counted",
             "Surface": "a half turn of the surface about its normal is not counted",
             "Clip": "a half turn of the clip about its axis is not counted",
             "Edge": "a half turn of the edge is not counted"}


def _symmetry_note(k: Kinematics) -> str | None:
    """How the target error is measured modulo the end primitive's symmetry, in words (None: full frame)."""
    if k.end is None or k.end_is_part:
        return None
    kind = k.nodes[k.end[0]].prims[k.end[1]].type
    note = _SYMMETRY.get(kind)
    return f"orientation measured up to the target's symmetry: {note}" if note else None


def _shortfall(k: Kinematics, x: np.ndarray, pos: float, ang: float, tol_mm: float,
               tol_deg: float) -> tuple[str, str]:
    """Why a designed pose misses its target: turned, too short, too long, or blocked (in words)."""
    if pos <= tol_mm:
        return "turned", (f"it gets there but turned {ang:.0f}° from the target's orientation; try "
                          "alignment=\"flip\", connect another primitive of the part, or loosen tolerance_deg")
    assert k.end is not None and k.target is not None
    pose, _ = k.poses(x)
    end_pid, end_prim = k.end
    reached_at = (pose[end_pid] @ k.nodes[end_pid].prims[end_prim].base)[:3, 3]
    wanted = k.target[:3, 3]
    # the fixed connection the target's chain hangs from
    parent = {e.second[0]: e for e in k.edges if not e.loop}
    cur = end_pid
    while cur in parent and not k.nodes[parent[cur].first[0]].fixed:
        cur = parent[cur].first[0]
    if cur not in parent:
        return "blocked", "the target part is not connected to anything fixed"
    root = parent[cur]
    anchor = (pose[root.first[0]] @ k.nodes[root.first[0]].prims[root.first[1]].base)[:3, 3]
    need, got = float(np.linalg.norm(wanted - anchor)), float(np.linalg.norm(reached_at - anchor))
    where = _name(*root.first)
    if need > got + tol_mm:
        return "too_short", (f"the target is {need:.0f} mm from {where} and the chain reaches {got:.0f} mm, "
                             f"{need - got:.0f} mm short: add a part or use longer ones")
    if need < got - tol_mm:
        return "too_long", (f"the target is {need:.0f} mm from {where} and the chain cannot come nearer than "
                            f"{got:.0f} mm: use fewer or shorter parts")
    return "blocked", (f"a connection's range or a loop holds it {pos:.0f} mm away (at {reached_at.round(0).tolist()} "
                       f"mm, wanted {wanted.round(0).tolist()} mm): try other primitives or alignment=\"flip\"")


_SLIDES_OFF = {"t": "slides off the end of", "theta": "slips off the tip of", "t1": "slides off the edge of",
               "t2": "slides off the edge of", "phi": "rolls off", "a": "slips off", "b": "slips off"}


def _name(part: str, prim: str) -> str:
    """part.primitive, or the name once for a lone primitive (a rod that is its own part)."""
    return part if part == prim else f"{part}.{prim}"


def _fall_report(k: Kinematics, x: np.ndarray, name: str) -> dict[str, Any]:
    """A fall-off by parameter name ("part.prim (param)") in words: what slides off what, where, what to do."""
    ref, _, rest = name.partition(" (")
    param = rest.rstrip(")")
    host_part, host_prim = ref.split(".", 1)
    other = None
    for e in k.edges:
        for a, b in ((e.first, e.second), (e.second, e.first)):
            if a == (host_part, host_prim) and k.dofs and any(
                    k.dofs[i].name == param for i in range(*(e.sl_first if a is e.first else e.sl_second).indices(
                        len(k.dofs)))):
                other = b
    pose, _ = k.poses(x)
    host = k.nodes[host_part].prims[host_prim]
    where = (pose[host_part] @ host.base)[:3, 3]
    what = _name(*other) if other else "what hangs there"
    verb = _SLIDES_OFF.get(param, "slips off")
    kind = host.type.lower()
    advice = {"rod": "add a stop at its end, turn the rod level, or use a closed rod",
              "hook": "turn the hook, use a hook with a longer arc, or a closed ring",
              "surface": "put it nearer the middle or level the surface",
              "edge": "clip it nearer the middle of the edge"}.get(kind, "add a stop, turn it, or use a closed ring")
    return {"part": other[0] if other else None, "primitive": other[1] if other else None, "host": host_part,
            "host_primitive": host_prim, "parameter": param, "where_mm": where.round(1).tolist(),
            "message": f"{what} {verb} {_name(host_part, host_prim)} (a {host.type.lower()}, near "
                       f"{', '.join(f'{v:.0f}' for v in where)} mm): {advice}"}


def connection_forces(k: Kinematics, x: np.ndarray) -> list[dict[str, Any]]:
    """The force (N) each connection carries in pose x: point forces at the connectors that balance every
    movable part's weight (forces and moments about its centre of mass), least squares with the smallest
    forces where the balance leaves a choice (two hooks sharing a load). Gravity is −z."""
    conns = [e for e in k.edges if not (k.nodes[e.first[0]].fixed and k.nodes[e.second[0]].fixed)]
    movable = [n for n, node in k.nodes.items() if not node.fixed]
    if not conns or not movable:
        return []
    pose, _ = k.poses(x)
    row = {n: i for i, n in enumerate(movable)}
    a = np.zeros((6 * len(movable), 3 * len(conns)))
    b = np.zeros(6 * len(movable))
    for j, e in enumerate(conns):
        pf = k.nodes[e.first[0]].prims[e.first[1]]
        q = x[e.sl_first]
        point = (pose[e.first[0]] @ pf.base @ pf.connector(q)[0])[:3, 3]
        for part, sign in ((e.first[0], -1.0), (e.second[0], 1.0)):
            if part not in row:
                continue
            r = 6 * row[part]
            com = (pose[part] @ np.append(k.nodes[part].com, 1.0))[:3]
            lever = point - com
            a[r:r + 3, 3 * j:3 * j + 3] += sign * np.eye(3)
            # moments in N·m so they weigh like forces at a 1 m lever
            a[r + 3:r + 6, 3 * j:3 * j + 3] += sign * np.array([[0, -lever[2], lever[1]], [lever[2], 0, -lever[0]],
                                                                 [-lever[1], lever[0], 0]]) / 1000.0
    for n in movable:
        b[6 * row[n] + 2] = k.nodes[n].mass * NEWTONS_PER_GRAM  # the connections hold the weight up
    f = np.linalg.lstsq(a, b, rcond=None)[0].reshape(-1, 3)
    return [{"a": f"{e.first[0]}.{e.first[1]}", "b": f"{e.second[0]}.{e.second[1]}", "loop": e.loop,
             "newtons": round(float(np.linalg.norm(fv)), 3), "line": e.line}
            for e, fv in zip(conns, f, strict=True)]


#: a relaxation: rounds of SLSQP of so many iterations, until one converges or a round lowers the mean height of
#: the parts by less than RELAX_ENERGY_TOL_MM
RELAX_ROUNDS, RELAX_ROUND_ITER = 10, 60
#: (a hundredth of a millimetre: the diaper caddy gained 45, 1, 0.4, 0.04, 0.005, … mm per round, and the rounds
#: below this moved nothing a fixture can show, for 40 % of its solve)
RELAX_ENERGY_TOL_MM = 1e-2
#: evaluations the bounds-only quasi-Newton may take before SLSQP carries on
BOX_MAX_EVALS = 300
#: static friction coefficient: a connector at the end of its range slides off only on a steeper slope than this
#: (wood, steel, cardboard on each other: 0.2–0.6; the low end, so a design that needs grip is still flagged).
#: The published solver has no friction: a paper roll on a rod 0.1° off level "falls off" there.
FRICTION = 0.2


def _relax(k: Kinematics, x: np.ndarray, with_loops: bool = True,
           hold: np.ndarray | None = None) -> tuple[np.ndarray, list[str]]:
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
    # a fixed joint, and a clip (it holds by its spring), stay where step 1 put them
    frozen = glued_by_program(k) | (False if hold is None else hold)
    for _ in range(4):
        z, slopes = _relax_once(k, x, frozen, movable, with_loops)
        # only what slid there: a connector that started on its stop simply rests on it
        held = [i for i, (slope, _) in slopes.items() if slope <= FRICTION and abs(x[i] - z[i]) > SLID_EPS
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
        e, g = k.gravity(full(y), movable)
        return e / scale, g[free] / scale

    lo, hi = _bounds(k)
    bounds = [(None if not np.isfinite(a) else a, None if not np.isfinite(b) else b)
              for a, b in zip(lo[free], hi[free], strict=True)]
    # SLSQP starts from an identity Hessian: in raw units a rod's t (one unit = the rod's length, up to 1.5 m)
    # and an angle (one degree = a few tenths of a mm) differ by 10⁴, and it stalled or ran out of iterations
    # (the reading nook, the bird feeder); in millimetres of travel every parameter weighs alike
    mm = _mm_per_unit(k)[free]
    scaled_bounds = [(None if a is None else a * m, None if b is None else b * m)
                     for (a, b), m in zip(bounds, mm, strict=True)]

    def scaled_energy(u: np.ndarray) -> tuple[float, np.ndarray]:
        e, g = energy(u / mm)
        return e, g / mm

    u = x[free] * mm
    if not any(e.loop for e in k.edges):  # a loop assembly hung with its loops open keeps SLSQP's path
        # bounds only: first our projected quasi-Newton, which settles a short chain (the demo, the mug hanger)
        # in tens of evaluations without importing SciPy's optimize (0.75 s, most of `ecofab hacks solve
        # demo.fabhal`); a long chain whose connectors keep meeting their bounds goes on with SLSQP from there
        lo_u = np.array([-np.inf if a is None else a for a, _ in scaled_bounds])
        hi_u = np.array([np.inf if b is None else b for _, b in scaled_bounds])
        u, converged = _minimize_in_box(scaled_energy, np.clip(u, lo_u, hi_u), lo_u, hi_u)
        if converged:
            return _relax_outcome(k, x, free, np.clip(u / mm, lo[free], hi[free]), energy, movable, scale,
                                  np.zeros(0, dtype=int), False)

    from scipy.optimize import minimize  # lazily: the command line starts in a fraction of a second

    # Short rounds, the independent loop rows chosen again at each round's start: with one choice for the
    # whole run SLSQP reached the bird feeder's equilibrium in 50 evaluations and then spent 2 300 more
    # without ever stopping (the rows chosen at the start grow dependent as the assembly moves)
    e_now = scaled_energy(u)[0]
    rows = np.zeros(0, dtype=int)
    for _ in range(RELAX_ROUNDS):
        rows = _independent_loop_rows(k, full(u / mm), free) if has_loops else np.zeros(0, dtype=int)
        cons = []
        if len(rows):
            cons = [{"type": "eq", "fun": (lambda v, rows=rows: k.loop_residual(full(v / mm))[0][rows]),
                     "jac": (lambda v, rows=rows: k.loop_residual(full(v / mm), True)[1][rows][:, free] / mm)}]  # type: ignore[index]
        r = minimize(scaled_energy, u, jac=True, method="SLSQP", bounds=scaled_bounds, constraints=cons,
                     options={"maxiter": RELAX_ROUND_ITER, "ftol": 1e-8})
        u_new = np.clip(r.x / mm, lo[free], hi[free]) * mm
        if has_loops:  # the next round starts on the loops
            closed = _close_loops(k, full(u_new / mm), free)
            if np.abs(k.loop_residual(closed)[0]).max() <= LOOP_TOLERANCE_MM:
                u_new = closed[free] * mm
        e_new = scaled_energy(u_new)[0]
        gain = e_now - e_new
        u, e_now = u_new, e_new
        if r.status == 0 or abs(gain) <= RELAX_ENERGY_TOL_MM:
            break
    return _relax_outcome(k, x, free, np.clip(u / mm, lo[free], hi[free]), energy, movable, scale, rows, has_loops)


def _relax_outcome(k: Kinematics, x: np.ndarray, free: np.ndarray, y: np.ndarray,
                   energy: Callable[[np.ndarray], tuple[float, np.ndarray]], movable: list[str], scale: float,
                   rows: np.ndarray, has_loops: bool) -> tuple[np.ndarray, dict[int, tuple[float, str]]]:
    """The relaxed free parameters y: loops closed exactly again, and the outward slope of every parameter
    that rests on a bound it could slide off (see _relax_once)."""
    lo, hi = _bounds(k)

    def full(v: np.ndarray) -> np.ndarray:
        z = x.copy()
        z[free] = v
        return z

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
    _, jac = k.poses(z, True)
    # the parameters resting on a bound they could slide off, with the sign that makes their force outward
    # and the weight they carry times their travel (force per unit → slope)
    resting: list[tuple[int, int, float, float, str]] = []  # (j in free, i, sign, carried × travel, name)
    stops = np.zeros(len(y), dtype=bool)  # on a bound that holds whatever pushes it (a stop, a closed end)
    for j, i in enumerate(np.flatnonzero(free)):
        d = k.dofs[i]
        if d.kind == "unbounded":
            continue
        at_lo = z[i] <= d.lo + ON_STOP_FRACTION * max(1.0, d.hi - d.lo)
        at_hi = z[i] >= d.hi - ON_STOP_FRACTION * max(1.0, d.hi - d.lo)
        if not (at_lo or at_hi):
            continue
        if d.name == "phi":
            stops[j] = True  # a tilt rests on its stop
            continue
        side = k.dof_owner(i)  # type: ignore[arg-type]
        carried = sum(k.nodes[n].mass for n in movable if np.abs(jac[n][i]).max() > 1e-12) / scale
        if carried > 0:
            weight = carried * _travel_mm(k.nodes[side[0]].prims[side[1]], d)
            resting.append((j, int(i), 1.0 if at_lo else -1.0, weight, f"{side[0]}.{side[1]} ({d.name})"))
        else:
            stops[j] = True
    if len(rows):
        # the force on each parameter after the loops take their share: ∇E − Jᵀλ. With loops the assembly is
        # statically indeterminate (two chains on one hoop): many λ balance it, and the least-norm one let a
        # chain pull its neighbour off. It stands if SOME λ balances every free parameter and leaves each
        # resting one within friction — a small LP (seed 4.2.4's fall-off test, made exact for loops)
        jl = k.loop_residual(z, True)[1][rows][:, free]  # type: ignore[index]
        lam = _balancing_multipliers(jl, grad, resting, stops)
        grad = grad - jl.T @ lam
    slopes: dict[int, tuple[float, str]] = {}
    for j, i, sign, weight, name in resting:  # type: ignore[assignment]
        outward = sign * grad[j]
        if outward > 0:
            slopes[i] = (outward / weight, name)  # type: ignore[index]
    return z, slopes


def _minimize_in_box(fun: Callable[[np.ndarray], tuple[float, np.ndarray]], u0: np.ndarray, lo: np.ndarray,
                     hi: np.ndarray, max_evals: int = BOX_MAX_EVALS, gtol: float = 1e-7,
                     ftol: float = 1e-10) -> tuple[np.ndarray, bool]:
    """Minimise fun (value, gradient) over the box [lo, hi]: BFGS on the parameters off their bounds (the
    active set: on a bound and pushed outward), a projected Armijo line search. Variables in mm of travel.
    Returns the point and whether it converged within ``max_evals`` evaluations."""
    u = np.clip(np.asarray(u0, dtype=float), lo, hi)
    e, g = fun(u)
    n = len(u)
    h_inv = np.eye(n)
    last_active = np.zeros(n, dtype=bool)
    evals = 1
    while evals < max_evals:
        on_lo, on_hi = u <= lo + BOX_STOP_EPS, u >= hi - BOX_STOP_EPS
        active = (on_lo & (g > 0)) | (on_hi & (g < 0))
        free = ~active
        if (active != last_active).any():  # another face of the box: the curvature model starts again
            h_inv = np.eye(n)
            last_active = active
        if np.max(np.abs(g[free]), initial=0.0) <= gtol:
            return u, True
        d = np.zeros(n)
        d[free] = -(h_inv[np.ix_(free, free)] @ g[free])
        if d @ g >= 0:  # not a descent direction: start the curvature model again
            h_inv = np.eye(n)
            d = np.where(free, -g, 0.0)
        step, accepted = 1.0, False
        while step > 1e-12:
            u_new = np.clip(u + step * d, lo, hi)
            e_new, g_new = fun(u_new)
            evals += 1
            if e_new <= e + WOLFE_C1 * float(g @ (u_new - u)):
                accepted = True
                break
            step *= 0.5
        if not accepted:
            return u, True  # no descent left along the projected path
        s_vec, y_vec = u_new - u, g_new - g
        sy = float(s_vec @ y_vec)
        gain = e - e_new
        u, e, g = u_new, e_new, g_new
        if sy > 1e-12:
            rho = 1.0 / sy
            v = np.eye(n) - rho * np.outer(s_vec, y_vec)
            h_inv = v @ h_inv @ v.T + rho * np.outer(s_vec, s_vec)
        if gain <= ftol * (1.0 + abs(e)):
            return u, True
    return u, False


def _balancing_multipliers(jl: np.ndarray, grad: np.ndarray, resting: list[tuple[int, int, float, float, str]],
                           stops: np.ndarray) -> np.ndarray:
    """Loop forces λ (one per independent loop row) that balance ∇E on every parameter that is off its bounds
    (to a tolerance: the relaxation ends near, not exactly at, equilibrium) and push each resting parameter
    outward as little as possible beyond friction. Least squares on the free parameters when the LP fails."""
    n_rows = jl.shape[0]
    inside = np.ones(len(grad), dtype=bool)
    inside[[j for j, *_ in resting]] = False
    inside &= ~stops
    fallback = (np.linalg.lstsq(jl[:, inside].T, grad[inside], rcond=None)[0] if inside.any()
                else np.zeros(n_rows))
    if not resting:
        return fallback
    from scipy.optimize import linprog

    m = len(resting)
    jt = jl.T  # (free params, rows)
    for slack in (1e-3, 1e-2, 1e-1):
        eps = 1e-6 + slack * float(np.abs(grad).max(initial=0.0))
        a_ub, b_ub = [], []
        for j in np.flatnonzero(inside):
            a_ub += [np.concatenate([jt[j], np.zeros(m)]), np.concatenate([-jt[j], np.zeros(m)])]
            b_ub += [grad[j] + eps, -grad[j] + eps]
        for c, (j, _, sign, weight, _) in enumerate(resting):  # type: ignore[assignment]
            row = np.concatenate([-sign * jt[j], np.zeros(m)])
            row[n_rows + c] = -1.0
            a_ub.append(row)
            b_ub.append(FRICTION * weight - sign * grad[j])
        cost = np.concatenate([np.zeros(n_rows), [1.0 / w for *_, w, _ in resting]])
        res = linprog(cost, A_ub=np.array(a_ub), b_ub=np.array(b_ub),
                      bounds=[(None, None)] * n_rows + [(0, None)] * m, method="highs")
        if res.status == 0:
            return res.x[:n_rows]
    return fallback


def _mm_per_unit(k: Kinematics) -> np.ndarray:
    """How far (mm) each connection parameter moves its connector per unit: the solver's variable scale."""
    cached = k.__dict__.get("_mm_per_unit")
    if cached is None:
        cached = np.array([max(_travel_mm(k.nodes[p].prims[n], d), MIN_TRAVEL_MM)
                           for d, (p, n) in ((d, k.dof_owner(i)) for i, d in enumerate(k.dofs))])
        k.__dict__["_mm_per_unit"] = cached
    return cached


def _independent_loop_rows(k: Kinematics, x: np.ndarray, free: np.ndarray) -> np.ndarray:
    """Indices of loop-residual rows that are independent at x over the free parameters (QR with column
    pivoting of Jᵀ). The 12 rows per loop repeat themselves (9 rotation entries hold 3 angles; a fixed joint
    leaves fewer freedoms than equations): SLSQP refuses such a set as singular, a subset it accepts."""
    j = k.loop_residual(x, True)[1][:, free]  # type: ignore[index]
    if not j.size:
        return np.zeros(0, dtype=int)
    from scipy.linalg import qr

    _, r, piv = qr(j.T, pivoting=True, mode="economic")
    d = np.abs(np.diag(r))
    rank = int((d > QR_RANK_RTOL * d[0]).sum()) if len(d) and d[0] > 0 else 0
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
