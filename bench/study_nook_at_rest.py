"""A study, not a benchmark: can the reading nook's hoop rest on the seed's target? (issue 32, stop 51)

Prints the figures of backend/ecofab/hacks/gallery/README.md's reading-nook paragraph:
1. the seed's designed pose (both rod chains through the same points) and where it rests when let go;
2. the rod chains set apart by hand (S-hooks 150–300 mm apart on the rod, chain ends 30–60° either side on the
   hoop) and where that rests: level, stable, off the target;
3. a Gauss–Newton on the maker's settings through rest poses (each step predicted by the rest pose's implicit
   derivative, then let go) towards the seed's target from those — it stalls far from it; and towards a target
   that is a rest pose (one of the set-apart ones), which it reaches.

The settings fit here is not in the solver: it cannot turn what gravity leaves neutral (a chain's turn about the
vertical), which the solver's fit at equilibrium can (the demo needs that), and on the gallery it only added CPU.
It is kept here, with the measurements, for whoever takes issue 32 on. Run: ``.venv/bin/python
bench/study_nook_at_rest.py`` (about a minute and a half of CPU).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

import ecofab  # noqa: F401  (the product's thread settings)
from ecofab.hacks.fabhal import parse_program
from ecofab.hacks.kinematics import ROTATION_SCALE_MM, Kinematics
from ecofab.hacks.rest import Rest, maker_set, settle, stable
from ecofab.hacks.solve import _close_loops, _errors, _mm_per_unit, _wrap, solve
from ecofab.hacks.transforms import matrix_to_euler_xyz

NOOK = Path(__file__).resolve().parents[1] / "backend" / "ecofab" / "hacks" / "gallery" / "reading_nook.fabhal"
SEED_FRAME = "Frame([0, -550, 940], [0, -80, 90])"


def weights(n: int, tol_mm: float, tol_deg: float) -> np.ndarray:
    chord = ROTATION_SCALE_MM * 2 * np.sin(np.radians(tol_deg) / 2)
    return np.concatenate([np.full(3, 1 / tol_mm), np.full(n - 3, 1 / chord)])


def rest_sensitivity(k: Kinematics, x: np.ndarray, held: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(f, h, dxf/dh) at rest x: the implicit derivative of the equilibrium L(x) = 0, (∇E − J_Lᵀλ)_f = 0."""
    movable = [n for n, node in k.nodes.items() if not node.fixed and node.mass > 0]
    scale = max(sum(k.nodes[n].mass for n in movable), 1.0)
    mm = _mm_per_unit(k)
    span = np.maximum(1.0, k.hi - k.lo)
    on_stop = ~k.unbounded & ((x <= k.lo + 1e-6 * span) | (x >= k.hi - 1e-6 * span))
    f, h = np.flatnonzero(~held & ~on_stop), np.flatnonzero(held)
    jl = k.loop_residual(x, True)[1]
    g = k.gravity(x, movable)[1] / scale
    lam = np.linalg.lstsq(jl[:, f].T, g[f], rcond=None)[0]

    def balance(y: np.ndarray) -> np.ndarray:
        return ((k.gravity(y, movable)[1] / scale - k.loop_residual(y, True)[1].T @ lam) / mm)[f]

    b0, cols = balance(x), np.concatenate([f, h])
    jb = np.zeros((len(f), len(cols)))
    for c, j in enumerate(cols):
        y = x.copy()
        y[j] += 1e-6
        jb[:, c] = (balance(y) - b0) / 1e-6
    nl = len(jl)
    j_free = np.vstack([np.hstack([jl[:, f], np.zeros((nl, nl))]),
                        np.hstack([jb[:, :len(f)], -(jl.T / mm[:, None])[f]])])
    j_held = np.vstack([jl[:, h], jb[:, len(f):]])
    col = np.concatenate([mm[f], np.ones(nl)])
    return f, h, (-np.linalg.lstsq(j_free / col, j_held, rcond=1e-10)[0] / col[:, None])[:len(f)]


