"""The knit REST resource (meshes, composition checks, fields) and CLI (fixture, field)."""

import gzip
import io
import json
from pathlib import Path

import numpy as np
import trimesh

from ecofab.knit.mesh.fixtures import fixture
from ecofab.store.owner import SYSTEM
from tests.knit.cli_run import knit_cli

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "meshes"


def _obj(name):
    V, F, rules = fixture(name)
    return trimesh.Trimesh(V, F, process=False).export(file_type="obj").encode(), rules


def _upload(client, data, filename, **form):
    return client.post("/api/knit/meshes", data={"file": (io.BytesIO(data), filename), **form},
                       content_type="multipart/form-data")


def test_upload_a_mesh_check_its_composition_and_build_its_field(client):
    data, rules = _obj("capsule")
    r = _upload(client, data, "capsule.obj")
    assert r.status_code == 201, r.get_json()
    mesh = r.get_json()
    assert (mesh["euler_characteristic"], mesh["genus"], mesh["boundaries"]) == (2, 0, 0)
    assert mesh["bounding_box_cm"]["size"][2] > 19  # 10 cm of tube and two 5 cm caps
    assert client.get(f"/api/knit/meshes/{mesh['id']}").get_json()["faces"] == mesh["faces"]
    # one flat patch only: the check says what is missing, in knitter's terms
    half = {"rules": rules["rules"][:1]}
    check = client.post(f"/api/knit/meshes/{mesh['id']}/rules/check", json=half).get_json()
    assert not check["ok"] and "add 1 more contraction" in check["problems"][0]
    refused = client.post(f"/api/knit/meshes/{mesh['id']}/field", json=half)
    assert refused.status_code == 422 and "χ = 2" in refused.get_json()["detail"]
    field = job_result(client, client.post(f"/api/knit/meshes/{mesh['id']}/field", json=rules))
    assert field["exact"] and len(field["singularities"]) == 8 and len(field["found"]) == 8
    assert len(field["course"]) == field["faces"] == len(field["triangles"])


def test_real_meshes_are_cleaned_and_a_non_manifold_one_is_refused_naming_the_edge(client):
    spot = _upload(client, gzip.decompress((FIXTURES / "spot.obj.gz").read_bytes()), "spot.obj").get_json()
    assert (spot["euler_characteristic"], spot["boundaries"]) == (2, 0) and "merged" in spot["notes"][0]
    # a flat patch at the muzzle and one at the rump (the extreme points along the body axis)
    cow_rules = {"rules": [{"rule": "C3", "at": [0.0, -0.081, 1.049], "spread_cm": 0.1},
                           {"rule": "C3", "at": [0.0, 0.301, -0.669], "spread_cm": 0.1}]}
    field = job_result(client, client.post(f"/api/knit/meshes/{spot['id']}/field", json=cow_rules))
    assert field["exact"], field.get("found")
    tube = _upload(client, (FIXTURES / "tube.obj").read_bytes(), "tube.obj", scale="10").get_json()
    assert (tube["euler_characteristic"], tube["genus"]) == (0, 1)  # a thick-walled tube is a torus
    fin = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n"
    bad = _upload(client, fin, "fin.obj")
    body = bad.get_json()
    assert bad.status_code == 422 and "non-manifold" in body["detail"] and body["where_cm"] == [[0.5, 0.0, 0.0]]
    assert _upload(client, b"solid x", "x.dxf").status_code == 415
    assert _upload(client, fin, "fin.obj", scale="-2").status_code == 422
    assert client.get("/api/knit/meshes/nope").status_code == 404


def test_cli_writes_fixtures_and_checks_their_field(tmp_path):
    out = knit_cli("fixture", "pants", "--out", str(tmp_path))
    assert out.returncode == 0, out.stderr
    rules = json.loads((tmp_path / "pants.rules.json").read_text())
    assert rules["rules"][0]["rule"] == "E1"
    field = knit_cli("field", str(tmp_path / "pants.obj"), "--rules", str(tmp_path / "pants.rules.json"), "--json")
    assert field.returncode == 0, field.stderr
    data = json.loads(field.stdout)
    assert data["euler_characteristic"] == -1 and data["exact"] and [s["index"] for s in data["singularities"]] == [-1]
    (tmp_path / "none.json").write_text('{"rules": []}')
    wrong = knit_cli("field", str(tmp_path / "pants.obj"), "--rules", str(tmp_path / "none.json"))
    assert wrong.returncode != 0 and "add 1 more expansion" in wrong.stderr


