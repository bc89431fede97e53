"""Parametric templates (seed 4.1.5): several shapes with the same triangles in vertex-by-vertex correspondence
(a hat at three head sizes, a tube at several lengths) meshed together, so that every shape gets the same quad
layout — the same singularities, seams, stitch counts per edge and quads — placed on its own geometry.

The composition is placed on the first shape and carried to the others by the correspondence (same vertices);
each shape gets its own cross field with those singularities; the integer-grid map is solved once for all of
them (one (u, v) per vertex, the energy summed over the shapes, one integer assignment); the quads are
extracted once and placed on each shape. Centimetres.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .cross_field import trivial_connection_field
from .grid_map import GridMap, integer_grid_map
from .quad_extraction import QuadMesh, extract_quads
from .rules import RulePlacement, fine_fan_vertices, place_singularities
from .strips import quad_helices
from .surface import Surface, refined_for_grid, split_faces_around

__all__ = ["TemplateLayout", "TemplateError", "template_layout"]

MAX_VARIATIONS = 12


class TemplateError(ValueError):
    """Variations that are not one template (different triangles, different topology)."""


@dataclass
class TemplateLayout:
    grid: GridMap
    quads: QuadMesh
    positions: list[np.ndarray]  # per variation, the quad vertices (k, 3) cm
    helices: int


def template_layout(variations: list[Surface], placements: list[RulePlacement], grid_cm: float) -> TemplateLayout:
    """Mesh all variations with one quad layout; see the module docstring."""
    if not 1 <= len(variations) <= MAX_VARIATIONS:
        raise TemplateError(f"a template has 1–{MAX_VARIATIONS} variations")
    first = variations[0]
    for i, other in enumerate(variations[1:], start=2):
        if other.F.shape != first.F.shape or not np.array_equal(other.F, first.F):
            raise TemplateError(f"variation {i} does not have the same triangles as variation 1 (vertex for vertex); "
                                "export every size of the template from the same mesh")
    variations = refined_for_grid(variations, grid_cm)
    first = variations[0]
    singular = place_singularities(first, placements)
    heavy = fine_fan_vertices(singular)
    shapes = [split_faces_around(v, heavy) for v in variations]
    fields = [trivial_connection_field(s, singular) for s in shapes]
    gm = integer_grid_map(shapes[0], fields[0], singular, grid_cm, list(zip(shapes[1:], fields[1:], strict=True)))
    qm = extract_quads(shapes[0], gm)
    positions = [qm.vertices] + [qm.placed_on(s, gm) for s in shapes[1:]]
    return TemplateLayout(gm, qm, positions, len(quad_helices(qm.vertices, qm.quads)))
