"""The build sheet of a solved hack (issue 32): parts list, assembly order, positions, fixes, PDF and its route.

The sheet itself needs no solve (it is made from a program and a parameter vector); one solve job, of the charger
holder (the smallest gallery program), serves the API tests. The CLI is tested in test_build_sheet_cli.py.
"""

from __future__ import annotations

import io
import json
import re
from collections import Counter
from pathlib import Path

import numpy as np
import pytest
from pypdf import PdfReader

from ecofab.hacks.build_sheet import build_sheet, has_answer
from ecofab.hacks.fabhal import parse_program
from ecofab.hacks.kinematics import Kinematics
from ecofab.store.owner import SYSTEM

GALLERY = Path(__file__).resolve().parents[2] / "backend" / "ecofab" / "hacks" / "gallery"
MASSES = Path(__file__).resolve().parents[2] / "backend" / "ecofab" / "hacks" / "data" / "masses.json"
PROGRAMS = sorted(p.stem for p in GALLERY.glob("*.fabhal"))
#: an M4 turnbuckle: its recorded mesh volume 1 699.8 mm³ of steel at 7.85 g/cm³ (ecofab.hacks.library)
TURNBUCKLE_G = round(1699.8 * 7.85 / 1000, 1)


def _sheet(name: str, x=None, **kw):
    text = (GALLERY / f"{name}.fabhal").read_text()
    program = parse_program(text)
    k = Kinematics(program)
    return build_sheet(program, k, k.x0 if x is None else x, text=text, **kw), program, k, text


def _declared_parts(text: str) -> Counter:
    """The fixture's parts as the program text declares them, read by hand: every ``PART_… = Kind(`` line, times
    the ``range(n)`` of the loop it is in (the gallery names every part it buys PART_…; environments are not)."""
    counts: Counter = Counter()
    repeat, loop_indent = 1, None
    for line in text.splitlines():
        indent = len(line) - len(line.lstrip())
        if loop_indent is not None and line.strip() and indent <= loop_indent:
            repeat, loop_indent = 1, None
        loop = re.match(r"\s*for \w+ in range\((\d+)\):", line)
        if loop:
            repeat, loop_indent = int(loop.group(1)), indent
            continue
        part = re.match(r"\s*PART_\w+\s*=\s*(\w+)\(", line)
        if part:
            counts[part.group(1)] += repeat
    return counts


@pytest.mark.parametrize("name", PROGRAMS)
def test_the_parts_list_is_what_the_program_declares_and_weighs_their_library_weights(name):
    sheet, _, _, text = _sheet(name)
    declared = _declared_parts(text)
    listed: Counter = Counter()
    for line in sheet.parts:
        listed[line.library_name] += line.quantity
        assert line.quantity == len(line.part_ids) == len(line.labels)
    assert listed == declared
    grams = {k: v["grams"] for k, v in json.loads(MASSES.read_text())["parts"].items()}
    expected = sum(n * (TURNBUCKLE_G if kind == "ParamTurnbuckle" else grams[kind]) for kind, n in declared.items())
    assert sheet.total_mass_g == pytest.approx(expected, abs=1e-6)
    # the held object is no part to buy: it is named on its own with its own weight
    if sheet.load is not None:
        assert sheet.load_id not in {p for line in sheet.parts for p in line.part_ids}


def test_the_demo_lists_a_hanger_and_a_double_hook_and_holds_the_curtain_ring():
    sheet, *_ = _sheet("demo")
    assert [(p.name, p.quantity) for p in sheet.parts] == [("hanger", 1), ("double hook", 1)]
    grams = json.loads(MASSES.read_text())["parts"]
    assert sheet.total_mass_g == pytest.approx(grams["Hanger"]["grams"] + grams["DoubleHook"]["grams"])
    assert sheet.load == ("curtain ring", grams["CurtainRing"]["grams"])
    assert sheet.environment == ("the rod",)


def test_scenery_nothing_connects_to_is_named_apart_and_a_turnbuckle_says_how_far_to_open_it():
    mug, *_ = _sheet("mug_hanger")  # a wall stands behind the rod the hooks hang from
    assert (mug.environment, mug.scenery) == (("the rod",), ("the wall",))
    light, *_ = _sheet("clip_light_1")  # its turnbuckles are ParamTurnbuckle({"extended_length": 25.135})
    openings = [s.text for s in light.steps if s.text.startswith("Open")]
    assert len(openings) == 4 and all("to 25.1 mm" in t for t in openings)


