"""The pose a fixture holds when it is let go: which unknowns the maker sets and which gravity decides, the
rest pose for a choice of the first, that choice fitted so the rest pose meets the target, a push test of
stability, and which connections must be fixed when no choice holds the target.

A maker sets where a hook sits along a rod, a clip's position, where an object stands on a surface and how
it is turned there, and every parameter of a fixed (glued, taped) connection: friction or glue keep them.
Gravity decides the rest: a hook's swing, where a ring rolls in a hook, a tube's turn on a rod. The rest pose
is the minimum of the potential energy over gravity's unknowns with the maker's held (``solve._relax``). A
held position along a rod or surface stays only if the slope there is gentler than static friction
(``solve.FRICTION``); steeper, it slides, and the rest pose is found again with it free.

Millimetres, degrees, grams.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .kinematics import Kinematics
from .tolerances import BOX_STOP_EPS, MIN_TOLERANCE, ON_STOP_FRACTION

__all__ = ["APART_FRACTION", "FIX_SEARCH_SETTLES", "PUSH_MM", "REST_FIT_ROUNDS", "SETTINGS_FIT_STEPS", "Rest",
           "fit_settings", "fix_set", "glued_by_program", "maker_set", "mean_height", "rest_fit", "rest_sensitivity",
           "set_apart", "settle", "stable"]

#: rounds (each one fit of the maker's settings and one rest pose) the fit at rest may take from one start: a
#: work budget, not a time
REST_FIT_ROUNDS = 3
#: evaluations of one fit at equilibrium, and the slope evaluations its Jacobians may take (a work budget: a
#: Jacobian is one slope evaluation per unknown, and the reading nook's 65 spent 90 of its 125 CPU s there)
EQUILIBRIUM_NFEV = 400
EQUILIBRIUM_SLOPE_EVALS = 8000
#: a slope (height lost per mm of travel) weighs as this many millimetres of target error in that fit
EQUILIBRIUM_MM = 200.0
#: the forward-difference step of the slopes' Jacobian (box-mapped parameters, radians of the sine map)
FD_STEP = 1e-6
#: settles the search for connections to fix may use; beyond it every connection that moves is named
FIX_SEARCH_SETTLES = 16
#: the push of the stability test, as millimetres of travel on each of gravity's unknowns
PUSH_MM = 1.0
#: a pushed fixture that settles this much lower (mean height of its parts, mm) was not at rest: well above the
#: relaxation's own stopping tolerance (solve.RELAX_ENERGY_TOL_MM)
SETTLE_NOISE_MM = 0.1
#: two held connections on one host closer than this (mm along it) are in one place: no one can build that
COINCIDENT_MM = 5.0
#: how far ``set_apart`` spreads coincident connections: this fraction of the host's range between neighbours
#: (a fifth of a 1.5 m curtain rod is 300 mm; round a ring, 72°)
APART_FRACTION = 0.2
#: Gauss–Newton steps of ``fit_settings`` (each one rest-pose sensitivity and at most SETTINGS_FIT_TRIALS
#: let-gos): a work budget
SETTINGS_FIT_STEPS = 12
SETTINGS_FIT_TRIALS = 5
#: the longest change of one setting in one step (mm of travel): beyond it the linear prediction is not trusted
SETTINGS_STEP_MM = 30.0


def maker_set(k: Kinematics) -> np.ndarray:
    """``(n,)`` bool: the connection parameters a maker sets (held by friction or glue at rest).

    Positions along a host (rod, tube, edge, surface: the ``spacing`` parameters), an object's turn on a
    surface (``spin``), a clip's parameters and its partner's, and every parameter of a fixed joint.
    """
    held = np.zeros(len(k.dofs), dtype=bool)
    for i, d in enumerate(k.dofs):
        if d.spacing:
            held[i] = True
        elif d.name == "spin":
            part, prim = k.dof_owner(i)
            held[i] = k.nodes[part].prims[prim].type == "Surface"
    return held | glued_by_program(k)


def glued_by_program(k: Kinematics) -> np.ndarray:
    """``(n,)`` bool: the parameters the program holds whatever the slope: both sides of a fixed joint, and of a
    clip's connection (a clip holds by its spring)."""
    glued = np.zeros(len(k.dofs), dtype=bool)
    for e in k.edges:
        if e.fixed_joint or any(k.nodes[end[0]].prims[end[1]].type == "Clip" for end in (e.first, e.second)):
            glued[e.sl_first] = glued[e.sl_second] = True
    return glued


