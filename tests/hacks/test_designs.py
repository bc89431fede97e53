"""Saved FabHacks designs (issue 19): saved on the server, reopened anywhere, versions that stop two tabs
overwriting each other, own parts validated with the reason, and owned-part limits that program search keeps."""

from __future__ import annotations

from pathlib import Path

DEMO = (Path(__file__).resolve().parents[2] / "examples" / "hacks" / "demo.fabhal").read_text()
MY_HOOK = {"name": "MyHook", "mass_mm3": 2000.0, "com": [0, 0, 0], "attach_length": 40.0,
           "prims": [{"var": "hook", "type": "Hook", "params": {"arc_radius": 15, "arc_angle": 200, "thickness": 2},
                      "pos": [0, 0, 0], "rot": [0, 0, 0], "is_open": True, "is_open_for_connect": True}]}


def test_a_design_is_saved_reopened_versioned_and_deleted(client):
    r = client.post("/api/hacks/designs", json={"name": "Demo", "program": DEMO, "owned": {"DoubleHook": 2},
                                                "parts": [MY_HOOK]})
    assert r.status_code == 201
    d = r.get_json()
    assert d["version"] == 1 and d["program"] == DEMO and d["owned"] == {"DoubleHook": 2}
    assert d["parts"][0]["name"] == "MyHook"
    assert client.get(f"/api/hacks/designs/{d['id']}").get_json() == d  # what another browser opens
    assert [s["id"] for s in client.get("/api/hacks/designs").get_json()] == [d["id"]]
    saved = client.put(f"/api/hacks/designs/{d['id']}", json={"version": 1, "name": "Demo 2", "program": DEMO + "\n"})
    assert saved.status_code == 200 and saved.get_json()["version"] == 2 and saved.get_json()["name"] == "Demo 2"
    # a second tab still at version 1 is told, and changes nothing
    stale = client.put(f"/api/hacks/designs/{d['id']}", json={"version": 1, "program": "overwritten"})
    assert stale.status_code == 409 and "reload" in stale.get_json()["detail"]
    assert client.get(f"/api/hacks/designs/{d['id']}").get_json()["program"] == DEMO + "\n"
    assert client.delete(f"/api/hacks/designs/{d['id']}").status_code == 204
    assert client.get(f"/api/hacks/designs/{d['id']}").status_code == 404


def test_own_parts_and_owned_counts_are_validated_with_the_reason(client):
    bad_name = {**MY_HOOK, "name": "Hanger"}  # a shipped name
    r = client.post("/api/hacks/designs", json={"program": DEMO, "parts": [bad_name]})
    assert r.status_code == 422 and "Hanger" in r.get_json()["detail"] and "already has" in r.get_json()["detail"]
    r = client.post("/api/hacks/designs", json={"program": DEMO, "owned": {"Sofa": 1}})
    assert r.status_code == 422 and "Sofa" in r.get_json()["detail"]
    r = client.post("/api/hacks/designs", json={"program": DEMO, "owned": {"RingL": -1}})
    assert r.status_code == 422
    # the user's own part counts like a library part
    r = client.post("/api/hacks/designs", json={"program": DEMO, "owned": {"MyHook": 1}, "parts": [MY_HOOK]})
    assert r.status_code == 201


def test_program_search_uses_no_more_parts_than_the_user_owns(client):
    family = DEMO.replace("Hanger()", "HANGER()")
    job = client.post("/api/hacks/searches", json={"program": family, "starts": 2, "owned": {"Hanger": 0},
                                                   "parameters": {"HANGER": ["Hanger", "FabricHanger"]}}).get_json()
    result = client.get(f"/api/jobs/{job['id']}/result").get_json()["result"]
    by = {v["parameters"]["HANGER"]: v for v in result["variants"]}
    assert not by["Hanger"]["success"] and by["Hanger"]["message"] == "needs 1 × Hanger; you own 0 × Hanger"
    assert "seconds" not in by["Hanger"]  # refused before any solving
    assert "seconds" in by["FabricHanger"] and by["FabricHanger"]["message"] != by["Hanger"]["message"]


def test_own_parts_from_a_json_file_become_library_entries_or_say_what_is_wrong(client):
    r = client.post("/api/hacks/user-parts", json={"parts": [MY_HOOK]})
    assert r.status_code == 200
    [part] = r.get_json()
    assert part["name"] == "MyHook" and part["group"] == "my objects" and not part["has_mesh"]
    assert [p["type"] for p in part["primitives"]] == ["Hook"]
    broken = {**MY_HOOK, "prims": [{**MY_HOOK["prims"][0], "type": "Sprocket"}]}
    r = client.post("/api/hacks/user-parts", json={"parts": [broken]})
    assert r.status_code == 422 and "Sprocket" in r.get_json()["detail"]


def test_the_own_parts_check_is_its_own_resource(client):
    # it lived under /parts/<name>, where the API advertised GET for it (the contract fuzzer's ST205)
    r = client.open("/api/hacks/user-parts", method="OPTIONS")
    assert set(r.headers["Allow"].replace(" ", "").split(",")) == {"POST", "OPTIONS"}
