"""The schematic (issue 33): each part drawn flat with its measurements — widths from the stitch counts and the
gauge, heights from the rows —, in cm and inches, its seams lettered as the instructions letter them; as SVG from
the API (and problem+json for a pattern that is not there). The expected figures are worked out here by hand from
the rows' counts and the gauge (and checked against the fixtures' real sizes), not read from the drawing code."""

from __future__ import annotations

import math
import re

from ecofab.knit.layout.labelling import complete_labelling
from ecofab.knit.pattern.hand_pattern import hand_pattern, seam_letters
from ecofab.knit.pattern.schematic import piece_outlines, schematic_svg, with_inches
from ecofab.knit.pattern.stitches import Gauge, knit_pattern
from ecofab.knit.pipeline import labelling_of
from tests.knit.test_api_cli import job_result
from tests.knit.test_machine_programs import _layout
from tests.knit.test_pattern_api_cli import hat_layout  # noqa: F401 — the fixture

G = Gauge(22, 30)  # 2.2 sts and 3 rows per cm


def _kp(key: str):  # noqa: ANN202
    lay = _layout(key)
    done = complete_labelling(lay, labelling_of({}, lay))
    return knit_pattern(lay, done, G)


def test_inches_to_the_nearest_quarter():
    assert with_inches(62.3) == "62.3 cm (24½ in)"  # 24.53 in
    assert with_inches(10.0) == "10.0 cm (4 in)"  # 3.94 in
    assert with_inches(5.7) == "5.7 cm (2¼ in)"  # 2.24 in
    assert with_inches(0.5) == "0.5 cm (¼ in)"


def test_the_tube_s_widths_and_length_are_its_stitches_and_rows_over_the_gauge():
    kp = _kp("tube")  # the sleeve at half size: 5 cm across, 10 cm long
    (run,) = kp.runs
    first, last = run.full_rows[0].count, run.full_rows[-1].count
    svg = schematic_svg(kp)
    # by hand: stitches ÷ 2.2 per cm around, rows ÷ 3 per cm long
    assert f"{first} sts = {first / 2.2:.1f} cm" in svg and "around" in svg
    assert f"{len(run.full_rows)} rows = {len(run.full_rows) / 3:.1f} cm" in svg
    # and those are the tube's real size: 2π × 2.5 cm round, 10 cm long (within a stitch and a row)
    assert abs(first / 2.2 - 2 * math.pi * 2.5) <= 1 / 2.2 + 0.3
    assert abs(len(run.full_rows) / 3 - 10) <= 1 / 3 + 0.3
    (pc,) = piece_outlines(kp)
    # drawn flat: a round is half its circumference wide
    assert math.isclose(pc.drawn_width_cm, max(r.count for r in run.full_rows) / 2.2 / 2, rel_tol=1e-9)
    assert last == first and pc.bottom_is == "cast on" and pc.top_is == "bound off"


def test_the_hat_s_outline_follows_its_rows_and_its_seams_are_lettered_as_the_text_letters_them():
    kp = _kp("hat")
    hand = hand_pattern(kp)
    pieces = piece_outlines(kp)
    brim = pieces[0]
    run = kp.runs[0]
    counts = [r.count for r in run.full_rows]
    # the outline's right edge, row by row: half of a flattened round's width, at rows ÷ 3 cm
    right = brim.outline[1: len(counts) + 1]
    for (x, y), n, k in zip(right, counts, range(1, len(counts) + 1), strict=True):
        assert math.isclose(x, n / 2.2 / 4, rel_tol=1e-9) and math.isclose(y, k / 3, rel_tol=1e-9)
    assert brim.top.count == counts[-1] and math.isclose(brim.top.cm, counts[-1] / 2.2)
    svg = schematic_svg(kp)
    for n in (counts[0], counts[-1]):
        assert f"{n} sts = {n / 2.2:.1f} cm" in svg
    # every seam the instructions letter is on the schematic, with the same letter
    text_seams = [k for k, v in seam_letters(kp).items() if v.startswith("Seam")]
    assert len(text_seams) == len(kp.seams) > 0
    drawn = sorted({letter for pc in pieces for letter, *_ in pc.seams})
    assert drawn == sorted(text_seams)
    for letter in text_seams:
        assert re.search(rf">{letter}</text>", svg)
        assert f"Seam {letter}" in hand.text
    # each seam is drawn at both its edges; one sewn to a flat part's row ends on the side the text names
    for letter in text_seams:
        assert sum(1 for pc in pieces for lt, *_ in pc.seams if lt == letter) == 2
        words = seam_letters(kp)[letter]
        for side in re.findall(r"row ends at the (right|left) edge", words):
            (x,) = [a for pc in pieces for lt, edge, a, _, _ in pc.seams if lt == letter and edge == "row ends"]
            assert (x > 0) == (side == "right")