@pytest.mark.parametrize("name", PROGRAMS)
def test_steps_bring_in_every_part_once_each_after_what_it_hangs_from(name):
    sheet, program, k, _ = _sheet(name)
    env = {pid for e in program.environments for pid in e["members"].values()}
    fixed = {pid for pid in env if k.nodes[pid].fixed}
    held = env - fixed
    placed = set(fixed)
    added = []
    for n, step in enumerate(sheet.steps, 1):
        assert step.number == n
        assert step.host in placed, f"step {n} connects to {step.host}, which is not in place yet"
        if step.adds is not None:
            assert step.adds not in placed
            added.append(step.adds)
            placed.add(step.adds)
        else:  # a loop closes between two parts already there
            assert step.kind == "close" and step.highlight in placed
        assert set(step.present) == placed
    non_environment = {p["id"] for p in program.parts} - env
    assert sorted(a for a in added if a not in held) == sorted(non_environment)
    assert Counter(added) == Counter(set(added))  # once each
    assert set(added) & held == held  # the held object is hung too, once
    # one step per connection the program makes, in the program's order
    assert [s.line for s in sheet.steps] == [c["line"] for c in program.connections]


ROD_FIXTURE = """# Two double hooks on a 400 mm rod (a test fixture)
A = Assembly()
rod = Rod({"length": 400, "radius": 5})
ENV_start = Environment({"rod": rod})
A.start_with(ENV_start.rod, Frame([0, 0, 500], [%s]))
PART_a = DoubleHook()
PART_b = DoubleHook()
A.connect(PART_a.hook1, ENV_start.rod)
A.connect(PART_b.hook1, ENV_start.rod)
"""


def _rod_sheet(rotation: str, t_first: float, t_second: float):
    text = ROD_FIXTURE % rotation
    program = parse_program(text)
    k = Kinematics(program)
    x = k.x0.copy()
    # the rod's position parameter t of each connection: the rod is the placed (first) side of both
    x[k.edges[0].sl_first.start] = t_first
    x[k.edges[1].sl_first.start] = t_second
    return build_sheet(program, k, x, text=text)


def _mm(sentence: str) -> tuple[float, str]:
    m = re.search(r"at (\d+) mm from the (\w+) end of the rod", sentence)
    assert m, sentence
    return float(m.group(1)), m.group(2)


def test_a_hook_on_a_level_rod_is_placed_in_mm_from_the_rods_left_end():
    # Frame rotation (0, 90°, 0) turns the rod's axis (z) onto the world's x: its ends are at x = −200 (t = 0) and
    # x = +200 (t = 1) mm, and t = 0.3 is 0.3 × 400 = 120 mm from the t = 0 end, 280 mm from the other
    sheet = _rod_sheet("0, 90, 0", 0.3, 0.8)
    right = np.array(sheet.view.right)
    t0_end, t1_end = np.array([-200.0, 0, 500]), np.array([200.0, 0, 500])
    t0_is_left = t0_end @ right < t1_end @ right  # left as the pictures show it
    assert abs(right[0]) > 0.3  # the rod runs across the picture, not into it
    first, second = (_mm(s.positions[0].text) for s in sheet.steps)
    assert first == (120.0 if t0_is_left else 280.0, "left")
    assert second == (320.0 if t0_is_left else 80.0, "left")
    assert "double hook 1's hook 1 at" in sheet.steps[0].positions[0].text


def test_a_hook_on_an_upright_rod_is_placed_in_mm_from_its_top():
    # no rotation: the rod stands along z from 300 (t = 0) to 700 mm (t = 1); t = 0.3 is 120 mm up, 280 mm from the top
    sheet = _rod_sheet("0, 0, 0", 0.3, 0.8)
    assert _mm(sheet.steps[0].positions[0].text) == (280.0, "top")
    assert _mm(sheet.steps[1].positions[0].text) == (80.0, "top")


