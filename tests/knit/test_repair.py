"""Messy meshes (issue 31): a scan is repaired into one clean surface and laid out, a garment keeps its openings,
what cannot be repaired is one clear line (core, CLI exit 2, HTTP 422), and clean meshes are left exactly alone.

Every check on a repaired mesh is made here, independently of the repair: edges counted from the triangles,
trimesh's watertightness, winding and pieces, χ = V − E + F."""

import gzip
import io
import json
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
import trimesh

from ecofab.knit.mesh import repair as repair_module
from ecofab.knit.mesh.cross_field import FieldError, trivial_connection_field
from ecofab.knit.mesh.fixtures import FIXTURES, fixture
from ecofab.knit.mesh.rules import Singularity
from ecofab.knit.mesh.surface import MeshError, _with_topology, load_surface, surface_from_arrays
from tests.knit.cli_run import knit_cli

MESHES = Path(__file__).resolve().parents[1] / "fixtures" / "meshes"


# --- independent checks ---------------------------------------------------------------------------------------

def faces_per_edge(F):
    e = np.sort(np.concatenate([F[:, [0, 1]], F[:, [1, 2]], F[:, [2, 0]]]), axis=1)
    return np.unique(e, axis=0, return_counts=True)


def euler(V, F):
    edges, _ = faces_per_edge(F)
    return len(V) - len(edges) + len(F)


def pieces(V, F):
    m = trimesh.Trimesh(V, F, process=False)
    return len(trimesh.graph.connected_components(m.face_adjacency, nodes=np.arange(len(F))))


def boundary_edge_count(F):
    _, counts = faces_per_edge(F)
    return int((counts == 1).sum())


def area(V, F):
    return float(trimesh.Trimesh(V, F, process=False).area)


# --- meshes built here ----------------------------------------------------------------------------------------

def sheet_with_touching_holes():
    """An 8 × 8 cm sheet with two 2 × 2 cm holes whose corners meet at the vertex (4, 4): two boundary loops
    through one vertex."""
    n = 8
    V = np.array([[x, y, 0.0] for y in range(n + 1) for x in range(n + 1)], dtype=float)
    F = []
    for y in range(n):
        for x in range(n):
            if (2 <= x <= 3 and 2 <= y <= 3) or (4 <= x <= 5 and 4 <= y <= 5):
                continue
            a = y * (n + 1) + x
            F += [(a, a + 1, a + n + 2), (a, a + n + 2, a + n + 1)]
    return V, np.array(F)


def hat_touching_a_ball():
    """The hat fixture with a ball of radius 3 cm resting on its crown: two sheets sharing one vertex, no edge
    (what crashed ``knit field`` with NaN)."""
    Vh, Fh, _ = fixture("hat")
    top = Vh[int(np.argmax(Vh[:, 2]))]
    ball = trimesh.creation.icosphere(subdivisions=2, radius=3.0)
    Vb = np.asarray(ball.vertices) + (top - np.asarray(ball.vertices)[int(np.argmin(ball.vertices[:, 2]))])
    return np.vstack([Vh, Vb]), np.vstack([Fh, np.asarray(ball.faces) + len(Vh)]), top


def obj_bytes(V, F):
    return trimesh.Trimesh(V, F, process=False).export(file_type="obj").encode()


def without_fan_of(V, F, v):
    """The mesh with the faces round vertex ``v`` removed: a small hole."""
    return F[~(F == v).any(axis=1)]


# --- the Stanford bunny -----------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def bunny_bytes():
    return gzip.decompress((MESHES / "bunny.ply.gz").read_bytes())