def test_the_grid_endpoint_gives_the_map_seams_and_helices(client):
    data, rules = _obj("tube")
    mesh = _upload(client, data, "tube.obj").get_json()
    out = layout_result(client, client.post(f"/api/knit/meshes/{mesh['id']}/grid", json=rules))
    assert out["grid_cm"] == 2.0 and out["mesh_id"] == mesh["id"]
    assert out["helices"] == [] and out["flipped_triangles"] == 0
    assert out["fold_overs_cm"] == []
    assert [t["translation"] for t in out["seam_transitions"]] in ([[-16, 0]], [[16, 0]])
    assert len(out["uv"]) == len(out["cut_to_vertex"])
    assert set(out["stage_seconds"]) == {"prepare", "field", "grid_map", "quads"}
    assert len(out["quad_mesh"]["quads"]) == 160 and out["quad_mesh"]["euler_characteristic"] == 0
    # every quad vertex maps back onto the triangle mesh: its triangle and (u, v) give its position again
    uv, cut, V, T = (np.array(out[k]) for k in ("uv", "cut_faces", "vertices", "triangles"))
    for (f, u, v), want in zip(out["quad_mesh"]["on_triangle"], out["quad_mesh"]["vertices"], strict=True):
        a, b, c = uv[cut[f]]
        l1, l2 = np.linalg.solve(np.array([b - a, c - a]).T, np.array([u, v]) - a)
        assert np.allclose((1 - l1 - l2) * V[T[f][0]] + l1 * V[T[f][1]] + l2 * V[T[f][2]], want, atol=1e-3)
    missing = client.post(f"/api/knit/meshes/{mesh['id']}/grid", json={"rules": []})
    assert missing.status_code == 422 and "grid_cm" in missing.get_json()["detail"]


