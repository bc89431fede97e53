"""Lengths the way a sewist reads them, in inches or centimetres (no dependencies: the cores' messages and the
renderers share it). Every length is computed in inches; a unit only changes how it is printed and which ruler
grid the printed plan cuts on (``printed.py``)."""

from __future__ import annotations

from typing import Literal

from .tolerances import LENGTH_TIE_IN, ON_GRID_EPS

__all__ = ["CM_PER_IN", "UNITS", "Units", "default_seam_allowance_in", "fine_in", "fraction_in", "grid_words",
           "length", "print_grid_in", "seam_length"]

Units = Literal["in", "cm"]
UNITS: tuple[Units, ...] = ("in", "cm")
CM_PER_IN = 2.54
#: the finest marking a quilting ruler's lines show: 1/8 inch; a metric ruler's 0.5 cm (its millimetre ticks are
#: for reading, not for cutting along)
PRINT_GRID: dict[str, float] = {"in": 0.125, "cm": 0.5 / CM_PER_IN}


def fraction_in(value: float, denominator: int = 8) -> str:
    """Inches the way a sewist writes them: ``3 3/8"``, ``1/4"``, ``12"``.

    Parameters
    ----------
    value : float
        Inches.
    denominator : int
        Rounded to this fraction of an inch (8: the nearest 1/8).

    Returns
    -------
    str
    """
    parts = round(value * denominator)
    whole, rest = divmod(parts, denominator)
    if rest == 0:
        return f'{whole}"'
    num, den = rest, denominator
    while num % 2 == 0:
        num, den = num // 2, den // 2
    return f'{whole} {num}/{den}"' if whole else f'{num}/{den}"'


def fine_in(value: float, than: float) -> str:
    """A length to the 1/8 inch, or to the 1/16 where the 1/8 would make it read the same as another.

    So that "reach 9 1/16", short of the 9 1/8" side" never reads as "reach 9 1/8", short of the 9 1/8" side".

    Parameters
    ----------
    value, than : float
        Inches: the length written, and the one it must not be confused with.

    Returns
    -------
    str
    """
    text = fraction_in(value)
    return fraction_in(value, 16) if text == fraction_in(than) and abs(value - than) > LENGTH_TIE_IN else text


def print_grid_in(units: str) -> float:
    """The printed plan's cutting grid.

    Parameters
    ----------
    units : {"in", "cm"}

    Returns
    -------
    float
        Inches: 1/8 in, or 0.5 cm.
    """
    return PRINT_GRID[units]


def length(value_in: float, units: str) -> str:
    """A length as the unit's ruler reads it: ``3 3/8"``, or ``8.5 cm`` (to the 0.5 cm).

    Parameters
    ----------
    value_in : float
        Inches.
    units : {"in", "cm"}

    Returns
    -------
    str
    """
    if units == "in":
        return fraction_in(value_in)
    halves = round(value_in * CM_PER_IN * 2)
    return f"{halves / 2:g} cm"


def seam_length(value_in: float, units: str) -> str:
    """A seam allowance as written: ``1/4"``, or centimetres to the half millimetre (``0.75 cm``).

    It is set on the machine's foot or throat plate, not cut along a ruler line.

    Parameters
    ----------
    value_in : float
        Inches.
    units : {"in", "cm"}

    Returns
    -------
    str
    """
    if units == "in":
        on_eighths = abs(value_in * 8 - round(value_in * 8)) <= ON_GRID_EPS
        return fraction_in(value_in) if on_eighths else fraction_in(value_in, 16)
    return f"{round(value_in * CM_PER_IN * 20) / 20:g} cm"


def default_seam_allowance_in(units: str) -> float:
    """The default seam allowance of a unit.

    Parameters
    ----------
    units : {"in", "cm"}

    Returns
    -------
    float
        Inches: 1/4 in, or 0.75 cm held on the 1/200 in grid (``constants.METRIC_SEAM_ALLOWANCE_IN``).
    """
    from .constants import METRIC_SEAM_ALLOWANCE_IN, SEAM_ALLOWANCE_IN

    return METRIC_SEAM_ALLOWANCE_IN if units == "cm" else SEAM_ALLOWANCE_IN


def grid_words(units: str) -> str:
    """The printed plan's cutting grid in words.

    Parameters
    ----------
    units : {"in", "cm"}

    Returns
    -------
    str
        "1/8 inch" or "half centimetre".
    """
    return "1/8 inch" if units == "in" else "half centimetre"