def test_short_rows_raise_the_edge_they_are_worked_at():
    kp = _kp("pants")
    body = max(kp.runs, key=lambda r: len(r.rows))
    short = sum(r.short is not None for r in body.rows)
    assert short
    pc = piece_outlines(kp)[body.id]
    assert pc.short_rows == short
    assert pc.tallest_cm > pc.height.cm  # the wedge is taller than the plain rows
    assert pc.tallest_cm <= (len(body.rows)) / 3 + 1e-9  # never more than every row at one place


def test_every_word_of_the_schematic_is_inside_it():
    from ecofab.knit.pattern.drawing import text_width
    from ecofab.knit.pattern.schematic import schematic_figure

    for key in ("hat", "pants", "elbow"):
        fig = schematic_figure(_kp(key), width=498.0)
        for item in fig.items:
            if item[0] == "text":
                _, x, y, text, size, anchor, bold, _ = item
                w = text_width(text, size, bold)
                x0 = x - w if anchor == "end" else x - w / 2 if anchor == "middle" else x
                assert -0.5 <= x0 and x0 + w <= fig.width + 0.5 and 0 < y <= fig.height, (key, text)


def test_a_graded_pattern_has_a_schematic_per_size(client, hat_layout):  # noqa: F811
    started = client.post("/api/knit/patterns", json={"layout_id": hat_layout, "gauge": "8x10",
                                                      "machine_check": False, "sizes": [50, 58]})
    pid = started.get_json()["id"]
    pattern = job_result(client, started)
    assert [s["name"] for s in pattern["sizes"]] == ["50 cm", "58 cm"]
    widest = []
    for k in (0, 1):
        got = client.get(f"/api/knit/patterns/{pid}/sizes/{k}/schematic.svg")
        assert got.status_code == 200 and got.mimetype == "image/svg+xml"
        svg = got.get_data(as_text=True)
        assert f"Size {pattern['sizes'][k]['name']}" in svg
        # the brim's cast-on, stated as stitches ÷ 0.8 per cm: each size's largest circumference within a stitch
        (n,) = {int(m) for m in re.findall(r"cast on: (\d+) sts", svg)}
        assert f"{n} sts = {n / 0.8:.1f} cm" in svg
        assert abs(n / 0.8 - pattern["sizes"][k]["measurement_cm"]) <= 1 / 0.8 + 0.1
        widest.append(n)
    assert widest[1] > widest[0]
    assert client.get(f"/api/knit/patterns/{pid}/sizes/2/schematic.svg").status_code == 404
    # each size's charts: the larger size's brim chart is wider, numbered from its cast-on
    charts = [client.get(f"/api/knit/patterns/{pid}/sizes/{k}/charts/0.svg") for k in (0, 1)]
    assert all(c.status_code == 200 and c.mimetype == "image/svg+xml" for c in charts)
    squares = [c.get_data(as_text=True).count("<rect") for c in charts]
    assert squares[1] > squares[0] and all(">CO</text>" in c.get_data(as_text=True) for c in charts)
    assert client.get(f"/api/knit/patterns/{pid}/sizes/2/charts/0.svg").status_code == 404
    assert client.get(f"/api/knit/patterns/{pid}/sizes/0/charts/9.svg").mimetype == "application/problem+json"


def test_the_schematic_routes_answer_svg_and_problem_json(client, hat_layout):  # noqa: F811
    missing = client.get("/api/knit/patterns/no-such-job/schematic.svg")
    assert missing.status_code == 404 and missing.mimetype == "application/problem+json"
    assert client.get("/api/knit/patterns/no-such-job/sizes/0/schematic.svg").status_code == 404
    assert client.get("/api/knit/patterns/no-such-job/charts/0.svg").mimetype == "application/problem+json"
    started = client.post("/api/knit/patterns", json={"layout_id": hat_layout, "gauge": "8x10",
                                                      "machine_check": False})
    pid = started.get_json()["id"]
    pattern = job_result(client, started)
    sch = client.get(f"/api/knit/patterns/{pid}/schematic.svg")
    assert sch.status_code == 200 and sch.mimetype == "image/svg+xml"
    svg = sch.get_data(as_text=True)
    first = pattern["runs"][0]["counts"][0]
    assert svg.startswith("<svg") and f"{first} sts = {first / 0.8:.1f} cm" in svg  # 8 sts per 10 cm
    size0 = client.get(f"/api/knit/patterns/{pid}/sizes/0/schematic.svg")
    assert size0.status_code == 200 and size0.mimetype == "image/svg+xml"
    far = client.get(f"/api/knit/patterns/{pid}/sizes/3/schematic.svg")
    assert far.status_code == 404 and far.mimetype == "application/problem+json"
    chart = client.get(f"/api/knit/patterns/{pid}/charts/0.svg").get_data(as_text=True)
    assert ">CO</text>" in chart and "knit" in chart  # numbered, with its legend
