"""What a pattern job keeps for download (``pipeline.Pattern.documents``), made through the pipeline as the job and
the CLI make it: the PDF pictures the shape from the layout's quads and, graded, has every size's schematic and
charts; each size's schematic and charts are kept under the names the download routes look for first. Read back
with an independent PDF reader (pypdf) and from the SVG's own words."""

from __future__ import annotations

import io
import re

import pytest
from pypdf import PdfReader

from ecofab.knit import pipeline
from ecofab.knit.mesh.fixtures import fixture
from ecofab.knit.mesh.surface import surface_from_arrays

#: 8 sts per 10 cm: coarse, so the pattern is quick; a size's cast-on in cm is its stitches ÷ 0.8
GAUGE = "8x10"
SIZES = [50.0, 58.0]


@pytest.fixture(scope="module")
def hat():  # noqa: ANN201
    V, F, rules = fixture("hat")
    lay = pipeline.layout(surface_from_arrays(V, F, "hat"), rules)
    graded = pipeline.pattern(lay, {}, GAUGE, validate=False, sizes_cm=SIZES)
    return lay, graded, graded.documents()


def _pdf_text(pdf: bytes) -> str:
    return "\n".join(p.extract_text() or "" for p in PdfReader(io.BytesIO(pdf)).pages)


def test_a_graded_job_keeps_every_size_s_schematic_and_charts(hat):
    _, made, docs = hat
    runs = range(len(made.knit.runs))
    assert len(runs) == 2  # the brim in the round, the crown flat
    assert set(docs) == ({"instructions.pdf", "schematic.svg"} | {f"chart-{r}.svg" for r in runs}
                         | {f"schematic-{k}.svg" for k in range(len(SIZES))}
                         | {f"size-{k}-chart-{r}.svg" for k in range(len(SIZES)) for r in runs})
    assert all(media == "image/svg+xml" for name, (_, media) in docs.items() if name.endswith(".svg"))
    cast_on = []
    for k, cm in enumerate(SIZES):  # the sizes smallest first, as the result's sizes[] lists them
        svg = docs[f"schematic-{k}.svg"][0].decode()
        assert f"Size {cm:g} cm" in svg
        # the brim's cast-on is the size's largest circumference at 0.8 sts per cm, to within a stitch
        (n,) = {int(m) for m in re.findall(r"cast on: (\d+) sts", svg)}
        assert abs(n / 0.8 - cm) <= 1 / 0.8 + 0.1
        cast_on.append(n)
        # the size's brim chart is numbered from its cast-on, its stitch numbers reaching its widest round's
        chart = docs[f"size-{k}-chart-0.svg"][0].decode()
        assert ">CO</text>" in chart and re.search(rf">{n}</text>", chart)
    assert cast_on[1] > cast_on[0]
    # the schematic of the shape at its own size (62.8 cm round: a 10 cm sphere's equator) is none of the sizes'
    (own,) = {int(m) for m in re.findall(r"cast on: (\d+) sts", docs["schematic.svg"][0].decode())}
    assert own > cast_on[1] and "Size " not in docs["schematic.svg"][0].decode()


def test_a_graded_job_s_pdf_has_each_size_s_schematic_and_charts_and_the_shape_from_its_quads(hat):
    _, made, docs = hat
    text = _pdf_text(docs["instructions.pdf"][0])
    for cm in SIZES:
        assert f"Schematic, size {cm:g} cm" in text
        for r in made.knit.runs:  # every part charted at every size
            assert f"Part {r.id + 1}, size {cm:g} cm" in text
    assert "The shape, as the pieces make it up" in text  # the layout's quads, not the rings from the counts
    assert "from the stitch counts" not in text


def test_the_picture_colours_each_quad_by_the_part_that_knits_it(hat):
    lay, made, _ = hat
    assert made.surface is not None and made.face_part is not None
    V, Q = made.surface
    assert len(V) == len(lay.quad_vertices) and len(Q) == len(made.face_part) == len(lay.quads)
    runs = {r.id: set(map(int, r.patches)) for r in made.knit.runs}
    for patch, part in zip(lay.patch_of_quad.tolist(), made.face_part, strict=True):
        assert patch in runs[part]
    assert set(made.face_part) == set(runs)  # both parts are seen


def test_a_pattern_of_one_size_keeps_its_schematic_as_size_0(hat):
    lay, _, _ = hat
    one = pipeline.pattern(lay, {}, GAUGE, validate=False)
    docs = one.documents()
    assert not one.size_patterns and not any(name.startswith("size-") for name in docs)
    assert docs["schematic-0.svg"] == docs["schematic.svg"]
    text = _pdf_text(docs["instructions.pdf"][0])
    assert "The shape, as the pieces make it up" in text and "Schematic" in text and ", size " not in text
