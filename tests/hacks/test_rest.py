"""Issue 32: a solve is judged at rest — where the fixture hangs when let go — not on its designed pose.

Each check is made independently of the solver's own relaxation: the rest pose is re-settled here with SciPy's
L-BFGS-B on the potential energy (Σ grams × height of each centre of mass, from the kinematic chain's poses),
its slopes are taken by central differences of that energy, and the target error is measured again from the
poses. A connection the answer says to fix is fixed in the program text, as a maker would write it.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import minimize

from ecofab.hacks.fabhal import parse_program
from ecofab.hacks.kinematics import Kinematics
from ecofab.hacks.rest import maker_set
from ecofab.hacks.solve import solve

GALLERY = Path(__file__).resolve().parents[2] / "backend" / "ecofab" / "hacks" / "gallery"
FIXTURES = Path(__file__).resolve().parent.parent / "fixtures" / "hacks"
RUN = [sys.executable, "-m", "ecofab.cli", "hacks"]


def _energy(k: Kinematics, x: np.ndarray) -> float:
    """Σ grams × height (mm) of every movable part's centre of mass, from the poses alone."""
    pose, _ = k.poses(x)
    return float(sum(n.mass * (pose[pid] @ np.append(n.com, 1.0))[2] for pid, n in k.nodes.items() if not n.fixed))


def _free(k: Kinematics, x: np.ndarray) -> np.ndarray:
    """Gravity's unknowns that are off their bounds (a part resting on a stop need not be level there)."""
    held = maker_set(k)
    off = np.array([d.kind == "unbounded" or (d.lo + 1e-3 * (d.hi - d.lo) < x[i] < d.hi - 1e-3 * (d.hi - d.lo))
                    for i, d in enumerate(k.dofs)])
    return ~held & off


def _resettle(k: Kinematics, x: np.ndarray, push: np.ndarray | None = None,
              also_held: np.ndarray | None = None) -> np.ndarray:
    """The rest pose again from x (+ push), by L-BFGS-B over gravity's unknowns, the maker's settings held (and
    ``also_held``)."""
    free = ~maker_set(k) & (True if also_held is None else ~also_held)
    start = x.copy()
    if push is not None:
        start[free] += push[free]

    def e(y: np.ndarray) -> float:
        z = x.copy()
        z[free] = y
        return _energy(k, z) / 1000.0

    lo = np.where(k.unbounded, -np.inf, k.lo)[free]
    hi = np.where(k.unbounded, np.inf, k.hi)[free]
    r = minimize(e, np.clip(start[free], lo, hi), method="L-BFGS-B", bounds=list(zip(lo, hi, strict=True)),
                 options={"ftol": 1e-14, "gtol": 1e-10, "maxiter": 2000})
    out = x.copy()
    out[free] = r.x
    return out


def _target_error(k: Kinematics, x: np.ndarray) -> tuple[float, float]:
    """mm and degrees of the end primitive from the target (orientation up to its symmetry, as the solver's)."""
    t, _ = k.target_residual(x)
    pos = float(np.linalg.norm(t[:3]))
    chord = float(np.linalg.norm(t[3:])) / 20.0
    half = 2.0 if len(t) == 6 else 2 * np.sqrt(2)
    return pos, float(np.degrees(2 * np.arcsin(min(1.0, chord / half))))


def _demo(rot: str = "[87, 0, 0]") -> str:
    """The gallery demo with its target turned to ``rot`` (XYZ Euler degrees)."""
    text = (GALLERY / "demo.fabhal").read_text()
    assert text.count("[87, 0, 0]") == 1
    return text.replace("[87, 0, 0]", rot)


@pytest.fixture(scope="module")
def pitched():
    """The demo with its target pitched 60° (issue 32): a curtain ring cannot hang tilted so from a hook."""
    text = _demo("[87, 60, 0]")
    k = Kinematics(parse_program(text))
    return text, k, solve(k)


