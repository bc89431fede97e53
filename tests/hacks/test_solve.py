"""Kinematics and step 1 of the solver on the gallery programs written so far."""

from pathlib import Path

import numpy as np
import pytest

from ecofab.hacks.fabhal import parse_program
from ecofab.hacks.kinematics import Kinematics, KinematicsError
from ecofab.hacks.solve import LOOP_TOLERANCE_MM, solve

from .programs import BRIDGE

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "hacks"


def kin(name):
    return Kinematics(parse_program((EXAMPLES / f"{name}.fabhal").read_text()))


@pytest.mark.parametrize("name", [p.stem for p in sorted(EXAMPLES.glob("*.fabhal"))])
def test_the_chain_jacobians_are_exact(name):
    k = kin(name)
    rng = np.random.default_rng(1)
    x = np.clip(k.x0 + rng.normal(0, 0.05, len(k.x0)), k.lo, k.hi)
    h = 1e-6
    eye = np.eye(len(x))
    for fn in (k.target_residual, k.loop_residual):
        r, j = fn(x, True)
        if not len(r):
            continue
        fd = np.stack([(fn(x + h * eye[i])[0] - fn(x - h * eye[i])[0]) / (2 * h) for i in range(len(x))], axis=1)
        assert np.abs(fd - j).max() < 1e-5 * max(1.0, np.abs(fd).max())


def test_the_demo_reaches_its_target_exactly_and_fast():
    r = solve(kin("demo"), relax=False)
    assert r.success and r.target_error_mm < 1e-3 and r.target_error_deg < 1e-3 and r.starts_tried <= 2
    assert set(r.parts) >= {"PART_hanger", "PART_doublehook", "curtainring", "rod"}


def test_the_charger_holder_closes_its_loop_and_reaches_the_target():
    r = solve(kin("charger_holder"), relax=False)
    assert r.success and r.max_residual_mm < LOOP_TOLERANCE_MM and r.target_error_mm < 1e-3


@pytest.mark.parametrize("name,mm,deg", [("toothbrush_holder", 1.0, 2.0), ("soap_bottle_holder", 2.0, 3.0)])
def test_loop_examples_reach_their_targets_before_relaxation(name, mm, deg):
    r = solve(kin(name), relax=False)
    assert r.success and r.max_residual_mm < LOOP_TOLERANCE_MM
    # the reference's step-1 figures: toothbrush 0.02 connector residual, soap bottle close to its target
    assert r.target_error_mm < mm and r.target_error_deg < deg


@pytest.mark.parametrize("name", ["toothbrush_holder", "soap_bottle_holder"])
def test_loops_are_closed_to_tolerance_whatever_the_target(name):
    r = solve(kin(name), relax=False, starts=4)
    assert r.max_residual_mm < LOOP_TOLERANCE_MM
    assert r.success == (r.max_residual_mm < LOOP_TOLERANCE_MM)  # success is never claimed with an open loop


def test_a_part_hanging_from_nothing_is_refused_with_its_line():
    text = """a = Assembly()
rod = Rod({"length": 500, "radius": 10})
env = Environment({"rod": rod})
a.start_with(env.rod, Frame([0, 0, 0], [0, 0, 0]))
h = Hanger()
d = DoubleHook()
a.connect(d.hook1, h.rod)
"""
    with pytest.raises(KinematicsError, match="line 7"):
        Kinematics(parse_program(text))


def test_the_quick_reject_refuses_a_loop_that_cannot_close_and_passes_the_gallery():
    from ecofab.hacks.quick_reject import quick_reject
    from ecofab.hacks.services import check_program

    bridge = BRIDGE
    problems = quick_reject(Kinematics(parse_program(bridge)))
    assert len(problems) == 1 and problems[0].startswith("line 6:") and "605" in problems[0]
    view = check_program(bridge).to_dict()
    assert not view["ok"] and view["diagnostics"][-1]["line"] == 6
    for name in ("toothbrush_holder", "charger_holder", "soap_bottle_holder"):
        assert quick_reject(kin(name)) == []


def test_the_gravity_gradient_through_twists_matches_finite_differences():
    # the relaxation's gradient comes from world twists summed over the parts each parameter moves; central
    # differences of the energy itself are the independent check
    rng = np.random.default_rng(5)
    for name in ("reading_nook", "bird_feeder", "toothbrush_holder"):
        k = kin(name)
        movable = [n for n, node in k.nodes.items() if not node.fixed and node.mass > 0]
        x = k.lo + rng.random(len(k.x0)) * (k.hi - k.lo)
        _, grad = k.gravity(x, movable)
        h = 1e-6
        fd = [(k.gravity(x + h * e, movable)[0] - k.gravity(x - h * e, movable)[0]) / (2 * h) for e in np.eye(len(x))]
        assert np.allclose(grad, fd, rtol=1e-5, atol=1e-5 * max(1.0, float(np.abs(grad).max())))
