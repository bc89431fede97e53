"""Optimistic concurrency on every edit (issue 23): an edit names the version it was made for and is a 409 when
that version is stale, so a stale tab never overwrites another tab's change; edits of *different* scraps of
one set do not conflict, on SQLite and on PostgreSQL."""

import io
from concurrent.futures import ThreadPoolExecutor

import pytest

from ecofab.app import create_app
from ecofab.runtime import build_runtime
from ecofab.store.migrate import upgrade
from tests.conftest import make_settings
from tests.lca.helpers import LEONARDO, board_bytes

N_SCRAPS = 40
CSV = "name,width_in,height_in\n" + "".join(f"piece {i},{3 + i % 4},{2 + i % 3}\n" for i in range(N_SCRAPS))


def new_set(client):
    set_id = client.post("/api/scraps/sets", json={"name": "tabs"}).get_json()["id"]
    made = client.post(f"/api/scraps/sets/{set_id}/csv", data={"file": (io.BytesIO(CSV.encode()), "s.csv")},
                       content_type="multipart/form-data")
    assert made.status_code == 201, made.get_json()
    return client.get(f"/api/scraps/sets/{set_id}").get_json()


def test_a_stale_tab_cannot_overwrite_another_tabs_bins(client):
    tab = new_set(client)  # both tabs loaded this version
    url = f"/api/scraps/sets/{tab['id']}/bins"
    first = client.put(url, json={"bins": {"reds": ["s0", "s1"]}, "version": tab["version"]})
    assert first.status_code == 200 and first.get_json()["version"] == tab["version"] + 1
    stale = client.put(url, json={"bins": {"blues": ["s2"]}, "version": tab["version"]})
    assert stale.status_code == 409 and stale.get_json()["current_version"] == tab["version"] + 1
    assert "another tab" in stale.get_json()["detail"]
    assert client.get(f"/api/scraps/sets/{tab['id']}").get_json()["bins"] == {"reds": ["s0", "s1"]}
    # a script that names no version edits the newest
    assert client.put(url, json={"bins": {"blues": ["s2"]}}).status_code == 200


def test_a_stale_edit_of_one_scrap_conflicts_but_an_edit_of_another_does_not(client):
    tab = new_set(client)
    versions = {s["id"]: s["version"] for s in tab["scraps"]}
    url = f"/api/scraps/sets/{tab['id']}/scraps"
    renamed = client.patch(f"{url}/s0", json={"name": "red linen", "version": versions["s0"]})
    assert renamed.status_code == 200
    # the other tab still shows the old set: its edit of s1 is fine, its edit of s0 is stale
    other = client.patch(f"{url}/s1", json={"directional": True, "version": versions["s1"]})
    assert other.status_code == 200
    stale = client.patch(f"{url}/s0", json={"name": "blue linen", "version": versions["s0"]})
    assert stale.status_code == 409 and "scrap s0" in stale.get_json()["detail"]
    got = {s["id"]: s for s in client.get(f"/api/scraps/sets/{tab['id']}").get_json()["scraps"]}
    assert got["s0"]["name"] == "red linen" and got["s0"]["version"] == versions["s0"] + 1 and got["s1"]["directional"]


@pytest.fixture
def app_on(backend, tmp_path):
    rt = build_runtime(make_settings(tmp_path, database_url=backend.database_url, queue_url="memory://"))
    upgrade(rt.db)
    yield create_app(runtime=rt)
    rt.close()


def test_forty_concurrent_edits_of_forty_scraps_all_land(app_on):
    tab = new_set(app_on.test_client())
    url = f"/api/scraps/sets/{tab['id']}/scraps"

    def rename(scrap):
        resp = app_on.test_client().patch(f"{url}/{scrap['id']}", json={"name": f"{scrap['name']} (sorted)",
                                                                       "version": scrap["version"]})
        return resp.status_code

    with ThreadPoolExecutor(max_workers=8) as pool:
        codes = list(pool.map(rename, tab["scraps"]))
    assert codes == [200] * N_SCRAPS, codes
    names = {s["name"] for s in app_on.test_client().get(f"/api/scraps/sets/{tab['id']}").get_json()["scraps"]}
    assert names == {f"piece {i} (sorted)" for i in range(N_SCRAPS)}


def test_a_stale_target_and_a_stale_part_edit_are_conflicts(client):
    tab = new_set(client)
    session = client.post("/api/scraps/sessions", json={"set_id": tab["id"]}).get_json()
    url = f"/api/scraps/sessions/{session['id']}/target"
    ok = client.put(url, json={"width_in": 16, "height_in": 16, "version": session["version"]})
    assert ok.status_code == 200
    stale = client.put(url, json={"width_in": 20, "height_in": 20, "version": session["version"]})
    assert stale.status_code == 409
    assert client.get(f"/api/scraps/sessions/{session['id']}").get_json()["target"]["width_in"] == 16

    made = client.post("/api/lca/designs", data={"file": (io.BytesIO(board_bytes(LEONARDO)), LEONARDO)},
                       content_type="multipart/form-data").get_json()
    part = f"/api/lca/designs/{made['id']}/parts/U4"
    assert client.patch(part, json={"node_nm": 250, "version": made["version"]}).status_code == 200
    stale = client.patch(part, json={"node_nm": 90, "version": made["version"]})
    assert stale.status_code == 409 and stale.get_json()["current_version"] == made["version"] + 1
    u4 = next(c for c in client.get(f"/api/lca/designs/{made['id']}").get_json()["components"] if c["ref"] == "U4")
    assert u4["attrs"]["node_nm"] == 250
