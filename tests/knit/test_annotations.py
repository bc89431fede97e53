"""Annotations beyond the rules: soft and hard direction strokes that bend the field where they are drawn,
feature lines the rows follow (or cut along), and a symmetry plane that mirrors everything."""

import io

import numpy as np
import trimesh

from ecofab.knit.mesh.cross_field import field_index, trivial_connection_field
from ecofab.knit.mesh.fixtures import fixture
from ecofab.knit.mesh.seams import parse_strokes
from ecofab.knit.mesh.surface import surface_from_arrays
from ecofab.knit.schemas import read_annotations
from ecofab.knit.services import build_grid_map


def _tube():
    V, F, _ = fixture("tube")  # radius 5 cm, z from 0 to 20 cm, open at both ends
    return surface_from_arrays(V, F, "tube")


def _slant(degrees=30.0):
    t = np.linspace(0, 1.2, 12)  # a stroke a sixth of the way round, rising at 30°, half way up
    return np.stack([5 * np.cos(t), 5 * np.sin(t), 10 + 5 * t * np.tan(np.radians(degrees))], axis=1).tolist()


def _off(field, faces, wanted):
    """Degrees between the field and the wanted directions on ``faces`` (up to the cross's quarter turns)."""
    course, _ = field.field_vectors()
    c = np.abs((course[faces] * wanted).sum(1))
    return np.degrees(np.arccos(np.clip(np.maximum(c, np.sqrt(1 - c**2)), -1, 1)))


def _off_rows(surface, field, below_cm=2.0):
    """Degrees between the courses and the circles round the tube, near its bottom rim."""
    centres = surface.V[surface.F].mean(axis=1)
    far = np.flatnonzero(centres[:, 2] < below_cm)
    round_ = np.stack([-centres[far, 1], centres[far, 0], np.zeros(len(far))], axis=1)
    return _off(field, far, round_ / np.linalg.norm(round_, axis=1, keepdims=True))


def test_a_soft_stroke_bends_the_field_where_it_is_drawn_and_nowhere_else():
    surface = _tube()
    soft, hard = parse_strokes(surface, read_annotations({"strokes": [{"points": _slant()}]}))
    assert len(soft) == 1 and hard == []
    faces, wanted = soft[0]
    plain = trivial_connection_field(surface, [])
    bent = trivial_connection_field(surface, [], strokes=soft)
    assert _off(plain, faces, wanted).mean() > 25  # the boundary-aligned field runs round the tube
    assert _off(bent, faces, wanted).mean() < 3
    assert _off_rows(surface, bent).mean() < 4  # 10 cm away the rows still follow the rim
    assert field_index(surface, bent) == {}  # and no singularity was added


def test_a_hard_stroke_is_followed_exactly_and_warns_about_spirals():
    surface = _tube()
    _, hard = parse_strokes(surface, read_annotations({"strokes": [{"points": _slant(), "hard": True}]}))
    faces, wanted = hard[0]
    field = trivial_connection_field(surface, [], hard_strokes=hard)
    assert np.median(_off(field, faces, wanted)) < 1.0 and field_index(surface, field) == {}
    out = build_grid_map(surface, {"grid_cm": 2.0, "strokes": [{"points": _slant(), "hard": True}]}).to_dict()
    assert any("hard strokes" in w and "spiral" in w for w in out["warnings"])


def test_a_feature_line_becomes_a_row_boundary():
    surface = _tube()
    a = np.linspace(0, 2 * np.pi, 33)
    ring = np.stack([5 * np.cos(a), 5 * np.sin(a), np.full_like(a, 7.0)], axis=1).tolist()
    plain = build_grid_map(surface, {"grid_cm": 2.0}).to_dict()
    lined = build_grid_map(surface, {"grid_cm": 2.0, "features": [{"points": ring, "closed": True}]}).to_dict()

    def row_heights(out):
        return np.unique(np.array(out["quad_mesh"]["vertices"])[:, 2].round(2))

    line_z = 6.875  # the mesh ring nearest to z = 7 (33 rings over 20 cm)
    assert np.abs(row_heights(plain) - line_z).min() > 0.5  # 2 cm rows from the rim miss it
    assert np.abs(row_heights(lined) - line_z).min() < 0.01  # with the feature a row runs along it
    assert len(lined["quad_mesh"]["quads"]) == len(plain["quad_mesh"]["quads"])
    assert lined["quad_mesh"]["euler_characteristic"] == 0 and lined["helices"] == []


