"""Centimetres (issue 39): lengths stay inches inside; a design in cm has the metric seam allowance, its printed plan
cuts on a metric ruler's 0.5 cm lines, and its instructions, PDF and CLI speak centimetres. Figures checked by hand:
2.54 cm to the inch, so 1 in = 2.54 cm reads 2.5 cm, 3.5 in = 8.89 cm reads 9 cm, 0.295 in = 0.7493 cm reads 0.75 cm.
"""

from __future__ import annotations

import json

import pypdf
import pytest

from ecofab.scraps.constants import DEFAULT_UNITS, METRIC_SEAM_ALLOWANCE_IN, SEAM_ALLOWANCE_CM
from ecofab.scraps.instructions import instruction_steps, instructions_pdf
from ecofab.scraps.printed import printed_plan
from ecofab.scraps.session import PackingError, PackingSession, SessionSettings
from ecofab.scraps.units import default_seam_allowance_in, length, seam_length
from tests.scraps.cli_run import ecofab
from tests.scraps.test_api import CSV, upload
from tests.scraps.test_printed_sizes import SCRAPS, SPIRAL

HALF_CM_IN = 0.5 / 2.54


def _on_half_cm(value_in: float) -> bool:
    return abs(value_in / HALF_CM_IN - round(value_in / HALF_CM_IN)) < 1e-6


def test_lengths_read_as_a_ruler_reads_them():
    assert length(1.0, "cm") == "2.5 cm" and length(3.5, "cm") == "9 cm" and length(10.0, "cm") == "25.5 cm"
    assert length(1.0, "in") == '1"' and length(3.5, "in") == '3 1/2"'
    assert seam_length(METRIC_SEAM_ALLOWANCE_IN, "cm") == "0.75 cm" and seam_length(0.25, "in") == '1/4"'
    # the metric seam allowance is 0.75 cm to within 0.01 mm, and on the strip search's 1/200-inch grid
    assert METRIC_SEAM_ALLOWANCE_IN * 2.54 == pytest.approx(SEAM_ALLOWANCE_CM, abs=1e-3)
    assert METRIC_SEAM_ALLOWANCE_IN * 200 == pytest.approx(round(METRIC_SEAM_ALLOWANCE_IN * 200), abs=1e-9)
    assert DEFAULT_UNITS == "in" and default_seam_allowance_in("in") == 0.25
    with pytest.raises(PackingError, match="units"):
        SessionSettings(units="mm")


@pytest.fixture(scope="module")
def cm_session():
    sa = default_seam_allowance_in("cm")
    session = PackingSession(SCRAPS, SessionSettings(strategy="log-cabin", seam_allowance_in=sa, units="cm"))
    session.auto_complete(max_steps=6)
    assert len(session.state.strips) == 6
    return session


def test_a_cm_design_cuts_on_half_centimetres_and_its_sizes_add_up(cm_session):
    session, sa = cm_session, cm_session.settings.seam_allowance_in
    plan = printed_plan(session)
    centre = next(s for s in SCRAPS if s.id == session.states[0].placed[0].scrap_id)
    cw, ch = plan.centre_cut_in
    assert _on_half_cm(cw) and _on_half_cm(ch) and 0 <= centre.width_in - cw < HALF_CM_IN
    w, h = cw - 2 * sa, ch - 2 * sa
    for strip, printed in zip(session.state.strips, plan.strips, strict=True):
        assert _on_half_cm(printed.cut_width_in)
        assert printed.cut_width_in <= min(p.across_in for p in strip.pieces) + 1e-9
        assert strip.cut_width_in - printed.cut_width_in < HALF_CM_IN
        assert sum(p.along_in - 2 * sa for p in strip.pieces) >= printed.side_in - 1e-9
        if SPIRAL["log-cabin"][strip.step % 4] in ("left", "right"):
            w += printed.thickness_in
        else:
            h += printed.thickness_in
        assert printed.size_after_in == pytest.approx((w, h))
    assert plan.size_in == pytest.approx((w, h))


