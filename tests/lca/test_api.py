"""The DeltaLCA REST resource end to end (jobs run inline)."""

import io

import pytest

from ecofab.store.owner import SYSTEM
from tests.lca.helpers import LEONARDO, MKR_FOX, UNO_WIFI, board_bytes


def upload(client, name, data=None, **form):
    data = board_bytes(name) if data is None else data
    return client.post("/api/lca/designs", data={"file": (io.BytesIO(data), name), **form},
                       content_type="multipart/form-data")


@pytest.fixture
def designs(client):
    ids = {}
    for name in (UNO_WIFI, LEONARDO, MKR_FOX):
        resp = upload(client, name)
        assert resp.status_code == 201, resp.get_json()
        ids[name] = resp.get_json()["id"]
    return ids


def test_an_upload_returns_the_inventory_lci_and_footprint(client, designs):
    d = client.get(f"/api/lca/designs/{designs[UNO_WIFI]}").get_json()
    assert d["board"]["copper_layers"] == 2 and d["board"]["area_mm2"] == pytest.approx(3610.45, rel=0.01)
    assert d["counts_by_class"]["ic"] >= 10 and d["counts_by_class"]["excluded"] == 25
    assert [p["id"] for p in d["lci"]][:2] == ["Board", "NonICs"]
    lo, mid, hi = d["footprint"]["total_kg"]
    assert 0 < lo < mid < hi and set(d["footprint"]["by_category_kg"]) == {"board", "ics", "passives", "other"}
    u901 = next(c for c in d["components"] if c["ref"] == "U901")
    assert u901["attrs"]["node_nm"] == 180 and "die_area_mm2" in u901["inferred"]
    listed = client.get("/api/lca/designs").get_json()
    assert {x["id"] for x in listed} == set(designs.values())


@pytest.mark.parametrize("name,data,status,fragment", [
    ("bomb.brd", b'<?xml version="1.0"?><!DOCTYPE x [<!ENTITY a "aaaa">]><eagle>&a;</eagle>', 422, "unsafe XML"),
    ("cut.kicad_pcb", b"(kicad_pcb (version 20221018) (footprint", 422, "broken"),
    ("board.gbr", b"G04*", 415, "not accepted"),
])
def test_bad_design_files_are_problems_that_name_the_file(client, name, data, status, fragment):
    resp = upload(client, name, data)
    assert resp.status_code == status and resp.mimetype == "application/problem+json"
    assert name in resp.get_json()["detail"] and fragment in resp.get_json()["detail"]


def test_a_bom_upload_takes_the_board_size_from_the_form(client):
    csv = b"Reference,Value,Footprint\nR1,10k,R_0603\nU1,ATSAMD21G18A,QFN-48\n"
    d = upload(client, "bom.csv", csv, board_width_mm="50", board_height_mm="40", layers="4").get_json()
    assert d["board"]["area_mm2"] == 2000 and d["board"]["copper_layers"] == 4
    assert upload(client, "bom.csv", csv, board_width_mm="50").status_code == 422


def test_compare_with_rules_edit_a_part_and_the_result_goes_stale(client, designs):
    # the Leonardo and the MKR FOX are not separated without a rule (the case study's "=")
    made = client.post("/api/lca/comparisons", json={"design_a": designs[LEONARDO], "design_b": designs[MKR_FOX]})
    assert made.status_code == 201, made.get_json()
    cid = made.get_json()["id"]
    assert made.get_json()["job"]["kind"] == "compare"
    comp = client.get(f"/api/lca/comparisons/{cid}").get_json()
    res = comp["result"]
    assert not comp["stale"] and res["verdict"] == "undecided" and res["unmatched_b"]
    assert set(res) >= {"verdict", "coverage_b", "unmatched_a", "unmatched_b", "edges", "seconds", "explanations"}
    before = len(res["a_over_b"]["unmatched_y"])

    rule = {"a": [{"part": "U1"}], "b": [{"part": "U1"}], "op": "=", "note": "two 90 nm MCUs in 7 x 7 mm QFNs"}
    added = client.post(f"/api/lca/comparisons/{cid}/rules", json=rule)
    assert added.status_code == 201 and added.get_json()["stale"]
    rid = added.get_json()["rules"][0]["id"]
    client.post(f"/api/lca/comparisons/{cid}/run")
    after = client.get(f"/api/lca/comparisons/{cid}").get_json()
    assert len(after["result"]["a_over_b"]["unmatched_y"]) <= before and not after["stale"]
    assert after["result"]["rules"][0]["b"] == ["U1"]

    bad = client.post(f"/api/lca/comparisons/{cid}/rules", json={"a": [{"part": "U999"}], "b": [{"part": "J1"}]})
    assert bad.status_code == 422 and "no part 'U999'" in bad.get_json()["detail"]
    assert client.put(f"/api/lca/comparisons/{cid}/rules/{rid}", json={**rule, "op": ">="}).status_code == 200
    assert client.delete(f"/api/lca/comparisons/{cid}/rules/{rid}").get_json()["rules"] == []

    edited = client.patch(f"/api/lca/designs/{designs[LEONARDO]}/parts/U4", json={"die_area_mm2": 2.0, "node_nm": 250})
    assert edited.status_code == 200
    u4 = next(p for p in edited.get_json()["lci"] if p["id"] == "U4")
    assert u4["cf_kg"] is not None and u4["attrs"]["node_nm"] == 250 and "die_area_mm2" not in u4["inferred"]
    assert client.get(f"/api/lca/comparisons/{cid}").get_json()["stale"]
    assert client.patch(f"/api/lca/designs/{designs[LEONARDO]}/parts/NOPE", json={"node_nm": 90}).status_code == 404
    assert client.patch(f"/api/lca/designs/{designs[LEONARDO]}/parts/U4", json={"node_nm": 0}).status_code == 422


