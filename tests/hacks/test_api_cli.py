"""The FabHacks REST resource and CLI."""

import json
import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "hacks"


def test_parts_programs_and_solves(client):
    parts = client.get("/api/hacks/parts").get_json()
    assert len(parts) == 56 and any(p["name"] == "Hanger" for p in parts)
    hanger = next(p for p in parts if p["name"] == "Hanger")
    assert [q["name"] for q in hanger["primitives"]] == ["hook1", "rod", "hook2", "hook3"]
    text = (EXAMPLES / "charger_holder.fabhal").read_text()
    check = client.post("/api/hacks/programs", json={"program": text}).get_json()
    assert check["ok"] and check["loops"] == 1 and check["dofs"] == 8
    bad = client.post("/api/hacks/programs", json={"program": "import os\n"})
    assert bad.status_code == 422 and bad.get_json()["line"] == 1 and "Import" in bad.get_json()["detail"]
    job = client.post("/api/hacks/solves", json={"program": text, "relax": False})
    assert job.status_code == 202
    result = client.get(job.headers["Location"] + "/result").get_json()["result"]
    assert result["success"] and result["max_residual_mm"] < 1e-6 and result["target_error_mm"] < 1e-3
    assert set(result["parts"]) >= {"PART_binderclip", "cable", "edge"}


def test_cli_check_and_solve_json():
    run = [sys.executable, "-m", "ecofab.cli", "hacks"]
    check = subprocess.run([*run, "check", str(EXAMPLES / "mug_hanger.fabhal"), "--json"], capture_output=True,
                           text=True, timeout=120)
    assert check.returncode == 0 and json.loads(check.stdout)["ok"]
    solve = subprocess.run([*run, "solve", str(EXAMPLES / "demo.fabhal"), "--no-relax", "--json"],
                           capture_output=True, text=True, timeout=120)
    assert solve.returncode == 0, solve.stderr
    out = json.loads(solve.stdout)
    assert out["success"] and out["target_error_mm"] < 1e-3
    assert {"max_residual_mm", "fell_off", "parts", "seconds"} <= set(out)


def test_program_search_ranks_the_variants_and_refuses_bad_parameters(client):
    text = (EXAMPLES / "search" / "clip_lights.fabhal").read_text()
    body = {"program": text, "parameters": {"N": [4], "EXT": [4.57, 25.135], "RING": ["RingXS"]}, "starts": 2}
    job = client.post("/api/hacks/searches", json=body)
    assert job.status_code == 202
    done = client.get(job.headers["Location"] + "/result").get_json()
    result = done["result"]
    assert result["count"] == 2 and [v["parameters"]["EXT"] for v in result["variants"]][0] == 25.135
    best, worst = result["variants"]
    # clip light 1 (four turnbuckles at 25.135 mm with XS rings) hangs on the light's target (where it rests)
    assert best["success"] and best["verdict"] == "reached" and best["target_error_mm"] <= 2.0

    def error(v):
        return v["target_error_mm"] + v["target_error_deg"]

    assert error(worst) > error(best)
    too_many = client.post("/api/hacks/searches",
                           json={**body, "parameters": {"EXT": list(range(50)), "N": list(range(5))}})
    assert too_many.status_code == 422 and "250 here" in too_many.get_json()["detail"]
    not_a_part = client.post("/api/hacks/searches",
                             json={**body, "parameters": {"N": [4], "EXT": [5], "RING": ["Donut"]}})
    assert not_a_part.status_code == 422 and "Donut" in not_a_part.get_json()["detail"]


