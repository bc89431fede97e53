"""What the FabHacks page reads besides the engine's answers (issue 19): which primitive kinds connect, the
gallery, and one variant of a program family checked and solved with its bindings (a search result's preview)."""

from __future__ import annotations

from pathlib import Path

from ecofab.hacks.connectivity import CONNECTABLE, check_connection
from ecofab.hacks.primitives import make_primitive

FAMILY_DIR = Path(__file__).resolve().parents[2] / "examples" / "hacks" / "search"
FAMILY = (FAMILY_DIR / "clip_lights.fabhal").read_text()
KINDS = ["Rod", "Hook", "Ring", "Clip", "Tube", "Edge", "Surface", "Hemisphere"]


def test_the_connectivity_table_is_what_check_connection_accepts_by_kind(client):
    pairs = {tuple(p) for p in client.get("/api/hacks/connectivity").get_json()["pairs"]}
    assert pairs == set(CONNECTABLE)
    # independently: every pair outside the table is refused by kind, whatever the sizes
    shapes = {"Rod": {"length": 100, "radius": 1},
              "Hook": {"arc_radius": 50, "arc_angle": 180, "thickness": 1},
              "Ring": {"arc_radius": 50, "thickness": 1},
              "Clip": {"width": 5, "height": 10, "thickness": 1, "dist": 5, "open_gap": 100},
              "Tube": {"length": 10, "inner_radius": 2, "thickness": 1},
              "Edge": {"width": 10, "length": 100, "height": 1},
              "Surface": {"width": 10, "length": 10}, "Hemisphere": {"radius": 1}}
    for a in KINDS:
        for b in KINDS:
            key = tuple(sorted((a, b)))
            if key in pairs:
                continue
            verdict = check_connection(make_primitive(a, shapes[a]), make_primitive(b, shapes[b]))
            assert not verdict.ok and "do not connect" in verdict.reason, (a, b, verdict)


def test_a_family_variant_is_checked_and_solved_with_its_bindings(client, rt):
    unbound = client.post("/api/hacks/programs", json={"program": FAMILY})
    assert unbound.status_code == 422 and "'N' is not defined" in unbound.get_json()["detail"]
    family = client.post("/api/hacks/programs", json={"program": FAMILY, "bindings": {
        "N": 2, "EXT": 4.57, "RING": "RingL"}}).get_json()
    types = [p["type"] for p in family["parts"] if "type" in p]
    assert family["ok"] and types.count("RingL") == 2 and sum(t.startswith("ParamTurnbuckle") for t in types) == 2
    # a small family (the demo with its rod length and its hanger free) solved as one variant
    demo = (FAMILY_DIR.parent / "demo.fabhal").read_text()
    small = demo.replace('"length": 500', '"length": L').replace("Hanger()", "HANGER()")
    bindings = {"L": 620, "HANGER": "FabricHanger"}
    job = client.post("/api/hacks/solves", json={"program": small, "bindings": bindings, "starts": 2}).get_json()
    result = client.get(f"/api/jobs/{job['id']}/result").get_json()["result"]  # inline queue: already run
    assert result["parts"]["PART_hanger"]["designed_matrix"] and result["max_residual_mm"] < 1e-3
    check = client.post("/api/hacks/programs", json={"program": small, "bindings": bindings}).get_json()
    assert {"id": "rod", "primitive": "Rod", "shape": {"length": 620.0, "radius": 10.0}} in check["parts"]
    assert {"id": "PART_hanger", "type": "FabricHanger"} in check["parts"]
    glb = client.get(f"/api/hacks/solves/{job['id']}/scene.glb")
    assert glb.status_code == 200 and glb.data[:4] == b"glTF"


def test_bindings_are_names_to_numbers_or_part_names(client):
    for bad in ({"N": True}, {"1x": 2}, {"N": [1, 2]}):
        r = client.post("/api/hacks/programs", json={"program": FAMILY, "bindings": bad})
        assert r.status_code == 422, bad
