"""Charts as a knitter reads them (issue 33): row numbers as the written instructions count them — every round at
the right, right-side rows at the right and wrong-side rows at the left when flat —, stitch numbers along the
bottom, a legend of every symbol the chart uses, texture repeats boxed, and a large chart cut into windows that a
printed page holds at squares of at least 4 mm, each stitch in exactly one window. The expected numbers come from
the stitch graph's rows and the instructions' text, not from the chart code.

Layouts: the generated fixtures at half size (cached per process, as the machine-program tests do)."""

from __future__ import annotations

import re

import pytest

from ecofab.knit.layout.labelling import complete_labelling
from ecofab.knit.pattern.charts import chart_figure, chart_of, chart_svg, chart_windows
from ecofab.knit.pattern.hand_pattern import hand_pattern
from ecofab.knit.pattern.pattern_pdf import CHART_CELL_PT, FRAME_HEIGHT, FRAME_WIDTH, chart_window_figures
from ecofab.knit.pattern.stitches import Gauge, knit_pattern
from ecofab.knit.pipeline import labelling_of
from tests.knit.test_machine_programs import _layout

MM = 72 / 25.4


def _kp(key: str, labels: dict | None = None, gauge: Gauge = Gauge(22, 30)):  # noqa: ANN202
    lay = _layout(key)
    done = complete_labelling(lay, labelling_of(labels or {}, lay))
    assert done.sat
    return knit_pattern(lay, done, gauge)


def _texts(svg: str) -> list[tuple[float, float, str, str]]:
    """(x, y, anchor, text) of every text element."""
    return [(float(x), float(y), a, t) for x, y, a, t in
            re.findall(r'<text x="([\d.]+)" y="([\d.]+)" [^>]*text-anchor="(\w+)"[^>]*>([^<]*)</text>', svg)]


def _grid_box(svg: str) -> tuple[float, float, float, float]:
    cells = [(float(x), float(y), float(w)) for x, y, w in
             re.findall(r'<rect x="([\d.]+)" y="([\d.]+)" width="([\d.]+)"', svg)]
    return (min(c[0] for c in cells), max(c[0] + c[2] for c in cells), min(c[1] for c in cells),
            max(c[1] + c[2] for c in cells))


def test_every_round_is_numbered_at_the_right_from_1_as_the_instructions_count_them():
    kp = _kp("tube")
    (run,) = kp.runs
    assert run.closed
    svg = chart_svg(kp, 0)
    left, right, top, bottom = _grid_box(svg)
    at_right = [(y, t) for x, y, a, t in _texts(svg) if x > right and y < bottom and a == "start"]
    at_left = [t for x, y, a, t in _texts(svg) if x < left and a == "end"]
    labels = [t for _, t in sorted(at_right, reverse=True)]  # from the bottom up
    # the tube is cast on: its first round is the cast-on, then rounds 1 … n
    n = len(run.full_rows) - 1
    assert labels == ["CO"] + [str(k) for k in range(1, n + 1)]
    assert at_left == []  # nothing at the left of a chart in the round
    # the instructions' last round is the chart's last number
    said = [int(b or a) for a, b in re.findall(r"\bRnds? (\d+)(?:[–-](\d+))?", hand_pattern(kp).text)]
    assert max(said) == n


def test_flat_rows_are_numbered_right_side_at_the_right_and_wrong_side_at_the_left():
    kp = _kp("hat")
    flat = [r for r in kp.runs if not r.closed]
    assert flat, "the hat's crown is knit flat"
    run = flat[0]
    svg = chart_svg(kp, run.id)
    left, right, top, bottom = _grid_box(svg)
    texts = _texts(svg)
    rs = sorted((y, t) for x, y, a, t in texts if x > right and y < bottom and t.isdigit())
    ws = sorted((y, t) for x, y, a, t in texts if x < left and a == "end" and t.isdigit())
    rs_n, ws_n = {int(t) for _, t in rs}, {int(t) for _, t in ws}
    # the crown is worked on from the brim's stitches: its first row is Row 1 (a right-side row)
    n = len(run.full_rows)
    assert rs_n == set(range(1, n + 1, 2)) and ws_n == set(range(2, n + 1, 2))
    # the text's last row of the part is the chart's last (alone, or ending a stretch of rows alike)
    assert re.search(rf"\bRows? (?:\d+[–-])?{n}\b", hand_pattern(kp).text)


