"""Every size a user controls has a stated cap, refused with 422 saying the limit (issue 17 item 1), and lists
are summaries: they read columns, not whole documents."""

from __future__ import annotations

import io

import pytest

from ecofab.lca.compare import MAX_RULES
from ecofab.lca.designs import MAX_PARTS
from ecofab.scraps.scrap_set import MAX_SCRAPS

BOM_HEAD = "reference,footprint,quantity\n"


def _bom(client, text, name="bom.csv"):
    return client.post("/api/lca/designs", data={"file": (io.BytesIO(text.encode()), name)},
                       content_type="multipart/form-data")


@pytest.mark.parametrize("quantity", ["100000000", "1e400", "inf", "nan", "-3", "0", "2.5"])
def test_a_bom_quantity_beyond_the_cap_or_not_a_count_is_refused_at_once(client, quantity):
    # a 47-byte BOM with a quantity of 10⁸ once grew a worker to 5.6 GB
    r = _bom(client, BOM_HEAD + f"R1,0603,{quantity}\n")
    body = r.get_json()
    assert r.status_code == 422 and body["line"] == 2 and str(MAX_PARTS) in body["detail"]


def test_a_bom_with_more_parts_than_the_cap_is_refused_naming_the_line(client):
    rows = "".join(f"R{i},0603,1\n" for i in range(MAX_PARTS + 5))
    r = _bom(client, BOM_HEAD + rows)
    assert r.status_code == 422 and r.get_json()["line"] == MAX_PARTS + 2
    ok = _bom(client, BOM_HEAD + "R1,0603,3\nC1,0402,2\n")
    assert ok.status_code == 201 and len(ok.get_json()["components"]) == 5


def test_the_design_list_reads_columns_not_documents(client):
    made = _bom(client, BOM_HEAD + "R1,0603,3\nC1,0402,2\n").get_json()
    from ecofab.api.context import runtime
    from ecofab.store.models import LcaDesignRecord

    # the stored document made unreadable for a list: the list must not need it
    with client.application.app_context(), runtime().db.session() as s:
        s.get(LcaDesignRecord, made["id"]).data = {"broken": True}
    listed = {d["id"]: d for d in client.get("/api/lca/designs").get_json()}
    assert listed[made["id"]]["parts"] == 5 and listed[made["id"]]["format"] == "bom"


def test_a_comparison_holds_at_most_the_rule_cap(client):
    a = _bom(client, BOM_HEAD + "R1,0603,3\n", "a.csv").get_json()["id"]
    b = _bom(client, BOM_HEAD + "R1,0603,2\n", "b.csv").get_json()["id"]
    rule = {"a": [{"part": "R1.1"}], "b": [{"part": "R1.1"}], "op": ">="}
    r = client.post("/api/lca/comparisons", json={"design_a": a, "design_b": b, "rules": [rule] * (MAX_RULES + 1)})
    assert r.status_code == 422 and "rules" in r.get_json()["errors"]


def test_a_scrap_set_holds_at_most_the_scrap_cap(client):
    sid = client.post("/api/scraps/sets", json={"name": "stash"}).get_json()["id"]
    rows = "name,width_in,height_in\n" + "".join(f"p{i},3,4\n" for i in range(MAX_SCRAPS + 1))
    r = client.post(f"/api/scraps/sets/{sid}/csv", data={"file": (io.BytesIO(rows.encode()), "sizes.csv")},
                    content_type="multipart/form-data")
    assert r.status_code == 422 and str(MAX_SCRAPS) in r.get_json()["detail"]
    half = "name,width_in,height_in\n" + "".join(f"p{i},3,4\n" for i in range(MAX_SCRAPS // 2 + 1))
    for _ in range(2):
        r = client.post(f"/api/scraps/sets/{sid}/csv", data={"file": (io.BytesIO(half.encode()), "sizes.csv")},
                        content_type="multipart/form-data")
    assert r.status_code == 422 and "at most" in r.get_json()["detail"]
    assert client.get("/api/scraps/sets").get_json()[0]["scraps"] == MAX_SCRAPS // 2 + 1
