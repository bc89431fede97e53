"""The hand pattern read back as a knitter reads it (``pattern_reader``: a parser written from the abbreviations,
independent of the writer) for every knit fixture — round and flat, plain, textured, shaped and short-rowed — and
for a hat graded in three sizes: every row takes the stitches on the needle and makes the count it states, every
section between markers holds the stitch graph's count for its patch, held stitches are picked up where they are
said to be, every seam's edges are found by markers that were placed, and the abbreviations listed are the ones
used.

Layouts are the machine-program tests' cached ones (small scales); Spot is the real mesh of tests/fixtures."""

from __future__ import annotations

import functools
import gzip
import math
import re

import pytest

from ecofab.knit.layout.labelling import complete_labelling
from ecofab.knit.layout.patch_grid import patch_layout
from ecofab.knit.mesh.surface import load_surface, surface_from_arrays
from ecofab.knit.pattern.grading import graded_patterns, size_name
from ecofab.knit.pattern.hand_pattern import hand_pattern, hand_pattern_sizes, seam_letters
from ecofab.knit.pattern.stitches import Gauge, knit_pattern
from ecofab.knit.pipeline import labelling_of
from ecofab.knit.services import build_grid_map

from .test_hand_pattern_reader import Reader, ReadError, select_size
from .test_machine_programs import FIXTURES, _layout, _scaled

G = Gauge(22, 30)


@functools.cache
def _extra_layout(name: str):  # noqa: ANN202
    if name == "spot":  # Keenan Crane's Spot (CC0), ×10 cm, a line seam (C1) at each end, as the machine test
        surface = load_surface(gzip.decompress((FIXTURES / "spot.obj.gz").read_bytes()), "spot.obj", 10)
        rules = {"grid_cm": 2, "rules": [{"rule": "C1", "at": [0.0, -0.81, 10.49], "spread_cm": 1, "axis": [1, 0, 0]},
                                         {"rule": "C1", "at": [0.0, 3.01, -6.69], "spread_cm": 1, "axis": [1, 0, 0]}]}
    else:
        V, F, rules = _scaled(name, 0.5)
        surface = surface_from_arrays(V, F, name)
    grid = build_grid_map(surface, rules).to_dict()
    return patch_layout(grid["quad_mesh"], grid["coarse_mesh"])


def _lay(name: str):  # noqa: ANN202
    return _extra_layout(name) if name in ("spot", "torus") else _layout(name)


FLAT = {"patch": 0, "orientation": "S"}  # the hat's and the capsule's patch 0 turned: knit as sheets
CASES = {
    "tube": ("tube", {}),
    "tube-rib-2x2": ("tube", {"patches": [{"patch": 0, "texture": "rib-2x2"}]}),
    "tube-cable": ("tube", {"patches": [{"patch": 0, "texture": "cable-4-front"}]}),
    "hat-rounds": ("hat", {}),
    "hat-lean-left": ("hat", {"patches": [{"patch": p, "shaping": "incdec", "lean": "left"} for p in range(4)]}),
    "hat-flat": ("hat", {"patches": [FLAT]}),
    "hat-flat-seed": ("hat-wide", {"patches": [{"patch": 4, "orientation": "N", "texture": "seed"}]}),
    "elbow-short-rows": ("elbow", {"patches": [{"patch": 0, "shaping": "short-rows"}]}),
    "capsule": ("capsule", {}),
    "capsule-flat": ("capsule", {"patches": [FLAT]}),
    "pants": ("pants", {}),
    "torus": ("torus", {}),
    "spot": ("spot", {}),
}


def _kp(case: str, gauge: Gauge = G):  # noqa: ANN202
    name, labels = CASES[case]
    lay = _lay(name)
    done = complete_labelling(lay, labelling_of(labels, lay))
    assert done.sat, done.explanation
    return knit_pattern(lay, done, gauge)


def _check_against_graph(kp, reader: Reader) -> None:  # noqa: ANN001
    """What the reader found is the stitch graph's: per part, each full row's count and its sections' counts
    (between markers, right-side order), the short rows, the seams."""
    assert sorted(reader.parts) == [r.id + 1 for r in kp.runs]
    for run in kp.runs:
        part = reader.parts[run.id + 1]
        assert part.closed == run.closed
        rows = run.full_rows[1:] if part.cast_on else run.full_rows
        assert part.counts == [r.count for r in rows]
        assert part.segments == [[n for _, n in r.segments] for r in rows]  # each patch's count, by its markers
        assert part.short_rows == [r.count for r in run.rows if r.short is not None]
        # a cable cross is said on exactly the rows whose stitches cross (C4F; C4Fp from the wrong side)
        for words, row in zip(part.row_words, rows, strict=True):
            assert bool(re.search(r"\bC\d[FB]p?\b", words)) == any(s in kp.crossing for s in row.stitches), words
        for row_n, cm in getattr(part, "lengths", []):  # "work even until the piece measures X cm"
            assert abs(cm - row_n / kp.gauge.rows_per_cm) <= 0.25 + 1e-9


