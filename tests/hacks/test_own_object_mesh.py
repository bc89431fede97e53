"""A user's own object keeps its own mesh (issue 19, "my own objects"): the uploaded file is simplified to a display
mesh the part description carries, and the solved scene draws that mesh, not primitive proxies."""

from __future__ import annotations

import io
import json
import math

import numpy as np
import pytest
import trimesh

from ecofab.hacks.library import LibraryError, part_from_dict
from ecofab.hacks.limits import MAX_OWN_MESH_FACES

# a mug-handle-like hook on a cylinder: what a person might scan (the tags below are in the file's own axes)
HOOK = {"var": "hook", "type": "Hook", "params": {"arc_radius": 15, "arc_angle": 200, "thickness": 2},
        "pos": [0, 0, 0], "rot": [0, 0, 0], "is_open": True, "is_open_for_connect": True}


def _obj_text(radius_cm: float, height_cm: float, around: int, along: int) -> str:
    """A closed cylinder as OBJ text in centimetres with 2·around·along side triangles (built here, independently of
    the code under test)."""
    lines = []
    for j in range(along + 1):
        z = height_cm * j / along
        for i in range(around):
            a = 2 * math.pi * i / around
            lines.append(f"v {radius_cm * math.cos(a):.6f} {radius_cm * math.sin(a):.6f} {z:.6f}")
    lines += ["v 0 0 0", f"v 0 0 {height_cm}"]
    bottom, top = (along + 1) * around + 1, (along + 1) * around + 2
    for j in range(along):
        for i in range(around):
            a, b = j * around + i + 1, j * around + (i + 1) % around + 1
            c, d = a + around, b + around
            lines += [f"f {a} {b} {d}", f"f {a} {d} {c}"]
    for i in range(around):
        a, b = i + 1, (i + 1) % around + 1
        lines.append(f"f {bottom} {b} {a}")
        lines.append(f"f {top} {along * around + a} {along * around + b}")
    return "\n".join(lines) + "\n"


def _upload(client, text: str, name: str = "mug.obj", unit: str | None = "cm"):
    data = {"file": (io.BytesIO(text.encode()), name)}
    if unit is not None:
        data["unit"] = unit
    return client.post("/api/hacks/object-meshes", data=data, content_type="multipart/form-data")


def test_a_large_mesh_file_is_simplified_to_a_display_mesh_in_millimetres(client):
    # 2·96·40 + 2·96 = 7872 triangles, a 4 cm radius, 10 cm tall cylinder
    r = _upload(client, _obj_text(4.0, 10.0, 96, 40))
    assert r.status_code == 200, r.get_json()
    mesh = r.get_json()
    v, f = np.array(mesh["vertices"]), np.array(mesh["faces"])
    assert mesh["faces_read"] == 2 * 96 * 40 + 2 * 96
    assert 0 < len(f) <= MAX_OWN_MESH_FACES
    assert f.min() >= 0 and f.max() == len(v) - 1  # every vertex is used, every index is one
    # centimetres became millimetres: 80 × 80 × 100 mm (simplification keeps the outline within a millimetre)
    assert mesh["size_mm"] == pytest.approx([80, 80, 100], abs=1.0)
    assert np.ptp(v, axis=0) == pytest.approx([80, 80, 100], abs=1.0)
    # still a cylinder: its vertices stay on the side or the caps
    radial = np.hypot(v[:, 0], v[:, 1])
    on_side = np.abs(radial - 40) < 1.0
    on_cap = (np.abs(v[:, 2]) < 1e-6) | (np.abs(v[:, 2] - 100) < 1e-6)
    assert (on_side | on_cap).all()


def test_a_small_mesh_is_kept_as_it_is(client):
    text = _obj_text(1.0, 2.0, 12, 2)  # 2·12·2 + 24 = 72 triangles
    mesh = _upload(client, text, unit="mm").get_json()
    assert len(mesh["faces"]) == 72 == mesh["faces_read"]
    assert mesh["size_mm"] == pytest.approx([2, 2, 2], abs=0.05)  # 12 around: the 0°, 90°, 180°, 270° points lie on it


def test_bad_mesh_files_and_units_are_refused_with_the_reason(client):
    r = _upload(client, "this is not a mesh\n", name="notes.obj")
    assert r.status_code == 422
    assert r.headers["Content-Type"].startswith("application/problem+json")
    assert "notes.obj" in r.get_json()["detail"]
    r = _upload(client, "v 0 0 0\n", name="sketch.txt")
    assert r.status_code == 415 and "sketch.txt" in r.get_json()["detail"]
    r = _upload(client, _obj_text(1, 1, 8, 1), unit="furlong")
    assert r.status_code == 422 and "mm" in r.get_json()["detail"]
    r = _upload(client, "v 1e300 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\n", name="huge.obj", unit="m")
    assert r.status_code == 422 and "unit" in r.get_json()["detail"]


def test_a_part_with_its_own_mesh_solves_and_its_scene_draws_that_mesh(client):
    mesh = _upload(client, _obj_text(1.5, 4.0, 24, 4)).get_json()
    part = {"name": "MugHook", "mass_g": 80, "attach_length": 20, "prims": [HOOK],
            "mesh": {"vertices": mesh["vertices"], "faces": mesh["faces"]}}
    view = client.post("/api/hacks/user-parts", json={"parts": [part]}).get_json()[0]
    assert view["has_mesh"] and view["group"] == "my objects"
    program = ('ASSEMBLY = Assembly()\nrod = Rod({"length": 500, "radius": 5})\nENV_start = Environment({"rod": rod})\n'
               'ASSEMBLY.start_with(ENV_start.rod, Frame([0, 0, 400], [90, 0, 90]))\n'
               'PART_mug = MugHook()\nASSEMBLY.connect(PART_mug.hook, ENV_start.rod)\n')
    job = client.post("/api/hacks/solves", json={"program": program, "parts": [part], "starts": 2}).get_json()
    assert client.get(f"/api/jobs/{job['id']}").get_json()["status"] == "succeeded"
    glb = client.get(f"/api/hacks/solves/{job['id']}/scene.glb")
    scene = trimesh.load(io.BytesIO(glb.data), file_type="glb")
    drawn = [g for name, g in scene.geometry.items() if "PART_mug" in name]
    assert len(drawn) == 1 and len(drawn[0].faces) == len(mesh["faces"])  # the object's mesh, not a swept arc


@pytest.mark.parametrize("mesh, says", [
    ({"vertices": [[0, 0, 0]] * 3, "faces": [[0, 1, 3]]}, "vertices are numbered 0–2"),
    ({"vertices": [[0, 0, "x"]] * 3, "faces": [[0, 1, 2]]}, "numbers"),
    ({"vertices": [[0, 0, float("inf")]] * 3, "faces": [[0, 1, 2]]}, "finite"),
    ({"vertices": [[0, 0, 0]] * 3, "faces": [[0, 1, 2]] * (MAX_OWN_MESH_FACES + 1)}, "at most"),
    ({"faces": [[0, 1, 2]]}, "vertices"),
])
def test_a_part_s_mesh_is_checked_before_it_is_used(mesh, says):
    with pytest.raises(LibraryError, match=says):
        part_from_dict({"name": "Bad", "mass_g": 1, "prims": [HOOK], "mesh": json.loads(json.dumps(mesh))})