def test_factor_overrides_are_stored_shown_and_validated(client, designs):
    f = client.get("/api/lca/factors").get_json()
    assert f["factors"]["version"] and f["factors"]["sources"]["ACT"]
    before = client.get(f"/api/lca/designs/{designs[UNO_WIFI]}").get_json()["footprint"]["by_category_kg"]["board"]
    put = client.put("/api/lca/factors", json={"factors": {"board.high_kg_per_m2_per_layer": 12.25},
                                                "known_ics": [{"match": "MC74LVX4245", "node_nm": 500,
                                                               "source": "test"}]})
    assert put.status_code == 200
    assert put.get_json()["overrides"]["factors"] == {"board.high_kg_per_m2_per_layer": 12.25}
    after = client.get(f"/api/lca/designs/{designs[UNO_WIFI]}").get_json()
    assert after["footprint"]["by_category_kg"]["board"][2] == pytest.approx(2 * before[2], rel=2e-3)
    assert next(c for c in after["components"] if c["ref"] == "U502")["attrs"]["node_nm"] == 500
    bad = client.put("/api/lca/factors", json={"factors": {"board.nope": 1}})
    assert bad.status_code == 422 and "board.nope" in bad.get_json()["detail"]


@pytest.mark.parametrize("path", ["/api/lca/designs/nope", "/api/lca/comparisons/nope"])
def test_unknown_ids_are_404(client, path):
    assert client.get(path).status_code == 404


def test_a_comparison_needs_two_known_designs(client, designs):
    resp = client.post("/api/lca/comparisons", json={"design_a": designs[UNO_WIFI], "design_b": "nope"})
    assert resp.status_code == 404
    assert upload(client, MKR_FOX).status_code == 201


def test_a_comparison_exports_as_json_and_a_pdf(client, designs):
    import pypdf

    cid = client.post("/api/lca/comparisons", json={"design_a": designs[LEONARDO], "design_b": designs[MKR_FOX],
                                                    "rules": [{"a": [{"part": "U1"}], "b": [{"part": "U1"}],
                                                               "op": "=", "note": "two 90 nm MCUs"}]}).get_json()["id"]
    exported = client.get(f"/api/lca/comparisons/{cid}/export.json")
    assert exported.status_code == 200 and "attachment" in exported.headers["Content-Disposition"]
    body = exported.get_json()
    assert body["comparison"]["result"]["verdict"] and body["design_a"]["lci"] and body["design_b"]["footprint"]
    assert body["comparison"]["rules"][0]["note"] == "two 90 nm MCUs"
    pdf = client.get(f"/api/lca/comparisons/{cid}/report.pdf")
    reader = pypdf.PdfReader(io.BytesIO(pdf.data))
    text = reader.pages[0].extract_text()
    assert "DeltaLCA comparison" in text and "two 90 nm MCUs" in text
    text = "\n".join(page.extract_text() for page in reader.pages)
    assert "What would settle it" in text and "Parts of A" in text
    placed = [c for c in body["design_a"]["components"] if c["x_mm"] is not None]
    assert len(placed) == len(body["design_a"]["components"])  # every part has a position to draw


