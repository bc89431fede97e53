"""The PDF report for every claim and every verdict (issue 37: it was a 500 when only A > B was asked, because the
report formatted the B > A coverage that was not computed). Each report is read back with pypdf: it names both
boards, says the verdict, and carries the per-part table and the sources."""

import io

import pypdf
import pytest

from ecofab.lca.report import VERDICT_WORDS
from tests.lca.helpers import LEONARDO, MKR_FOX, UNO_WIFI, board_bytes

# which (A, B, claim) gives which verdict is the case study's, checked by hand in test_case_study.py: the UNO WiFi
# is proved larger than the Leonardo, the Leonardo and the MKR FOX are not separated, a board equals itself
CASES = [
    (UNO_WIFI, LEONARDO, "A>B", "A>B"), (UNO_WIFI, LEONARDO, "both", "A>B"),
    (LEONARDO, UNO_WIFI, "B>A", "B>A"), (LEONARDO, UNO_WIFI, "both", "B>A"),
    (LEONARDO, LEONARDO, "both", "equal"),
    (LEONARDO, MKR_FOX, "A>B", "undecided"), (LEONARDO, MKR_FOX, "B>A", "undecided"),
    (LEONARDO, MKR_FOX, "both", "undecided"),
    (UNO_WIFI, LEONARDO, "B>A", "undecided"),  # the claim asked is the false one: not proved
]


def text_of(data: bytes) -> str:
    reader = pypdf.PdfReader(io.BytesIO(data))
    return "\n".join(page.extract_text() for page in reader.pages)


@pytest.fixture
def ids(client):
    out = {}
    for name in (UNO_WIFI, LEONARDO, MKR_FOX):
        resp = client.post("/api/lca/designs", data={"file": (io.BytesIO(board_bytes(name)), name)},
                           content_type="multipart/form-data")
        out[name] = resp.get_json()["id"]
    return out


#: the cases whose report is rendered and read back: every verdict, each way a claim can be asked (one direction,
#: both, the false one), the direction not asked and the undecided's advice — rendering and reading a PDF is most
#: of this test's CPU, and the other four cases' reports meet no check below that these do not (their verdicts
#: are still checked)
REPORTED = {(UNO_WIFI, LEONARDO, "A>B"), (LEONARDO, UNO_WIFI, "both"), (LEONARDO, LEONARDO, "both"),
            (LEONARDO, MKR_FOX, "both"), (UNO_WIFI, LEONARDO, "B>A")}


def test_every_claim_and_verdict_gives_a_pdf_with_the_verdict(client, ids):
    assert REPORTED <= {case[:3] for case in CASES}
    assert {verdict for *case, verdict in CASES if tuple(case) in REPORTED} == {v for *_, v in CASES}
    for a, b, claim, verdict in CASES:
        made = client.post("/api/lca/comparisons", json={"design_a": ids[a], "design_b": ids[b], "claim": claim})
        cid = made.get_json()["id"]
        result = client.get(f"/api/lca/comparisons/{cid}").get_json()["result"]
        assert result["verdict"] == verdict, (a, b, claim, result["sentence"])
        if (a, b, claim) not in REPORTED:
            continue
        resp = client.get(f"/api/lca/comparisons/{cid}/report.pdf")
        assert resp.status_code == 200 and resp.mimetype == "application/pdf", (a, b, claim)
        text = " ".join(text_of(resp.data).split())
        assert f"Verdict: {' '.join(VERDICT_WORDS[verdict].split())}" in text, (a, b, claim)
        design_a = client.get(f"/api/lca/designs/{ids[a]}").get_json()
        design_b = client.get(f"/api/lca/designs/{ids[b]}").get_json()
        assert design_a["name"] in text and design_b["name"] in text
        # the coverage of a direction not asked is said so, never formatted as a number
        if claim == "A>B":
            assert "not asked of A covered" in text
        assert "Parts of A" in text and "Parts of B" in text and "Sources" in text and "ACT" in text
        # every part of the comparison has its row (the per-part table is not cut to a page)
        for row in result["parts"]["b"]:
            assert row["part"] in text
        if verdict == "undecided":
            assert "What would settle it" in text
        else:
            assert "The proof's pairs" in text
        json_export = client.get(f"/api/lca/comparisons/{cid}/export.json")
        assert json_export.status_code == 200


def test_a_comparison_not_run_yet_still_has_a_report(client, ids, monkeypatch):
    from ecofab.lca import services

    # the job does nothing: the comparison is stored with no result yet
    monkeypatch.setattr(services, "run_comparison", lambda *args, **kwargs: {})
    made = client.post("/api/lca/comparisons", json={"design_a": ids[LEONARDO], "design_b": ids[MKR_FOX]})
    cid = made.get_json()["id"]
    assert client.get(f"/api/lca/comparisons/{cid}").get_json()["result"] is None
    resp = client.get(f"/api/lca/comparisons/{cid}/report.pdf")
    assert resp.status_code == 200 and "Verdict: not run yet" in " ".join(text_of(resp.data).split())


def test_the_report_states_rules_with_their_use_and_no_label_is_cut(client, ids):
    rule = {"a": [{"part": "U1"}], "b": [{"part": "U1"}], "op": "=", "note": "two 90 nm MCUs"}
    cid = client.post("/api/lca/comparisons", json={"design_a": ids[LEONARDO], "design_b": ids[MKR_FOX],
                                                    "rules": [rule]}).get_json()["id"]
    result = client.get(f"/api/lca/comparisons/{cid}").get_json()["result"]
    text = " ".join(text_of(client.get(f"/api/lca/comparisons/{cid}/report.pdf").data).split())
    assert "U1 = U1" in text and result["rules"][0]["status"] in text
    # the footprint estimate of each board is written whole: central and both ends (the old one-page table cut
    # "2.30 kg (964.1 g–8." at its column's edge)
    for side in ("design_a", "design_b"):
        total = client.get(f"/api/lca/designs/{ids[LEONARDO if side == 'design_a' else MKR_FOX]}").get_json()[
            "footprint"]["total_kg"]
        assert f"{total[1]:.4g} kg ({total[0]:.4g}–{total[2]:.4g})" in text
