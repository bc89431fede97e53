"""Template variations share one quad layout (seed 4.1.5, equation E)."""

import numpy as np
import pytest

from ecofab.knit.layout.templates import TemplateError, template_layout
from ecofab.knit.mesh.cross_field import trivial_connection_field
from ecofab.knit.mesh.fixtures import fixture
from ecofab.knit.mesh.grid_map import integer_grid_map
from ecofab.knit.mesh.quad_extraction import extract_quads
from ecofab.knit.mesh.rules import place_singularities
from ecofab.knit.mesh.surface import surface_from_arrays
from ecofab.knit.pipeline import placements_of
from ecofab.knit.schemas import read_annotations


def hats(scales):
    V, F, rules = fixture("hat")
    # head sizes: the hat widened or narrowed round the head, the same height
    return [surface_from_arrays(V * [s, s, 1.0], F, f"hat x{s}") for s in scales], rules, rules["grid_cm"]


def test_three_head_sizes_get_the_same_quads_on_their_own_geometry():
    shapes, rules, grid = hats([0.85, 1.0, 1.2])
    layout = template_layout(shapes, read_annotations(rules), grid)
    qm = layout.quads
    assert qm.euler_characteristic == 1 and len(qm.irregular) == 4
    assert layout.grid.integer_error < 1e-6 and len(layout.positions) == 3
    # the same quads (one list) on three geometries: round the brim the small hat's quads are narrower
    brim = np.flatnonzero(qm.boundary_vertices)
    radius = [np.linalg.norm(p[brim][:, :2], axis=1).mean() for p in layout.positions]
    assert radius[0] < radius[1] < radius[2]
    assert np.allclose(np.array(radius) / radius[1], [0.85, 1.0, 1.2], atol=0.02)


def test_meshed_one_by_one_the_sizes_would_not_share_their_stitch_counts():
    shapes, rules, grid = hats([0.85, 1.2])
    placements, _ = placements_of(rules)
    counts = []
    for s in shapes:
        singular = place_singularities(s, placements)
        gm = integer_grid_map(s, trivial_connection_field(s, singular), singular, grid)
        counts.append(len(extract_quads(s, gm).quads))
    assert counts[0] != counts[1]  # why the template is solved jointly


def test_variations_must_be_one_template():
    shapes, rules, grid = hats([1.0])
    V, F, _ = fixture("tube")
    with pytest.raises(TemplateError, match="same triangles"):
        template_layout([shapes[0], surface_from_arrays(V, F)], read_annotations(rules), grid)


def test_a_template_carries_its_seams_features_and_strokes_to_every_size():
    # tubes of three lengths with a feature ring a third of the way up and a soft stroke: the feature is a row
    # boundary on every size (at a third of each one's length), and the layout is one
    V, F, _ = fixture("tube")  # z from 0 to 20 cm
    shapes = [surface_from_arrays(V * [1.0, 1.0, k], F, f"tube x{k}") for k in (0.8, 1.0, 1.25)]
    a = np.linspace(0, 2 * np.pi, 33)
    ring = np.stack([5 * np.cos(a), 5 * np.sin(a), np.full_like(a, 6.875 * 0.8)], axis=1).tolist()
    t = np.linspace(0, 1.0, 8)
    stroke = np.stack([5 * np.cos(t), 5 * np.sin(t), 8 + 2 * t], axis=1).tolist()
    rules = {"grid_cm": 2.0, "rules": [], "features": [{"points": ring, "closed": True}],
             "strokes": [{"points": stroke}]}
    layout = template_layout(shapes, read_annotations(rules), 2.0)
    assert layout.quads.euler_characteristic == 0 and layout.helices == 0
    for k, pos in zip((0.8, 1.0, 1.25), layout.positions, strict=True):
        heights = np.unique(pos[:, 2].round(2))
        assert np.abs(heights - 6.875 * k).min() < 0.01  # a row boundary on the feature line of this size
