"""FabHacks defaults and limits, defined once: the solver, the CLI, the REST schemas, the job and the docs read
them from here (plain constants, so that ``ecofab --help`` need not import numpy to show them)."""

from __future__ import annotations

__all__ = ["DEFAULT_SEARCH_STARTS", "DEFAULT_STARTS", "DEFAULT_TOLERANCE_DEG", "DEFAULT_TOLERANCE_MM",
           "ESCALATED_STARTS", "MAX_OWN_MESH_FACES", "MAX_OWN_MESH_VERTICES", "MAX_STARTS", "MESH_UNITS_MM",
           "OWN_MESH_READ_FACES", "SEARCH_TIME_LIMIT_S", "SOLVE_TIME_LIMIT_S"]

#: starts of step 1 by default; when no designed pose within tolerance stands under gravity, the solve goes on
#: to ESCALATED_STARTS before it reports a verdict other than "reached"
DEFAULT_STARTS = 24
ESCALATED_STARTS = 64
#: the most starts a request may ask for
MAX_STARTS = 256
#: starts per variant of a program search (many variants are solved)
DEFAULT_SEARCH_STARTS = 8
#: a target counts as reached within this unless the program says otherwise (end_with(…, tolerance_mm=…,
#: tolerance_deg=…)): hand-made fixtures are not placed more exactly than a millimetre or two
DEFAULT_TOLERANCE_MM = 2.0
DEFAULT_TOLERANCE_DEG = 2.0

#: the time limits of the solve and search jobs (a solve that escalates to ESCALATED_STARTS takes 10–35 s on an
#: idle 2-core machine; a search is up to MAX_VARIANTS screening solves)
SOLVE_TIME_LIMIT_S = 300
SEARCH_TIME_LIMIT_S = 1800

#: the most of one part a saved design may say the user owns (a limit on what a search may combine)
MAX_OWNED = 1000

#: an own object's display mesh (kept inside its part description, sent with every check and solve, stored with
#: the design) is simplified to at most this many triangles — a few hundred kB of JSON, enough to recognise it
MAX_OWN_MESH_FACES = 4000
MAX_OWN_MESH_VERTICES = 4000
#: the largest mesh file read to make one (a scan of a household object is well below this)
OWN_MESH_READ_FACES = 2_000_000
#: what one unit of an uploaded mesh file is in millimetres (a mesh file carries no unit)
MESH_UNITS_MM = {"mm": 1.0, "cm": 10.0, "m": 1000.0, "in": 25.4}