def test_the_bunny_is_refused_without_repair_and_repaired_into_one_closed_manifold(bunny_bytes):
    with pytest.raises(MeshError, match="non-manifold edges"):
        load_surface(bunny_bytes, "bunny.ply", scale=100.0, repair=False)
    raw = trimesh.load(io.BytesIO(bunny_bytes), file_type="ply", process=False)
    raw_V, raw_F = np.asarray(raw.vertices) * 100.0, np.asarray(raw.faces)
    assert pieces(raw_V, raw_F) > 1 and boundary_edge_count(raw_F) > 0  # the defects are in the file

    s = load_surface(bunny_bytes, "bunny.ply", scale=100.0)
    _, counts = faces_per_edge(s.F)
    assert (counts == 2).all()  # edge-manifold and closed
    m = trimesh.Trimesh(s.V, s.F, process=False)
    assert m.is_watertight and m.is_winding_consistent and m.volume > 0  # outward, as the scan was
    assert euler(s.V, s.F) == 2 and pieces(s.V, s.F) == 1
    assert (s.euler_characteristic, s.genus, len(s.boundary_loops)) == (2, 0, 0)
    # the same bunny: the box and the area of the scan's main piece (the specks lie outside it)
    merged = trimesh.Trimesh(raw_V, raw_F)
    body = max(merged.split(only_watertight=False), key=lambda p: len(p.faces))
    assert np.allclose(s.V.min(axis=0), body.vertices.min(axis=0), atol=0.5)
    assert np.allclose(s.V.max(axis=0), body.vertices.max(axis=0), atol=0.5)
    assert abs(m.area - body.area) < 0.05 * body.area
    said = " | ".join(s.summary()["notes"])
    for what in ("non-manifold edge", "small loose piece", "filled", "hole"):
        assert what in said, said
    # stored meshes are read back through the clean-up: the repaired one comes back as it is, nothing to repair
    again = surface_from_arrays(s.V.round(6), s.F, "bunny.ply", repair=False)
    assert len(again.F) == len(s.F) and again.notes == []


def test_the_repaired_bunny_is_laid_out_with_two_flat_patches(bunny_bytes):
    from ecofab.knit.services import build_field, build_grid_map

    s = load_surface(bunny_bytes, "bunny.ply", scale=100.0)
    # χ 2 needs contractions adding up to 2: a flat patch (C3) at the top of the ears and one under the bunny
    top, bottom = s.V[int(np.argmax(s.V[:, 1]))], s.V[int(np.argmin(s.V[:, 1]))]
    rules = {"rules": [{"rule": "C3", "at": p.round(3).tolist(), "spread_cm": 1.0} for p in (top, bottom)]}
    field = build_field(s, rules)
    assert field.exact and field.libigl_agrees  # exactly the 8 quarter singularities asked for, no others
    course = np.array(field.course)
    assert np.isfinite(course).all() and np.allclose(np.linalg.norm(course, axis=1), 1.0)
    grid = build_grid_map(s, rules, 3.0).to_dict()  # a coarse grid: a 15 cm bunny in about 5 stitches
    quads = grid["quad_mesh"]
    assert grid["euler_characteristic"] == 2 and len(quads["quads"]) > 0
    qv = np.array(quads["vertices"])
    assert np.isfinite(qv).all() and np.isfinite(np.array(grid["uv"])).all()
    assert (qv >= s.V.min(axis=0) - 0.5).all() and (qv <= s.V.max(axis=0) + 0.5).all()  # on the bunny
    # the ears are narrower than a stitch at this grid: where the map folds over, the layout says so
    assert not grid["flipped_triangles"] or any("folds over" in w for w in grid["warnings"])


# --- clean meshes are left exactly alone ---------------------------------------------------------------------------

def test_clean_meshes_are_exactly_what_they_were_and_never_reach_the_repair(monkeypatch):
    def no_repair(*args, **kwargs):
        raise AssertionError("a clean mesh went to the repair")

    monkeypatch.setattr(repair_module, "repair_mesh", no_repair)
    meshes = {name: fixture(name)[:2] for name in FIXTURES}
    spot = trimesh.load(io.BytesIO(gzip.decompress((MESHES / "spot.obj.gz").read_bytes())), file_type="obj",
                        process=False, force="mesh")
    meshes["spot"] = (np.asarray(spot.vertices), np.asarray(spot.faces))
    tube = trimesh.load(MESHES / "tube.obj", process=False, force="mesh")
    meshes["tube.obj"] = (np.asarray(tube.vertices), np.asarray(tube.faces))
    for name, (V, F) in meshes.items():
        a = surface_from_arrays(V, F, name)
        b = surface_from_arrays(V, F, name, repair=False)
        assert np.array_equal(a.V, b.V) and np.array_equal(a.F, b.F), name
        assert np.array_equal(a.edges, b.edges) and np.array_equal(a.edge_faces, b.edge_faces), name
        assert [x.tolist() for x in a.boundary_loops] == [x.tolist() for x in b.boundary_loops], name
        assert a.notes == b.notes and not any("repair" in n or "filled" in n for n in a.notes), name