def test_stitch_numbers_run_from_the_right_along_the_bottom():
    kp = _kp("tube")
    svg = chart_svg(kp, 0)
    left, right, top, bottom = _grid_box(svg)
    below = sorted((x, int(t)) for x, y, a, t in _texts(svg) if bottom < y < bottom + 15 and t.isdigit())
    widest = max(r.count for r in kp.runs[0].full_rows)
    numbers = [n for _, n in below]
    assert numbers[-1] == 1 and numbers[0] == widest  # stitch 1 at the right
    assert numbers == sorted(numbers, reverse=True)


def test_the_legend_names_every_symbol_the_part_uses():
    kp = _kp("hat", {"patches": [{"patch": 0, "texture": "rib-2x2"}]})
    run = kp.runs[0]
    stitches = [s for row in run.rows for s in row.stitches]
    children: dict[int, int] = {}
    for s in stitches:
        for x in kp.parents[s]:
            children[x] = children.get(x, 0) + 1
    decreases = any(len(kp.parents[s]) == 2 for s in stitches)
    purls = any(kp.kind[s] == "p" for s in stitches)
    svg = chart_svg(kp, run.id)
    words = " ".join(t for *_, t in _texts(svg))
    assert decreases and purls
    assert "decrease" in words and "purl" in words and "knit" in words
    # rib 2x2 repeats over 4 stitches: its repeat is boxed and said
    assert "one repeat of rib-2x2 (4 sts wide" in words
    assert "no stitch" in words  # the brim narrows towards the crown


def test_a_cable_is_in_the_legend_with_its_abbreviation():
    kp = _kp("tube", {"patches": [{"patch": 0, "texture": "cable-4-front"}]})
    words = " ".join(t for *_, t in _texts(chart_svg(kp, 0)))
    assert "C4F (green)" in words and "cable needle" in words


def test_a_large_chart_is_cut_into_page_windows_each_stitch_in_exactly_one():
    kp = _kp("pants")
    body = max(kp.runs, key=lambda r: len(r.rows))
    ch = chart_of(kp, body.id)
    windows = chart_windows(ch, 40, 50)
    assert len(windows) > 1
    seen: dict[tuple[int, int], int] = {}
    for (c0, c1), (r0, r1) in windows:
        assert c1 - c0 <= 40 and r1 - r0 <= 50
        for r in range(r0, r1):
            for c in ch.rows[r].cells:
                if c0 <= c < c1:
                    seen[(r, c)] = seen.get((r, c), 0) + 1
    every = {(r, c) for r, row in enumerate(ch.rows) for c in row.cells}
    assert set(seen) == every and set(seen.values()) == {1}
    assert sum(len(r.cells) for r in ch.rows) == sum(r.count if r.short is None else len(r.stitches)
                                                     for r in body.rows)


def test_the_pdf_s_chart_windows_fit_the_page_at_4_mm_squares_with_captions_inside():
    kp = _kp("pants")
    figs = chart_window_figures(kp, FRAME_WIDTH, FRAME_HEIGHT)
    assert CHART_CELL_PT >= 4 * MM - 1e-9
    for fig, cell in figs:
        assert cell >= 4 * MM - 1e-9
        assert fig.width <= FRAME_WIDTH + 1e-6 and fig.height <= FRAME_HEIGHT + 1e-6  # never shrunk to fit
        from ecofab.knit.pattern.drawing import text_width

        for item in fig.items:  # every word inside the figure
            if item[0] == "text":
                _, x, _, text, size, anchor, bold, _ = item
                w = text_width(text, size, bold)
                x0 = x - w if anchor == "end" else x - w / 2 if anchor == "middle" else x
                assert x0 >= -0.5 and x0 + w <= fig.width + 0.5, text


def test_a_window_repeats_its_numbers_on_every_side():
    kp = _kp("pants")
    body = max(kp.runs, key=lambda r: len(r.rows))
    ch = chart_of(kp, body.id)
    (c0, c1), (r0, r1) = chart_windows(ch, 40, 50)[-1]
    svg = chart_figure(ch, (c0, c1), (r0, r1)).svg()
    texts = _texts(svg)
    numbered = [r.label for r in ch.rows[r0:r1] if r.numbered]
    assert numbered and all(any(t == lab for *_, t in texts) for lab in numbered)
    assert any(t == str(c0 + 1) for *_, t in texts) and any(t == str(c1) for *_, t in texts)


@pytest.mark.parametrize("key", ["hat"])
def test_the_chart_svg_has_one_square_per_stitch(key):
    kp = _kp(key)
    for run in kp.runs:
        svg = chart_svg(kp, run.id)
        assert svg.count("<rect") == sum(len(r.stitches) for r in run.rows)