def test_cli_search_prints_the_ranking():
    # the API test's two variants (one reached, one short of its target): RingL's 'held only if fixed' variant
    # alone cost more than these two together (11.6 against 3.7 + 5.5 CPU s) and tests the ranking no better
    run = [sys.executable, "-m", "ecofab.cli", "hacks", "search", str(EXAMPLES / "search" / "clip_lights.fabhal"),
           "--param", "N=4", "--param", "EXT=4.57,25.135", "--param", "RING=RingXS", "--starts", "2", "--json"]
    out = subprocess.run(run, capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr  # the best variant is solved
    data = json.loads(out.stdout)
    assert data["count"] == 2 and {v["parameters"]["EXT"] for v in data["variants"]} == {4.57, 25.135}
    assert [v["success"] for v in data["variants"]] == [True, False]
    keys = [(not v["success"], round(v["target_error_mm"] + v["target_error_deg"], 2)) for v in data["variants"]]
    assert keys == sorted(keys)  # solved first, then the error at rest


def test_part_meshes_as_arrays_and_gltf(client):
    import io

    import trimesh

    part = client.get("/api/hacks/parts/Hanger").get_json()
    verts = part["mesh"]["vertices"]
    assert len(verts) > 100 and max(f for face in part["mesh"]["faces"] for f in face) < len(verts)
    # the bar is 390 mm long along the part's y axis (its rod primitive turned from z)
    ys = [v[1] for v in verts]
    assert 380 < max(ys) - min(ys) < 420
    glb = client.get("/api/hacks/parts/DoubleHook/mesh.glb")
    assert glb.status_code == 200 and glb.data[:4] == b"glTF"
    scene = trimesh.load(io.BytesIO(glb.data), file_type="glb")
    assert len(scene.geometry) == 1
    missing = client.get("/api/hacks/parts/Noodle")
    assert missing.status_code == 404 and "GET /api/hacks/parts" in missing.get_json()["detail"]


def test_a_solved_assembly_exports_as_a_gltf_scene_at_its_solved_frames(client):
    import io

    import numpy as np
    import trimesh

    job = client.post("/api/hacks/solves", json={"program": (EXAMPLES / "demo.fabhal").read_text(), "starts": 2})
    result = client.get(job.headers["Location"] + "/result").get_json()["result"]
    job_id = job.headers["Location"].rsplit("/", 1)[-1]
    glb = client.get(f"/api/hacks/solves/{job_id}/scene.glb")
    assert glb.status_code == 200 and glb.data[:4] == b"glTF"
    scene = trimesh.load(io.BytesIO(glb.data), file_type="glb")
    assert set(scene.graph.nodes_geometry) == set(result["parts"])
    # glTF is metres and y up: the hanger's solved position (mm, z up) comes back through that change
    pose, _ = scene.graph.get("PART_hanger")
    x, y, z = np.array(result["parts"]["PART_hanger"]["position_mm"]) / 1000
    assert np.allclose(pose[:3, 3], [x, z, -y], atol=1e-6)
    assert client.get("/api/hacks/solves/nope/scene.glb").status_code == 404


USER_HOOK = {"name": "BigHook", "prims": [{"var": "hook", "type": "Hook",
                                          "params": {"arc_radius": 30, "arc_angle": 200, "thickness": 3},
                                          "pos": [0, 0, 0], "rot": [0, 0, 0]}]}


def test_user_defined_parts_get_a_mass_from_their_mesh_and_can_be_used(client):
    from ecofab.hacks.library import load_library

    spec = load_library([USER_HOOK])["BigHook"]
    # a wire of radius 3 along 200° of a 30 mm arc: π·3²·(30·200°) ≈ 2 960 mm³ (the mesh is slightly inside)
    assert 2700 < spec.mass < 3000
    text = """a = Assembly()
rod = Rod({"length": 500, "radius": 10})
env = Environment({"rod": rod})
a.start_with(env.rod, Frame([0, 0, 400], [90, 0, 90]))
h = BigHook()
a.connect(h.hook, env.rod)
"""
    ok = client.post("/api/hacks/programs", json={"program": text, "parts": [USER_HOOK]}).get_json()
    assert ok["ok"] and ok["parts"][-1]["type"] == "BigHook"
    unknown = client.post("/api/hacks/programs", json={"program": text})
    assert unknown.status_code == 422 and "'BigHook' is not a FabHaL constructor" in unknown.get_json()["detail"]
    clash = client.post("/api/hacks/programs", json={"program": text, "parts": [{**USER_HOOK, "name": "Hanger"}]})
    assert clash.status_code == 422 and "already has a part" in clash.get_json()["detail"]
    bad = client.post("/api/hacks/programs", json={"program": text, "parts": [{"name": "X", "prims": [
        {"var": "r", "type": "Rod", "params": {"length": 5}, "pos": [0, 0, 0], "rot": [0, 0, 0]}]}]})
    assert bad.status_code == 422 and "needs radius" in bad.get_json()["detail"]


def test_a_solve_reports_each_start_in_words_and_stops_when_cancelled():
    from ecofab.hacks.services import solve_program
    from ecofab.jobs.errors import JobCancelled

    text = (EXAMPLES / "reading_nook.fabhal").read_text()
    seen = []

    def progress(fraction, message):
        seen.append((fraction, message))
        # the job system raises this from progress() once a user cancels; the first start's report always comes
        # (the nook may stand from that start, so a later report need not)
        if len(seen) == 2:
            raise JobCancelled("cancelled on request")

    try:
        solve_program(text, 24, True, progress)
    except JobCancelled:
        pass
    else:
        raise AssertionError("the solve ran on after it was cancelled")
    # in a maker's words: which start, and how near the target it comes (no solver internals)
    assert len(seen) == 2 and "trying start 1 of" in seen[1][1] and "mm of the target" in seen[1][1]
    assert "loop" not in seen[1][1] and "e-" not in seen[1][1]
    assert seen[0][0] < seen[1][0]


def test_a_solve_job_says_its_verdict_and_takes_the_target_weight(client):
    far = (EXAMPLES / "demo.fabhal").read_text().replace("Frame([0, 2.1, 142], [87, 0, 0])",
                                                          "Frame([0, 2.1, -1600], [87, 0, 0])")
    job = client.post("/api/hacks/solves", json={"program": far, "load_g": 250})
    assert job.status_code == 202
    result = client.get(job.headers["Location"] + "/result").get_json()["result"]
    # the job ran to its end; what it found is that the target is out of reach
    assert result["success"] is False and result["verdict"] == "short" and result["shortfall"] == "too_short"
    assert result["parts"]["curtainring"]["mass_g"] == 250
    assert abs(result["forces"][0]["newtons"] - result["total_mass_g"] * 9.80665e-3) < 0.05
    bad = client.post("/api/hacks/solves", json={"program": far, "load_g": -5})
    assert bad.status_code == 422 and "load_g" in str(bad.get_json()["errors"])