def test_the_pitched_demo_is_reached_only_if_it_rests_within_tolerance(pitched):
    _, k, r = pitched
    x_rest = _resettle(k, r.x)
    pos, ang = _target_error(k, x_rest)
    within = pos <= r.tolerance_mm + 0.05 and ang <= r.tolerance_deg + 0.05
    assert (r.verdict == "reached") == within
    assert r.success == (r.verdict == "reached")
    if r.verdict == "reached":  # the answer's pose is the rest pose: re-settled here it moves far less than that
        assert abs(pos - r.target_error_mm) < 0.25 * r.tolerance_mm
    # and the message gives the rest error first, in the words of the verdict
    assert r.message.startswith({"reached": "reached: at rest", "held_if_fixed": "held only if fixed",
                                 "short": "short of the target: at rest"}[r.verdict])


def test_held_only_if_fixed_names_the_connections_and_is_reached_once_they_are_fixed(pitched):
    text, k, r = pitched
    if r.verdict != "held_if_fixed":
        pytest.skip(f"the pitched demo ended {r.verdict}")  # (the test below covers a fixture that must be fixed)
    _check_fixing_makes_it_reach(text, r)


def test_a_tilted_mug_is_held_only_if_fixed_and_reached_once_fixed():
    # the mug hanger with its mug tipped 35° from how it hangs (seed appendix A.3.4's target): a mug hangs by its
    # handle with its centre of mass below the hook, so it holds that tilt only with a connection fixed
    text = (GALLERY / "mug_hanger.fabhal").read_text()
    text = re.sub(r"end_frame = Frame\(\[[^]]*\], \[[^]]*\]\)", "end_frame = Frame([0, 0, 50], [-35, 0, -90])", text)
    k = Kinematics(parse_program(text))
    r = solve(k)
    assert r.verdict == "held_if_fixed" and not r.success and r.fix
    assert r.unfixed_error_deg > r.tolerance_deg  # left free it is off
    assert r.target_error_mm <= r.tolerance_mm and r.target_error_deg <= r.tolerance_deg  # fixed, it is on
    for f in r.fix:  # each named by its program line
        assert f"(line {f['line']})" in r.message
    _check_fixing_makes_it_reach(text, r)


def _check_fixing_makes_it_reach(text: str, r) -> None:  # noqa: ANN001
    lines = text.splitlines()
    for f in r.fix:
        n = f["line"] - 1
        assert ".connect(" in lines[n] and "is_fixed" not in lines[n]
        lines[n] = lines[n].rstrip()[:-1] + ", is_fixed=True)"
    fixed = solve(Kinematics(parse_program("\n".join(lines) + "\n")))
    assert fixed.verdict == "reached", fixed.message


def test_a_loop_between_rods_two_metres_apart_is_refused_by_check():
    # a hanger (237 mm) and a double hook (29 mm) cannot join rods 2 m apart: hacks check says so, with the
    # distance, before any solve (the solve alone refused it before: "cannot close … 1685.7 mm open")
    out = subprocess.run([*RUN, "check", str(FIXTURES / "two_rods_2m.fabhal")], capture_output=True, text=True,
                         timeout=120)
    assert out.returncode == 2, out.stdout + out.stderr
    line = out.stderr.strip()
    assert "\n" not in line and "cannot close" in line and "line 13" in line
    short = float(re.search(r"\((\d+) mm short\)", line)[1])
    # the rods' nearest ends are 1 500 mm apart (2 000 − 2 × 250): whatever the bound, it lacks > 1 000 mm
    assert short > 1000
    near = subprocess.run([*RUN, "check", str(FIXTURES / "two_rods_near.fabhal")], capture_output=True, text=True,
                          timeout=120)
    assert near.returncode == 0, near.stderr  # 300 mm apart the same parts may close the loop


