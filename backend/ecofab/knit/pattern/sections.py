"""A pattern's sections as printed (a light module: the schemas read the kinds without importing the writer)."""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["SECTION_KINDS", "Section"]

#: the kinds of a pattern's sections, in the order a pattern prints them
SECTION_KINDS = ("materials", "gauge", "measurements", "abbreviations", "notes", "piece", "finishing")


@dataclass
class Section:
    """One section of the pattern as printed: its heading, its lines (each a paragraph or an instruction row) and
    its kind (one of :data:`SECTION_KINDS`; the PDF lays each kind out its own way)."""

    heading: str
    lines: list[str]
    kind: str
