"""Graded sizes: the shape scaled to each size (same quads, patches and seams), the request's sizes validated with
the field named, and one pattern with every size's numbers from the API and the CLI."""

from __future__ import annotations

import io
import json
import math
import re

import numpy as np
import pytest

from ecofab.cli import main as cli
from ecofab.knit.layout.labelling import complete_labelling
from ecofab.knit.mesh.fixtures import fixture
from ecofab.knit.pattern.grading import GradingError, graded_patterns, scaled_layout
from ecofab.knit.pattern.stitches import Gauge
from ecofab.knit.pipeline import labelling_of
from tests.knit.test_api_cli import job_result

from .test_machine_programs import _layout

G = Gauge(22, 30)


def test_a_scaled_layout_is_the_same_quads_with_every_length_scaled():
    lay = _layout("hat")
    big = scaled_layout(lay, 1.5)
    assert np.array_equal(big.Q, lay.Q) and len(big.grids) == len(lay.grids)
    for q in range(0, len(lay.Q), 7):
        for e in range(4):
            assert big.edge_length(q, e) == pytest.approx(1.5 * lay.edge_length(q, e))
    assert [s.length_cm for s in big.sides] == pytest.approx([1.5 * s.length_cm for s in lay.sides])
    assert lay.V is not big.V and lay.sides[0].length_cm != big.sides[0].length_cm  # the original is untouched


def test_each_size_s_largest_round_is_its_measurement_and_the_parts_are_the_same():
    lay = _layout("hat")
    done = complete_labelling(lay, labelling_of({}, lay))
    sizes = [26.0, 31.0, 36.0]
    kps = graded_patterns(lay, done, G, sizes)
    for cm, kp in zip(sizes, kps, strict=True):
        widest = max(r.count for run in kp.runs if run.closed for r in run.full_rows)
        # the brim's length is the size, to within the half stitch the count is rounded to and the 1 % a quad's
        # rounding of the shape to stitches may leave (counted at 22 sts per 10 cm: 2.2 sts a cm)
        assert abs(widest - cm * G.stitches_per_cm) <= 0.5 + 0.01 * cm * G.stitches_per_cm
        assert [(r.patches, r.closed) for r in kp.runs] == [(r.patches, r.closed) for r in kps[0].runs]
        assert len(kp.seams) == len(kps[0].seams)
    # rows scale with the size too: the tallest size works more rows
    rows = [sum(len(r.full_rows) for r in kp.runs) for kp in kps]
    assert rows == sorted(rows) and rows[0] < rows[-1]


@pytest.mark.parametrize("sizes, why", [
    ([50.0], "sizes"), ([50.0, 51, 52, 53, 54, 55], "sizes"), ([50.0, 500.0], "not a size"),
    ([50.0, 50.0], "different"), ([6.0, 8.0], "times the shape"),
])
def test_sizes_out_of_bounds_are_refused_in_words(sizes, why):
    lay = _layout("hat")
    done = complete_labelling(lay, labelling_of({}, lay))
    with pytest.raises(GradingError, match=why):
        graded_patterns(lay, done, G, sizes)


@pytest.mark.parametrize("sizes", [[54], [1, 2, 3, 4, 5, 6], [0, 54], [54, 1e9], [54, 54], "54,58", [54, "x"]])
def test_a_pattern_request_with_bad_sizes_is_a_problem_naming_the_field(client, sizes):
    got = client.post("/api/knit/patterns", json={"layout_id": "nope", "sizes": sizes})
    assert got.status_code == 422 and got.mimetype == "application/problem+json"
    assert "sizes" in json.dumps(got.get_json()["errors"])


def test_the_api_and_the_cli_write_one_pattern_for_every_size(client, tmp_path, capsys):
    import trimesh

    V, F, rules = fixture("tube")  # a tube of radius 5 cm: 31.4 cm round
    data = trimesh.Trimesh(V, F, process=False).export(file_type="obj").encode()
    mesh = client.post("/api/knit/meshes", data={"file": (io.BytesIO(data), "tube.obj")},
                       content_type="multipart/form-data").get_json()
    lay = job_result(client, client.post("/api/knit/layouts", json={"mesh_id": mesh["id"], "grid_cm": 2.0,
                                                                    "rules": rules["rules"]}))
    result = job_result(client, client.post("/api/knit/patterns", json={
        "layout_id": lay["layout_id"], "gauge": "12x16", "machine_check": False, "sizes": [36, 26, 31]}))
    assert [s["name"] for s in result["sizes"]] == ["26 cm", "31 cm", "36 cm"]  # smallest first
    grams = [s["yarn"]["grams"] for s in result["sizes"]]
    assert grams == sorted(grams) and grams[0] < grams[-1]
    factors = [s["factor"] for s in result["sizes"]]
    assert factors == pytest.approx([cm / (2 * math.pi * 5) for cm in (26, 31, 36)], rel=0.05)
    text = result["hand"]["text"]
    co = re.search(r"CO (\d+) \((\d+), (\d+)\) sts", text)
    assert co, text[:1500]
    counts = [int(x) for x in co.groups()]
    assert counts == [round(cm * 1.2) for cm in (26, 31, 36)] or all(  # 12 sts per 10 cm
        abs(n - cm * 1.2) <= 1 for n, cm in zip(counts, (26, 31, 36), strict=True))
    assert "Sizes: 26 cm (31 cm, 36 cm)" in text
    # the CLI: --sizes, and out-of-bounds sizes are one line and exit 2
    d = tmp_path
    assert cli(["knit", "fixture", "tube", "--out", str(d)]) == 0
    assert cli(["knit", "layout", str(d / "tube.obj"), "--rules", str(d / "tube.rules.json")]) == 0
    (d / "design.json").write_text(json.dumps({"layout": "tube.layout.json", "labels": {}}))
    assert cli(["knit", "pattern", str(d / "design.json"), "--out", str(d / "out"), "--gauge", "12x16",
                "--no-validate", "--sizes", "26,31,36"]) == 0
    said = capsys.readouterr().out
    assert "size 26 cm:" in said and "size 36 cm:" in said
    assert "CO " + co.group(0)[3:] in (d / "out" / "pattern.txt").read_text()
    report = json.loads((d / "out" / "report.json").read_text())
    assert [s["yarn"]["grams"] for s in report["sizes"]] == grams
    for bad in ("54", "a,b", "20,20", "1,54"):
        assert cli(["knit", "pattern", str(d / "design.json"), "--out", str(d / "o2"), "--sizes", bad]) == 2
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "--sizes" in err[0]
