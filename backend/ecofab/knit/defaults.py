"""Defaults of a knit pattern, defined once (the schemas, the job, the CLI and the cores read these; a light module,
so the schemas do not import the solver)."""

#: a worsted-weight stockinette gauge, stitches × rows per 10 cm
DEFAULT_GAUGE = "22x30"
#: a worsted-weight yarn (about 200 m per 100 g) unless the user gives theirs
DEFAULT_METRES_PER_100G = 200.0