# --- duplicate faces and holes ----------------------------------------------------------------------------------

def test_duplicate_faces_and_a_small_hole_in_a_closed_mesh_are_repaired_and_said():
    V, F, _ = fixture("capsule")
    side = int(np.argmin(np.linalg.norm(V - [3.5, 0.0, 8.5], axis=1)))  # on a cap, away from its pole
    assert 7 < V[side, 2] < 9.5
    holed = without_fan_of(V, F, side)
    assert boundary_edge_count(holed) > 0
    messy = np.vstack([holed, holed[:5], holed[5:8, ::-1]])  # five faces twice, three more twice the other way
    s = surface_from_arrays(V, messy, "capsule.obj")
    _, counts = faces_per_edge(s.F)
    assert (counts == 2).all() and euler(s.V, s.F) == 2 and pieces(s.V, s.F) == 1
    assert trimesh.Trimesh(s.V, s.F, process=False).is_watertight
    said = " | ".join(s.notes)
    assert "removed 8 degenerate or repeated faces" in said and "filled 1 hole" in said, said
    # without repair the duplicates still go (as they always did) but the hole stays
    kept = surface_from_arrays(V, messy, "capsule.obj", repair=False)
    assert len(kept.boundary_loops) == 1 and not any("filled" in n for n in kept.notes)


def test_an_open_garment_keeps_its_opening_and_only_its_small_hole_is_filled():
    V, F, _ = fixture("hat")
    side = int(np.argmin(np.abs(V[:, 2] - 5.0) + np.abs(V[:, 1])))  # half way up the side
    s = surface_from_arrays(V, without_fan_of(V, F, side), "hat.obj")
    assert len(s.boundary_loops) == 1 and euler(s.V, s.F) == 1
    brim = s.V[s.boundary_loops[0]]
    assert np.allclose(brim[:, 2], 0.0) and np.allclose(np.linalg.norm(brim[:, :2], axis=1), 10.0)
    said = " | ".join(s.notes)
    assert "filled 1 hole" in said and "kept 1 opening" in said, said
    # a hole as large as an opening is an opening: a tube with a third of its side cut away keeps it
    Vt, Ft, _ = fixture("tube")
    centres = Vt[Ft].mean(axis=1)
    cut = Ft[~((centres[:, 2] > 8) & (centres[:, 2] < 12) & (centres[:, 0] > 3))]
    t = surface_from_arrays(Vt, cut, "tube.obj")
    assert len(t.boundary_loops) == 3 and len(t.F) == len(cut)
    assert not any("filled" in n or "kept" in n for n in t.notes), t.notes


# --- touching boundaries ------------------------------------------------------------------------------------------

def test_two_openings_touching_at_a_vertex_are_split_apart_and_kept_open():
    V, F = sheet_with_touching_holes()
    with pytest.raises(MeshError, match="touch at a single point") as refused:
        surface_from_arrays(V, F, "sheet.obj", repair=False)
    assert refused.value.where == [[4.0, 4.0, 0.0]]
    s = surface_from_arrays(V, F, "sheet.obj")
    _, counts = faces_per_edge(s.F)
    assert counts.max() == 2 and pieces(s.V, s.F) == 1 and len(s.F) == len(F)
    # nothing removed, nothing filled (the two sides of the vertex are 10 µm apart now)
    assert abs(area(s.V, s.F) - area(V, F)) < 1e-4 * area(V, F)
    # every boundary vertex now has exactly two boundary edges: the rims are simple loops
    edges, counts = faces_per_edge(s.F)
    per_vertex = np.bincount(edges[counts == 1].ravel(), minlength=len(s.V))
    assert set(per_vertex[per_vertex > 0].tolist()) == {2}
    assert len(s.V) == len(np.unique(F)) + 1 and euler(s.V, s.F) == 0 and len(s.boundary_loops) == 2
    assert any("split 1 vertex" in n for n in s.notes), s.notes