def test_answers_match_their_declared_schemas(client, designs):
    """The schemas are the one definition of each resource (OpenAPI, the page's generated types): what the use
    cases return — before serialisation, which would drop an undeclared field silently — must satisfy them
    exactly: every required field there, none undeclared, every type right."""
    from ecofab.lca import services
    from ecofab.lca.schemas import ComparisonSchema, ComparisonSummary, DesignSchema, DesignSummary

    uow = client.application.extensions["ecofab"].uow(SYSTEM)
    assert DesignSchema().validate(services.get_design(uow, designs[UNO_WIFI]).to_dict()) == {}
    assert DesignSummary(many=True).validate([d.to_dict() for d in services.list_designs(uow)]) == {}
    rule = {"a": [{"part": "JDIGITAL"}], "b": [{"part": "J2"}], "op": ">="}
    made = client.post("/api/lca/comparisons", json={"design_a": designs[UNO_WIFI], "design_b": designs[LEONARDO],
                                                     "rules": [rule]}).get_json()
    comp = services.get_comparison(uow, made["id"]).to_dict()
    assert comp["result"] is not None and comp["result"]["a_over_b"] is not None
    assert ComparisonSchema().validate(comp) == {}
    assert ComparisonSummary(many=True).validate([c.to_dict() for c in services.list_comparisons(uow)]) == {}
    # and what the page receives is the same document
    assert client.get(f"/api/lca/comparisons/{made['id']}").get_json()["result"] == comp["result"]


def test_the_class_of_a_part_is_editable_and_mechanical_leaves_it_out(client, designs):
    url = f"/api/lca/designs/{designs[LEONARDO]}/parts/Q1"
    edited = client.patch(url, json={"cls": "ic"})
    assert edited.status_code == 200
    q1 = next(c for c in edited.get_json()["components"] if c["ref"] == "Q1")
    assert q1["cls"] == "ic" and q1["sources"]["cls"] == "user"
    assert next(p for p in edited.get_json()["lci"] if p["id"] == "Q1")["cls"] == "ic"
    gone = client.patch(url, json={"cls": "mechanical"}).get_json()
    assert "Q1" not in {p["id"] for p in gone["lci"]}
    back = client.patch(url, json={"cls": "transistor"}).get_json()
    assert next(p for p in back["lci"] if p["id"] == "Q1")["cls"] == "transistor"
    bad = client.patch(url, json={"cls": "gizmo"})
    assert bad.status_code == 422 and bad.mimetype == "application/problem+json"


def test_a_boms_board_size_is_editable_after_upload_and_the_comparison_goes_stale(client, designs):
    # issue 37: editing a BOM's board size after upload changed nothing
    csv = b"Reference,Value,Footprint\nR1,10k,R_0603\nU1,ATSAMD21G18A,QFN-48\n"
    bom = upload(client, "bom.csv", csv, board_width_mm="50", board_height_mm="40", layers="2").get_json()
    cid = client.post("/api/lca/comparisons", json={"design_a": bom["id"], "design_b": designs[MKR_FOX]}).get_json()[
        "id"]
    edited = client.patch(f"/api/lca/designs/{bom['id']}", json={"board_width_mm": 100, "board_height_mm": 40,
                                                                 "layers": 4, "version": bom["version"]})
    assert edited.status_code == 200, edited.get_json()
    d = edited.get_json()
    assert d["board"]["area_mm2"] == 4000 and d["board"]["copper_layers"] == 4
    board = next(p for p in d["lci"] if p["id"] == "Board")
    assert board["attrs"] == {"area_mm2": 4000, "copper_layers": 4}
    assert client.get(f"/api/lca/comparisons/{cid}").get_json()["stale"]
    # the version it was made for is stale now
    again = client.patch(f"/api/lca/designs/{bom['id']}", json={"layers": 2, "version": bom["version"]})
    assert again.status_code == 409
    # a board file's size is its outline's; its layers can be set
    uno = designs[UNO_WIFI]
    sized = client.patch(f"/api/lca/designs/{uno}", json={"board_width_mm": 10, "board_height_mm": 10})
    assert sized.status_code == 422 and "outline" in sized.get_json()["detail"]
    assert client.patch(f"/api/lca/designs/{uno}", json={"layers": 4}).get_json()["board"]["copper_layers"] == 4
    assert client.patch(f"/api/lca/designs/{uno}", json={"board_width_mm": 10}).status_code == 422
