"""Comparison edits through the REST resource (issue 34 item 5, issue 37): a rule edit names the comparison's
version it was made for and is a 409 when stale; ten concurrent adds of different rules all land; the tolerance
is a setting of the comparison; what the page needs to settle a pool is in the result."""

import io
from concurrent.futures import ThreadPoolExecutor

import pytest

from ecofab.app import create_app
from ecofab.runtime import build_runtime
from ecofab.store.migrate import upgrade
from tests.conftest import make_settings
from tests.lca.helpers import LEONARDO, MKR_FOX, UNO_WIFI, board_bytes

RULE = {"a": [{"part": "U1"}], "b": [{"part": "U1"}], "op": "=", "note": "two 90 nm MCUs"}


def upload(client, name):
    resp = client.post("/api/lca/designs", data={"file": (io.BytesIO(board_bytes(name)), name)},
                       content_type="multipart/form-data")
    assert resp.status_code == 201, resp.get_json()
    return resp.get_json()["id"]


def new_comparison(client, a=LEONARDO, b=MKR_FOX, **extra):
    made = client.post("/api/lca/comparisons", json={"design_a": upload(client, a), "design_b": upload(client, b),
                                                     **extra})
    assert made.status_code == 201, made.get_json()
    return made.get_json()


def test_a_stale_tab_cannot_replace_another_tabs_rule(client):
    made = new_comparison(client, rules=[RULE])
    # (the job stored its result after the create answered: the tabs load the comparison as it is now)
    comp = client.get(f"/api/lca/comparisons/{made['id']}").get_json()
    rid, seen = comp["rules"][0]["id"], comp["version"]
    url = f"/api/lca/comparisons/{comp['id']}/rules/{rid}"
    first = client.put(url, json={**RULE, "note": "tab 1", "version": seen})
    assert first.status_code == 200 and first.get_json()["version"] > seen
    stale = client.put(url, json={**RULE, "note": "tab 2", "version": seen})
    assert stale.status_code == 409 and stale.mimetype == "application/problem+json"
    assert stale.get_json()["current_version"] == first.get_json()["version"] and "another tab" in stale.get_json()[
        "detail"]
    assert client.get(f"/api/lca/comparisons/{comp['id']}").get_json()["rules"][0]["note"] == "tab 1"
    # an add made for a stale version is refused the same way; one naming no version applies to the newest
    add = f"/api/lca/comparisons/{comp['id']}/rules"
    assert client.post(add, json={**RULE, "version": seen}).status_code == 409
    assert client.post(add, json=RULE).status_code == 201


@pytest.fixture
def app_on(backend, tmp_path):
    rt = build_runtime(make_settings(tmp_path, database_url=backend.database_url, queue_url="memory://"))
    upgrade(rt.db)
    yield create_app(runtime=rt)
    rt.close()


def test_ten_concurrent_adds_of_different_rules_all_land(app_on):
    comp = new_comparison(app_on.test_client())
    url = f"/api/lca/comparisons/{comp['id']}/rules"

    def add(k):
        return app_on.test_client().post(url, json={**RULE, "id": f"r{k}", "note": f"tab {k}"}).status_code

    with ThreadPoolExecutor(max_workers=10) as pool:
        codes = list(pool.map(add, range(10)))
    assert codes == [201] * 10, codes
    rules = app_on.test_client().get(f"/api/lca/comparisons/{comp['id']}").get_json()["rules"]
    assert sorted(r["id"] for r in rules) == sorted(f"r{k}" for k in range(10))


def test_the_tolerance_is_a_setting_of_the_comparison(client):
    comp = new_comparison(client, tolerance=0.2)
    assert comp["tolerance"] == 0.2
    got = client.get(f"/api/lca/comparisons/{comp['id']}").get_json()
    assert got["result"]["tolerance"] == 0.2
    edited = client.patch(f"/api/lca/comparisons/{comp['id']}", json={"tolerance": 0.05})
    assert edited.status_code == 200 and edited.get_json()["tolerance"] == 0.05 and edited.get_json()["stale"]
    assert client.post(f"/api/lca/comparisons/{comp['id']}/run").status_code == 202
    assert client.get(f"/api/lca/comparisons/{comp['id']}").get_json()["result"]["tolerance"] == 0.05
    assert client.patch(f"/api/lca/comparisons/{comp['id']}", json={"tolerance": 0.9}).status_code == 422
    assert client.patch(f"/api/lca/comparisons/{comp['id']}", json={}).status_code == 422
    # a new comparison without one takes the core's default
    from ecofab.lca.heuristics import TOLERANCE

    assert new_comparison(client)["tolerance"] == TOLERANCE


def test_the_result_carries_what_the_page_needs(client):
    comp = new_comparison(client, a=UNO_WIFI, b=LEONARDO, rules=[{"a": [{"part": "U901"}], "b": [{"part": "NonICs"}]}])
    res = client.get(f"/api/lca/comparisons/{comp['id']}").get_json()["result"]
    assert res["verdict"] == "A>B"
    rule = res["rules"][0]
    assert rule["status"] in ("used", "already matched", "parts used elsewhere", "outside tolerance",
                              "contradicts a heuristic") and set(rule["directions"]) == {"a_over_b", "b_over_a"}
    assert rule["used"] == (rule["status"] == "used") and (rule["reason"] is None) == rule["used"]
    assert res["counts"]["b"]["sentence"].startswith("B: ")
    assert [row["part"] for row in res["parts"]["b"]] == [p["id"] for p in client.get(
        f"/api/lca/designs/{comp['design_b']}").get_json()["lci"]]
    cut = res["where_to_cut"]
    assert cut["larger"] == "A" and len(cut["dominant"]["a"]) == 5
    shares = [d["share"] for d in cut["dominant"]["a"]]
    assert shares == sorted(shares, reverse=True) and sum(shares) <= 1.0
    assert all(s["cumulative_kg"] > 0 for s in cut["swaps"])
