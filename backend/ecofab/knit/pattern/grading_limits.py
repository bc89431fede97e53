"""The limits of graded sizes, defined once (a light module: the request schema reads them without the solver)."""

#: how many sizes a graded pattern has (one pattern of 2–5 sizes, as published patterns grade)
MIN_SIZES, MAX_SIZES = 2, 5
#: a size's measurement, cm (a doll's wrist to a blanket's edge)
SIZE_CM = (5.0, 300.0)
#: how far a size may be from the shape it is scaled from: beyond, the layout's quads no longer fit the size (a
#: quad of 2 cm at a quarter is half a cm: rows of one stitch)
MIN_SCALE, MAX_SCALE = 0.25, 4.0
