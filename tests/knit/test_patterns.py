"""From a labelled layout to stitches, hand instructions and knitout, end to end on the generated fixtures: the
stitch graph's invariants, the hand text read back into the counts it states, every knitout program run on the
independent virtual knitting machine (strict: its warnings are errors) with the loops it made counted."""

from __future__ import annotations

import math

import pytest

from ecofab.knit.layout.labelling import complete_labelling
from ecofab.knit.layout.patch_grid import patch_layout
from ecofab.knit.mesh.fixtures import fixture
from ecofab.knit.mesh.surface import surface_from_arrays
from ecofab.knit.pattern.hand_pattern import fold, hand_pattern, parse_row
from ecofab.knit.pattern.knitout import knitout_programs, validate_knitout
from ecofab.knit.pattern.machine_check import check_program
from ecofab.knit.pattern.stitches import Gauge, StitchError, _shape, knit_pattern, parse_gauge
from ecofab.knit.pipeline import labelling_of
from ecofab.knit.services import build_grid_map

from .test_hand_pattern_text import _check_against_graph, _read

#: a coarse gauge keeps the machine runs short; the counts still follow the layout
COARSE = Gauge(8, 10)
LABELS = {
    "tube": {},
    "hat": {},
    "capsule": {},
    "pants": {},
    "elbow": {"patches": [{"patch": 0, "shaping": "short-rows"}]},
}


@pytest.fixture(scope="module")
def patterns():
    out = {}
    for name, labels in LABELS.items():
        V, F, rules = fixture(name)
        grid = build_grid_map(surface_from_arrays(V, F, name), rules).to_dict()
        layout = patch_layout(grid["quad_mesh"], grid["coarse_mesh"])
        done = complete_labelling(layout, labelling_of(labels, layout))
        assert done.sat, name
        out[name] = knit_pattern(layout, done, COARSE)
    return out


@pytest.mark.parametrize("name", list(LABELS))
def test_the_stitch_graph_keeps_the_two_loop_limit_and_every_row_after_its_parents(patterns, name):
    kp = patterns[name]
    children: dict[int, int] = {}
    for s, par in enumerate(kp.parents):
        assert len(par) <= 2 and all(x < s for x in par)  # parents made earlier: the graph is acyclic
        for x in par:
            children[x] = children.get(x, 0) + 1
    assert max(children.values()) <= 2
    for run in kp.runs:
        for row in run.rows[1:]:
            assert all(kp.parents[s] for s in row.stitches)  # only a first row is cast on
        assert all(r.count == sum(n for _, n in r.segments) for r in run.full_rows)


def test_counts_follow_the_real_size(patterns):
    # the tube is 10 cm across: 31.4 cm round at 0.8 sts/cm; 20 cm long at 1 row/cm
    tube = patterns["tube"].runs[0]
    assert abs(tube.full_rows[0].count - 2 * math.pi * 5 * 0.8) <= 1.5
    assert abs(len(tube.full_rows) - 20 * 1.0) <= 1.5
    # the hat's brim is the equator of a 10 cm sphere; each round is narrower than the one before or equal
    hat = patterns["hat"].runs[0]
    counts = [r.count for r in hat.full_rows]
    assert abs(counts[0] - 2 * math.pi * 10 * 0.8) <= 2 and counts[-1] < counts[0] / 2
    assert all(b <= a for a, b in zip(counts, counts[1:], strict=False))


def test_short_rows_work_more_rows_outside_the_bend(patterns):
    run = patterns["elbow"].runs[0]
    short = [r for r in run.rows if r.short is not None]
    assert short and len(short) % 2 == 0
    # the outside of a 90° bend of radius 12 ± 4 cm is (16 − 8)·π/2 ≈ 12.6 cm longer: ~12 rows at 1 row/cm
    assert abs(len(short) - 12.6) <= 4


@pytest.mark.parametrize("name", list(LABELS))
def test_the_hand_instructions_say_the_counts_of_the_stitch_graph(patterns, name):
    # at this coarse gauge (test_hand_pattern_text reads the same shapes at a finer one): the text worked stitch by
    # stitch on a knitter's needles (markers placed and slipped, repeats expanded) reads back to each part's full
    # rows, their counts between markers, the short rows and the seams of the stitch graph
    kp = patterns[name]
    _check_against_graph(kp, _read(hand_pattern(kp).text))


@pytest.mark.parametrize("name", list(LABELS))
def test_every_knitout_program_runs_on_the_virtual_machine(patterns, name):
    kp = patterns[name]
    made = []
    for prog in knitout_programs(kp):
        assert prog.text.startswith(";!knitout-2\n")
        assert prog.validated, prog.error
        # our own simulation of the same program counts the same loops and finds the pattern's stitch graph
        ours = check_program(prog.text, kp.parents, prog.stitches)
        assert ours.ok and ours.loops == prog.loops, ours.summary()
        made += prog.stitches
    assert sorted(made) == list(range(kp.stitches))


def test_the_virtual_machine_refuses_a_broken_program():
    head = ";!knitout-2\n;;Machine: SWG091N2\n;;Gauge: 15\n;;Carriers: 1 2 3 4 5 6 7 8 9 10\n;;Position: Center\n"
    cast = "inhook 3\ntuck - f9 3\ntuck - f7 3\nreleasehook 3\n"
    ok, error, _, _ = validate_knitout(head + cast + "knit - f5 3\nouthook 3\n")  # a knit on an empty needle
    assert not ok and "Empty" in error and "line 9" in error
    ok, error, _, _ = validate_knitout(head + cast + "rack 5\n")
    assert not ok and "rack" in error.lower()


