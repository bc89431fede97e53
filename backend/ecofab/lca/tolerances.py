"""DeltaLCA's numerical tolerances: every small constant its core compares against, named for what it is.

Lengths mm, areas mm², angles radians. The comparison's *size* tolerance (how near two parts' sizes must be for
a heuristic) is a modelling choice, not a float guard: it is ``heuristics.TOLERANCE``.
"""

__all__ = ["AREA_EPS_MM2", "COLLINEAR_EPS_MM2", "STRAIGHT_ARC_RAD"]

#: an arc turning less than this is drawn as its straight chord (EAGLE writes ``curve="0"`` as a float)
STRAIGHT_ARC_RAD = 1e-9
#: three points whose circle's determinant (twice the triangle's area, mm²) is below this are collinear: the
#: KiCad arc through them is drawn as a straight line
COLLINEAR_EPS_MM2 = 1e-12
#: a part's area at least the needed one less this counts as large enough (areas are sums of float products)
AREA_EPS_MM2 = 1e-9