def fit_settings(k: Kinematics, rest: Rest, held: np.ndarray, tol_mm: float, tol_deg: float,
                 iterations: int = 12) -> Rest:
    """Damped Gauss–Newton on the held settings; every trial is let go (settle); settings on an end of their
    range that a step would push beyond it are left out of that step."""
    mm = _mm_per_unit(k)
    cur = rest
    r = k.target_residual(cur.x)[0] * weights(6, tol_mm, tol_deg)
    cost, mu = float(r @ r), 1e-2
    for _ in range(iterations):
        if cost <= 0.25:
            break
        x = cur.x
        f, h, dxf = rest_sensitivity(k, x, held)
        jt = k.target_residual(x, True)[1]
        a = (jt[:, h] + jt[:, f] @ dxf) * weights(6, tol_mm, tol_deg)[:, None] / mm[h]
        norm = max(float(np.trace(a.T @ a)) / len(h), 1e-12)
        improved = False
        for _ in range(5):
            active = np.ones(len(h), dtype=bool)
            for _ in range(3):
                step = np.zeros(len(h))
                aa = a[:, active]
                step[active] = -np.linalg.solve(aa.T @ aa + mu * norm * np.eye(int(active.sum())), aa.T @ r)
                out = ~k.unbounded[h] & (((x[h] <= k.lo[h] + 1e-9) & (step < 0))
                                         | ((x[h] >= k.hi[h] - 1e-9) & (step > 0)))
                if not out.any():
                    break
                active &= ~out
            longest = float(np.abs(step).max(initial=0.0))
            if longest < 0.01:
                break
            step *= min(1.0, 30.0 / longest)
            y = x.copy()
            y[h] += step / mm[h]
            y[f] += dxf @ (step / mm[h])
            nxt = settle(k, _wrap(k, y), held)
            rn = k.target_residual(nxt.x)[0] * weights(6, tol_mm, tol_deg)
            if nxt.holds and float(rn @ rn) < cost:
                cur, r, cost, mu, improved = nxt, rn, float(rn @ rn), max(mu / 3, 1e-6), True
                break
            mu *= 4
        if not improved:
            break
    return cur


def hoop(k: Kinematics, x: np.ndarray) -> str:
    w = k.poses(x)[0]["hoop"]
    tilt = np.degrees(np.arccos(abs(w[2, 0])))
    _, pos, ang = _errors(k, x)
    return f"{pos:6.1f} mm / {ang:5.1f}° from the target; hoop at {np.round(w[:3, 3], 0)}, {tilt:4.1f}° from level"


def main() -> None:
    t0 = time.process_time()
    text = NOOK.read_text()
    k = Kinematics(parse_program(text))
    held = maker_set(k)
    held[44] = False  # the turnbuckle's place on the wall hook slides to its end (slope beyond friction)
    designed = solve(k, relax=False).x
    rod, ends = [0, 22], [57, 61]  # the two S-hooks' places on the rod; the two chain ends' places on the hoop
    print(f"designed: {hoop(k, designed)}; S-hooks at t = {np.round(designed[rod], 3)}, "
          f"chain ends at {np.round(designed[ends], 1)}°")
    print(f"let go:   {hoop(k, settle(k, designed, held).x)}")
    apart = {}
    for dt, dth in [(0.05, 30), (0.075, 45), (0.1, 60)]:
        x = designed.copy()
        x[rod] += [-dt, dt]
        x[ends] += [-dth, dth]
        movable = ~maker_set(k)
        movable[rod + ends] = True
        r = settle(k, _close_loops(k, x, movable), held)
        apart[dth] = r
        print(f"apart {2 * dt * 1500:.0f} mm / ±{dth}°: {hoop(k, r.x)}; stable: {stable(k, r, held, 1, 5)}")
    for dth, r in apart.items():
        fit = fit_settings(k, r, held, 1, 5)
        print(f"settings fitted to the seed's target from ±{dth}°: {hoop(k, fit.x)}")
    # a target that is a rest pose (the ±60° one): the fit reaches it from the ±30° one
    w = k.poses(apart[60].x)[0]["hoop"]
    frame = (f"Frame({[float(round(v, 1)) for v in w[:3, 3]]}, "
             f"{[float(round(v, 1)) for v in matrix_to_euler_xyz(w)]})")
    k2 = Kinematics(parse_program(text.replace(SEED_FRAME, frame)))
    fit = fit_settings(k2, apart[30], held, 1, 5)
    print(f"settings fitted to a rest pose ({frame}) from ±30°: {hoop(k2, fit.x)}")
    print(f"CPU {time.process_time() - t0:.1f} s")


if __name__ == "__main__":
    main()
