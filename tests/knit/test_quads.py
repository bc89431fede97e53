"""Quad extraction from the integer-grid map: closed quad meshes with the surface's χ and exactly the prescribed
irregular vertices."""

import numpy as np
import pytest

from ecofab.knit.mesh.cross_field import trivial_connection_field
from ecofab.knit.mesh.fixtures import fixture
from ecofab.knit.mesh.grid_map import integer_grid_map
from ecofab.knit.mesh.quad_extraction import extract_quads
from ecofab.knit.mesh.rules import fine_fan_vertices, place_singularities
from ecofab.knit.mesh.seams import apply_seams
from ecofab.knit.mesh.surface import split_faces_around, surface_from_arrays
from ecofab.knit.pipeline import placements_of
from ecofab.knit.schemas import read_annotations


def quads(name):
    V, F, rules = fixture(name)
    surface = apply_seams(surface_from_arrays(V, F, name), read_annotations(rules))
    placements, g = placements_of(rules)
    singular = place_singularities(surface, placements)
    surface = split_faces_around(surface, fine_fan_vertices(singular))
    gm = integer_grid_map(surface, trivial_connection_field(surface, singular), singular, g)
    return surface, singular, extract_quads(surface, gm)


def test_the_tube_is_a_grid_of_16_stitches_by_10_rows():
    surface, _, qm = quads("tube")
    assert len(qm.quads) == 16 * 10 and qm.euler_characteristic == 0 and qm.irregular == []
    assert qm.boundary_vertices.sum() == 2 * 16  # two rims of 16 stitches
    # quads are about the grid size (2 cm) on a side
    sides = np.linalg.norm(qm.vertices[qm.quads] - qm.vertices[np.roll(qm.quads, -1, axis=1)], axis=2)
    assert 1.5 < np.median(sides) < 2.5


def test_the_hat_closes_with_the_four_corners_of_its_flat_patch():
    surface, singular, qm = quads("hat")
    assert qm.euler_characteristic == 1 and len(qm.irregular) == 4
    assert (qm.valence[qm.irregular] == 3).all()  # four +1/4: valence 3
    # and they sit where the rule put its singularities
    want = surface.V[[s.vertex for s in singular]]
    got = qm.vertices[qm.irregular]
    assert max(np.linalg.norm(want - g, axis=1).min() for g in got) < 2.0


def test_the_torus_with_its_seam_is_a_regular_helix_free_tube_of_quads():
    from ecofab.knit.mesh.strips import quad_helices

    _, _, qm = quads("torus")
    assert qm.euler_characteristic == 0 and qm.irregular == [] and len(qm.quads) == 28 * 12
    assert qm.boundary_vertices.sum() == 2 * 12  # the seam's two sides, 12 stitches round the tube each
    assert quad_helices(qm.vertices, qm.quads) == []


def test_rows_and_columns_are_traced_and_a_spiral_is_a_helix():
    from ecofab.knit.mesh.strips import quad_helices, strips

    _, _, tube = quads("tube")
    rows_cols, _ = strips(tube.vertices, tube.quads)
    # 10 closed rows of 16 stitches round the tube, 16 open columns of 10 along it, no helix
    assert sorted((len(s.quads), s.closed) for s in rows_cols) == [(10, False)] * 16 + [(16, True)] * 10
    assert quad_helices(tube.vertices, tube.quads) == []
    _, _, hat = quads("hat")
    assert quad_helices(hat.vertices, hat.quads) == []
    # the torus without its seam: the field follows the ring only to a few degrees, so one row winds round all
    # 12 rows — the helix the seam removes
    V, F, _ = fixture("torus")
    uncut = surface_from_arrays(V, F, "torus")
    gm = integer_grid_map(uncut, trivial_connection_field(uncut, []), [], 2.0)
    torus = extract_quads(uncut, gm)
    helices = quad_helices(torus.vertices, torus.quads)
    assert len(helices) == 1 and len(helices[0].quads) == 336 and len(helices[0].polyline_cm) == 336
    assert "add a seam" in helices[0].suggestion(2.0)


def test_the_capsule_closes_with_two_flat_patches():
    surface, singular, qm = quads("capsule")
    assert qm.euler_characteristic == 2 and qm.boundary_vertices.sum() == 0
    assert len(qm.irregular) == 8 and (qm.valence[qm.irregular] == 3).all()


def test_the_pants_split_is_one_valence_8_vertex_at_the_crotch():
    from ecofab.knit.mesh.strips import quad_helices

    surface, singular, qm = quads("pants")
    assert qm.euler_characteristic == -1
    assert len(qm.irregular) == 1 and qm.valence[qm.irregular[0]] == 8  # index −1: 4·(1 − (−1)) quads round it
    assert np.linalg.norm(qm.vertices[qm.irregular[0]] - surface.V[singular[0].vertex]) < 1e-6
    # three openings, each a closed loop of quad edges: the quad mesh has no holes of its own
    assert _boundary_loops(qm.quads) == 3
    assert quad_helices(qm.vertices, qm.quads) == []


