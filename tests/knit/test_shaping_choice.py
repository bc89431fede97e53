"""Shaping chosen from the geometry (issue 31): the completion compares the heights of each patch's columns of quads
and the lengths of its rows and chooses short rows where one side is longer (a bend), increases and decreases where
the rows change length, none where nothing changes; the user's own shaping is kept; the label checks say in words
what the shaping does. Expectations are worked out from the fixtures' own dimensions (mesh/fixtures.py), not read
from the code: the elbow is a sleeve of radius a = 4 cm bent through 90° about an axis R = 12 cm away, so its
outside is (R + a)·π/2 and its inside (R − a)·π/2 long, a difference of a·π = 12.57 cm."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from ecofab.knit import schemas
from ecofab.knit.layout.labelling import SHAPINGS, check_labelling, complete_labelling
from ecofab.knit.layout.patch_grid import patch_layout
from ecofab.knit.layout.shaping import MIN_SHORT_CM, ShapingNeed, shaping_need
from ecofab.knit.mesh.fixtures import fixture
from ecofab.knit.mesh.surface import surface_from_arrays
from ecofab.knit.pattern.stitches import Gauge, _patch_row, knit_pattern
from ecofab.knit.pipeline import labelling_of
from ecofab.knit.services import build_grid_map
from ecofab.knit.views import LabelResultView

#: the elbow's dimensions (fixtures._elbow): tube radius, bend radius, and the mesh's sections round the tube
TUBE_A, BEND_R, AROUND = 4.0, 12.0, 24
#: outside minus inside of the 90° bend: (R + a)·π/2 − (R − a)·π/2
BEND_DIFF_CM = (BEND_R + TUBE_A) * math.pi / 2 - (BEND_R - TUBE_A) * math.pi / 2
COARSE = Gauge(8, 10)


def _layout(name):
    V, F, rules = fixture(name)
    out = build_grid_map(surface_from_arrays(V, F, name), rules).to_dict()
    return patch_layout(out["quad_mesh"], out["coarse_mesh"])


@pytest.fixture(scope="module")
def built():
    """Each layout once, with its completion from empty labels."""
    out = {}
    for name in ("elbow", "tube", "hat", "pants"):
        layout = _layout(name)
        done = complete_labelling(layout, labelling_of({}, layout))
        assert done.sat, name
        out[name] = (layout, done)
    return out


def _shaping(done, p):
    return SHAPINGS[done.labelling.patches[p].shaping]


def _sampling_factor(n_columns: int) -> float:
    """How much of the bend's outside-minus-inside the grid's columns can miss: a column's height is the mean of
    its two side edges, π/n either side of its middle (a factor cos(π/n) on the cos-profile of a bend), and its
    middle may be up to π/n from the outermost line (cos(π/n) again); the mesh's vertices lie on a polygon of
    AROUND sides inside the true tube (cos(π/AROUND) on the radius)."""
    return math.cos(math.pi / n_columns) ** 2 * math.cos(math.pi / AROUND)


def test_the_elbow_completed_from_empty_labels_is_short_rowed_by_the_bend(built):
    layout, done = built["elbow"]
    assert len(layout.grids) == 1 and _shaping(done, 0) == "short-rows"
    n_cols = len(shaping_need(layout, 0, done.labelling.patches[0].orientation).columns_cm)
    for gauge in (Gauge(22, 30), Gauge(18, 24)):
        kp = knit_pattern(layout, done, gauge)
        short = [r for run in kp.runs for r in run.rows if r.short is not None]
        # by hand: the difference in rows, a·π × rows/cm (37.7 at 22x30, 30.2 at 18x24), worked in whole pairs
        # (rounded down: at most 2 rows fewer) and measured on the grid's columns (at most the sampling factor
        # fewer: 12 columns round a 25 cm round at a 2 cm grid, 0.92)
        rows = BEND_DIFF_CM * gauge.rows_per_cm
        assert len(short) % 2 == 0
        assert rows * _sampling_factor(n_cols) - 2 <= len(short) <= rows, (gauge, len(short), rows)
        # the rounds keep the tube's round, 2π·a (less the grid's chords, ≤ 1.2 %): short rows add rows, not
        # stitches (the generator follows each round's measured length, so a count may round either way by 1)
        counts = {r.count for run in kp.runs for r in run.full_rows}
        assert max(counts) - min(counts) <= 1
        assert all(abs(c - 2 * math.pi * TUBE_A * gauge.stitches_per_cm) <= 1.5 for c in counts), counts


def test_the_elbow_short_rows_are_on_the_outside_of_the_bend(built):
    layout, done = built["elbow"]
    o = done.labelling.patches[0].orientation
    need = shaping_need(layout, 0, o)
    g = layout.grids[0]
    cols = g.columns(o)

    def from_axis(columns):  # the bend turns about the z axis: a point's distance from it is R + a·cos v
        centres = layout.V[layout.Q[g.quads[np.isin(cols, columns)]]].mean(axis=1)
        return float(np.hypot(centres[:, 0], centres[:, 1]).mean())

    assert len(need.taller) == 1 and from_axis(need.taller[0]) > BEND_R
    assert from_axis([int(np.argmin(need.columns_cm))]) < BEND_R
    # the shape by hand: outside minus inside a·π, across the round its diameter 2a, so the angle 90°
    assert BEND_DIFF_CM * _sampling_factor(len(need.columns_cm)) <= need.difference_cm <= BEND_DIFF_CM
    assert abs(need.width_cm - 2 * TUBE_A) <= 0.05 * 2 * TUBE_A
    assert 90 * _sampling_factor(len(need.columns_cm)) - 1 <= need.angle_deg <= 92


def test_the_completion_says_what_the_short_rows_do_to_the_bend(built):
    layout, done = built["elbow"]
    (note,) = done.shaping_notes
    m = re.search(r"patch 0: the bend of about (\d+)° becomes short rows on the outside \(the outside is "
                  r"([\d.]+) cm longer than the inside: about (\d+) short rows at 30 rows per 10 cm, the default "
                  r"gauge 22x30\)", note)
    assert m, note
    assert 90 * _sampling_factor(12) - 1 <= int(m.group(1)) <= 92
    assert abs(float(m.group(2)) - BEND_DIFF_CM) <= BEND_DIFF_CM * (1 - _sampling_factor(12)) + 0.05
    # the count it states is the count generated at that gauge
    kp = knit_pattern(layout, done, Gauge(22, 30))
    assert int(m.group(3)) == sum(r.short is not None for run in kp.runs for r in run.rows)
    assert LabelResultView.of(done).to_dict()["shaping_notes"] == [note]
    assert schemas.LabelResultView().validate(LabelResultView.of(done).to_dict()) == {}


def test_the_straight_tube_gets_no_short_rows_and_one_count(built):
    layout, done = built["tube"]
    assert _shaping(done, 0) == "none"
    kp = knit_pattern(layout, done, Gauge(22, 30))
    assert not any(r.short is not None for run in kp.runs for r in run.rows)
    counts = {r.count for run in kp.runs for r in run.full_rows}
    # a round of 2π·5 cm at 2.2 stitches/cm: 69.1 (the grid's chords a little shorter)
    assert len(counts) == 1 and abs(counts.pop() - 2 * math.pi * 5 * 2.2) <= 1.5
    assert "one stitch count" in done.shaping_notes[0]


def test_the_hat_shrinks_its_rounds_with_increases_and_decreases_not_short_rows(built):
    layout, done = built["hat"]
    assert "short-rows" not in {_shaping(done, g.id) for g in layout.grids}
    brim = sorted({s.patch for s in layout.sides if s.other is None})  # the patches on the hat's open edge
    assert brim and all(_shaping(done, p) == "incdec" for p in brim)
    kp = knit_pattern(layout, done, COARSE)
    assert not any(r.short is not None for run in kp.runs for r in run.rows)
    counts = [r.count for r in kp.runs[0].full_rows]
    assert abs(counts[0] - 2 * math.pi * 10 * COARSE.stitches_per_cm) <= 2 and counts[-1] < counts[0]
    assert all("by increases and decreases" in done.shaping_notes[p] for p in brim)


def test_a_users_shaping_is_kept_and_the_loss_said(built):
    layout, _ = built["elbow"]
    for shaping in ("none", "incdec"):
        done = complete_labelling(layout, labelling_of({"patches": [{"patch": 0, "shaping": shaping}]}, layout))
        assert done.sat and _shaping(done, 0) == shaping
        kp = knit_pattern(layout, done, COARSE)
        assert not any(r.short is not None for run in kp.runs for r in run.rows)
        (note,) = done.shaping_notes
        assert "bend of about" in note and "is lost" in note and f"you set its shaping to {shaping}" in note
    # and the other way: short rows the user asks for where the geometry does not need them
    hat, _ = built["hat"]
    done = complete_labelling(hat, labelling_of({"patches": [{"patch": 0, "shaping": "short-rows"}]}, hat))
    assert done.sat and _shaping(done, 0) == "short-rows"


def test_where_the_labels_forbid_the_short_rows_the_note_says_why(built):
    layout, _ = built["pants"]
    # patches 0 and 1 meet along their row ends (the body's sides) and are longer there than in the middle; with
    # patch 1 set to no shaping, short rows in patch 0 need a seam between them (short rows are shared across a side)
    between = sorted(s.id for s in layout.sides if {s.patch, s.other} == {0, 1} and s.id < (s.twin or -1))
    assert between
    done = complete_labelling(layout, labelling_of({"patches": [{"patch": 1, "shaping": "none"}]}, layout))
    assert _shaping(done, 0) == "incdec"  # its rows still shrink: the part of its shape that is left is kept
    note = done.shaping_notes[0]
    named = re.search(r"need a seam on sides? ([\d, ]+), and the completion keeps the fewest seams", note)
    assert "is lost" in note and named, note
    assert {int(x) for x in named.group(1).split(",")} <= set(between)
    forbid = {"patches": [{"patch": 1, "shaping": "none"}],
              "seams": [{"side": s, "seam": False} for s in between]}
    done = complete_labelling(layout, labelling_of(forbid, layout))
    note = done.shaping_notes[0]
    assert "short rows there contradict" in note and "you set patch 1's shaping to none" in note, note


def test_a_label_check_says_what_the_users_shaping_does(built):
    layout, _ = built["elbow"]
    checked = check_labelling(layout, labelling_of({"patches": [{"patch": 0, "shaping": "short-rows"}]}, layout))
    assert checked.sat and "becomes short rows on the outside" in checked.shaping_notes[0]
    undecided = check_labelling(layout, labelling_of({}, layout))
    assert "short rows would keep its shape" in undecided.shaping_notes[0]
    assert "bend of about" in undecided.shaping_notes[0]


def test_the_threshold_in_cm_and_in_share_of_the_height():
    def need(cols, rows=(10.0, 10.0), closed=False):
        return ShapingNeed(0, 2, closed, tuple(cols), tuple(rows))

    assert not need((10, 10, 10 + MIN_SHORT_CM - 0.1)).needs_short_rows  # under a pair of rows at 10 rows/10 cm
    assert need((10, 10, 10 + MIN_SHORT_CM + 0.1)).needs_short_rows
    assert not need((60, 60, 62.5)).needs_short_rows  # 2.5 cm, but 4 % of 62.5 cm: eased in blocking
    assert need((60, 60, 64)).needs_short_rows
    assert need((10, 10, 10), rows=(20, 10)).wanted == "incdec"
    assert need((10, 10, 10), rows=(20, 19.5)).wanted == "none"
    # a flat wedge: columns from the right end 10, 12, 14 cm over rows 10 cm long: Δ/w = 0.4 rad, the left end
    wedge = need((10, 12, 14))
    assert wedge.where() == "the left end" and abs(wedge.angle_deg - math.degrees(0.4)) < 1e-9
    # a round's long side may run past its first column: one block, the outside
    assert need((14, 10, 10, 14), closed=True).taller == [[3, 0]]
    assert need((14, 10, 14, 10), closed=True).angle_deg is None  # longer in two places: not one bend


def test_the_need_measures_the_columns_the_generator_short_rows(built):
    # the stitch generator's own per-row measure (stitches._patch_row), summed over the rows: the same columns
    for name in ("elbow", "hat"):
        layout, done = built[name]
        for g in layout.grids:
            o = done.labelling.patches[g.id].orientation
            rows = [_patch_row(layout, g.id, o, r) for r in range(g.height(o))]
            need = shaping_need(layout, g.id, o)
            assert np.allclose(np.sum([r["columns"] for r in rows], axis=0), need.columns_cm)
            assert np.allclose([r["bottom"] for r in rows] + [rows[-1]["top"]], need.rows_cm)