def test_two_sheets_touching_at_a_point_are_one_clear_refusal_not_nan():
    V, F, top = hat_touching_a_ball()
    for repair in (False, True):
        with pytest.raises(MeshError, match="touch at a single point") as refused:
            surface_from_arrays(V, F, "hat.obj", repair=repair)
        assert np.allclose(refused.value.where[0], top) and "\n" not in str(refused.value)
    # the cross field itself never returns NaN: pieces that share no edge are refused there too
    Vc, Fc, _ = fixture("capsule")
    two = _with_topology(np.vstack([Vc, Vc + [30.0, 0, 0]]), np.vstack([Fc, Fc + len(Vc)]), "two", [])
    quarter = [Singularity(int(v), Fraction(1), 0) for v in (0, 1, len(Vc), len(Vc) + 1)]
    with pytest.raises(FieldError, match="share no edge"):
        trivial_connection_field(two, quarter)


def test_the_cli_refuses_touching_sheets_in_one_line_and_says_what_it_repaired(tmp_path):
    V, F, _ = hat_touching_a_ball()
    (tmp_path / "hat.obj").write_bytes(obj_bytes(V, F))
    rules = {"rules": [{"rule": "C3", "at": [0, 0, 8], "spread_cm": 2.0}, {"rule": "C3", "at": [0, 0, 15]}]}
    (tmp_path / "rules.json").write_text(json.dumps(rules))
    for extra in ([], ["--no-repair"]):
        out = knit_cli("field", str(tmp_path / "hat.obj"), "--rules", str(tmp_path / "rules.json"), *extra)
        assert out.returncode == 2, out.stderr
        lines = out.stderr.strip().splitlines()
        assert len(lines) == 1 and "touch at a single point" in lines[0] and "Traceback" not in out.stderr
    # a hat with a small hole and a repeated face: repaired, said, and its field built
    Vh, Fh, hat_rules = fixture("hat")
    holed = without_fan_of(Vh, Fh, int(np.argmin(np.abs(Vh[:, 2] - 5.0) + np.abs(Vh[:, 1]))))
    (tmp_path / "holed.obj").write_bytes(obj_bytes(Vh, np.vstack([holed, holed[:1]])))
    (tmp_path / "hat.rules.json").write_text(json.dumps(hat_rules))
    ok = knit_cli("field", str(tmp_path / "holed.obj"), "--rules", str(tmp_path / "hat.rules.json"), "--json")
    assert ok.returncode == 0, ok.stderr
    out = json.loads(ok.stdout)
    assert (out["euler_characteristic"], out["boundaries"]) == (1, 1) and out["exact"]
    for said in ("repeated faces", "filled 1 hole", "kept 1 opening"):
        assert said in ok.stderr, ok.stderr


def test_the_upload_refuses_touching_sheets_as_a_problem_and_accepts_a_repaired_one_with_notes(client):
    def upload(data, name):
        return client.post("/api/knit/meshes", data={"file": (io.BytesIO(data), name)},
                           content_type="multipart/form-data")

    V, F, top = hat_touching_a_ball()
    bad = upload(obj_bytes(V, F), "hat.obj")
    assert bad.status_code == 422 and bad.content_type.startswith("application/problem+json")
    body = bad.get_json()
    assert "touch at a single point" in body["detail"] and np.allclose(body["where_cm"][0], top)
    Vs, Fs = sheet_with_touching_holes()
    good = upload(obj_bytes(Vs, Fs), "sheet.obj")
    assert good.status_code == 201, good.get_json()
    mesh = good.get_json()
    assert mesh["boundaries"] == 2 and any("split 1 vertex" in n for n in mesh["notes"])
    # what was stored is the repaired surface: read back, it has the two separate rims
    again = client.get(f"/api/knit/meshes/{mesh['id']}").get_json()
    assert again["notes"] == mesh["notes"] and again["faces"] == len(Fs)
