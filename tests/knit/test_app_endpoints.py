"""What the knit page reads besides the engine's answers (issue 20): the rule menu and texture library, fixtures
stored as meshes, a mesh's triangles for drawing, and designs saved on the server."""

from __future__ import annotations

from fractions import Fraction

REQUIRED_TEXTURES = {"stockinette", "reverse-stockinette", "garter", "rib-1x1", "rib-2x2", "seed", "moss",
                     "basketweave"}


def test_the_menu_lists_the_nine_rules_in_a_knitter_s_words_with_their_singularities(client):
    v = client.get("/api/knit/vocabulary").get_json()
    rules = {r["code"]: r for r in v["rules"]}
    assert set(rules) == {"C1", "C2", "C3", "E1", "E2", "E3", "E4", "E5", "E6"}
    for code, r in rules.items():
        # Poincaré–Hopf bookkeeping: a contraction's singularities add up to +1, an expansion's to −1
        total = sum(Fraction(s) for s in r["singularities"])
        assert total == (1 if code.startswith("C") else -1) == Fraction(r["index_sum"]), code
        assert r["kind"] == ("contraction" if code.startswith("C") else "expansion")
        assert r["title"] and not r["title"].startswith(code)
    assert "seam" in rules["C1"]["title"] and "legs" in rules["E1"]["title"]
    assert REQUIRED_TEXTURES <= set(v["textures"])
    assert all(set("".join(rows)) <= {"k", "p"} for rows in v["textures"].values())
    assert {"hat", "tube", "pants"} <= {f["name"] for f in v["fixtures"]}


def test_a_fixture_becomes_a_stored_mesh_with_its_composition_and_its_triangles(client):
    r = client.post("/api/knit/fixture-meshes", json={"name": "hat"})
    assert r.status_code == 201
    hat = r.get_json()
    mesh = hat["mesh"]
    assert mesh["euler_characteristic"] == 1 and mesh["boundaries"] == 1 and mesh["genus"] == 0  # a disc
    assert [rule["rule"] for rule in hat["annotations"]["rules"]] == ["C3"]
    geometry = client.get(f"/api/knit/meshes/{mesh['id']}/surface").get_json()
    assert len(geometry["vertices"]) == mesh["vertices"] and len(geometry["triangles"]) == mesh["faces"]
    flat = [i for t in geometry["triangles"] for i in t]
    assert min(flat) == 0 and max(flat) == mesh["vertices"] - 1
    # V − E + F of the triangles drawn is the χ the summary states
    edges = {tuple(sorted((t[i], t[(i + 1) % 3]))) for t in geometry["triangles"] for i in range(3)}
    assert len(geometry["vertices"]) - len(edges) + len(geometry["triangles"]) == 1
    # the stored fixture's composition checks out on it
    check = client.post(f"/api/knit/meshes/{mesh['id']}/rules/check", json=hat["annotations"]).get_json()
    assert check["ok"] and check["problems"] == []


def test_unknown_fixtures_and_meshes_are_404_with_what_exists(client):
    r = client.post("/api/knit/fixture-meshes", json={"name": "sock"})
    assert r.status_code == 404 and "hat" in r.get_json()["detail"]
    assert client.get("/api/knit/meshes/nope/surface").status_code == 404


def test_a_design_is_saved_reopened_and_guarded_against_a_stale_save(client):
    mesh_id = client.post("/api/knit/fixture-meshes", json={"name": "tube"}).get_json()["mesh"]["id"]
    body = {"name": "Sleeve", "mesh_id": mesh_id, "annotations": {"grid_cm": 2.0, "rules": []},
            "labels": {"patches": [{"patch": 0, "texture": "rib-2x2"}]}, "gauge": "20x28"}
    r = client.post("/api/knit/saved-designs", json=body)
    assert r.status_code == 201
    saved = r.get_json()
    assert saved["version"] == 1 and saved["metres_per_100g"] == 200 and saved["layout_job"] is None
    again = client.get(f"/api/knit/saved-designs/{saved['id']}").get_json()
    assert again["labels"] == body["labels"] and again["annotations"] == body["annotations"]
    assert again["gauge"] == "20x28"
    listed = client.get("/api/knit/saved-designs").get_json()
    assert [d["name"] for d in listed] == ["Sleeve"] and "annotations" not in listed[0]
    v2 = client.put(f"/api/knit/saved-designs/{saved['id']}", json={**body, "version": 1, "gauge": "22x30"})
    assert v2.status_code == 200 and v2.get_json()["version"] == 2
    stale = client.put(f"/api/knit/saved-designs/{saved['id']}", json={**body, "version": 1})
    assert stale.status_code == 409 and "reload" in stale.get_json()["detail"]
    assert client.get(f"/api/knit/saved-designs/{saved['id']}").get_json()["gauge"] == "22x30"
    bad = client.post("/api/knit/saved-designs", json={**body, "mesh_id": "missing"})
    assert bad.status_code == 422 and "missing" in bad.get_json()["detail"]
    assert client.delete(f"/api/knit/saved-designs/{saved['id']}").status_code == 204
    assert client.get(f"/api/knit/saved-designs/{saved['id']}").status_code == 404