def test_connections_to_fix_are_the_programs_fixed_ones_and_those_the_solve_names():
    # the charger holder's program fixes the binder clip on the desk edge (line 9)
    sheet, *_ = _sheet("charger_holder")
    assert [(f.step, f.line, f.because) for f in sheet.fixes] == [(1, 9, "the program fixes it")]
    assert "binder clip" in sheet.fixes[0].text and "edge" in sheet.fixes[0].text
    # the demo fixes nothing itself; a solve that says the double hook must be fixed on the hanger's bar (line 9)
    plain, *_ = _sheet("demo")
    assert plain.fixes == []
    named, *_ = _sheet("demo", fix=[{"a": "PART_hanger.rod", "b": "PART_doublehook.hook1", "line": 9}])
    assert [(f.step, f.line, f.because) for f in named.fixes] == [(2, 9, "the solve needs it fixed")]
    assert "the double hook's hook 1" in named.fixes[0].text and "the hanger's rod" in named.fixes[0].text


def test_only_answers_have_a_sheet():
    assert has_answer({"success": True, "verdict": "reached"})
    assert has_answer({"success": False, "verdict": "held_if_fixed", "fix": [{"a": "x.y", "b": "z.w", "line": 3}]})
    for verdict in ("short", "falls", "open"):
        assert not has_answer({"success": False, "verdict": verdict})


def test_the_pdf_has_one_picture_per_step_and_the_parts_list():
    from ecofab.hacks.sheet_pdf import sheet_pdf
    from ecofab.hacks.sheet_render import PICTURE_SIZE, render_step_pictures

    sheet, _, k, _ = _sheet("demo")
    pictures = render_step_pictures(sheet, k, k.poses(k.x0)[0])
    assert len(pictures) == len(sheet.steps) == 3
    from PIL import Image

    first = Image.open(io.BytesIO(pictures[0])).convert("RGB")
    assert first.size == PICTURE_SIZE
    pixels = np.asarray(first).reshape(-1, 3).astype(int)
    # the part the step adds is drawn orange (red well above blue), the rest of the picture is not empty white
    orange = (pixels[:, 0] > 180) & (pixels[:, 0] - pixels[:, 2] > 120)
    assert orange.sum() > 500
    reader = PdfReader(io.BytesIO(sheet_pdf(sheet, pictures)))
    assert sum(len(page.images) for page in reader.pages) == 3
    text = " ".join(page.extract_text() for page in reader.pages)
    for words in ("Build sheet: Demo", "hanger", "double hook", "Step 1", "Step 3", "47.5 g"):
        assert words in text, words


# --- the route -----------------------------------------------------------------------------------------------

@pytest.fixture
def solved(client):
    text = (GALLERY / "charger_holder.fabhal").read_text()
    job = client.post("/api/hacks/solves", json={"program": text, "starts": 4})
    assert job.status_code == 202
    result = client.get(job.headers["Location"] + "/result").get_json()["result"]
    return job.headers["Location"].rsplit("/", 1)[-1], result, parse_program(text)


def test_the_sheet_of_a_finished_solve_downloads_as_a_pdf_and_unknown_or_unfinished_jobs_are_problems(solved, client,
                                                                                                   rt):
    job_id, result, program = solved
    assert has_answer(result), result["message"]
    got = client.get(f"/api/hacks/solves/{job_id}/sheet.pdf")
    assert got.status_code == 200 and got.mimetype == "application/pdf"
    assert "attachment" in got.headers["Content-Disposition"]
    reader = PdfReader(io.BytesIO(got.data))
    # one picture per connection the program makes (three: the clip on the edge, the cable through both rings)
    assert sum(len(page.images) for page in reader.pages) == len(program.connections) == 3
    text = " ".join(page.extract_text() for page in reader.pages)
    assert "binder clip" in text and "Connections to fix" in text

    missing = client.get("/api/hacks/solves/no-such-job/sheet.pdf")
    assert missing.status_code == 404 and missing.mimetype == "application/problem+json"

    # a solve still waiting for a worker: recorded as queued, never run
    from ecofab.store.models import DEFAULT_OWNER

    with rt.uow(SYSTEM) as uow:
        uow.jobs.add(job_id="queued-solve", tool="hacks", kind="solve", owner=DEFAULT_OWNER,
                     params={"program": "x"}, max_attempts=1, time_limit_s=60, message="waiting")
        uow.commit()
    waiting = client.get("/api/hacks/solves/queued-solve/sheet.pdf")
    assert waiting.status_code == 409 and waiting.mimetype == "application/problem+json"
    assert "queued" in waiting.get_json()["detail"]