def test_textures_reach_the_stitches_and_the_machine(patterns):
    V, F, rules = fixture("tube")
    grid = build_grid_map(surface_from_arrays(V, F, "tube"), rules).to_dict()
    layout = patch_layout(grid["quad_mesh"], grid["coarse_mesh"])
    done = complete_labelling(layout, labelling_of({"patches": [{"patch": 0, "texture": "rib-1x1"}]}, layout))
    kp = knit_pattern(layout, done, COARSE)
    row = kp.runs[0].full_rows[3]
    assert [kp.kind[s] for s in row.stitches][:6] == list("kpkpkp")
    assert "*k1, p1; rep from * 11 more times, k1 (25 sts)" in hand_pattern(kp).text  # 25 sts round: odd
    assert all(p.validated for p in knitout_programs(kp))


def test_shaping_steeper_than_two_loops_per_stitch_is_refused():
    with pytest.raises(StitchError, match="more than 2 loops"):
        _shape(list(range(10)), 4, "even", "row 3")
    with pytest.raises(StitchError, match="more than 2"):
        _shape(list(range(4)), 9, "even", "row 3")
    merged = _shape(list(range(10)), 7, "even", "row 3")
    assert len(merged) == 7 and sorted(x for p in merged for x in p) == list(range(10))


def test_repeats_fold_and_read_back():
    tokens = (["k"] * 6 + ["k2tog"]) * 6
    assert fold(tokens) == "*k6, k2tog; rep from * to end"
    assert parse_row("Rnd 4: *k6, k2tog; rep from * to end (42 sts).", 48) == (48, 42, 42)
    said = fold(["k"] * 3 + (["k"] * 5 + ["k2tog"]) * 4 + ["k"] * 2)
    taken, made, _ = parse_row(said, 33)
    assert (taken, made) == (33, 29)


def test_yarn_follows_the_gauge_by_munden():
    g = parse_gauge("20x25")
    # 0.5 · (5.0 / 2.5 rows per cm + 3.8 / 2.0 sts per cm) = 1.95 cm of yarn per stitch
    assert g.loop_length_cm() == pytest.approx(1.95)
    for bad in ("22", "0x30", "22x300", "abc"):
        with pytest.raises(ValueError, match="gauge"):
            parse_gauge(bad)


def test_the_yarn_estimate_adds_up(patterns):
    kp = patterns["hat"]
    y = kp.yarn(metres_per_100g=100)
    assert y["stitches"] == kp.stitches == sum(p["stitches"] for p in y["pieces"])
    assert y["metres"] == pytest.approx(kp.stitches * COARSE.loop_length_cm() / 100, abs=0.01)
    assert y["grams"] == pytest.approx(y["metres"], abs=0.1)  # 100 m per 100 g: a gram a metre


def test_equal_count_sides_get_equal_stitch_counts():
    from ecofab.knit.layout.labelling import side_role

    V, F, rules = fixture("hat")
    grid = build_grid_map(surface_from_arrays(V, F, "hat"), rules).to_dict()
    layout = patch_layout(grid["quad_mesh"], grid["coarse_mesh"])
    plain = complete_labelling(layout, labelling_of({}, layout))
    orient = plain.orientations()
    brim = sorted((s for s in layout.sides if s.other is None and side_role(s.label, orient[s.patch]) == "bottom"),
                  key=lambda s: s.length_cm)
    short, long = brim[0], brim[-1]
    assert long.length_cm > 1.2 * short.length_cm

    def first_counts(labels):
        done = complete_labelling(layout, labelling_of(labels, layout))
        kp = knit_pattern(layout, done, parse_gauge("22x30"))
        return dict(kp.runs[0].rows[0].segments)

    before = first_counts({})
    assert before[long.patch] > before[short.patch]
    after = first_counts({"equal_counts": [[short.id, long.id]]})
    assert after[long.patch] == after[short.patch]


def test_short_rows_are_planned_on_a_patch_whose_rows_of_quads_differ_in_width():
    # a patch that narrows towards a singularity has rows of 3 and of 2 quads (Spot with two C3, found by trying
    # it: the pattern job crashed summing the columns); the columns are resampled across the widest row
    from types import SimpleNamespace

    from ecofab.knit.layout.labelling import SHAPINGS
    from ecofab.knit.pattern.stitches import Run, _Builder

    fake = SimpleNamespace(lab=[SimpleNamespace(shaping=SHAPINGS.index("short-rows"))], gauge=Gauge(22, 30))
    run = Run(0, 0, [0], True, (0, 1))
    geo = {0: [{"columns": [2.0, 2.0, 6.0]}, {"columns": [2.0, 6.0]}]}  # cm: the right end 8 cm taller
    plan = _Builder._short_plan(fake, run, geo, 40)
    spans = [span for row in plan.values() for (_, *span) in row]
    # 8 cm × 3 rows/cm = 24 extra rows at the right end: 12 pairs, each a pair of rows over the right part
    assert len(spans) == 2 * 12 and all(hi == 1.0 and lo >= 1 / 3 for lo, hi in spans)
