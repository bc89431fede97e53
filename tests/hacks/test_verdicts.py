"""Named verdicts: a target out of reach is never a success, the CLI's exit code and output follow the verdict,
and every refusal of the CLI is exit 2 with one line (problem+json with --json)."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ecofab.hacks.fabhal import parse_program
from ecofab.hacks.kinematics import Kinematics
from ecofab.hacks.limits import DEFAULT_STARTS
from ecofab.hacks.services import check_program
from ecofab.hacks.solve import solve

from .programs import BRIDGE

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "hacks"
RUN = [sys.executable, "-m", "ecofab.cli", "hacks"]

# the demo chain (hanger 237 mm, double hook 29 mm, curtain ring 34 mm, all hanging from the rod at z = 400) with
# its target 2 m below the rod: no pose of 300 mm of parts reaches 2 000 mm
FAR = (EXAMPLES / "demo.fabhal").read_text().replace("Frame([0, 2.1, 142], [87, 0, 0])",
                                                      "Frame([0, 2.1, -1600], [87, 0, 0])")


def test_a_target_two_metres_out_of_reach_is_short_not_solved():
    r = solve(Kinematics(parse_program(FAR)))
    assert not r.success and r.verdict == "short" and r.shortfall == "too_short"
    # the chain hangs at most its own length below the rod: the miss is at least 2000 − 300 mm
    assert r.designed_error_mm > 1600 and "short of the target: at rest" in r.message and "mm short" in r.message
    # so far out that the bound says it before any search: no escalation to more starts (a work budget)
    assert r.starts_tried <= 3 < DEFAULT_STARTS


@pytest.mark.parametrize("z", [-200, 0, 400, 600])
def test_the_reach_bound_never_gives_up_on_a_target_the_chain_can_reach(z):
    # the demo chain spans about 300 mm below the rod at z = 400 (hand-measured above): targets from the rod down
    # to 600 mm below it are within twice that, so the solver must still search them in full
    from ecofab.hacks.quick_reject import target_out_of_reach

    near = (EXAMPLES / "demo.fabhal").read_text().replace("Frame([0, 2.1, 142], [87, 0, 0])",
                                                           f"Frame([0, 2.1, {z}], [87, 0, 0])")
    assert target_out_of_reach(Kinematics(parse_program(near))) is None
    for path in sorted(EXAMPLES.glob("*.fabhal")):  # and every gallery design, all reachable, is searched
        assert target_out_of_reach(Kinematics(parse_program(path.read_text()))) is None, path.name


def test_the_cli_exit_code_follows_the_verdict(tmp_path):
    far = tmp_path / "far.fabhal"
    far.write_text(FAR)
    out = subprocess.run([*RUN, "solve", str(far), "--json"], capture_output=True, text=True, timeout=600)
    assert out.returncode == 1, out.stderr
    data = json.loads(out.stdout)
    assert data["success"] is False and data["verdict"] == "short" and data["designed_error_mm"] > 1600


def test_the_bird_feeder_solves_from_the_command_line_with_its_defaults():
    out = subprocess.run([*RUN, "solve", str(EXAMPLES / "bird_feeder.fabhal"), "--json"], capture_output=True,
                         text=True, timeout=600)
    assert out.returncode == 0, out.stdout + out.stderr
    assert json.loads(out.stdout)["verdict"] == "reached"
    helptext = subprocess.run([*RUN, "solve", "--help"], capture_output=True, text=True, timeout=60).stdout
    assert f"default {DEFAULT_STARTS}" in helptext


def test_cli_refusals_are_exit_2_one_line_and_problem_json(tmp_path):
    bad = tmp_path / "bad.fabhal"
    bad.write_text("a = Assembly()\nimport os\n")
    for verb in ("check", "solve"):
        text = subprocess.run([*RUN, verb, str(bad)], capture_output=True, text=True, timeout=120)
        assert text.returncode == 2 and text.stdout == "" and len(text.stderr.strip().splitlines()) == 1
        assert str(bad) in text.stderr and "line 2" in text.stderr and text.stderr.count("line 2") == 1
        js = subprocess.run([*RUN, verb, str(bad), "--json"], capture_output=True, text=True, timeout=120)
        problem = json.loads(js.stdout)
        assert js.returncode == 2 and problem["status"] == 422 and problem["file"] == str(bad) and problem["line"] == 2
    missing = subprocess.run([*RUN, "solve", str(tmp_path / "nope.fabhal"), "--json"], capture_output=True,
                             text=True, timeout=60)
    assert missing.returncode == 2 and "no such file" in json.loads(missing.stdout)["detail"]
    search = subprocess.run([*RUN, "search", str(bad), "--param", "N=1,2", "--json"], capture_output=True,
                            text=True, timeout=120)
    assert search.returncode == 2 and json.loads(search.stdout)["status"] == 422


def test_a_loop_that_cannot_close_is_refused_by_the_necessary_condition_only():
    # a 29 mm double hook cannot span the bird-feeder beam's two hooks 630 mm apart: the quick reject refuses
    text = BRIDGE
    view = check_program(text).to_dict()
    assert not view["ok"] and view["diagnostics"][-1]["line"] == 6
    assert not view["diagnostics"][-1]["message"].startswith("line ")  # the line is said once, in its field
    # every gallery program passes the check, and none of their loops is refused: the solve closes them all
    for path in sorted(EXAMPLES.glob("*.fabhal")):
        assert check_program(path.read_text()).to_dict()["ok"], path.name


def test_a_heavier_target_loads_every_connection_above_it():
    light = solve(Kinematics(parse_program((EXAMPLES / "mug_hanger.fabhal").read_text())))
    k = Kinematics(parse_program((EXAMPLES / "mug_hanger.fabhal").read_text()))
    k.set_load(300 + k.nodes["mug"].mass)  # 300 g of coffee more
    heavy = solve(k)
    assert light.success and heavy.success
    # a chain of hooks: each connection carries everything below it; 300 g more is 2.94 N more on each
    extra = [h["newtons"] - g["newtons"] for g, h in zip(light.forces, heavy.forces, strict=True)]
    assert np.allclose(extra, 300 * 9.80665e-3, atol=0.05)
    top = heavy.forces[0]["newtons"]
    assert abs(top - heavy.total_mass_g * 9.80665e-3) < 0.05  # the rod holds everything


def test_a_loop_the_short_closure_attempt_leaves_open_is_a_warning_and_the_solve_closes_it(monkeypatch):
    # the check's closure attempt (loops alone, 4 starts) once said "stayed open … 2.8 mm apart" of a loop the
    # solve closed to 1e-13 mm: a few starts prove nothing, so what it finds must not refuse the program
    import ecofab.hacks.services as services

    text = (EXAMPLES / "bathroom_basket.fabhal").read_text()
    monkeypatch.setattr(services, "loop_feasibility", lambda k: ["line 9: connect(a, b) closes a loop that stayed "
                                                                 "open from 4 starts: 2.8 mm apart"])
    view = check_program(text).to_dict()
    assert view["ok"] and [d["severity"] for d in view["diagnostics"]] == ["warning"]
    assert view["diagnostics"][0]["line"] == 9 and "the solve tries more starts" in view["diagnostics"][0]["message"]
    monkeypatch.undo()
    r = solve(Kinematics(parse_program(text)))
    assert r.verdict == "reached" and r.max_residual_mm < 1e-6
