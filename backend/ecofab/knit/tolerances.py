"""The knit cores' numerical tolerances, each named for what it is and why it has the size it has.

The cores work in centimetres (mesh coordinates), grid units (the integer-grid map: one unit is one quad, ``h``
cm) and barycentric or drawing coordinates. A tolerance below is absolute in the unit it names; one that scales is
said to be relative and multiplied where it is used. None of them is a modelling choice the user sees (those are
in the modules that use them, e.g. ``grid_map.STIFFENING_ROUNDS``, ``symmetry.SYMMETRY_TOLERANCE_EDGES``).
"""

from __future__ import annotations

__all__ = [
    "AREA_FLOOR",
    "AXIS_ALONG_NORMAL",
    "BARYCENTRIC_INSIDE",
    "BARYCENTRIC_ON_CORNER",
    "BARYCENTRIC_ON_EDGE",
    "CONSTRAINT_RESIDUAL",
    "DEGENERATE_DETERMINANT",
    "DRAWING_EXTENT_MIN",
    "GRID_POINT_MERGE",
    "INTEGRAL",
    "KKT_REGULARISER_FIELD",
    "KKT_REGULARISER_MAP",
    "LENGTH_MIN",
    "NORM_FLOOR",
    "ROW_SHARE_BELOW_ONE",
    "SAME_VERTEX",
    "TRANSLATION_WEIGHT",
    "TREND_DEADBAND",
    "UNIT_DIRECTION_MIN",
    "WALK_NUDGE",
    "WALK_SLACK",
]

# --- divisions and degenerate geometry -------------------------------------------------------------------------

#: floor of a norm, area or length that is divided by (any unit): far below every real value (doubles reach 1e-308),
#: so a zero-length vector stays zero (or a degenerate triangle weighs little) instead of becoming NaN or inf
NORM_FLOOR = 1e-300
#: floor (cm²) of a triangle's area that a weight is divided by (a singularity's fan in the grid map's fit): a
#: triangle of a square micrometre is already a sliver no scan has
AREA_FLOOR = 1e-12
#: a 2 × 2 determinant (grid units²) at or below which two lines are parallel and have no crossing: the same
#: underflow guard as ``NORM_FLOOR``, the lines' own directions are of order one grid unit
DEGENERATE_DETERMINANT = 1e-300
#: a direction (cm, or unit-free after a projection) shorter than this is no direction: a drawn stroke's step that
#: projects to nothing in a face's plane, a symmetry plane given a zero normal. Far below a mesh's 0.1–10 cm edges
UNIT_DIRECTION_MIN = 1e-12
#: relative: a rule's axis whose part along the surface is below this share of its length is perpendicular to the
#: surface (its direction in the tangent plane would be rounding noise)
AXIS_ALONG_NORMAL = 1e-6
#: a length or extent (cm, stitches, drawing units) divided by, floored so an empty or flat thing scales by a
#: finite factor: one billionth of a centimetre or a stitch is never a real size
LENGTH_MIN = 1e-9
#: the smallest extent (cm) a schematic is scaled for: a piece of no height or width still draws
DRAWING_EXTENT_MIN = 1e-6

# --- linear solves ---------------------------------------------------------------------------------------------

#: the negative diagonal (−ε I) in the cross field's KKT system: its constraints (one per cycle) may be dependent,
#: and the regularised saddle-point matrix still factorises; at 1e-12 against entries of order one, the constraints
#: hold to about 1e-12 radians
KKT_REGULARISER_FIELD = 1e-12
#: the same regulariser in the integer-grid map's KKT system (grid units): the seam and iso-line constraints are
#: dependent round every vertex of the cut; 1e-10 keeps the factorisation stable and the constraints within 1e-9,
#: well inside ``CONSTRAINT_RESIDUAL``
KKT_REGULARISER_MAP = 1e-10
#: the weight on the seam translations in the map's energy (grid units⁻²): they appear in no energy term, so
#: without it the Hessian is singular in them; 1e-9 against the Poisson terms' order one leaves them to the
#: constraints
TRANSLATION_WEIGHT = 1e-9
#: a constraint residual (grid units) at or below which the map's integer constraints hold: a thousandth of the
#: regulariser's error would do, a millionth of a quad is invisible in any stitch count
CONSTRAINT_RESIDUAL = 1e-6
#: a value within this (grid units) of an integer already is one (implied by the integers fixed so far)
INTEGRAL = 1e-9

# --- points on triangles and grids -------------------------------------------------------------------------------

#: a barycentric coordinate above 1 − this puts a point on that corner
BARYCENTRIC_ON_CORNER = 1e-6
#: a barycentric coordinate below this (in magnitude) puts a point on the edge opposite that corner
BARYCENTRIC_ON_EDGE = 1e-6
#: a point whose barycentric coordinates are all at least −this is inside the triangle (a grid point exactly on an
#: edge of two triangles must land in one of them despite rounding)
BARYCENTRIC_INSIDE = 1e-7
#: slack (barycentric, or grid units) of the quad extraction's walk over the map: a point this far outside a
#: triangle or a segment's ends is still on it, so a walk along an iso-line through a vertex does not fall between
#: two triangles
WALK_SLACK = 1e-9
#: how far (grid units) a walk along an iso-line is moved off it to one side, to tell the two sides of a line that
#: runs along a triangle's edge apart: far above ``WALK_SLACK``, far below a quad
WALK_NUDGE = 1e-4
#: relative to the grid size: quad vertices closer than this share of a quad are one vertex (rounding of the same
#: grid point reached from two triangles)
GRID_POINT_MERGE = 1e-3
#: relative to the mesh's size: two vertices this close are the same point (trimesh's clean-up rounds coordinates
#: by about 1e-7 of the size)
SAME_VERTEX = 1e-6

# --- stitch counts and drawings ----------------------------------------------------------------------------------

#: rows (or stitches) per row whose difference is below this are level: no trend up or down (counts are whole
#: numbers or their means; 1e-9 only absorbs rounding)
TREND_DEADBAND = 1e-9
#: a share of a row (0–1) kept just below one so the last stitch maps into the row, not past its end
ROW_SHARE_BELOW_ONE = 1e-9