def _spot():
    import gzip
    from pathlib import Path

    from ecofab.knit.mesh.surface import load_surface

    data = gzip.decompress((Path(__file__).parents[1] / "fixtures" / "meshes" / "spot.obj.gz").read_bytes())
    return load_surface(data, "spot.obj")


MUZZLE, RUMP = [0.0, -0.081, 1.049], [0.0, 0.301, -0.669]  # the extreme points along the cow's body axis


def test_spot_knit_as_a_tube_closed_by_line_seams_is_helix_free():
    # the body as a tube closed at the muzzle and the rump by a line seam each (C1, laid across): the real mesh
    # gives a closed quad mesh with exactly the four valence-2 seam ends, no fold-over, no spiral
    from ecofab.knit.services import build_grid_map

    rules = {"grid_cm": 0.05, "rules": [{"rule": "C1", "at": MUZZLE, "spread_cm": 0.1, "axis": [1, 0, 0]},
                                        {"rule": "C1", "at": RUMP, "spread_cm": 0.1, "axis": [1, 0, 0]}]}
    out = build_grid_map(_spot(), rules).to_dict()
    qm = out["quad_mesh"]
    assert out["flipped_triangles"] == 0 and out["helices"] == [] and out["warnings"] == []
    assert qm["euler_characteristic"] == 2 and qm["boundary_vertices"] == 0
    assert sorted(v["valence"] for v in qm["irregular"]) == [2, 2, 2, 2]
    Q = np.array(qm["quads"])  # every quad edge shared by exactly two quads: closed, no fold-over
    edges = np.sort(np.stack([Q, np.roll(Q, -1, axis=1)], axis=2).reshape(-1, 2), axis=1)
    assert set(np.unique(edges, axis=0, return_counts=True)[1]) == {2}


def test_spot_with_two_flat_patches_closes_and_reports_its_one_spiral():
    # two C3 flat patches at muzzle and rump: a closed quad mesh with exactly its eight corners; one belt over
    # the back drifts round the body, which the map cannot hold closed without folding — it is reported with its
    # polyline and what to change
    from ecofab.knit.services import build_grid_map

    rules = {"grid_cm": 0.05, "rules": [{"rule": "C3", "at": MUZZLE, "spread_cm": 0.1},
                                        {"rule": "C3", "at": RUMP, "spread_cm": 0.1}]}
    out = build_grid_map(_spot(), rules).to_dict()
    qm = out["quad_mesh"]
    assert out["flipped_triangles"] == 0 and qm["euler_characteristic"] == 2
    assert sorted(v["valence"] for v in qm["irregular"]) == [3] * 8
    assert len(out["helices"]) == 1
    helix = out["helices"][0]
    assert len(helix["polyline_cm"]) == helix["quads"] and "seam" in helix["suggestion"]


def _boundary_loops(Q):
    edges = np.sort(np.stack([Q, np.roll(Q, -1, axis=1)], axis=2).reshape(-1, 2), axis=1)
    uniq, counts = np.unique(edges, axis=0, return_counts=True)
    boundary = uniq[counts == 1]
    parent = {int(v): int(v) for v in boundary.ravel()}

    def find(v):
        while parent[v] != v:
            v = parent[v]
        return v

    for a, b in boundary:
        parent[find(int(a))] = find(int(b))
    return len({find(v) for v in parent})


def test_rows_round_each_rule_are_held_closed():
    # a finer capsule at 1.5 cm stitches: left to rounding, the rows round the body come back one row up (a
    # helix); with each rule's loop period held across the rows at 0 they close
    import trimesh

    from ecofab.knit.mesh.strips import quad_helices

    m = trimesh.creation.capsule(height=10.0, radius=5.0, count=[48, 48])
    m.merge_vertices()
    surface = surface_from_arrays(np.asarray(m.vertices), np.asarray(m.faces), "capsule")
    placements, _ = placements_of({"rules": [{"rule": "C3", "at": [0, 0, 10], "spread_cm": 2.5},
                                           {"rule": "C3", "at": [0, 0, -10], "spread_cm": 2.5}]})
    singular = place_singularities(surface, placements)
    field = trivial_connection_field(surface, singular)
    loose = extract_quads(surface, integer_grid_map(surface, field, singular, 1.5, close_rows=False))
    assert len(quad_helices(loose.vertices, loose.quads)) == 1
    gm = integer_grid_map(surface, field, singular, 1.5)
    held = extract_quads(surface, gm)
    assert quad_helices(held.vertices, held.quads) == [] and held.euler_characteristic == 2
    assert any("held closed round 2" in n for n in gm.notes)