@dataclass
class Rest:
    """A rest pose: parameters ``x`` (n,), what fell off, which held settings slid, whether every loop closed."""

    x: np.ndarray
    fell: list[str]
    slid: list[int] = field(default_factory=list)
    closed: bool = True

    @property
    def holds(self) -> bool:
        return not self.fell and self.closed


def _held_slopes(k: Kinematics, x: np.ndarray, held: np.ndarray) -> dict[int, float]:
    """Slope (height lost per mm of travel in the direction x grows: negative downhill the other way) along each
    held position parameter at x, after the loops take their share of the load (least-squares loop forces
    balancing the free parameters)."""
    from .solve import _independent_loop_rows, _mm_per_unit

    movable = [n for n, node in k.nodes.items() if not node.fixed and node.mass > 0]
    if not movable:
        return {}
    scale = max(sum(k.nodes[n].mass for n in movable), 1.0)
    _, grad = k.gravity(x, movable)
    grad = grad / scale
    if any(e.loop for e in k.edges):
        rows = _independent_loop_rows(k, x, np.ones(len(x), dtype=bool))
        if len(rows):
            jl = k.loop_residual(x, True)[1][rows]  # type: ignore[index]
            free = ~held
            lam = np.linalg.lstsq(jl[:, free].T, grad[free], rcond=None)[0] if free.any() else np.zeros(len(rows))
            grad = grad - jl.T @ lam
    mm = _mm_per_unit(k)
    return {int(i): float(-grad[i] / mm[i]) for i in np.flatnonzero(held) if k.dofs[i].spacing}


def _against_stop(k: Kinematics, x: np.ndarray, i: int, downhill: float) -> bool:
    """True when x[i] rests on a stop of its range (a clamped end) and its slope ``downhill`` (height lost per
    mm as x[i] grows) pushes it into that stop: let slide, it would not move."""
    d = k.dofs[i]
    if d.kind != "clamped":
        return False
    eps = ON_STOP_FRACTION * max(1.0, d.hi - d.lo)
    return (x[i] >= d.hi - eps and downhill > 0) or (x[i] <= d.lo + eps and downhill < 0)


def settle(k: Kinematics, x: np.ndarray, held: np.ndarray, glued: np.ndarray | None = None) -> Rest:
    """The rest pose from x with the ``held`` parameters kept: gravity's unknowns at their energy minimum,
    loops closed. A held position on a slope steeper than friction is let slide, and the pose found again,
    unless it is ``glued`` (a connection the answer says to fix)."""
    from .solve import FRICTION, LOOP_TOLERANCE_MM, _relax

    held = held.copy()
    by_program = glued_by_program(k)
    slid: list[int] = []
    has_loops = any(e.loop for e in k.edges)
    for _ in range(3):
        z, fell = _relax(k, x, hold=held)
        closed = not has_loops or float(np.abs(k.loop_residual(z)[0]).max()) <= 20 * LOOP_TOLERANCE_MM
        # a held place already against its stop, pushed into it, stays where it is: no second rest pose for it
        # (the nook's turnbuckle on the end of the wall hook: every let-go of the nook was two rest poses)
        steep = [i for i, s in _held_slopes(k, z, held).items()
                 if abs(s) > FRICTION and not by_program[i] and not (glued is not None and glued[i])
                 and not _against_stop(k, z, i, s)]
        if not steep or fell:
            return Rest(z, fell, slid, closed)
        held[steep] = False
        slid += steep
        x = z
    return Rest(z, fell, slid, closed)