def _read(text: str) -> Reader:
    try:
        return Reader(text).read()
    except ReadError as exc:
        raise AssertionError(f"{exc}\n\n{text}") from None


def _abbreviations_listed(text: str) -> set[str]:
    sec = text.split("\nABBREVIATIONS\n", 1)[1].split("\n\n", 1)[0]
    return {line.split(" = ", 1)[0] for line in sec.splitlines()}


STITCH_WORDS = {"k", "p", "k2tog", "ssk", "p2tog", "ssp", "kfb", "pfb", "w&t", "pm", "sm", "CO", "BO", "rep", "m"}


@pytest.mark.parametrize("case", list(CASES))
def test_every_row_of_the_pattern_reads_back_to_the_stitch_graph(case):
    kp = _kp(case)
    hp = hand_pattern(kp)
    reader = _read(hp.text)
    if case == "tube-cable":  # the case has crosses to say (the rows that cross are checked against the graph)
        assert kp.crossing and re.search(r"\bC4F\b", hp.text)
    if case == "elbow-short-rows":
        assert any(p.short_rows for p in reader.parts.values())
    _check_against_graph(kp, reader)
    listed = _abbreviations_listed(hp.text)
    used = {t for t in reader.tokens_used if not t.startswith("C") or t == "CO"}
    cables = {t for t in reader.tokens_used if re.fullmatch(r"C\d[FB]p?", t)}
    assert used <= listed and cables <= listed  # every abbreviation the rows use is listed …
    assert {a for a in listed if a in STITCH_WORDS} <= used | {"BO", "CO"}  # … and none that they do not
    # seams: lettered A, B, … in the finishing as seam_letters names them for the schematic
    said = re.findall(r"^Seam ([A-Z]+) ", hp.text, re.M)
    assert said == [k for k, v in seam_letters(kp).items() if v.startswith("Seam")] and len(said) == len(kp.seams)
    # no stretch of plain rounds or rows written out one line each
    lines = hp.text.splitlines()
    for a, b in zip(lines, lines[1:], strict=False):
        assert not (a.split(": ", 1)[-1] == b.split(": ", 1)[-1] and re.match(r"\s*Rnd \d+:", a)
                    and re.match(r"\s*Rnd \d+:", b)), (a, b)


def test_the_cases_cover_flat_and_round_parts():
    kinds = {r.closed for case in ("hat-flat", "capsule-flat", "hat-rounds", "tube") for r in _kp(case).runs}
    assert kinds == {True, False}
    assert all(not r.closed for r in _kp("hat-flat").runs)


@pytest.mark.parametrize("case", ["hat-rounds", "hat-flat"])
def test_a_pattern_graded_in_three_sizes_reads_back_for_each_size(case):
    name, labels = CASES[case]
    lay = _lay(name)
    done = complete_labelling(lay, labelling_of(labels, lay))
    base = knit_pattern(lay, done, G)
    own = max(r.count for run in base.runs for r in run.full_rows) / G.stitches_per_cm
    sizes = [round(own * k) for k in (0.85, 1.0, 1.15)]
    kps = graded_patterns(lay, done, G, sizes)
    hp = hand_pattern_sizes(kps, [size_name(s) for s in sizes])
    assert re.search(r"^  CO \d+ \(\d+, \d+\) sts\.", hp.text, re.M), hp.text[:2000]
    for i, kp in enumerate(kps):
        text = select_size(hp.text, i)
        _check_against_graph(kp, _read(text))
        # the size's largest circumference is its measurement, to within a stitch
        widest = max(r.count for run in kp.runs for r in run.full_rows if run.closed or case == "hat-flat")
        assert abs(widest / G.stitches_per_cm - sizes[i]) <= 1.5 / G.stitches_per_cm + 0.5


def test_a_tube_s_rounds_are_its_circumference_at_the_gauge_to_within_a_stitch():
    # the tube fixture: radius 5 cm at half size (2.5 cm), a 32-sided prism: its round is 2·32·r·sin(π/32) =
    # 15.68 cm, 34.5 sts at 22 sts per 10 cm; the text's every round (read back) within one stitch of it
    part = _read(hand_pattern(_kp("tube")).text).parts[1]
    round_cm = 2 * 32 * 2.5 * math.sin(math.pi / 32)
    assert part.counts and all(abs(n - round_cm * G.stitches_per_cm) < 1 for n in part.counts)