def test_the_instructions_of_a_cm_design_speak_centimetres(cm_session):
    data = instruction_steps(cm_session)
    assert data["units"] == "cm"
    text = " ".join(data["summary"] + data["finished"] + [ln for s in data["steps"] for ln in s["lines"]]
                    + [r["cut_size"] for r in data["supplies"]])
    assert '"' not in text and " cm" in text
    assert "0.75 cm seam allowance" in text and "half centimetre" in text
    # the finished size printed is the printed plan's, in cm
    w, h = printed_plan(cm_session).size_in
    assert f"{length(w, 'cm')} × {length(h, 'cm')} once sewn" in data["finished"][-1]
    # the same design asked for in inches cuts on eighths
    assert '"' in " ".join(instruction_steps(cm_session, "in")["summary"])


def test_the_pdf_of_a_cm_design_is_in_centimetres(cm_session, tmp_path):
    path = tmp_path / "cm.pdf"
    path.write_bytes(instructions_pdf(cm_session))
    text = "".join(p.extract_text() for p in pypdf.PdfReader(path).pages)
    assert "0.75 cm seam allowance" in text and " cm" in text


def test_the_api_makes_and_prints_a_cm_design(client):
    set_id = client.post("/api/scraps/sets", json={"name": "metric"}).get_json()["id"]
    assert upload(client, f"/api/scraps/sets/{set_id}/csv", "s.csv", CSV.encode()).status_code == 201
    limits = client.get("/api/scraps/limits").get_json()
    assert limits["default_units"] == "in" and limits["units"] == ["in", "cm"]
    assert limits["metric_seam_allowance_in"] == METRIC_SEAM_ALLOWANCE_IN
    resp = client.post("/api/scraps/sessions", json={"set_id": set_id, "units": "cm"})
    assert resp.status_code == 201, resp.get_json()
    view = resp.get_json()
    assert view["settings"]["units"] == "cm" and view["settings"]["seam_allowance_in"] == METRIC_SEAM_ALLOWANCE_IN
    sid = view["id"]
    assert client.post(f"/api/scraps/sessions/{sid}/auto", json={}).status_code in (200, 202)
    got = client.get(f"/api/scraps/sessions/{sid}/instructions").get_json()
    assert got["units"] == "cm" and "0.75 cm seam allowance" in " ".join(got["summary"])
    inches = client.get(f"/api/scraps/sessions/{sid}/instructions?units=in").get_json()
    assert inches["units"] == "in" and '"' in " ".join(inches["summary"])
    assert client.get(f"/api/scraps/sessions/{sid}/instructions?units=mm").status_code == 422
    pdf = client.get(f"/api/scraps/sessions/{sid}/instructions.pdf?units=cm")
    assert pdf.status_code == 200 and pdf.headers["ETag"].strip('"').endswith("-cm")
    other = client.post("/api/scraps/sessions", json={"set_id": set_id}).get_json()
    assert other["settings"]["units"] == "in" and other["settings"]["seam_allowance_in"] == 0.25


def test_the_cli_packs_and_prints_in_cm(tmp_path):
    csv = tmp_path / "s.csv"
    csv.write_text(CSV)
    saved = tmp_path / "s.json"
    run = ecofab("scraps", "auto", "--set", str(csv), "--units", "cm", "--save", str(saved))
    assert run.returncode == 0, run.stderr
    assert " cm; reused" in run.stdout and " in;" not in run.stdout
    session = json.loads(saved.read_text())["settings"]
    assert session["units"] == "cm" and session["seam_allowance_in"] == METRIC_SEAM_ALLOWANCE_IN
    given = ecofab("scraps", "auto", "--set", str(csv), "--units", "cm", "--seam-allowance", "1", "--json")
    assert json.loads(given.stdout)["units"] == "cm"
    pdf = ecofab("scraps", "pdf", str(saved), "--out", str(tmp_path / "s.pdf"), "--units", "in")
    assert pdf.returncode == 0, pdf.stderr
    text = "".join(p.extract_text() for p in pypdf.PdfReader(tmp_path / "s.pdf").pages)
    assert '5/16" seam allowance' in text  # 0.295 in to the 1/16 (not on the 1/8 a ruler cuts on)