def _target_rows(k: Kinematics, x: np.ndarray, tol_mm: float, tol_deg: float) -> np.ndarray:
    """The target residual scaled so that 1 is the tolerance (position rows by tol_mm, rotation rows by the
    chord the angle tolerance makes at ROTATION_SCALE_MM)."""
    from .kinematics import ROTATION_SCALE_MM

    t, _ = k.target_residual(x)
    chord = ROTATION_SCALE_MM * 2 * np.sin(np.radians(max(tol_deg, MIN_TOLERANCE)) / 2)
    return np.concatenate([t[:3] / max(tol_mm, MIN_TOLERANCE), t[3:] / chord])


def _fit_at_equilibrium(k: Kinematics, rest: Rest, held: np.ndarray, max_nfev: int = EQUILIBRIUM_NFEV
                        ) -> np.ndarray:
    """Step 1 with the rest condition as residuals: Levenberg–Marquardt over every parameter on [target,
    LOOP_WEIGHT·loops, EQUILIBRIUM_MM·slopes], the slopes being the potential's gradient along each of gravity's
    unknowns after the loops take their share (height lost per mm of travel: zero at rest). A zero residual is a
    rest pose on the target; the maker's settings, and the directions gravity leaves neutral (a hook chain's
    turn about the vertical), are what it moves to get there. Gravity's unknowns resting on a stop at the start
    keep resting there. The slope rows' Jacobian by forward differences; the rest analytic."""
    from .solve import LOOP_WEIGHT, _BoxMap, _independent_loop_rows, _lm, _mm_per_unit, _wrap

    movable_parts = [n for n, node in k.nodes.items() if not node.fixed and node.mass > 0]
    if not movable_parts:
        return rest.x
    scale = max(sum(k.nodes[n].mass for n in movable_parts), 1.0)
    mm = _mm_per_unit(k)
    box = _BoxMap(k)
    x0 = rest.x
    on_stop = np.array([d.kind != "unbounded" and (x0[i] <= d.lo + ON_STOP_FRACTION * max(1.0, d.hi - d.lo)
                                                    or x0[i] >= d.hi - ON_STOP_FRACTION * max(1.0, d.hi - d.lo))
                        for i, d in enumerate(k.dofs)], dtype=bool)
    gravity_rows = ~held & ~on_stop
    has_loops = any(e.loop for e in k.edges)
    rows = _independent_loop_rows(k, x0, ~held) if has_loops else np.zeros(0, dtype=int)
    n = len(x0)

    def slopes(x: np.ndarray) -> np.ndarray:
        _, g = k.gravity(x, movable_parts)
        g = g / scale
        if len(rows):
            jl = k.loop_residual(x, True)[1][rows]  # type: ignore[index]
            lam = np.linalg.lstsq(jl[:, gravity_rows].T, g[gravity_rows], rcond=None)[0]
            g = g - jl.T @ lam
        return EQUILIBRIUM_MM * (g / mm)[gravity_rows]

    def fun(z: np.ndarray) -> np.ndarray:
        x = box.x(z)
        r = np.concatenate([k.target_residual(x)[0], LOOP_WEIGHT * k.loop_residual(x)[0], slopes(x)])
        return np.concatenate([r, np.zeros(max(0, n - len(r)))])

    def jac(z: np.ndarray) -> np.ndarray:
        x = box.x(z)
        d = box.dx_dz(z)
        jt = k.target_residual(x, True)[1] * d
        jl = LOOP_WEIGHT * k.loop_residual(x, True)[1] * d  # type: ignore[operator]
        s0 = slopes(x)
        js = np.zeros((len(s0), n))
        for j in range(n):
            zj = z.copy()
            zj[j] += FD_STEP
            js[:, j] = (slopes(box.x(zj)) - s0) / FD_STEP
        out = np.vstack([jt, jl, js])
        return np.vstack([out, np.zeros((max(0, n - len(out)), n))])

    z = _lm(fun, jac, box.z(x0), max_nfev=max(20, min(max_nfev, EQUILIBRIUM_SLOPE_EVALS // (n + 1))))
    return _wrap(k, box.x(z))


def rest_fit(k: Kinematics, rest: Rest, held: np.ndarray, tol_mm: float, tol_deg: float,
             rounds: int = REST_FIT_ROUNDS, designed: np.ndarray | None = None) -> Rest:
    """Choose the maker's settings (and the turns gravity leaves neutral) so that the rest pose meets the target:
    fit the target with the rest condition as residuals (``_fit_at_equilibrium``), then let go and find the rest
    pose again from there; again from that rest pose while it improves, at most ``rounds`` times. Returns the
    best rest pose that holds."""
    from .solve import _errors

    if k.target is None:
        return rest

    def cost(x: np.ndarray) -> float:
        _, pos, ang = _errors(k, x)
        return pos / tol_mm + ang / tol_deg

    best, best_cost = rest, cost(rest.x)
    cur = rest
    if designed is not None:
        # from the designed pose first: it is on the target, and the fit only has to bring it to rest there
        nxt = settle(k, _fit_at_equilibrium(k, Rest(designed, []), held), held)
        if nxt.holds and cost(nxt.x) < best_cost:
            best, best_cost, cur = nxt, cost(nxt.x), nxt
            if best_cost <= 0.5:
                return best
    for _ in range(rounds):
        nxt = settle(k, _fit_at_equilibrium(k, cur, held), held)
        c = cost(nxt.x)
        if not nxt.holds or c >= best_cost - 1e-3:
            break
        best, best_cost, cur = nxt, c, nxt
        if c <= 0.5:  # within half the tolerance: a further round moves nothing a maker can set
            break
    return best


def _positions_on(k: Kinematics, held: np.ndarray) -> dict[tuple[str, str], list[int]]:
    """Held one-dimensional places by the primitive they are places on: along a rod, tube or edge (``t``) or
    round a ring (its ``theta``), one per connection. A surface's place is two-dimensional and left out (which
    way to spread two objects on a shelf is the maker's to say)."""
    by_host: dict[tuple[str, str], list[int]] = {}
    for e in k.edges:
        for end, sl in ((e.first, e.sl_first), (e.second, e.sl_second)):
            prim = k.nodes[end[0]].prims[end[1]]
            if prim.type not in ("Rod", "Tube", "Edge", "Ring") or (prim.type == "Ring" and prim.variant == "Ctl"):
                continue
            for i in range(sl.start, sl.stop):
                d = k.dofs[i]
                place = d.spacing if prim.type != "Ring" else d.name == "theta"
                if place and held[i]:
                    by_host.setdefault(end, []).append(i)
                    break
    return by_host


def set_apart(k: Kinematics, x: np.ndarray, held: np.ndarray) -> np.ndarray | None:
    """The x given, with held connections that share one place on one host spread apart, loops closed again; None when
    no two are within COINCIDENT_MM.

    Step 1 leaves identical chains from identical defaults identical (the reading nook's two S-hooks at one
    point of the rod, both chain ends at one point of the hoop): a pose no one can build, and let go it hangs
    from fewer points than it has. Neighbours are set APART_FRACTION of the host's range apart about their
    mean, kept inside the range; the loops are closed again by gravity's unknowns and the spread places.
    """
    mm = _units(k)
    out = x.copy()
    spread: list[int] = []
    for idx in _positions_on(k, held).values():
        if len(idx) < 2:
            continue
        lo, hi = k.lo[idx[0]], k.hi[idx[0]]
        periodic = bool(k.unbounded[idx[0]])
        vals = out[idx]
        gaps = np.abs(vals[:, None] - vals[None, :])
        if periodic:
            gaps = np.minimum(gaps, (hi - lo) - gaps)
        close = (gaps * mm[idx[0]] < COINCIDENT_MM) & ~np.eye(len(idx), dtype=bool)
        group = [j for j in range(len(idx)) if close[j].any()]
        if len(group) < 2:
            continue
        step = APART_FRACTION * (hi - lo)
        centre = float(vals[group].mean())
        offsets = (np.arange(len(group)) - (len(group) - 1) / 2) * step
        new = centre + offsets
        if not periodic:  # keep the spread inside the host, away from its ends by half a step
            new += max(0.0, lo + step / 2 - new.min()) - max(0.0, new.max() - (hi - step / 2))
        for j, v in zip(group, new, strict=True):
            out[idx[j]] = v
            spread.append(idx[j])
    if not spread:
        return None
    from .solve import _close_loops, _wrap

    out = _wrap(k, out)
    if any(e.loop for e in k.edges):
        movable = ~held
        movable[spread] = True
        out = _close_loops(k, out, movable)
    return out


def _units(k: Kinematics) -> np.ndarray:
    from .solve import _mm_per_unit

    return _mm_per_unit(k)


def rest_sensitivity(k: Kinematics, x: np.ndarray, held: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """How the rest pose at x moves with the maker's settings: the implicit derivative of the equilibrium.

    At rest the loops are closed, L(x) = 0, and the potential's gradient along gravity's unknowns f is
    balanced by the loops' forces, (∇E − J_Lᵀλ)_f = 0. Differentiating both in the settings h gives the linear
    system solved here (least squares: loop rows are dependent at some poses).

    Parameters
    ----------
    k : Kinematics
    x : (n,) ndarray
        A rest pose (units of each parameter: ``k.dofs``).
    held : (n,) bool ndarray
        The maker's settings.

    Returns
    -------
    f : (nf,) int ndarray
        Gravity's unknowns (those not resting on a stop of their range).
    h : (nh,) int ndarray
        The settings.
    dxf_dh : (nf, nh) ndarray
        d x[f] / d x[h], in the parameters' own units.
    """
    movable = [n for n, node in k.nodes.items() if not node.fixed and node.mass > 0]
    scale = max(sum(k.nodes[n].mass for n in movable), 1.0)
    mm = _units(k)
    span = np.maximum(1.0, k.hi - k.lo)
    on_stop = ~k.unbounded & ((x <= k.lo + ON_STOP_FRACTION * span) | (x >= k.hi - ON_STOP_FRACTION * span))
    f, h = np.flatnonzero(~held & ~on_stop), np.flatnonzero(held)
    jl = k.loop_residual(x, True)[1]
    assert jl is not None
    g = k.gravity(x, movable)[1] / scale
    lam = np.linalg.lstsq(jl[:, f].T, g[f], rcond=None)[0] if len(jl) else np.zeros(0)

    def balance(y: np.ndarray) -> np.ndarray:
        jy = k.loop_residual(y, True)[1]
        assert jy is not None
        return ((k.gravity(y, movable)[1] / scale - jy.T @ lam) / mm)[f]

    b0, cols = balance(x), np.concatenate([f, h])
    jb = np.zeros((len(f), len(cols)))
    for c, j in enumerate(cols):
        y = x.copy()
        y[j] += FD_STEP
        jb[:, c] = (balance(y) - b0) / FD_STEP
    nl = len(jl)
    j_free = np.vstack([np.hstack([jl[:, f], np.zeros((nl, nl))]),
                        np.hstack([jb[:, :len(f)], -(jl.T / mm[:, None])[f]])])
    j_held = np.vstack([jl[:, h], jb[:, len(f):]])
    col = np.concatenate([mm[f], np.ones(nl)])
    return f, h, (-np.linalg.lstsq(j_free / col, j_held, rcond=1e-10)[0] / col[:, None])[:len(f)]


def fit_settings(k: Kinematics, rest: Rest, held: np.ndarray, tol_mm: float, tol_deg: float,
                 steps: int = SETTINGS_FIT_STEPS) -> Rest:
    """The maker's settings moved so that the rest pose meets the target: a damped Gauss–Newton whose steps are
    predicted through the rest pose (``rest_sensitivity``) and then let go (``settle``); a setting on an end of
    its range that a step would push beyond it sits that step out (without it, an S-hook's swing on its stop
    took every step). Returns the best rest pose that holds (``rest`` when no step improves).

    Unlike ``_fit_at_equilibrium`` it moves only the settings, so it cannot turn what gravity leaves neutral
    (a hook chain about the vertical); it stays well conditioned where that one's loop multipliers do not (the
    reading nook: every Levenberg–Marquardt step rejected there, 48.7 mm -> 0.2 mm in four steps here).
    """
    from .kinematics import ROTATION_SCALE_MM

    if k.target is None:
        return rest
    mm = _units(k)
    chord = ROTATION_SCALE_MM * 2 * np.sin(np.radians(max(tol_deg, MIN_TOLERANCE)) / 2)

    def scaled(x: np.ndarray) -> np.ndarray:
        t = k.target_residual(x)[0]
        return np.concatenate([t[:3] / max(tol_mm, MIN_TOLERANCE), t[3:] / chord])

    cur = rest
    r = scaled(cur.x)
    cost, mu, radius = float(r @ r), 1e-2, SETTINGS_STEP_MM
    for _ in range(steps):
        if cost <= 0.25:  # within half the tolerance
            break
        x = cur.x
        f, h, dxf = rest_sensitivity(k, x, held)
        if not len(h):
            break
        jt = k.target_residual(x, True)[1]
        assert jt is not None
        w = np.concatenate([np.full(3, 1 / max(tol_mm, MIN_TOLERANCE)), np.full(len(r) - 3, 1 / chord)])
        a = (jt[:, h] + jt[:, f] @ dxf) * w[:, None] / mm[h]
        norm = max(float(np.trace(a.T @ a)) / len(h), 1e-12)
        improved = False
        for _ in range(SETTINGS_FIT_TRIALS):
            active = np.ones(len(h), dtype=bool)
            step = np.zeros(len(h))
            for _ in range(3):
                step = np.zeros(len(h))
                aa = a[:, active]
                step[active] = -np.linalg.solve(aa.T @ aa + mu * norm * np.eye(int(active.sum())), aa.T @ r)
                out = ~k.unbounded[h] & (((x[h] <= k.lo[h] + BOX_STOP_EPS) & (step < 0))
                                         | ((x[h] >= k.hi[h] - BOX_STOP_EPS) & (step > 0)))
                if not out.any():
                    break
                active &= ~out
            longest = float(np.abs(step).max(initial=0.0))
            if longest < 0.01:
                break
            step *= min(1.0, radius / longest)
            y = x.copy()
            y[h] += step / mm[h]
            y[f] += dxf @ (step / mm[h])
            from .solve import _wrap

            nxt = settle(k, _wrap(k, y), held)
            rn = scaled(nxt.x)
            if nxt.holds and float(rn @ rn) < cost:
                cur, r, cost, improved = nxt, rn, float(rn @ rn), True
                mu, radius = max(mu / 3, 1e-6), min(SETTINGS_STEP_MM, 2 * radius)
                break
            # the rest pose did not follow the prediction that far: a shorter, more damped step (a larger damping
            # alone barely shortened the nook's steps along its stiff directions: four trials alike)
            mu, radius = mu * 4, min(radius, min(1.0, radius / longest) * longest) / 4
        if not improved:
            break
    return cur


def mean_height(k: Kinematics, x: np.ndarray) -> float:
    """The potential energy as the mass-weighted mean height of the movable parts' centres of mass (mm)."""
    movable = [n for n, node in k.nodes.items() if not node.fixed and node.mass > 0]
    if not movable:
        return 0.0
    return k.gravity(x, movable)[0] / max(sum(k.nodes[n].mass for n in movable), 1.0)


def stable(k: Kinematics, rest: Rest, held: np.ndarray, tol_mm: float, tol_deg: float, seed: int = 0,
           pushes: int = 3) -> bool:
    """Push gravity's unknowns PUSH_MM of travel each, in ``pushes`` directions (seeded), and let the fixture
    settle again. Stable when no push finds a lower rest: the mean height comes back to within SETTLE_NOISE_MM
    (an equilibrium that a push lets fall lower is not an answer). A neutral direction — a hook chain turning
    about the vertical, which gravity does not decide — stays where pushed at the same height: the maker sets
    it, as friction keeps it (the rest pose keeps its designed value), so it does not count against stability."""
    from .solve import _close_loops, _mm_per_unit, _wrap

    free = ~held
    if not free.any():
        return True
    e0 = mean_height(k, rest.x)
    mm = _mm_per_unit(k)
    rng = np.random.default_rng(seed + 104_729)
    has_loops = any(e.loop for e in k.edges)
    for _ in range(pushes):
        d = np.where(free, rng.choice([-1.0, 1.0], len(rest.x)) * PUSH_MM / mm, 0.0)
        x = _wrap(k, rest.x + d)
        if has_loops:
            x = _close_loops(k, x, free)
        back = settle(k, x, held)
        if not back.holds or mean_height(k, back.x) < e0 - SETTLE_NOISE_MM:
            return False
    return True


def fix_set(k: Kinematics, x_designed: np.ndarray, held: np.ndarray, within: Callable[[np.ndarray], bool],
            budget: int = FIX_SEARCH_SETTLES) -> tuple[list[int], Rest | None]:
    """The fewest connections (edge indices) whose gravity unknowns, fixed where the designed pose has them,
    make the rest pose meet the target: connections added in the order of how far they move on letting go,
    until it holds, then each dropped again if it still holds without it, within ``budget`` rest poses (out of it,
    every connection that moves is named). ([], None) when even that does not hold."""
    from .solve import _mm_per_unit

    free_rest = settle(k, x_designed, held)
    mm = _mm_per_unit(k)
    moved: list[tuple[float, int]] = []
    slid = np.zeros(len(held), dtype=bool)
    slid[free_rest.slid] = True
    for n, e in enumerate(k.edges):
        if e.fixed_joint:
            continue
        mask = np.zeros(len(x_designed), dtype=bool)
        mask[e.sl_first] = mask[e.sl_second] = True
        mask &= ~held | slid  # what gravity moves, and a setting that slid
        if mask.any():
            travel = float(np.abs((free_rest.x - x_designed)[mask] * mm[mask]).sum())
            moved.append((travel, n))
    order = [n for _, n in sorted(moved, key=lambda t: (-t[0], t[1]))]

    def glued_with(edges: list[int]) -> np.ndarray:
        g = np.zeros(len(held), dtype=bool)
        for n in edges:
            g[k.edges[n].sl_first] = g[k.edges[n].sl_second] = True
        return g

    def held_with(edges: list[int]) -> np.ndarray:
        return held | glued_with(edges)

    used = 0
    chosen: list[int] = []
    answer: Rest | None = None
    for n in order:
        chosen.append(n)
        used += 1
        if used >= budget:  # out of budget: every connection that moves, fixed (the designed pose, held rigid)
            chosen = list(order)
        r = settle(k, x_designed, held_with(chosen), glued=glued_with(chosen))
        if r.holds and within(r.x):
            answer = r
            break
        if used >= budget:
            return [], None
    if answer is None:
        return [], None
    for n in list(chosen):
        if used >= budget:
            break
        trial = [m for m in chosen if m != n]
        used += 1
        r = settle(k, x_designed, held_with(trial), glued=glued_with(trial))
        if r.holds and within(r.x):
            chosen, answer = trial, r
    return sorted(chosen), answer
