"""The real objects ship with the package (issue 19): each library part's own mesh, decimated for the browser,
in the part frame and at the size the library records — so what the scene shows is where the primitives are."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from ecofab.hacks.display_mesh import SHIPPED_MESHES, display_mesh, shipped_mesh
from ecofab.hacks.library import load_library

LIBRARY = load_library()
RECORDED = {d["name"]: d for d in json.loads((Path(SHIPPED_MESHES).with_name("parts.json")).read_text())}
WITH_MESH = [name for name in LIBRARY if shipped_mesh(name) is not None]


def test_every_part_of_the_published_library_has_its_mesh_and_the_file_stays_small():
    # the published library has a mesh for every class except the connector and the parametric turnbuckles
    assert len(WITH_MESH) >= 53
    assert SHIPPED_MESHES.stat().st_size < 3_000_000


@pytest.mark.parametrize("name", WITH_MESH)
def test_the_mesh_is_in_the_part_frame_at_the_recorded_size(name):
    mesh = shipped_mesh(name)
    lo, hi = mesh.bounds
    # every connecting primitive sits on the object: inside its bounding box (2 mm of slack for decimation)
    for prim_name, prim in LIBRARY[name].primitives.items():
        pos = prim.base[:3, 3]
        assert np.all(pos >= lo - 2) and np.all(pos <= hi + 2), f"{name}.{prim_name} at {pos} is off the mesh"
    recorded = RECORDED.get(name, {}).get("bbox_extent")
    if recorded:  # the original code's bounding box of the full-resolution mesh
        assert np.allclose(np.sort(hi - lo), np.sort(recorded), rtol=0.03, atol=1.0), (hi - lo, recorded)
    assert len(mesh.faces) <= 12_000


def test_a_part_without_a_mesh_is_drawn_from_its_primitives():
    name = next(n for n in LIBRARY if shipped_mesh(n) is None)
    proxy = display_mesh(name, LIBRARY[name].primitives)
    assert len(proxy.faces) > 0 and proxy.is_watertight


def test_every_shipped_part_is_in_exactly_one_library_group():
    from ecofab.hacks.library import PART_GROUPS

    listed = [n for names in PART_GROUPS.values() for n in names]
    assert len(listed) == len(set(listed)), "a part is in two groups"
    shipped = {n for n in LIBRARY if not n.startswith("ParamTurnbuckle")}
    assert set(listed) == shipped


def test_the_gallery_lists_the_fourteen_programs_demo_first_and_the_search_family(client):
    entries = client.get("/api/hacks/gallery").get_json()
    plain = [e for e in entries if not e["parameters"]]
    assert len(plain) == 14 and plain[0]["name"] == "demo"
    assert {"charger_holder", "reading_nook"} <= {e["name"] for e in plain}
    family = [e for e in entries if e["parameters"]]
    assert family and set(family[0]["parameters"]) == {"N", "EXT", "RING"}
    for e in plain:  # each is a program the pre-check accepts as it is
        check = client.post("/api/hacks/programs", json={"program": e["program"]}).get_json()
        assert check["ok"], (e["name"], check["diagnostics"])


def test_a_part_mesh_is_the_real_object(client):
    import io

    import trimesh

    glb = client.get("/api/hacks/parts/DoubleHook/mesh.glb")
    assert glb.status_code == 200
    scene = trimesh.load(io.BytesIO(glb.data), file_type="glb")
    faces = sum(len(g.faces) for g in scene.geometry.values())
    assert faces == len(shipped_mesh("DoubleHook").faces)  # the decimated scan, not the primitives' proxy
