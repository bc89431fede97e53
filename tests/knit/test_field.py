"""Meshes, composition rules and the singularity-driven cross field on the generated fixtures (seed 4.1.5)."""

from fractions import Fraction

import numpy as np
import pytest

from ecofab.knit.mesh.cross_field import FieldError, field_index, field_singularities, trivial_connection_field
from ecofab.knit.mesh.fixtures import FIXTURES, fixture
from ecofab.knit.mesh.rules import (
    RuleError,
    Singularity,
    check_composition,
    fine_fan_vertices,
    place_singularities,
)
from ecofab.knit.mesh.seams import apply_seams
from ecofab.knit.mesh.surface import MeshError, load_surface, split_faces_around, surface_from_arrays
from ecofab.knit.pipeline import placements_of
from ecofab.knit.schemas import read_annotations

# χ, genus, boundaries once the fixture's seams are cut (the torus's seam round its tube makes it a tube)
TOPOLOGY = {"tube": (0, 0, 2), "hat": (1, 0, 1), "capsule": (2, 0, 0), "pants": (-1, 0, 3), "torus": (0, 0, 2),
            "elbow": (0, 0, 2)}  # a bent open tube: an annulus


def build(name):
    V, F, rules = fixture(name)
    surface = apply_seams(surface_from_arrays(V, F, name), read_annotations(rules))
    placements, _ = placements_of(rules)
    return surface, placements


@pytest.mark.parametrize("name", sorted(FIXTURES))
def test_fixtures_have_their_topology_and_a_valid_composition(name):
    surface, placements = build(name)
    assert (surface.euler_characteristic, surface.genus, len(surface.boundary_loops)) == TOPOLOGY[name]
    assert check_composition(surface, placements) == []


@pytest.mark.parametrize("name", sorted(FIXTURES))
def test_the_field_has_exactly_the_prescribed_singularities(name):
    surface, placements = build(name)
    singular = place_singularities(surface, placements)
    surface = split_faces_around(surface, fine_fan_vertices(singular))
    field = trivial_connection_field(surface, singular)
    assert field.residual < 1e-9
    wanted = {s.vertex: s.index for s in singular}
    assert field_index(surface, field) == wanted
    # libigl (comb → mismatch → singularities) agrees on every fractional one and finds no others
    assert field_singularities(surface, field) == {v: i for v, i in wanted.items() if i.denominator > 1}


def test_the_field_follows_the_brim_of_an_open_tube():
    surface, _ = build("tube")
    field = trivial_connection_field(surface, [])
    course, _ = field.field_vectors()
    # along both rims the courses run round the tube (horizontal), so rows are knit in the round
    rim = surface.edge_faces[surface.is_boundary_edge].max(axis=1)
    assert np.abs(course[rim][:, 2]).max() < 1e-6 or np.abs(np.cross(course[rim], [0, 0, 1])).max() < 1e-6


def test_a_wrong_index_sum_says_which_rules_to_add():
    surface, placements = build("capsule")
    problems = check_composition(surface, placements[:1])
    assert len(problems) == 1 and "χ = 2" in problems[0] and "add 1 more contraction (C1–C3" in problems[0]
    surface, _ = build("tube")
    problems = check_composition(surface, [placements[0]])
    assert "add 1 more expansion (E1–E6" in problems[0]
    with pytest.raises(FieldError, match="add up to 1, the surface's χ is 0"):
        trivial_connection_field(surface, [Singularity(100, Fraction(1), 0)])


def test_rules_off_the_surface_or_too_close_are_refused():
    surface, placements = build("hat")
    far = placements_of({"rules": [{"rule": "C3", "at": [0, 0, 30]}]})[0]
    with pytest.raises(RuleError, match="from the surface"):
        place_singularities(surface, far)
    twice = placements_of({"rules": [{"rule": "E1", "at": [0, 0, 10]}, {"rule": "E1", "at": [0, 0, 10]}]})[0]
    with pytest.raises(RuleError, match="too close to rule 1"):
        place_singularities(surface, twice)
    with pytest.raises(RuleError, match=r"rules\[0\]\.rule: Must be one of: C1") as unknown:
        placements_of({"rules": [{"rule": "C9", "at": [0, 0, 0]}]})
    assert unknown.value.rule == 0


def test_a_non_manifold_mesh_is_refused_naming_the_edge():
    # three triangles on one edge
    V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1.0]])
    F = np.array([[0, 1, 2], [1, 0, 3], [0, 1, 4]])
    with pytest.raises(MeshError, match="non-manifold edges.*vertices 0 and 1") as info:
        surface_from_arrays(V, F, "fin.obj")
    assert info.value.where == [[0.5, 0.0, 0.0]]


def test_uploads_are_cleaned_and_bad_files_refused():
    V, F, _ = fixture("tube")
    # an OBJ with every triangle's corners written separately (as UV seams do) merges back to one surface
    lines = []
    for k, f in enumerate(F):
        lines += [f"v {V[i][0]} {V[i][1]} {V[i][2]}" for i in f]
        lines.append(f"f {3 * k + 1} {3 * k + 2} {3 * k + 3}")
    s = load_surface("\n".join(lines).encode(), "tube.obj")
    assert (s.euler_characteristic, len(s.boundary_loops)) == (0, 2) and "merged" in s.notes[0]
    with pytest.raises(MeshError, match="could not be read|no triangles"):
        load_surface(b"this is not a mesh", "x.ply")
    with pytest.raises(MeshError, match=r"\.obj, \.ply, \.stl or \.off"):
        load_surface(b"", "x.dxf")


def test_the_uncut_torus_field_uses_its_handle_generators():
    V, F, _ = fixture("torus")
    surface = surface_from_arrays(V, F, "torus")
    assert (surface.euler_characteristic, surface.genus) == (0, 1)
    field = trivial_connection_field(surface, [])
    assert field.residual < 1e-9 and field_index(surface, field) == {}


def test_a_soft_stroke_turns_the_field_and_keeps_the_singularities():
    from ecofab.knit.mesh.seams import parse_strokes
    from ecofab.knit.schemas import read_annotations

    surface, placements = build("capsule")
    singular = place_singularities(surface, placements)
    # a stroke slanting 30° round the capsule's middle
    t = np.linspace(0, 1.0, 12)
    pts = np.stack([5 * np.cos(t), 5 * np.sin(t), 5 * t * np.tan(np.radians(30))], axis=1).tolist()
    strokes, _ = parse_strokes(surface, read_annotations({"strokes": [{"points": pts, "direction": "course"}]}))
    field = trivial_connection_field(surface, singular, strokes)
    assert field_index(surface, field) == {s.vertex: s.index for s in singular}
    faces, wanted = strokes[0]

    def off_stroke(f):
        course, _ = f.field_vectors()
        c = np.abs((course[faces] * wanted).sum(1))
        # the angle to the stroke up to the cross's quarter-turn symmetry, degrees
        return np.degrees(np.arccos(np.clip(np.maximum(c, np.sqrt(1 - c**2)), -1, 1))).mean()

    assert off_stroke(field) < 6
    assert off_stroke(trivial_connection_field(surface, singular)) > 15  # without it the field goes its own way
