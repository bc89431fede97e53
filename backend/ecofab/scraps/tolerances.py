"""ScrapPack's numerical tolerances: every small constant its core compares against, named for what it is.

Lengths inches, areas square inches. A grid step is whatever the caller measures on (1/8 inch, 0.5 cm, the
strip search's 1/200-inch units).
"""

__all__ = ["AREA_TIE_IN2", "ARANGE_END_SLACK", "BOUND_SLACK_IN2", "KMEANS_EPS", "LENGTH_EPS_IN", "LENGTH_TIE_IN",
           "NONZERO_DIVISOR", "ON_GRID_EPS", "SIZE_MATCH_IN"]

#: lengths are compared at this resolution, so float noise never decides feasibility
LENGTH_EPS_IN = 1e-6
#: a length within this many grid steps of a grid line is on it (rounding to a ruler's marks, the knapsack's
#: units): 2.9999999 eighths is 3 eighths, never 2
ON_GRID_EPS = 1e-6
#: a candidate is better only when it beats the best so far by more than this: ties keep the first found
LENGTH_TIE_IN = 1e-9
AREA_TIE_IN2 = 1e-9
#: an edge is kept in the strip search's sub-model while its own cost is within this of the bound (in², the
#: bound's float noise)
BOUND_SLACK_IN2 = 1e-7
#: a piece of an option matches its scrap when their sides agree within this (sizes go through JSON, rounded)
SIZE_MATCH_IN = 1e-4
#: the least a divisor is taken to be (a blank photo's colour range, a zero-size box or strip), so nothing
#: divides by zero
NONZERO_DIVISOR = 1e-6
#: added to ``np.arange``'s end so that the end itself is sampled
ARANGE_END_SLACK = 1e-9
#: k-means (the dominant colour) stops once its centres move less than this, in the pixels' units
KMEANS_EPS = 1e-4
