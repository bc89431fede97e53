"""What the knit page reads besides the engine's answers (issue 20): the rule menu and texture library, fixtures
stored as meshes, a mesh's triangles for drawing, and designs saved on the server — those saved when a design named
its layout job (before layouts were stored, issue 31) open with their layout after the migration."""

from __future__ import annotations

from fractions import Fraction

from tests.knit.test_api_cli import job_result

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
    # charts are knit and purl, and cables: F…f a front cross, B…b a back cross (textures.py's alphabet)
    assert all(set("".join(rows)) <= set("kpFfBb") for rows in v["textures"].values())
    assert {"cable-4-front", "cable-4-back"} <= set(v["textures"]) and len(v["textures"]) >= 20  # the seed's 20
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
    assert saved["version"] == 1 and saved["metres_per_100g"] == 200 and saved["layout_id"] is None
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
    gone = client.post("/api/knit/saved-designs", json={**body, "layout_id": "missing"})
    assert gone.status_code == 422 and gone.get_json()["errors"] == {"layout_id": ["unknown layout"]}
    # with its layout: reopened, it names the layout, which the page reads as it was made
    layout = job_result(client, client.post("/api/knit/layouts", json={"mesh_id": mesh_id, "grid_cm": 2.0}))
    with_layout = client.post("/api/knit/saved-designs", json={**body, "layout_id": layout["layout_id"]}).get_json()
    reopened = client.get(f"/api/knit/saved-designs/{with_layout['id']}").get_json()
    assert reopened["layout_id"] == layout["layout_id"]
    assert len(client.get(f"/api/knit/layouts/{reopened['layout_id']}").get_json()["quad_mesh"]["quads"]) == 160
    assert client.delete(f"/api/knit/saved-designs/{saved['id']}").status_code == 204
    assert client.get(f"/api/knit/saved-designs/{saved['id']}").status_code == 404


def test_a_design_saved_with_its_layout_job_opens_with_that_layout_after_the_migration(tmp_path):
    """Before issue 31 a saved design named the knit.layout job it was meshed with (``layout_job``) and the layout
    was that job's JSON result. Migration 0013 copies each such layout into the layouts under the job's id and the
    design names it (``layout_id``); the layout then reads, labels and makes a pattern as a new one does. A design
    whose job is gone opens without a layout (to be meshed again)."""
    import sqlalchemy as sa

    from ecofab.app import create_app
    from ecofab.knit.mesh.fixtures import fixture
    from ecofab.knit.mesh.surface import surface_from_arrays
    from ecofab.knit.services import build_grid_map
    from ecofab.runtime import build_runtime
    from ecofab.store.migrate import upgrade
    from ecofab.store.models import utcnow
    from tests.conftest import make_settings

    V, F, rules = fixture("tube")
    old_result = build_grid_map(surface_from_arrays(V, F, "tube"), rules).to_dict()  # what the job stored
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://", progress_throttle_s=0.0))
    try:
        upgrade(rt.db, "0012")
        # the rows as the tables stood at 0012 (read from the database, not today's models: a column added by a
        # later migration does not exist yet)
        now = utcnow()
        with rt.db.engine.begin() as conn:
            jobs, designs = (sa.Table(t, sa.MetaData(), autoload_with=conn) for t in ("jobs", "knit_designs"))
            conn.execute(jobs.insert().values(
                id="oldlayoutjob", tool="knit", kind="layout", owner="local", status="succeeded",
                params={"mesh_id": "m1", "grid_cm": 2.0, "rules": rules["rules"]}, result=old_result, progress=1.0,
                message="done", attempts=1, max_attempts=2, time_limit_s=600.0, cancel_requested=False, version=3,
                created_at=now, updated_at=now))
            for design_id, job in (("keeps", "oldlayoutjob"), ("lost", "a-job-long-gone"), ("never", None)):
                conn.execute(designs.insert().values(id=design_id, owner="local", version=1, name=design_id, data={
                    "mesh_id": None, "annotations": rules, "layout_job": job,
                    "labels": {"patches": [{"patch": 0, "texture": "rib-2x2"}]}, "gauge": "8x10",
                    "metres_per_100g": 200.0}, created_at=now, updated_at=now))
        upgrade(rt.db)
        client = create_app(runtime=rt).test_client()
        design = client.get("/api/knit/saved-designs/keeps").get_json()
        assert design["layout_id"] == "oldlayoutjob" and "layout_job" not in design
        assert design["labels"]["patches"][0]["texture"] == "rib-2x2"
        layout = client.get("/api/knit/layouts/oldlayoutjob").get_json()
        assert layout["quad_mesh"]["quads"] == old_result["quad_mesh"]["quads"]
        assert layout["coarse_mesh"]["patches"] == old_result["coarse_mesh"]["patches"]
        check = client.post("/api/knit/designs", json={"layout_id": "oldlayoutjob", "labels": design["labels"]})
        assert check.status_code == 200 and check.get_json()["result"]["knittable"]
        pattern = job_result(client, client.post("/api/knit/patterns", json={
            "layout_id": "oldlayoutjob", "labels": design["labels"], "gauge": design["gauge"]}))
        assert pattern["validated"] and "k2, p2" in pattern["hand"]["text"]
        for gone in ("lost", "never"):
            assert client.get(f"/api/knit/saved-designs/{gone}").get_json()["layout_id"] is None
        # and the design saves again as it is (its layout is a stored one)
        again = client.put("/api/knit/saved-designs/keeps", json={
            "name": "keeps", "version": 1, "layout_id": "oldlayoutjob", "annotations": rules})
        assert again.status_code == 200, again.get_json()
    finally:
        rt.close()
