"""Constants of the ScrapPack method (seed ch. 5; merlinyx/patchup ``PackingConfig``). Lengths in inches."""

#: seam allowance on each sewn edge (1/4 inch, the quilting standard)
SEAM_ALLOWANCE_IN = 0.25
#: the unit a design is printed in unless it says otherwise ("in" or "cm": ecofab.scraps.units)
DEFAULT_UNITS = "in"
#: the metric seam allowance: 0.75 cm in place of 1/4 in (0.635 cm, which no metric ruler marks) — "Seam
#: allowances in Germany are 0.75cm", from a pattern converter for a German patchwork shop (P&Q magazine forum,
#: "Inches or centimetres?", https://www.pandqmagazine.com/forums/postings.asp?th=13; issue 39 names the same).
#: Held as 0.295 in — 0.7493 cm, 0.007 mm short — so lengths stay on the 1/200-inch grid the strip search's
#: knapsack is exact on
SEAM_ALLOWANCE_CM = 0.75
METRIC_SEAM_ALLOWANCE_IN = 0.295
#: the calibration square's side in a photo (a 1-inch paper square, seed section 5.4.1)
CALIBRATION_SQUARE_IN = 1.0
#: a strip may overshoot its target length by up to this much (THRESH in section 5.4.3)
LENGTH_THRESHOLD_IN = 1.0
#: a strip narrower than this once sewn (finished inches) is flagged in the instructions: fiddly to sew and press
NARROW_STRIP_IN = 1.0
#: the largest trim allowance a session takes (and the no-option advice suggests), inches
MAX_THRESHOLD_IN = 6.0
#: the largest seam allowance a session takes, inches
MAX_SEAM_ALLOWANCE_IN = 1.0
#: Rail Fence: the finished length of its first three strips (L_S), by default and the range a session takes
DEFAULT_START_LENGTH_IN = 8.0
MIN_START_LENGTH_IN = 1.0
MAX_START_LENGTH_IN = 100.0
#: a target block size (finished inches, each side) may be 1 to this
MAX_TARGET_IN = 200.0
#: the most bins an automatic sorting makes
MAX_BINS = 50
#: a cut-off piece is kept as a new scrap when both of its sides are at least this long
MIN_LEFTOVER_IN = 1.0
#: defaults of one option request (the REST schema, the job, the CLI and the session read these; the page asks
#: for fewer with a shorter budget on purpose, so its list is complete within a second)
DEFAULT_MAX_OPTIONS = 50
DEFAULT_TIME_BUDGET_S = 2.0
#: options a step of the automatic run considers
AUTO_MAX_OPTIONS = 20
#: the automatic run's work budget: MIP solves per step (a count, the same on every machine, so one click gives
#: the same block on an idle laptop and a busy server; 20 options never needed more than 20 solves on the
#: shipped sets). Its time budget is only a ceiling against a pathological step, generous enough never to bind
#: before the count does on a busy 2-core machine
AUTO_MAX_SOLVES = 40
AUTO_STEP_TIME_CEILING_S = 30.0
#: when greedy least waste ends above the waste goal, the automatic run is made again choosing among this many
#: least-waste options by their waste plus the next strip's (Etsy bag Courthouse 2.14 % -> 1.74 % wasted)
AUTO_LOOKAHEAD = 5
#: the waste goal: at most this share of the fabric wasted (issue 21; the paper's real sets 0.75 % on average).
#: Rail Fence has twelve strips whatever their width, so its automatic run takes the thickest strip whose waste is
#: at most this share of its finished area (least waste alone picked thin strips: 18 % of FABSCRAP reused), and
#: the start-length survey prefers a block within it
WASTE_SHARE_GOAL = 0.02
#: strips one block may have. A session's history is its sewing sequence (every state up to the current one is a
#: step of the instructions, stored as what changed), so this also bounds the stored history: at most this many
#: steps, plus the redo branch, which placing a strip drops. A real block has 4–40 strips.
MAX_STRIPS = 200

#: what strip options can be ranked by (ecofab.scraps.ranking); here so the API schemas need no colour science
RANK_CRITERIA: tuple[str, ...] = ("waste", "colour", "tone", "brightness", "target")