def test_cli_layout_writes_the_quads_and_reports_them(tmp_path):
    assert knit_cli("fixture", "tube", "--out", str(tmp_path)).returncode == 0
    out = knit_cli("layout", str(tmp_path / "tube.obj"), "--rules", str(tmp_path / "tube.rules.json"), "--grid", "2.0",
                   "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert data["euler_characteristic"] == 0 and data["quads"] == 160 and data["helices"] == []
    assert data["singularities"] == [] and data["irregular_vertices"] == [] and data["seconds"] > 0
    obj = (tmp_path / "tube.quads.obj").read_text().splitlines()
    assert sum(1 for line in obj if line.startswith("f ")) == 160
    assert all(len(line.split()) == 5 for line in obj if line.startswith("f "))  # quads, not triangles
    assert json.loads((tmp_path / "tube.layout.json").read_text())["quad_mesh"]["quads"]
    scene = trimesh.load(tmp_path / "tube.layout.glb")
    assert (tmp_path / "tube.layout.glb").read_bytes()[:4] == b"glTF" and len(scene.geometry) == 1
    assert sum(len(g.faces) for g in scene.geometry.values()) == 2 * 160


def test_a_layout_job_reports_its_stages_and_returns_the_quads(client):
    data, rules = _obj("hat")
    mesh = _upload(client, data, "hat.obj").get_json()
    job = client.post("/api/knit/layouts", json={"mesh_id": mesh["id"], "grid_cm": 2.0, "rules": rules["rules"]})
    assert job.status_code == 202
    view = client.get(job.headers["Location"]).get_json()
    assert view["status"] == "succeeded"
    assert view["progress"] == 1.0
    # the stages it went through, as the job's progress reported them
    from ecofab.knit.services import build_grid_map, mesh_surface

    seen = []
    build_grid_map(mesh_surface(_uow(client), mesh["id"]),
                   rules, 2.0, lambda f, m: seen.append((f, m)))
    assert [m.split()[0] for _, m in seen] == ["checking", "cross", "integer-grid", "quads", "128", "patch"]
    assert [f for f, _ in seen] == sorted(f for f, _ in seen)
    made = client.get(job.headers["Location"] + "/result").get_json()["result"]
    # the job's result names the layout it stored, a resource of its own, with a summary of it
    assert made["layout_id"] and made["quads"] == 128 and made["patches"] == 5 and made["helices"] == 0
    result = client.get(f"/api/knit/layouts/{made['layout_id']}").get_json()
    assert result["quad_mesh"]["euler_characteristic"] == 1 and len(result["quad_mesh"]["irregular"]) == 4
    assert len(result["quad_mesh"]["quads"]) == 128 and len(result["coarse_mesh"]["patches"]) == 5
    assert client.get("/api/knit/layouts/nope").status_code == 404
    wrong = client.post("/api/knit/layouts", json={"mesh_id": mesh["id"], "grid_cm": 2.0, "rules": []})
    assert wrong.status_code == 422 and "add 1 more contraction" in wrong.get_json()["detail"]
    assert client.post("/api/knit/layouts", json={"mesh_id": "nope", "grid_cm": 2.0}).status_code == 404


def job_result(client, resp):
    """The result of the job a request started (jobs run inline in these tests): heavy work is never answered on
    the web thread, so these endpoints answer 202 with the job."""
    assert resp.status_code == 202, resp.get_json()
    job = client.get(resp.headers["Location"]).get_json()
    assert job["status"] == "succeeded", job
    return client.get(resp.headers["Location"] + "/result").get_json()["result"]


def layout_result(client, resp):
    """The layout a layout job stored (the job's result names it): read as the page reads it."""
    made = job_result(client, resp)
    got = client.get(f"/api/knit/layouts/{made['layout_id']}")
    assert got.status_code == 200, got.get_json()
    layout = got.get_json()
    assert layout["id"] == made["layout_id"] and len(layout["quad_mesh"]["quads"]) == made["quads"]
    return layout


def _uow(client):
    from ecofab.api.context import runtime

    with client.application.app_context():
        return runtime().uow(SYSTEM)


def test_a_template_of_three_sizes_is_meshed_with_one_layout(client):
    V, F, rules = fixture("hat")
    ids = []
    for s in (0.9, 1.0, 1.1):
        data = trimesh.Trimesh(V * [s, s, 1.0], F, process=False).export(file_type="obj").encode()
        ids.append(_upload(client, data, f"hat-{s}.obj").get_json()["id"])
    out = job_result(client, client.post("/api/knit/templates", json={"mesh_ids": ids, **rules}))
    assert out["variations"] == 3 and len(out["positions_cm"]) == 3 and out["euler_characteristic"] == 1
    assert len({len(p) for p in out["positions_cm"]}) == 1 and len(out["irregular"]) == 4
    tube = _upload(client, _obj("tube")[0], "tube.obj").get_json()["id"]
    mixed = client.post("/api/knit/templates", json={"mesh_ids": [ids[0], tube], **rules})
    assert mixed.status_code == 422 and "same triangles" in mixed.get_json()["detail"]


def test_a_seam_round_the_torus_makes_it_knittable_without_a_helix(client):
    data, rules = _obj("torus")
    mesh = _upload(client, data, "torus.obj").get_json()
    assert (mesh["euler_characteristic"], mesh["genus"]) == (0, 1)
    out = layout_result(client, client.post(f"/api/knit/meshes/{mesh['id']}/grid", json=rules))
    assert out["helices"] == [] and len(out["quad_mesh"]["quads"]) == 336
    seamless = layout_result(client, client.post(f"/api/knit/meshes/{mesh['id']}/grid",
                                                 json={**rules, "seams": []}))
    # without the seam the first layout spirals; the repair holds that row's loop closed (see test_quads)
    assert seamless["helices"] == [] and any("spiral" in n for n in seamless["map_notes"])
    off = client.post(f"/api/knit/meshes/{mesh['id']}/grid",
                      json={**rules, "seams": [{"points": [[0, 0, 50], [10, 0, 4]]}]})
    assert off.status_code == 422 and "from the surface" in off.get_json()["detail"]


def test_meshes_without_a_surface_or_with_absurd_coordinates_are_refused(client):
    huge = b"v 1e300 0 0\nv 0 1e300 0\nv 0 0 1e300\nv 1e300 1e300 1e300\nf 1 2 3\nf 1 3 4\n"
    r = _upload(client, huge, "huge.obj")
    assert r.status_code == 422 and "give the scale" in r.get_json()["detail"]
    flat = b"solid z\n" + b"".join(b"facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 0\nvertex 0 0 0\n"
                                   b"endloop\nendfacet\n" for _ in range(3)) + b"endsolid z\n"
    r = _upload(client, flat, "flat.stl")
    assert r.status_code == 422 and "zero area" in r.get_json()["detail"]