@pytest.mark.parametrize("name", ["demo", "mug_hanger", "clip_light_3"])
def test_rest_poses_are_equilibria_and_stable(name):
    k = Kinematics(parse_program((GALLERY / f"{name}.fabhal").read_text()))
    r = solve(k)
    assert r.verdict == "reached", r.message
    x = r.x
    free = _free(k, x)
    total = sum(n.mass for n in k.nodes.values() if not n.fixed)
    assert free.any() and not any(k.dofs[i].spacing for i in np.flatnonzero(free))
    # the slope along each of gravity's unknowns (angles here: swings, rolls), by central differences of the
    # energy, per mm the connector travels on its arc: below static friction (μ = 0.2, solve.FRICTION: a hook
    # resting on a gentler slope is held there); most are at a true minimum, slope ≈ 0
    held_by_friction = np.zeros(len(x), dtype=bool)
    for i in np.flatnonzero(free):
        up, down = x.copy(), x.copy()
        up[i] += 0.01
        down[i] -= 0.01
        slope = (_energy(k, up) - _energy(k, down)) / 0.02 / total  # mm of mean height per degree
        part, prim = k.dof_owner(i)
        shape = k.nodes[part].prims[prim].shape
        radius = shape.get("arc_radius", shape.get("radius", 10.0)) - shape.get("thickness", 0.0)
        per_mm = abs(slope) / (np.radians(1.0) * max(radius, 1.0))
        assert per_mm <= 0.2, (part, prim, k.dofs[i].name, per_mm)
        held_by_friction[i] = per_mm > 1e-3
    # pushed half a degree on every unknown at a true minimum and let go, it comes back no lower: an equilibrium
    # that a push lets fall lower is no answer
    e0 = _energy(k, x)
    rng = np.random.default_rng(12345)
    for _ in range(2):
        back = _resettle(k, x, rng.choice([-0.5, 0.5], len(x)), also_held=held_by_friction)
        assert _energy(k, back) >= e0 - 0.05 * total


def test_connections_step_1_puts_in_one_place_are_set_apart_and_the_nook_then_hangs_on_its_target():
    # the reading nook's step 1 hangs both rod chains from one point of the rod and one point of the hoop (identical
    # chains from identical defaults): measured here from the parts' own poses, not from the parameters
    from ecofab.hacks.rest import COINCIDENT_MM, set_apart, settle

    k = Kinematics(parse_program((GALLERY / "reading_nook.fabhal").read_text()))
    held = maker_set(k)
    designed = solve(k, relax=False).x

    def hook_gap(x: np.ndarray) -> float:
        pose, _ = k.poses(x)
        return float(np.linalg.norm(pose["PART_doublehook1"][:3, 3] - pose["PART_doublehook2"][:3, 3]))

    def chain_end_gap(x: np.ndarray) -> float:
        pose, _ = k.poses(x)
        return float(np.linalg.norm(pose["PART_link3"][:3, 3] - pose["PART_link6"][:3, 3]))

    assert hook_gap(designed) < COINCIDENT_MM and chain_end_gap(designed) < COINCIDENT_MM
    apart = set_apart(k, designed, held)
    assert apart is not None
    # a fifth of the 1.5 m rod between the S-hooks, and the chain ends apart round the 0.8 m hoop
    assert hook_gap(apart) > 250 and chain_end_gap(apart) > 100
    loop, _ = k.loop_residual(apart)
    assert np.abs(loop).max() < 1e-4
    # let go, the canopy hangs from three points, within 30° of level (from two it turns on edge, 85° off)
    hoop = k.poses(settle(k, apart, held).x)[0]["hoop"]
    assert np.degrees(np.arccos(abs(hoop[2, 0]))) < 30
    # and the search answers from there: on its target at rest, measured again from the poses
    r = solve(k, seed=1)
    assert r.verdict == "reached", r.message
    pos, ang = _target_error(k, r.x)
    assert pos <= 1.0 and ang <= 5.0
    assert hook_gap(r.x) > 100 and chain_end_gap(r.x) > 50


def test_a_fixture_without_connections_in_one_place_is_not_set_apart():
    from ecofab.hacks.rest import set_apart

    for name in ("demo", "soap_bottle_holder", "paper_towel_holder"):
        k = Kinematics(parse_program((GALLERY / f"{name}.fabhal").read_text()))
        assert set_apart(k, solve(k, relax=False).x, maker_set(k)) is None, name
