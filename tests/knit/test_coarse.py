"""The coarse patch layout: separatrices from the irregular vertices cut the quads into patches."""

from ecofab.knit.layout.coarse_layout import coarse_layout
from ecofab.knit.layout.templates import template_layout
from ecofab.knit.pipeline import _coarse_document
from ecofab.knit.schemas import read_annotations
from tests.knit.test_quads import quads
from tests.knit.test_templates import hats


def test_the_hat_is_a_flat_patch_and_four_sides():
    _, _, qm = quads("hat")
    cm = coarse_layout(qm)
    assert len(cm.patches) == 5 and sum(len(p.quads) for p in cm.patches) == len(qm.quads)
    centre = [p for p in cm.patches if all(s["kind"] == "separatrix" for s in p.sides)]
    assert len(centre) == 1 and len(centre[0].sides) == 4  # the flat patch: four sides between its corners
    assert len(cm.patch_graph()) >= 8  # the centre meets all four, the four meet round the crown
    # as a stored layout keeps it and the grid result serves it
    assert set(_coarse_document(cm)) >= {"patches", "separatrices", "patch_graph", "euler_characteristic"}


def test_the_tube_is_one_patch_between_two_rims_of_16_stitches():
    _, _, qm = quads("tube")
    cm = coarse_layout(qm)
    assert len(cm.patches) == 1 and cm.separatrices == []
    rims = cm.patches[0].sides
    assert [(s["kind"], s["quads_along"], s["closed"]) for s in rims] == [("boundary", 16, True)] * 2


def test_template_variations_share_the_patch_graph_and_side_counts():
    import dataclasses

    import numpy as np

    shapes, rules, grid = hats([0.85, 1.2])
    layout = template_layout(shapes, read_annotations(rules), grid)
    # the layout on each variation's own geometry
    per_size = [coarse_layout(dataclasses.replace(layout.quads, vertices=pos)) for pos in layout.positions]
    small, large = per_size
    assert small.patch_graph() == large.patch_graph() and len(small.patches) == 5
    assert [[s["quads_along"] for s in p.sides] for p in small.patches] == \
        [[s["quads_along"] for s in p.sides] for p in large.patches]

    def brim_cm(cm):
        pts = cm.vertices
        return sum(np.linalg.norm(pts[s["vertices"][1:]] - pts[s["vertices"][:-1]], axis=1).sum()
                   for p in cm.patches for s in p.sides if s["kind"] == "boundary")

    assert 1.3 < brim_cm(large) / brim_cm(small) < 1.5  # the same stitches, 1.2 / 0.85 ≈ 1.41 wider
