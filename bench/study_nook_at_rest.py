"""A study, not a benchmark: can the reading nook's hoop rest on the seed's target? (issue 32, stop 51)

Prints the figures of backend/ecofab/hacks/gallery/README.md's reading-nook paragraph:
1. the seed's designed pose (both rod chains through the same points) and where it rests when let go;
2. the rod chains set apart by hand (S-hooks 150–300 mm apart on the rod, chain ends 30–60° either side on the
   hoop) and where that rests: level, stable, off the target;
3. a Gauss–Newton on the maker's settings through rest poses (each step predicted by the rest pose's implicit
   derivative, then let go) towards the seed's target from those — it stalls far from it; and towards a target
   that is a rest pose (one of the set-apart ones), which it reaches.

The settings fit is the solver's own since stop 52 (``rest.fit_settings``, used after ``rest.set_apart``); the
figures are those of the gallery README's reading-nook paragraph (the seed's target, which the program no longer
uses: it is restored here). Run: ``.venv/bin/python
bench/study_nook_at_rest.py`` (about a minute and a half of CPU).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

import ecofab  # noqa: F401  (the product's thread settings)
from ecofab.hacks.fabhal import parse_program
from ecofab.hacks.kinematics import Kinematics
from ecofab.hacks.rest import fit_settings, maker_set, settle, stable
from ecofab.hacks.solve import _close_loops, _errors, solve
from ecofab.hacks.transforms import matrix_to_euler_xyz

NOOK = Path(__file__).resolve().parents[1] / "backend" / "ecofab" / "hacks" / "gallery" / "reading_nook.fabhal"
SEED_FRAME = "Frame([0, -550, 940], [0, -80, 90])"
#: the program's own target since stop 52 (where the canopy hangs with its chains apart)
PROGRAM_FRAME = "Frame([54.1, -525.9, 969.4], [106.1, -75.0, 84.2])"


def hoop(k: Kinematics, x: np.ndarray) -> str:
    w = k.poses(x)[0]["hoop"]
    tilt = np.degrees(np.arccos(abs(w[2, 0])))
    _, pos, ang = _errors(k, x)
    return f"{pos:6.1f} mm / {ang:5.1f}° from the target; hoop at {np.round(w[:3, 3], 0)}, {tilt:4.1f}° from level"


def main() -> None:
    t0 = time.process_time()
    text = NOOK.read_text()
    assert PROGRAM_FRAME in text, "the nook's target moved: update PROGRAM_FRAME"
    text = text.replace(PROGRAM_FRAME, SEED_FRAME)  # the seed's target, which this study is about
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
