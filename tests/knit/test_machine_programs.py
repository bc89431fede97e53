"""Machine programs a knitting machine can knit, at the gauges knitters use (22x30 worsted, 18x24 aran) and a
coarse 8x10, over a representative set: flat and round, narrow and wide parts, every shaping (none, increases and
decreases evenly and leaning, short rows), textures, parts joined on the machine, and random labellings from the
Z3 completion. Each program is checked two independent ways: the virtual knitting machine (knitout-interpreter,
its warnings as errors) and our own simulation over the stitch graph (every pattern stitch made once, through
exactly the loops the pattern says; floats within the machine's limit), and the two must count the same loops.

The fixtures are the generated ones at half size or less (the hat at three quarters, so its flat parts are wider
than the machine's float limit): the same topology and layouts with a fraction of the stitches, so the virtual
machine's run stays short."""

from __future__ import annotations

import copy
import functools
import gzip
import random
from pathlib import Path

import pytest

from ecofab.knit.layout.labelling import ORIENTATIONS, complete_labelling
from ecofab.knit.layout.patch_grid import patch_layout
from ecofab.knit.mesh.fixtures import fixture
from ecofab.knit.mesh.surface import load_surface, surface_from_arrays
from ecofab.knit.pattern.knitout import MAX_FLOAT, MachineLimitError, knitout_programs, validate_knitout
from ecofab.knit.pattern.machine_check import check_program
from ecofab.knit.pattern.stitches import Gauge, knit_pattern
from ecofab.knit.pattern.textures import TEXTURES
from ecofab.knit.pipeline import labelling_of
from ecofab.knit.services import build_grid_map

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "meshes"
GAUGES = {"22x30": Gauge(22, 30), "18x24": Gauge(18, 24), "8x10": Gauge(8, 10)}


def _scaled(name: str, k: float):  # noqa: ANN202
    """A fixture and its rules scaled by ``k`` (the grid too, so the layout is the same)."""
    V, F, rules = fixture(name)
    r = copy.deepcopy(rules)
    r["grid_cm"] *= k
    for rule in r.get("rules", []):
        rule["at"] = [c * k for c in rule["at"]]
        if "spread_cm" in rule:
            rule["spread_cm"] *= k
    for seam in r.get("seams", []):
        seam["points"] = [[c * k for c in p] for p in seam["points"]]
    return V * k, F, r


#: the layouts, by name: (fixture, scale)
SIZES = {"tube": ("tube", 0.5), "hat": ("hat", 0.5), "hat-wide": ("hat", 0.75), "elbow": ("elbow", 0.5),
         "pants": ("pants", 0.3), "capsule": ("capsule", 0.5)}


@functools.cache
def _layout(key: str):  # noqa: ANN202
    """A layout built once per test process (a cache, not a module fixture, so the tests spread over workers)."""
    name, k = SIZES[key]
    V, F, rules = _scaled(name, k)
    grid = build_grid_map(surface_from_arrays(V, F, name), rules).to_dict()
    return patch_layout(grid["quad_mesh"], grid["coarse_mesh"])


class _Layouts:
    def __getitem__(self, key: str):  # noqa: ANN204
        return _layout(key)


@pytest.fixture
def layouts():
    return _Layouts()


def _programs_pass(kp, vm: bool = True):  # noqa: ANN001, ANN202
    """Every program of ``kp`` passes both checks; together they make every stitch of the pattern once."""
    programs = knitout_programs(kp, validate=False)
    made: list[int] = []
    for prog in programs:
        ours = check_program(prog.text, kp.parents, prog.stitches)
        assert ours.ok, ours.summary() + "\n" + "\n".join(ours.errors[:5])
        assert ours.stitches_matched == ours.stitches_expected == len(prog.stitches)
        assert ours.longest_float <= MAX_FLOAT and ours.held == 0
        if vm:
            ok, error, loops, _ = validate_knitout(prog.text)
            assert ok, error
            assert loops == ours.loops  # two simulations of the same program agree
        made += prog.stitches
    assert sorted(made) == list(range(kp.stitches))
    return programs


