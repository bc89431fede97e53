"""The seamless integer-grid map (MIQ-style) and the helix check on the fixtures."""

import numpy as np
import pytest

from ecofab.knit.mesh.cross_field import trivial_connection_field
from ecofab.knit.mesh.fixtures import _cut_sphere, fixture
from ecofab.knit.mesh.grid_map import _ROT, integer_grid_map
from ecofab.knit.mesh.rules import fine_fan_vertices, place_singularities
from ecofab.knit.mesh.seams import apply_seams
from ecofab.knit.mesh.surface import split_faces_around, surface_from_arrays
from ecofab.knit.pipeline import placements_of
from ecofab.knit.schemas import read_annotations


def grid(name, grid_cm=None):
    V, F, rules = fixture(name)
    surface = apply_seams(surface_from_arrays(V, F, name), read_annotations(rules))
    placements, g = placements_of(rules)
    singular = place_singularities(surface, placements)
    surface = split_faces_around(surface, fine_fan_vertices(singular))
    field = trivial_connection_field(surface, singular)
    return surface, singular, integer_grid_map(surface, field, singular, grid_cm or g)


@pytest.mark.parametrize("name", ["tube", "hat", "capsule", "pants", "torus"])
def test_the_map_is_seamless_with_integer_seams_and_singularities(name):
    surface, singular, gm = grid(name)
    assert gm.residual < 1e-6 and gm.integer_error < 1e-6
    # across every seam the two sides' coordinates agree up to the quarter turn and the (integer) translation
    corner = {(f, int(surface.F[f, i])): int(gm.cut_faces[f, i]) for f in range(len(surface.F)) for i in range(3)}
    for s in gm.seams:
        f, g = surface.edge_faces[s.edge]
        R = np.linalg.matrix_power(_ROT, s.rotation % 4)
        assert np.allclose(s.translation, np.round(s.translation), atol=1e-6)
        for v in surface.edges[s.edge]:
            assert np.allclose(gm.uv[corner[(g, int(v))]], R @ gm.uv[corner[(f, int(v))]] + s.translation, atol=1e-6)
    singular_uv = gm.uv[np.isin(gm.to_original, [s.vertex for s in singular])]
    assert np.allclose(singular_uv, np.round(singular_uv), atol=1e-6)


def test_the_tube_gets_its_stitch_count_and_no_helix():
    surface, _, gm = grid("tube")  # 10 cm across, 2 cm stitches: 2π·5/2 ≈ 15.7 → 16 round
    assert gm.flipped == 0
    assert {(abs(round(s.translation[0])), abs(round(s.translation[1]))) for s in gm.seams} == {(16, 0)}
    _, _, finer = grid("tube", 1.0)
    assert {(abs(round(s.translation[0])), abs(round(s.translation[1]))) for s in finer.seams} == {(31, 0)}


def test_fold_overs_are_located_for_the_user():
    # legs 37° off the axis: the leg openings come within 0.9 cm of the E1 between them, too tight for 2 cm
    # stitches; the map folds there and says where
    V, F = _cut_sphere(10.0, 4, np.array([[0, 0, 1.0], [0.6, 0, -0.8], [-0.6, 0, -0.8]]), 0.85)
    surface = surface_from_arrays(V, F, "narrow pants")
    placements, _ = placements_of({"rules": [{"rule": "E1", "at": [0, 0, -10]}]})
    singular = place_singularities(surface, placements)
    surface = split_faces_around(surface, [s.vertex for s in singular])
    gm = integer_grid_map(surface, trivial_connection_field(surface, singular), singular, 2.0)
    assert gm.flipped == len(gm.flipped_faces) > 0
    centres = surface.V[surface.F[gm.flipped_faces]].mean(axis=1)
    assert np.linalg.norm(centres - surface.V[singular[0].vertex], axis=1).min() < 2.0


@pytest.mark.parametrize("name", ["tube", "hat", "capsule", "pants", "torus"])
def test_fixture_maps_do_not_fold(name):
    _, _, gm = grid(name)
    assert gm.flipped == 0


def test_the_pants_field_keeps_one_angle_to_every_opening():
    # without the loop-to-loop paths the legs' rows ran 45° off their openings (and the map folded 30 times)
    from ecofab.knit.mesh.cross_field import _loop_offsets

    V, F, rules = fixture("pants")
    surface = surface_from_arrays(V, F, "pants")
    singular = place_singularities(surface, placements_of(rules)[0])
    surface = split_faces_around(surface, [s.vertex for s in singular])
    field = trivial_connection_field(surface, singular)
    assert np.abs(np.degrees(_loop_offsets(surface, field.theta, field.e1, field.e2))).max() < 1.0


def test_a_mesh_with_edges_far_longer_than_a_stitch_is_refined_first():
    from ecofab.knit.mesh.surface import refine_long_edges, refined_for_grid

    V, F, _ = fixture("capsule")  # its cylinder is one band of 10 cm triangles
    surface = surface_from_arrays(V, F, "capsule")
    (fine,) = refined_for_grid([surface], 2.0)
    E = fine.edges
    assert np.linalg.norm(fine.V[E[:, 1]] - fine.V[E[:, 0]], axis=1).max() <= 2.0 + 1e-9
    assert fine.euler_characteristic == 2 and len(fine.boundary_loops) == 0 and "faces added" in fine.notes[-1]
    assert refined_for_grid([surface], 5.0)[0] is surface  # no edge over 3 stitches: left alone
    # variations of a template are split alike, so they keep the same triangles
    shapes, F2 = refine_long_edges([V, V * [1.0, 1.0, 1.5]], F, 2.0)
    assert len(shapes) == 2 and len(shapes[0]) == len(shapes[1])
    assert np.linalg.norm(shapes[1][F2[:, 0]] - shapes[1][F2[:, 1]], axis=1).max() <= 2.0 + 1e-9