@pytest.mark.parametrize(("name", "rule"), [
    ("hat", {"rule": "C1", "at": [0, 0, 10], "spread_cm": 3}),
    ("hat", {"rule": "C2", "at": [0, 0, 10], "spread_cm": 3}),
    ("pants", {"rule": "E1", "at": [0, 0, -10]}),
    ("pants", {"rule": "E2", "at": [0, 0, -10], "spread_cm": 2, "axis": [0, 1, 0]}),
    ("pants", {"rule": "E3", "at": [0, 0, -10], "spread_cm": 2, "axis": [0, 1, 0]}),
    ("pants", {"rule": "E4", "at": [0, 0, -10], "spread_cm": 2}),
    ("pants", {"rule": "E5", "at": [0, 0, -10], "spread_cm": 2, "axis": [0, 1, 0]}),
    ("pants", {"rule": "E6", "at": [0, 0, -10], "spread_cm": 2}),
])
def test_every_rule_of_the_vocabulary_lays_out_cleanly(name, rule):
    # each composition rule alone closes its fixture (C on the hat's crown, E at the pants' crotch, pairs laid
    # front to back along the crotch): a closed quad mesh with the surface's χ, one irregular vertex per
    # singularity with valence 4·(1 − index), no fold-over, no helix
    from ecofab.knit.mesh.rules import RULES
    from ecofab.knit.services import build_grid_map

    V, F, _ = fixture(name)
    out = build_grid_map(surface_from_arrays(V, F, name), {"grid_cm": 2.0, "rules": [rule]}).to_dict()
    qm = out["quad_mesh"]
    assert out["flipped_triangles"] == 0 and out["helices"] == [] and out["warnings"] == []
    assert qm["euler_characteristic"] == out["euler_characteristic"]
    wanted = sorted(int(4 * (1 - index)) for index in RULES[rule["rule"]][0])
    assert sorted(v["valence"] for v in qm["irregular"]) == wanted


def test_a_spiral_of_a_first_layout_is_traced_back_and_held_closed():
    # the torus without its seam: one row winds through all 336 quads (see above); traced back onto the
    # triangles, the loop it makes in one passage gets its period held across the rows at 0, and the rows close
    from ecofab.knit.services import build_grid_map

    V, F, _ = fixture("torus")
    out = build_grid_map(surface_from_arrays(V, F, "torus"), {"grid_cm": 2.0, "rules": []}).to_dict()
    assert out["helices"] == [] and out["quad_mesh"]["euler_characteristic"] == 0
    assert out["quad_mesh"]["irregular"] == [] and out["flipped_triangles"] == 0
    assert any("spiral" in n and "held closed" in n for n in out["map_notes"])


def test_a_belt_that_drifts_round_the_capsule_is_mended():
    # at 2.5 cm the capsule's columns over both poles drift a column per passage (one strip through 104 quads);
    # the repair holds the period of one passage across the strip at 0 and they close
    from ecofab.knit.mesh.helix_repair import helix_free_layout

    V, F, rules = fixture("capsule")
    surface = surface_from_arrays(V, F, "capsule")
    singular = place_singularities(surface, placements_of(rules)[0])
    field = trivial_connection_field(surface, singular)
    _, _, spiral = helix_free_layout(surface, field, singular, 2.5, repair=False)
    assert len(spiral) == 1
    gm, qm, helices = helix_free_layout(surface, field, singular, 2.5)
    assert helices == [] and qm.euler_characteristic == 2 and len(qm.irregular) == 8 and gm.flipped == 0
    assert any("spiral" in n for n in gm.notes)


def test_the_thick_walled_tube_mesh_lays_out_as_a_regular_torus_of_quads():
    # the team's tube.obj: a 118 cm tube with 8.3 / 6.8 cm walls in 120 full-length slivers, a torus (genus 1).
    # Refined to 4 cm edges, its field's handle loops rounded from the smoothest field (the loops the tree–cotree
    # step picks cross the rims' ±24° corners), it maps to 60 stitches round its length loop and 12 round it
    from pathlib import Path

    from ecofab.knit.mesh.surface import load_surface
    from ecofab.knit.services import build_grid_map

    data = (Path(__file__).parents[1] / "fixtures" / "meshes" / "tube.obj").read_bytes()
    out = build_grid_map(load_surface(data, "tube.obj", 10.0), {"grid_cm": 4.0, "rules": []}).to_dict()
    qm = out["quad_mesh"]
    assert out["flipped_triangles"] == 0 and out["helices"] == [] and out["warnings"] == []
    assert qm["euler_characteristic"] == 0 and qm["irregular"] == [] and qm["boundary_vertices"] == 0
    assert len(qm["quads"]) == 60 * 12
    assert {abs(v) for t in out["seam_transitions"] for v in t["translation"] if v} == {12, 60}