# flat and round, narrow and wide, each shaping and texture: (layout, labels)
FLAT_CROWN = {"patch": 4, "orientation": "N"}  # the hat's crown patch turned: the hat is knit as sheets
CASES = {
    "tube": ("tube", {}),
    "tube-rib-2x2": ("tube", {"patches": [{"patch": 0, "texture": "rib-2x2"}]}),
    "tube-seed": ("tube", {"patches": [{"patch": 0, "texture": "seed"}]}),
    "hat-rounds": ("hat", {}),
    "hat-decreases-lean-right": ("hat", {"patches": [{"patch": p, "shaping": "incdec", "lean": "right"}
                                                     for p in range(4)]}),
    "hat-flat-garter": ("hat-wide", {"patches": [{**FLAT_CROWN, "texture": "garter"}]}),
    "hat-flat-diamond": ("hat-wide", {"patches": [{**FLAT_CROWN, "texture": "diamond"}]}),
    "elbow-short-rows": ("elbow", {"patches": [{"patch": 0, "shaping": "short-rows"}]}),
    "capsule": ("capsule", {}),
    "pants": ("pants", {}),
}


@pytest.mark.parametrize("gauge", list(GAUGES))
@pytest.mark.parametrize("case", list(CASES))
def test_every_program_passes_the_virtual_machine_and_our_check(layouts, case, gauge):
    name, labels = CASES[case]
    layout = layouts[name]
    done = complete_labelling(layout, labelling_of(labels, layout))
    assert done.sat, done.explanation
    _programs_pass(knit_pattern(layout, done, GAUGES[gauge]))


@pytest.mark.parametrize("gauge", list(GAUGES))
def test_a_flat_textured_hat_with_a_seam_is_one_program_the_machine_knits(layouts, gauge):
    # the case: the crown turned, rib 2x2, a seam on side 1; every part was refused (the first two knit
    # passes ran the same way: "Long float greater than 20 formed between f4 and f42")
    layout = layouts["hat-wide"]
    labels = {"patches": [{**FLAT_CROWN, "texture": "rib-2x2"}], "seams": [{"side": 1, "seam": True}]}
    done = complete_labelling(layout, labelling_of(labels, layout))
    kp = knit_pattern(layout, done, GAUGES[gauge])
    flat = [r for r in kp.runs if not r.closed]
    assert flat and max(r.rows[0].count for r in flat) > 20 or gauge == "8x10"  # wider than the old limit
    programs = _programs_pass(kp)
    assert len(programs) == len({r.piece for r in kp.runs})  # one program per piece, parts joined on the machine
    assert any("on the machine" in note for p in programs for note in p.notes)


def test_short_rows_at_a_real_gauge_turn_inside_the_round(layouts):
    # the elbow at 22x30: short rows were entered from the round's start ("Long float … between b57 and f28")
    layout = layouts["elbow"]
    done = complete_labelling(layout, labelling_of({"patches": [{"patch": 0, "shaping": "short-rows"}]}, layout))
    kp = knit_pattern(layout, done, GAUGES["22x30"])
    shorts = [r for r in kp.runs[0].rows if r.short is not None]
    assert len(shorts) >= 10
    (prog,) = _programs_pass(kp)
    # each short row turns on its own last stitch: the program knits each short-row stitch where the pattern does
    assert check_program(prog.text, kp.parents, prog.stitches).longest_float <= 4


def test_the_legs_join_the_body_on_the_machine(layouts):
    layout = layouts["pants"]
    done = complete_labelling(layout, labelling_of({}, layout))
    kp = knit_pattern(layout, done, GAUGES["18x24"])
    body = [r for r in kp.runs if len([p for p in r.starts.values() if p]) == 2]
    assert body, "the pants' body continues both legs"
    (prog,) = _programs_pass(kp)
    assert sorted(prog.runs) == [r.id for r in kp.runs]
    assert f"part {body[0].id + 1} is knit on from parts" in " ".join(prog.notes)
    # the body's first round is knit through the legs' last loops (not cast on and sewn)
    first = body[0].rows[0].stitches
    assert all(kp.parents[s] for s in first)


def test_a_run_too_wide_for_the_machine_is_refused_in_words():
    # a sleeve 25 cm across (78.5 cm round) at 80 sts/10 cm: 628 stitches, 628 needles in half gauge; 540 a bed
    V, F, rules = _scaled("tube", 2.5)
    grid = build_grid_map(surface_from_arrays(V, F, "tube"), rules).to_dict()
    layout = patch_layout(grid["quad_mesh"], grid["coarse_mesh"])
    done = complete_labelling(layout, labelling_of({}, layout))
    with pytest.raises(MachineLimitError, match=r"part 1 needs 6\d\d needles .*the machine has 540"):
        knitout_programs(knit_pattern(layout, done, Gauge(80, 30)), validate=False)
    _programs_pass(knit_pattern(layout, done, Gauge(22, 30)), vm=False)  # at worsted gauge it fits: 173 sts


