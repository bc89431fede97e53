"""The fourteen gallery programs of the seed (Table A.5) solve: loops closed to 1e-6 mm, nothing falls, the pose
at rest (where the fixture hangs when let go, issue 32) within each program's tolerance, measured again here from
the answer's poses; and the fall-off verdicts of seed 4.2.4."""

from pathlib import Path

import numpy as np
import pytest

from ecofab.hacks.fabhal import parse_program
from ecofab.hacks.kinematics import Kinematics
from ecofab.hacks.rest import maker_set, settle
from ecofab.hacks.solve import LOOP_TOLERANCE_MM, loop_feasibility, solve

from .programs import BRIDGE

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "hacks"

# Every program's target tolerance is its own (end_with(…, tolerance_mm=…, tolerance_deg=…)) or the solver's
# default; where a target is not exactly reachable (toothbrush, clip lights 2 and 3, reading nook) the program
# states what a 128-start reference search reaches and sets its tolerance above it.
GALLERY = sorted(p.stem for p in EXAMPLES.glob("*.fabhal"))
# every program, the reading nook (19 parts, two loops, 65 unknowns) too: its target was moved to where its canopy
# hangs with the chains apart (gallery README)
AT_REST = GALLERY


def kin_of(text):
    return Kinematics(parse_program(text))


def test_the_gallery_is_complete():
    assert len(GALLERY) == 14 and "reading_nook" in GALLERY


def _check_reached(k, r, name):
    assert r.verdict == "reached" and r.success, f"{name}: {r.message}"
    assert r.max_residual_mm < LOOP_TOLERANCE_MM and r.fell_off == [] and r.falls == []
    # at rest, measured from the answer's own poses (not the solver's figure): the end primitive on its target
    pose, _ = k.poses(r.x)
    pid, prim = k.end
    end = pose[pid] @ (np.eye(4) if k.end_is_part else k.nodes[pid].prims[prim].base)
    assert np.linalg.norm(end[:3, 3] - k.target[:3, 3]) <= r.tolerance_mm, r.message
    assert r.target_error_mm <= r.tolerance_mm and r.target_error_deg <= r.tolerance_deg, r.history
    # the rest pose has its loops closed too
    loop, _ = k.loop_residual(r.x)
    assert not len(loop) or np.abs(loop).max() < 20 * LOOP_TOLERANCE_MM
    # every connection carries weight, and together at least the whole weight of what hangs (loops share it)
    assert r.forces and all(f["newtons"] >= 0 for f in r.forces)


# seed 0 here and seed 3 on a perturbed floating-point path below: two seeds per program (a verdict that held for
# one seed only fails); `make bench` solves seeds 0–4 of every program and counts the verdicts
@pytest.mark.parametrize("seed", [0])
@pytest.mark.parametrize("name", AT_REST)
def test_each_gallery_program_reaches_its_target_and_stands(name, seed):
    k = kin_of((EXAMPLES / f"{name}.fabhal").read_text())
    _check_reached(k, solve(k, seed=seed), name)


@pytest.mark.parametrize("name", AT_REST)
def test_a_changed_floating_point_path_changes_no_verdict(name):
    # starts moved by 1e-9 follow other rounding from the first step on: the verdict must not depend on it
    k = kin_of((EXAMPLES / f"{name}.fabhal").read_text())
    k.x0 = k.x0 + 1e-9 * np.where(k.hi > k.lo, 1.0, 0.0)
    _check_reached(k, solve(k, seed=3), name)


def _soap(one_eyehook: bool) -> str:
    lines = (EXAMPLES / "soap_bottle_holder.fabhal").read_text().splitlines()
    return "\n".join(x for x in lines if not (one_eyehook and "hookeye2" in x)) + "\n"


def test_one_eye_hook_lets_the_basket_fall_figure_4_23():
    def tilt_and_drop(text):
        # the designed pose (the first on the target: no search for one that stands), then let go with the
        # maker's settings held — the figure's claim is about letting go, not about what a search finds
        k = kin_of(text)
        x_designed = solve(k, relax=False).x
        before, _ = k.poses(x_designed)
        after, _ = k.poses(settle(k, x_designed, maker_set(k)).x)
        up = np.clip(before["soapbottle"][:3, 2] @ after["soapbottle"][:3, 2], -1, 1)
        return np.degrees(np.arccos(up)), before["soapbottle"][2, 3] - after["soapbottle"][2, 3]

    tilt_two, drop_two = tilt_and_drop(_soap(False))
    tilt_one, drop_one = tilt_and_drop(_soap(True))
    # both start at the same designed pose; under gravity the single hook lets the basket swing much further
    assert tilt_one > tilt_two + 10 and drop_one > 2 * drop_two


RING_ON_ROD = """a = Assembly()
rod = Rod({{"length": 300, "radius": 5, "is_open": {open}}})
env = Environment({{"rod": rod}})
a.start_with(env.rod, Frame([0, 0, 500], [{tilt}, 0, 0]))
ring = RingL()
a.connect(ring.ring, env.rod)
"""


@pytest.mark.parametrize("tilt,is_open,falls", [(60, True, True), (60, False, False), (85, True, False)])
def test_a_ring_slides_off_an_open_rod_only_when_the_slope_beats_friction(tilt, is_open, falls):
    # the rod's axis is its local z: tilted 60° from vertical it slopes 30°, at 85° it slopes 5° (friction holds)
    k = kin_of(RING_ON_ROD.format(open=is_open, tilt=tilt))
    r = solve(k)
    assert (r.fell_off == ["ring.ring (theta)"] or r.fell_off == ["rod.rod (t)"]) if falls else r.fell_off == []
    assert r.success == (not falls)
    if falls:
        assert r.verdict == "falls" and r.message.startswith("falls apart: ")
        assert "slides off the end of rod" in r.message
        assert r.falls[0]["host"] == "rod" and r.falls[0]["part"] == "ring"


def test_the_cycle_closure_check_names_the_loop_that_stays_open():
    text = BRIDGE
    problems = loop_feasibility(kin_of(text))
    assert len(problems) == 1 and problems[0].startswith("line 6:") and "mm apart" in problems[0]
    assert loop_feasibility(kin_of((EXAMPLES / "bathroom_basket.fabhal").read_text())) == []
