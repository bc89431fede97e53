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
from typing import TYPE_CHECKING

import numpy as np

from ..mesh.cross_field import trivial_connection_field
from ..mesh.grid_map import GridMap
from ..mesh.helix_repair import helix_free_layout
from ..mesh.quad_extraction import QuadMesh
from ..mesh.rules import RuleError, check_composition, fine_fan_vertices, parse_rules, place_singularities
from ..mesh.seams import cut_along, feature_lines, parse_seams, parse_strokes, seam_edges
from ..mesh.surface import Surface, refined_for_grid, split_faces_around
from ..tolerances import NORM_FLOOR

if TYPE_CHECKING:
    from ..mesh.annotations import Annotations

__all__ = ["TemplateLayout", "TemplateError", "template_layout"]

MAX_VARIATIONS = 12


class TemplateError(ValueError):
    """Variations that are not one template (different triangles, different topology)."""


@dataclass
class TemplateLayout:
    """A template's one quad layout: the joint map, the shared quads and each variation's vertex positions."""

    grid: GridMap
    quads: QuadMesh
    positions: list[np.ndarray]  # per variation, the quad vertices (k, 3) cm
    helices: int


def check_variations(variations: list[Surface]) -> None:
    """Raise :class:`TemplateError` unless the variations can share one layout: 1–MAX_VARIATIONS of them, all with
    the same triangles vertex for vertex (a quick check, before any solve)."""
    if not 1 <= len(variations) <= MAX_VARIATIONS:
        raise TemplateError(f"a template has 1–{MAX_VARIATIONS} variations")
    first = variations[0]
    for i, other in enumerate(variations[1:], start=2):
        if other.F.shape != first.F.shape or not np.array_equal(other.F, first.F):
            raise TemplateError(f"variation {i} does not have the same triangles as variation 1 (vertex for vertex); "
                                "export every size of the template from the same mesh")


def template_layout(variations: list[Surface], rules: Annotations, grid_cm: float) -> TemplateLayout:
    """Mesh all variations with one quad layout; see the module docstring. ``rules``: the annotations — their
    rules, seams, feature lines and strokes are drawn on the first shape and carried to the others by the
    correspondence (the same edges, the same faces; a stroke's direction re-expressed in each face's own edges)."""
    check_variations(variations)
    variations = refined_for_grid(variations, grid_cm)
    cut = np.unique(np.concatenate([seam_edges(variations[0], pts, closed, k)
                                    for k, (pts, closed) in enumerate(parse_seams(rules))] or [np.zeros(0, int)]))
    variations = [cut_along(v, cut) for v in variations]
    placements, _ = parse_rules(rules)
    problems = check_composition(variations[0], placements)
    if problems:
        raise RuleError(problems[0])
    singular = place_singularities(variations[0], placements)
    heavy = fine_fan_vertices(singular)
    shapes = [split_faces_around(v, heavy) for v in variations]
    soft, hard = parse_strokes(shapes[0], rules)
    feature_edges, along = feature_lines(shapes[0], rules)
    soft = soft + along
    fields = [trivial_connection_field(sh, singular, strokes=_carried(shapes[0], sh, soft),
                                       hard_strokes=_carried(shapes[0], sh, hard)) for sh in shapes]
    gm, qm, helices = helix_free_layout(shapes[0], fields[0], singular, grid_cm,
                                        variations=list(zip(shapes[1:], fields[1:], strict=True)),
                                        feature_edges=feature_edges, turn_free=not (soft or hard))
    positions = [qm.vertices] + [qm.placed_on(sh, gm) for sh in shapes[1:]]
    return TemplateLayout(gm, qm, positions, len(helices))


def _carried(source: Surface, target: Surface, strokes: list[tuple[np.ndarray, np.ndarray]]
             ) -> list[tuple[np.ndarray, np.ndarray]]:
    """Strokes drawn on ``source`` on the same faces of ``target``: each direction written in its face's two
    edge vectors and rebuilt from the target's (unit, (k, 3))."""
    if target is source:
        return strokes
    out = []
    for faces, dirs in strokes:
        a, b, c = (source.V[source.F[faces, i]] for i in range(3))
        ta, tb, tc = (target.V[target.F[faces, i]] for i in range(3))
        new = np.zeros_like(dirs)
        for k in range(len(faces)):
            basis = np.stack([b[k] - a[k], c[k] - a[k]], axis=1)  # (3, 2)
            coef, *_ = np.linalg.lstsq(basis, dirs[k], rcond=None)
            d = np.stack([tb[k] - ta[k], tc[k] - ta[k]], axis=1) @ coef
            new[k] = d / max(np.linalg.norm(d), NORM_FLOOR)
        out.append((faces, new))
    return out