@pytest.mark.parametrize("seed", range(6))
def test_random_labellings_completed_by_z3_knit_on_the_machine(layouts, seed):
    """A property: whatever a user fixes (a patch's orientation, shaping, lean, texture; a seam) and Z3 completes,
    the machine programs pass both checks. Fixed seeds, so a failure is reproducible."""
    rng = random.Random(seed)
    name = rng.choice(["tube", "hat", "elbow", "capsule"])
    layout = layouts[name]
    patches = []
    for p in rng.sample(range(len(layout.grids)), k=min(2, len(layout.grids))):
        item: dict = {"patch": p}
        if rng.random() < 0.5:
            item["orientation"] = rng.choice(ORIENTATIONS)
        item["shaping"] = rng.choice(["none", "incdec", "short-rows"])
        if item["shaping"] == "incdec":
            item["lean"] = rng.choice(["even", "right", "left"])
        item["texture"] = rng.choice(sorted(TEXTURES))
        patches.append(item)
    doc: dict = {"patches": patches}
    twins = [s.id for s in layout.sides if s.twin is not None and s.id < s.twin]
    if twins and rng.random() < 0.5:
        doc["seams"] = [{"side": rng.choice(twins), "seam": True}]
    done = complete_labelling(layout, labelling_of(doc, layout))
    if not done.sat:  # a contradictory choice is said so, never knit: try the patches' textures alone
        done = complete_labelling(layout, labelling_of(
            {"patches": [{"patch": it["patch"], "texture": it["texture"]} for it in patches]}, layout))
    assert done.sat
    gauge = GAUGES[rng.choice(list(GAUGES))]
    try:
        kp = knit_pattern(layout, done, gauge)
    except Exception as exc:  # shaping steeper than two loops per stitch is refused in words, before the machine
        assert "loops per stitch" in str(exc) or "stitches" in str(exc), exc
        return
    _programs_pass(kp)


def test_a_real_mesh_whose_round_shifts_on_the_needles_knits(tmp_path):
    # Keenan Crane's Spot (CC0; tests/fixtures/README.md) at 10 × (cm), closed by a line seam (C1) at each end: a
    # tube whose count changes round by round, so its loops shift on the needles and go round the fold; the
    # carrier used to be left behind after a round of transfers ("Long float … between b47 and f70")
    data = gzip.decompress((FIXTURES / "spot.obj.gz").read_bytes())
    surface = load_surface(data, "spot.obj", 10)
    rules = {"grid_cm": 2, "rules": [{"rule": "C1", "at": [0.0, -0.81, 10.49], "spread_cm": 1, "axis": [1, 0, 0]},
                                     {"rule": "C1", "at": [0.0, 3.01, -6.69], "spread_cm": 1, "axis": [1, 0, 0]}]}
    grid = build_grid_map(surface, rules).to_dict()
    layout = patch_layout(grid["quad_mesh"], grid["coarse_mesh"])
    done = complete_labelling(layout, labelling_of({}, layout))
    kp = knit_pattern(layout, done, GAUGES["22x30"])
    counts = [r.count for r in kp.runs[0].full_rows]
    assert max(counts) - min(counts) > 20  # the round grows and shrinks: loops move between rows
    (prog,) = _programs_pass(kp)
    assert any(line.startswith("rack ") for line in prog.text.splitlines())


def test_a_patch_longer_at_both_ends_gets_short_rows_at_both(layouts):
    # the pants' body patches are longer along their wales at both ends (towards each leg's outside): the label
    # check says "at both ends", and the pattern shapes both, not only the longer block
    layout = layouts["pants"]
    done = complete_labelling(layout, labelling_of({}, layout))
    kp = knit_pattern(layout, done, GAUGES["22x30"])
    shaped = [p for p in range(len(layout.grids))
              if any(n.startswith(f"patch {p}:") and "short rows at both ends" in n for n in done.shaping_notes)]
    assert shaped, done.shaping_notes
    for run in kp.runs:
        for p in set(shaped) & set(run.patches):
            ends = {"start": 0, "end": 0}
            for r in run.rows:  # a short row's span against its patch's segment in that row
                if r.short is not None:
                    offset = sum(n for q, n in r.segments[: run.patches.index(p)])
                    width = dict(r.segments)[p]
                    ends["start"] += r.short[0] == offset
                    ends["end"] += r.short[1] == offset + width
            # the fixture is symmetric about the legs' plane: as many short rows at each end, give or take a pair
            assert min(ends.values()) >= 4 and abs(ends["start"] - ends["end"]) <= 2, (p, ends)
    _programs_pass(kp)
