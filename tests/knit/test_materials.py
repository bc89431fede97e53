"""Materials: the yarn weight class and needle from the gauge match the Craft Yarn Council's Standard Yarn Weight
System (the values below typed from its table at YarnStandards.com, "Yarn Weight" and "Knitting Needle Sizes"),
and the yarn estimate is one number everywhere — the text, the PDF, report.json (CLI) and the API — for the yarn
the user chose (issue 33: 120 m/100 g, the API said 73.4 g and the text 44 g)."""

from __future__ import annotations

import io
import json
import re

import pytest
from pypdf import PdfReader

from ecofab.cli import main as cli
from ecofab.knit.mesh.fixtures import fixture
from ecofab.knit.pattern.materials import needle_for, weight_class_for
from ecofab.knit.pattern.stitches import parse_gauge
from tests.knit.test_api_cli import job_result

#: gauge → (class number, class name, needle range mm) — the CYC Standard Yarn Weight System, knit gauge ranges in
#: stockinette per 4 in / 10 cm: 1 Super Fine 27–32 sts on 2.25–3.25 mm; 3 Light 21–24 sts on 3.75–4.5 mm;
#: 4 Medium 16–20 sts on 4.5–5.5 mm; 5 Bulky 12–15 sts on 5.5–8 mm
CYC = {"28x36": (1, "Super Fine", (2.25, 3.25)), "22x30": (3, "Light", (3.75, 4.5)),
       "18x24": (4, "Medium", (4.5, 5.5)), "12x16": (5, "Bulky", (5.5, 8.0))}
#: the CYC's needle table, metric → US
US = {2.25: "1", 2.75: "2", 3.25: "3", 3.5: "4", 3.75: "5", 4.0: "6", 4.5: "7", 5.0: "8", 5.5: "9", 6.0: "10",
      6.5: "10½", 8.0: "11"}


@pytest.mark.parametrize("gauge", list(CYC))
def test_weight_class_and_needle_of_a_gauge_are_the_standard_table_s(gauge):
    number, name, (lo, hi) = CYC[gauge]
    sts = parse_gauge(gauge).stitches_per_10cm
    w = weight_class_for(sts)
    assert (w.number, w.name) == (number, name)
    mm, us = needle_for(sts)
    assert lo <= mm <= hi and US[mm] == us


def test_needles_grow_as_the_gauge_loosens():
    sizes = [needle_for(s)[0] for s in (36, 30, 26, 22, 18, 14, 10, 6)]
    assert sizes == sorted(sizes) and len(set(sizes)) >= 6


def _grams_said(text: str) -> set[float]:
    """Every "N g" a document says (the PDF may break lines anywhere between words)."""
    return {float(x) for x in re.findall(r"(\d+(?:\.\d+)?) ?g\b", " ".join(text.split()))}


@pytest.fixture(scope="module")
def tube_layout_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("tube")
    assert cli(["knit", "fixture", "tube", "--out", str(d)]) == 0
    assert cli(["knit", "layout", str(d / "tube.obj"), "--rules", str(d / "tube.rules.json")]) == 0
    (d / "design.json").write_text(json.dumps({"layout": "tube.layout.json", "labels": {}}))
    return d


def test_grams_are_the_same_in_the_text_the_pdf_report_json_and_the_api(client, tube_layout_file, capsys):
    import trimesh

    d = tube_layout_file
    V, F, rules = fixture("tube")  # the API, from the same mesh as the CLI's
    data = trimesh.Trimesh(V, F, process=False).export(file_type="obj").encode()
    mesh = client.post("/api/knit/meshes", data={"file": (io.BytesIO(data), "tube.obj")},
                       content_type="multipart/form-data").get_json()
    lay = job_result(client, client.post("/api/knit/layouts", json={"mesh_id": mesh["id"], "grid_cm": 2.0,
                                                                    "rules": rules["rules"]}))
    metres = set()
    for per_100g in (120, 200, 400):
        out = d / f"out-{per_100g}"
        assert cli(["knit", "pattern", str(d / "design.json"), "--out", str(out), "--metres-per-100g",
                    str(per_100g), "--no-validate", "--gauge", "12x16"]) == 0
        capsys.readouterr()
        yarn = json.loads((out / "report.json").read_text())["yarn"]
        grams = yarn["grams"]
        # the user's yarn: the same metres whatever its weight, grams = metres at its metres per 100 g
        assert yarn["metres_per_100g"] == per_100g
        assert grams == pytest.approx(yarn["metres"] / per_100g * 100, abs=0.05)
        metres.add(yarn["metres"])
        text = (out / "pattern.txt").read_text()
        assert re.search(rf"\b{grams:g} g of a yarn of {per_100g} m per 100 g", text), text[:600]
        pdf = " ".join(page.extract_text() for page in PdfReader(out / "pattern.pdf").pages)
        assert grams in _grams_said(pdf)
        started = client.post("/api/knit/patterns", json={"layout_id": lay["layout_id"], "gauge": "12x16",
                                                          "metres_per_100g": per_100g, "machine_check": False})
        result = job_result(client, started)
        assert result["yarn"]["grams"] == result["hand"]["materials"]["grams"] == grams
        assert f"{grams:g} g of a yarn of {per_100g} m per 100 g" in result["hand"]["text"]
        got = client.get(f"/api/knit/patterns/{started.get_json()['id']}/instructions.pdf")
        assert got.status_code == 200
        assert grams in _grams_said(" ".join(p.extract_text() for p in PdfReader(io.BytesIO(got.data)).pages))
    assert len(metres) == 1
