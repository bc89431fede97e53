"""The pattern PDF (issue 33) read back with an independent PDF reader (pypdf): every page carries the pattern's
name and "page n of m"; every line of the instructions is in the PDF whole — no word broken across a line or a
page without a hyphen (the old PDF cut lines every 110 characters: "row en|ds") and nothing lost to the font's
encoding —; the first page has the shape and the schematic before the instructions; graded sizes get a schematic
each. Layouts: the fixtures at half size or less (cached per process, as the machine-program tests do)."""

from __future__ import annotations

import io
import re

import pytest
from pypdf import PdfReader

from ecofab.knit.layout.labelling import complete_labelling
from ecofab.knit.pattern.hand_pattern import hand_pattern
from ecofab.knit.pattern.pattern_pdf import face_parts, pattern_pdf
from ecofab.knit.pattern.stitches import Gauge, knit_pattern
from ecofab.knit.pipeline import labelling_of
from tests.knit.test_machine_programs import _layout


def _kp(key: str, gauge: Gauge = Gauge(22, 30)):  # noqa: ANN202
    lay = _layout(key)
    done = complete_labelling(lay, labelling_of({}, lay))
    return knit_pattern(lay, done, gauge)


def _pages(pdf: bytes) -> list[str]:
    return [p.extract_text() or "" for p in PdfReader(io.BytesIO(pdf)).pages]


def _flat(text: str) -> str:
    return " ".join(text.split())


@pytest.fixture(scope="module")
def hat():
    kp = _kp("hat")
    hand = hand_pattern(kp, title="Half-size hat")
    return kp, hand, pattern_pdf(kp, hand)


def test_every_page_has_the_pattern_s_name_and_its_number_of_all(hat):
    _, _, pdf = hat
    pages = _pages(pdf)
    assert len(pages) >= 2
    for n, text in enumerate(pages, 1):
        assert "Half-size hat" in text and f"page {n} of {len(pages)}" in text, (n, text[:200])


@pytest.mark.parametrize("key", ["hat", "pants", "elbow"])
def test_every_line_of_the_instructions_is_in_the_pdf_whole(key):
    kp = _kp(key)
    hand = hand_pattern(kp, title=f"Test {key}")
    pages = _pages(pattern_pdf(kp, hand))
    # the body text with each page's header taken out, pages joined: a line broken at a page or a line end
    # without a hyphen would read as two words here ("row en ds")
    body = []
    for n, text in enumerate(pages, 1):
        lines = [ln for ln in text.splitlines() if ln.strip() not in (f"Test {key}", f"page {n} of {len(pages)}")
                 and not re.fullmatch(rf"\s*Test {key}\s*page {n} of {len(pages)}\s*", ln)]
        body.append(" ".join(lines))
    flat = _flat(" ".join(body))
    # (a heading in capitals in the text is a heading in the PDF: compared without case)
    missing = [ln for ln in hand.text.splitlines()[1:] if ln.strip() and _flat(ln).lower() not in flat.lower()]
    assert not missing, missing[:3]
    # and no word of the text appears only broken: each word of the instructions is a word of the PDF
    pdf_words = set(re.findall(r"[a-z]+", flat.lower()))
    text_words = set(re.findall(r"[a-z]+", "\n".join(hand.text.lower().splitlines()[1:])))
    assert text_words <= pdf_words, sorted(text_words - pdf_words)[:5]


def test_the_first_page_has_the_shape_and_the_schematic_before_the_instructions(hat):
    kp, _, pdf = hat
    first = _pages(pdf)[0]
    assert "Schematic" in first and "part 1" in first  # the picture's labels and the schematic's heading
    run = kp.runs[0]
    n = run.full_rows[0].count
    assert f"{n} sts = {n / 2.2:.1f} cm" in first  # the brim's cast-on width, from its count and the gauge
    assert first.index("Schematic") < first.index("Materials") if "Materials" in first else True


def test_the_charts_come_after_the_pieces_and_number_their_rows(hat):
    kp, hand, pdf = hat
    pages = _pages(pdf)
    charts_at = next(k for k, t in enumerate(pages) if re.search(r"^Charts$", t, re.M))
    assert not any("Part 1: Rnds" in t for t in pages[:charts_at])
    chart_text = " ".join(pages[charts_at:])
    assert "Part 1: Rnds CO–" in chart_text and "Part 2: Rows 1–" in chart_text


def test_the_shape_is_pictured_from_the_layout_s_quads_when_given(hat):
    kp, hand, plain = hat
    lay = _layout("hat")
    patch_of = [0] * len(lay.Q)
    for g in lay.grids:
        for q in g.quads:
            patch_of[int(q)] = g.id
    # each quad coloured by the part that knits its patch
    parts = face_parts(kp, patch_of)
    assert parts == [next(r.id for r in kp.runs if p in r.patches) for p in patch_of]
    assert set(parts) == {r.id for r in kp.runs}
    pdf = pattern_pdf(kp, hand, surface=(lay.V, lay.Q), face_part=parts)
    first = _pages(pdf)[0]
    assert "each part its own colour" in first and len(_pages(pdf)) == len(_pages(plain))


def test_graded_sizes_get_a_schematic_each():
    small, large = _kp("hat"), _kp("hat-wide")  # the same layout at 0.5 and 0.75 of the hat
    hand = hand_pattern(small, title="Graded hat")
    pages = _pages(pattern_pdf(small, hand, sizes=[small, large], size_names=["S", "L"]))
    text = " ".join(pages)
    assert "Schematic, size S" in text and "Schematic, size L" in text
    for kp in (small, large):
        n = kp.runs[0].full_rows[0].count
        assert f"{n} sts = {n / 2.2:.1f} cm" in text
    with pytest.raises(ValueError, match="2 size names for 1 sizes"):
        pattern_pdf(small, hand, sizes=[small], size_names=["S", "L"])
