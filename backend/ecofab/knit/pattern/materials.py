"""What a knitter buys and gathers before Row 1: the yarn (its weight class and how much of the chosen yarn) and
the needles for the gauge, and the notions. The ONE place the yarn estimate is made: the hand text, the PDF
(``HandPattern.materials``), ``report.json``, the API's JSON and the CLI all read :func:`materials` /
:func:`yarn_estimate`, so they cannot disagree.

Yarn length per stitch from the gauge by Munden's dry-relaxed relations (``Gauge.loop_length_cm``). Amounts are
rounded once, here (metres to the centimetre, grams to a tenth), and every reader prints those same numbers: the
text's "73.4 g" is the API's ``grams``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from ..defaults import DEFAULT_METRES_PER_100G

if TYPE_CHECKING:
    from .stitches import Gauge, KnitPattern

__all__ = ["NEEDLES", "WEIGHT_CLASSES", "Materials", "WeightClass", "materials", "needle_for", "weight_class_for",
           "yarn_estimate"]


@dataclass(frozen=True)
class WeightClass:
    """One row of the Craft Yarn Council's Standard Yarn Weight System: stockinette stitches per 10 cm (4 in) and
    the recommended needles (mm) for it."""

    number: int
    name: str
    types: str
    stitches_min: float
    stitches_max: float
    needle_min_mm: float
    needle_max_mm: float


#: Craft Yarn Council of America, "Standard Yarn Weight System" (YarnStandards.com, "Yarn Weight" table):
#: knit gauge ranges in stockinette stitch to 4 in / 10 cm and the recommended needle sizes in metric. Jumbo is
#: "6 sts and fewer" on "12.75 mm and larger" (its upper needle bound here is the largest needle in NEEDLES).
WEIGHT_CLASSES: tuple[WeightClass, ...] = (
    WeightClass(0, "Lace", "fingering, 10-count crochet thread", 33, 40, 1.5, 2.25),
    WeightClass(1, "Super Fine", "sock, fingering, baby", 27, 32, 2.25, 3.25),
    WeightClass(2, "Fine", "sport, baby", 23, 26, 3.25, 3.75),
    WeightClass(3, "Light", "DK, light worsted", 21, 24, 3.75, 4.5),
    WeightClass(4, "Medium", "worsted, afghan, aran", 16, 20, 4.5, 5.5),
    WeightClass(5, "Bulky", "chunky, craft, rug", 12, 15, 5.5, 8.0),
    WeightClass(6, "Super Bulky", "super bulky, roving", 7, 11, 8.0, 12.75),
    WeightClass(7, "Jumbo", "jumbo, roving", 0, 6, 12.75, 25.0),
)

#: Craft Yarn Council, "Knitting Needle Sizes" (YarnStandards.com): metric size (mm) → US size
NEEDLES: tuple[tuple[float, str], ...] = (
    (1.5, "000"), (1.75, "00"), (2.0, "0"), (2.25, "1"), (2.75, "2"), (3.25, "3"), (3.5, "4"), (3.75, "5"),
    (4.0, "6"), (4.5, "7"), (5.0, "8"), (5.5, "9"), (6.0, "10"), (6.5, "10½"), (8.0, "11"), (9.0, "13"),
    (10.0, "15"), (12.75, "17"), (15.0, "19"), (19.0, "35"), (25.0, "50"),
)

#: the notions every pattern of ours needs (markers are counted per pattern)
TAPESTRY_NEEDLE = "tapestry needle (to sew the seams and weave in the ends)"


def weight_class_for(stitches_per_10cm: float) -> WeightClass:
    """The weight class whose gauge range holds the stitches per 10 cm. The table's ranges overlap (23–24 sts is
    both Fine and Light) and leave gaps (26–27): the class whose range is nearest — by the distance to the range,
    then to its middle — is taken."""

    def distance(w: WeightClass) -> tuple[float, float]:
        outside = max(w.stitches_min - stitches_per_10cm, stitches_per_10cm - w.stitches_max, 0.0)
        return outside, abs(stitches_per_10cm - 0.5 * (w.stitches_min + w.stitches_max))

    return min(WEIGHT_CLASSES, key=distance)


def needle_for(stitches_per_10cm: float) -> tuple[float, str]:
    """The needle (mm, US) for a gauge: among the standard needles the weight class recommends, the one at the
    gauge's place in its range — the largest at the loosest gauge, the smallest at the tightest (a knitter goes
    up a size to get fewer stitches)."""
    w = weight_class_for(stitches_per_10cm)
    sizes = [n for n in NEEDLES if w.needle_min_mm <= n[0] <= w.needle_max_mm]
    span = w.stitches_max - w.stitches_min
    t = min(max((w.stitches_max - stitches_per_10cm) / span, 0.0), 1.0) if span else 0.5
    return sizes[int(round(t * (len(sizes) - 1)))]


def yarn_estimate(kp: KnitPattern, metres_per_100g: float = DEFAULT_METRES_PER_100G) -> dict[str, Any]:
    """Yarn length and weight per piece and in total, of a yarn of ``metres_per_100g`` (the API's ``yarn``;
    pieces numbered from 1 as in the text). Rounded once, here: metres to 2 places, grams to 1."""
    loop = kp.gauge.loop_length_cm()
    per_piece: dict[int, int] = {}
    for run in kp.runs:
        per_piece[run.piece] = per_piece.get(run.piece, 0) + sum(r.count for r in run.rows)

    def amounts(n: int) -> tuple[float, float]:
        metres = n * loop / 100
        return round(metres, 2), round(metres / metres_per_100g * 100, 1)

    pieces = []
    for p, n in sorted(per_piece.items()):
        m, g = amounts(n)
        pieces.append({"piece": p + 1, "stitches": n, "metres": m, "grams": g})
    total = sum(per_piece.values())
    m, g = amounts(total)
    return {"pieces": pieces, "stitches": total, "metres": m, "grams": g, "loop_length_cm": round(loop, 3),
            "metres_per_100g": metres_per_100g,
            "assumption": ("yarn per stitch from the gauge by Munden's dry-relaxed plain-knit relations "
                           "(courses/cm × loop = 5.0, wales/cm × loop = 3.8; Munden 1959), the same for every "
                           "texture; seams, tails and swatches not counted")}


@dataclass
class Materials:
    """What the pattern's MATERIALS section says (and the PDF prints): the yarn's weight class (Craft Yarn Council)
    from the gauge, how much of the chosen yarn, the needle, the notions."""

    weight_class: str  # "Light (DK, light worsted)"
    weight_number: int  # the class's number, 0–7
    metres: float
    grams: float
    metres_per_100g: float
    needle_mm: float
    needle_us: str
    notions: list[str] = field(default_factory=list)
    #: per piece (numbered from 1): stitches, metres, grams
    pieces: list[dict[str, Any]] = field(default_factory=list)

    @property
    def yards(self) -> int:
        return math.ceil(round(self.metres / 0.9144, 6))  # 1 yd = 0.9144 m exactly

    def lines(self) -> list[str]:
        """The materials as the pattern prints them."""
        return [f"Yarn: {self.weight_class} weight (CYC {self.weight_number}); about {self.metres:.0f} m "
                f"({self.yards} yd), {self.grams:g} g of a yarn of {self.metres_per_100g:g} m per 100 g.",
                f"Needles: {self.needle_mm:g} mm (US {self.needle_us}), or the size that gives the gauge.",
                *[f"Notions: {', '.join(self.notions)}."]]


def materials(kp: KnitPattern, metres_per_100g: float = DEFAULT_METRES_PER_100G, markers: int = 0,
              holders: int = 0, circular: bool = False) -> Materials:
    """The materials of a stitch graph knit in a yarn of ``metres_per_100g``; ``markers``: how many stitch
    markers the text places at once at most (one of them the start of the round), ``holders``: stitch holders,
    ``circular``: some part is worked in the round."""
    y = yarn_estimate(kp, metres_per_100g)
    w = weight_class_for(kp.gauge.stitches_per_10cm)
    mm, us = needle_for(kp.gauge.stitches_per_10cm)
    notions = []
    if circular:
        notions.append(f"a {mm:g} mm circular needle or double-pointed needles for the rounds")
    if markers:
        notions.append(f"{markers} stitch marker{'s' if markers > 1 else ''}")
    if holders:
        notions.append(f"{holders} stitch holder{'s' if holders > 1 else ''} (or waste yarn)")
    notions.append(TAPESTRY_NEEDLE)
    return Materials(weight_class=f"{w.name} ({w.types})", weight_number=w.number, metres=y["metres"],
                     grams=y["grams"], metres_per_100g=metres_per_100g, needle_mm=mm, needle_us=us, notions=notions,
                     pieces=y["pieces"])


def gauge_line(gauge: Gauge) -> str:
    """The gauge as a pattern states it (per 10 cm and per 4 in: the same square)."""
    return (f"{gauge.stitches_per_10cm:g} sts and {gauge.rows_per_10cm:g} rows = 10 cm (4 in) in stockinette stitch, "
            "after blocking. Take time to check your gauge.")
