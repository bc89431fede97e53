"""FabHacks defaults and limits, defined once: the solver, the CLI, the REST schemas, the job and the docs read
them from here (plain constants, so that ``ecofab --help`` need not import numpy to show them)."""

from __future__ import annotations

__all__ = ["DEFAULT_SEARCH_STARTS", "DEFAULT_STARTS", "DEFAULT_TOLERANCE_DEG", "DEFAULT_TOLERANCE_MM",
           "ESCALATED_STARTS", "MAX_STARTS"]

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