def test_a_seam_that_cuts_the_piece_in_two_is_refused(client):
    V, F, _ = fixture("tube")
    data = trimesh.Trimesh(V, F, process=False).export(file_type="obj").encode()
    mesh = client.post("/api/knit/meshes", data={"file": (io.BytesIO(data), "tube.obj")},
                       content_type="multipart/form-data").get_json()
    a = np.linspace(0, 2 * np.pi, 33)
    ring = np.stack([5 * np.cos(a), 5 * np.sin(a), np.full_like(a, 7.0)], axis=1).tolist()
    r = client.post(f"/api/knit/meshes/{mesh['id']}/grid",
                    json={"grid_cm": 2.0, "features": [{"points": ring, "closed": True, "seam": True}]})
    assert r.status_code == 422 and r.mimetype == "application/problem+json"
    assert "2 separate pieces" in r.get_json()["detail"]


def test_a_symmetry_plane_mirrors_the_rules(client):
    V, F, rules = fixture("capsule")
    surface = surface_from_arrays(V, F, "capsule")
    top_only = {"grid_cm": 2.0, "rules": rules["rules"][:1], "symmetry": {"point": [0, 0, 0], "normal": [0, 0, 1]}}
    out = build_grid_map(surface, top_only).to_dict()
    corners = np.array([x["position_cm"] for x in out["quad_mesh"]["irregular"]])
    assert len(corners) == 8 and out["quad_mesh"]["euler_characteristic"] == 2
    mirrored = corners * [1, 1, -1]
    assert max(np.linalg.norm(corners - p, axis=1).min() for p in mirrored) < 0.05
    # a plane the mesh does not have is refused, naming a point without a mirror image
    data = trimesh.Trimesh(V, F, process=False).export(file_type="obj").encode()
    mesh = client.post("/api/knit/meshes", data={"file": (io.BytesIO(data), "capsule.obj")},
                       content_type="multipart/form-data").get_json()
    slanted = {**top_only, "symmetry": {"point": [0, 0, 3], "normal": [0, 0, 1]}}
    r = client.post(f"/api/knit/meshes/{mesh['id']}/rules/check", json=slanted)
    assert r.status_code == 422 and "not symmetric" in r.get_json()["detail"]
    # a plane of the wrong shape is refused by the schema, field by field (the normal missing, the point short)
    bad = client.post(f"/api/knit/meshes/{mesh['id']}/rules/check", json={**top_only, "symmetry": {"point": [0]}})
    errors = bad.get_json()["errors"]["symmetry"]
    assert bad.status_code == 422
    assert "non-zero normal" in errors["normal"][0] and "non-zero normal" in errors["point"][0]
    # and a zero normal by the core, in the detail
    flat = client.post(f"/api/knit/meshes/{mesh['id']}/rules/check",
                       json={**top_only, "symmetry": {"point": [0, 0, 0], "normal": [0, 0, 0]}})
    assert flat.status_code == 422 and "non-zero normal" in flat.get_json()["detail"]


def test_a_rule_can_be_laid_along_an_axis():
    import pytest

    from ecofab.knit.mesh.rules import RuleError, place_singularities
    from ecofab.knit.pipeline import placements_of

    V, F, _ = fixture("pants")
    surface = surface_from_arrays(V, F, "pants")
    for axis, along in (([0, 1, 0], 1), ([1, 0, 0], 0)):
        placements, _ = placements_of({"rules": [{"rule": "E2", "at": [0, 0, -10], "spread_cm": 2, "axis": axis}]})
        a, b = (surface.V[s.vertex] for s in place_singularities(surface, placements))
        assert abs(a[along] - b[along]) > 3 and abs(a[1 - along] - b[1 - along]) < 1  # the pair lies along it
    with pytest.raises(RuleError, match=r"rules\[0\]\.axis"):
        placements_of({"rules": [{"rule": "E2", "at": [0, 0, -10], "axis": [0, 0]}]})
    placements, _ = placements_of({"rules": [{"rule": "E2", "at": [0, 0, -10], "axis": [0, 0, 1]}]})
    with pytest.raises(RuleError, match="perpendicular to the surface"):
        place_singularities(surface, placements)
