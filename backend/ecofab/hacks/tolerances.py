"""FabHacks' numerical tolerances: every small constant its core compares against, named for what it is.

Lengths mm, angles degrees unless a name says radians, masses g. The solver's convergence targets
(``solve.LOOP_TOLERANCE_MM``, a program's ``tolerance_mm`` / ``tolerance_deg``) are what a fixture must meet;
the constants here only keep float noise from deciding anything.
"""

__all__ = ["ARC_FULL_CIRCLE_EPS_DEG", "BOX_STOP_EPS", "DEGENERATE_DET", "DEGENERATE_NORMAL_MM2", "DISTINCT_POSE_EPS",
           "ENV_SIDE_EPS_MM", "FLAT_EDGE_PX", "GIMBAL_LOCK_EPS", "HORIZONTAL_EPS_MM", "LENGTH_PRODUCT_FLOOR_MM2",
           "LM_DAMPING_START", "LM_SCALE_FLOOR", "LM_STEP_ACCEPT", "MIN_CYLINDER_MM", "MIN_TOLERANCE", "MIN_TRAVEL_MM",
           "NONZERO_DIVISOR", "ON_STOP_FRACTION", "QR_RANK_RTOL", "REACH_SLACK_MM", "REFIT_GAIN_MM", "SLID_EPS",
           "WOLFE_C1"]

# --- the core outside the solver ----------------------------------------------------------------------------

#: the quick reject's slack: a chain or connector that reaches short of what it must by less than this reaches
REACH_SLACK_MM = 1e-3
#: a rotation whose |r[2, 0]| is within this of 1 is in gimbal lock (Euler angles: yaw taken as 0)
GIMBAL_LOCK_EPS = 1e-9
#: an arc sweeping within this of 360° is drawn as a full, closed ring
ARC_FULL_CIRCLE_EPS_DEG = 1e-9
#: the shortest cylinder a display mesh draws (a zero-length rod is still seen)
MIN_CYLINDER_MM = 1e-3
#: a fixture spreading sideways by no more than this has no thinnest horizontal direction: the sheet looks along y
HORIZONTAL_EPS_MM = 1e-9
#: the environment lies in front of the fixture by more than this: the sheet's camera turns round
ENV_SIDE_EPS_MM = 1e-6
#: a 2-D determinant (the sheet picture's projected triangle, px²) below this is taken as this: no division by 0
DEGENERATE_DET = 1e-12
#: a triangle's edge rising less than this in the picture (px) is flat
FLAT_EDGE_PX = 1e-12
#: a triangle whose normal (twice its area, mm²) is shorter than this is degenerate: left out of the picture
DEGENERATE_NORMAL_MM2 = 1e-12
#: the least a divisor is taken to be (a ring of radius 0), so nothing divides by zero
NONZERO_DIVISOR = 1e-9
#: the least the product of two lengths (mm²) is taken to be when it divides: two connections at a ring's centre
LENGTH_PRODUCT_FLOOR_MM2 = 1e-12

# --- for the solver and the rest check (solve.py, rest.py: the lead switches them over) --------------------

#: a Jacobian column's norm is at least this in the Levenberg–Marquardt scaling (a parameter nothing depends on)
LM_SCALE_FLOOR = 1e-12
#: the Levenberg–Marquardt damping starts at this times the largest scaled diagonal of JᵀJ
LM_DAMPING_START = 1e-3
#: a Levenberg–Marquardt step is taken when its actual gain is more than this share of the predicted one
LM_STEP_ACCEPT = 1e-4
#: the Armijo (sufficient decrease) constant of the projected quasi-Newton line search
WOLFE_C1 = 1e-4
#: two screened starts are distinct when some parameter differs by more than this (mm or radians)
DISTINCT_POSE_EPS = 1e-3
#: a refit replaces the best pose only when the target error falls by more than this (mm + degrees)
REFIT_GAIN_MM = 1e-6
#: a connector slid when its parameter moved by more than this while settling
SLID_EPS = 1e-9
#: a parameter within this share of its range (at least 1) of an end rests on that stop
ON_STOP_FRACTION = 1e-6
#: a parameter within this of a bound of the box solve is on it (the projected gradient's active set)
BOX_STOP_EPS = 1e-9
#: a pivoted QR diagonal entry below this times the largest counts as zero (the rank of the loop Jacobian)
QR_RANK_RTOL = 1e-8
#: a target tolerance (mm or degrees) is taken to be at least this: no division by a zero tolerance
MIN_TOLERANCE = 1e-3
#: the least travel a parameter's unit is taken to move a part, mm
MIN_TRAVEL_MM = 1e-3