def test_a_result_that_is_no_answer_has_no_sheet():
    from ecofab.errors import Conflict
    from ecofab.hacks.services import build_sheet_pdf

    text = (GALLERY / "demo.fabhal").read_text()
    with pytest.raises(Conflict) as refused:
        build_sheet_pdf(text, {"success": False, "verdict": "short", "message": "short by 40 mm", "parameters": []})
    assert refused.value.status == 409 and "nothing to build" in refused.value.detail


def test_parts_of_one_kind_are_numbered_in_the_order_the_steps_bring_them_in():
    text = (ROD_FIXTURE % "0, 90, 0").replace("A.connect(PART_b.hook1, ENV_start.rod)",
                                               "A.connect(PART_b.hook1, PART_a.hook2)")
    text = text.replace("PART_a = DoubleHook()\nPART_b = DoubleHook()", "PART_b = DoubleHook()\nPART_a = DoubleHook()")
    program = parse_program(text)
    k = Kinematics(program)
    sheet = build_sheet(program, k, k.x0, text=text)
    assert [p["id"] for p in program.parts if p["id"].startswith("PART_")] == ["PART_b", "PART_a"]
    assert [s.text for s in sheet.steps] == ["Hang double hook 1's hook 1 on the rod.",
                                             "Hang double hook 2's hook 1 on double hook 1's hook 2."]
    assert sheet.labels["PART_a"] == "double hook 1"


def test_a_connection_fixed_on_a_ring_is_placed_in_mm_round_it_from_the_nearest_one_and_which_way():
    # the reading nook's hoop (arc radius 345.75 mm, wire 11.5 mm: connections sit on the circle of 334.25 mm, the
    # connector's ρ) carries ring link 7 (gravity's, at 10°), link 3 fixed at 100° and link 6 fixed at 250°: by
    # hand, 90° and (the shorter way) 120° of that circle from link 7 — a tape laid on the hoop measures that
    sheet, _, k, _ = _sheet("reading_nook", x=_with(k_x0("reading_nook"), {55: 10.0, 57: 100.0, 61: 250.0}))
    rho = 345.75 - 11.5
    ring = [p for s in sheet.steps for p in s.positions if "round the hula hoop" in p.text]
    assert [p.text.split(" at ")[0] for p in ring] == ["ring link 3's hook 2", "ring link 6's hook 2"]
    assert all("from ring link 7's hook 1" in p.text for p in ring)
    assert ring[0].mm[0] == pytest.approx(rho * np.pi / 2, abs=0.5)
    assert ring[1].mm[0] == pytest.approx(rho * np.radians(120), abs=0.5)
    # from 10° to 250° the shorter way runs down through 0°, not past link 3 at 100°: the sheet says which way
    assert ring[1].text.endswith("from ring link 7's hook 1, away from ring link 3's hook 2 (2100 mm round)")
    # the nearest connection already on the ring is the reference: link 3 at 100°, link 6 at 130° -> 30° from link 3
    sheet2, *_ = _sheet("reading_nook", x=_with(k_x0("reading_nook"), {55: 10.0, 57: 100.0, 61: 130.0}))
    [_, six] = [p for s in sheet2.steps for p in s.positions if "round the hula hoop" in p.text]
    assert "from ring link 3's hook 2, away from ring link 7's hook 1" in six.text
    assert six.mm[0] == pytest.approx(rho * np.radians(30), abs=0.5)
    assert ring[0].length_mm[0] == pytest.approx(2 * np.pi * rho, abs=0.5)


def k_x0(name: str) -> np.ndarray:
    return Kinematics(parse_program((GALLERY / f"{name}.fabhal").read_text())).x0


def _with(x: np.ndarray, values: dict[int, float]) -> np.ndarray:
    out = x.copy()
    for i, v in values.items():
        out[i] = v
    return out
