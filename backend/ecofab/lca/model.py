"""The DeltaLCA domain: a parsed design (board + components) and its partial life-cycle inventory.

Lengths are millimetres, areas mm², masses grams, carbon footprints kg CO2e.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

__all__ = ["COMPONENT_CLASSES", "Board", "Component", "Design", "DesignFileError"]

ComponentClass = Literal["ic", "resistor", "capacitor", "inductor", "ferrite", "fuse", "diode", "led", "transistor",
                         "connector", "crystal", "electromechanical", "mechanical", "unknown"]
COMPONENT_CLASSES: tuple[str, ...] = ("ic", "resistor", "capacitor", "inductor", "ferrite", "fuse", "diode", "led",
                                      "transistor", "connector", "crystal", "electromechanical", "mechanical",
                                      "unknown")
#: passives are summed into one NonICs part; a chip fuse is a passive chip (a resistive element) of its size
PASSIVE_CLASSES = frozenset({"resistor", "capacitor", "inductor", "ferrite", "fuse"})


class DesignFileError(ValueError):
    """A design file that cannot be read: the message names the file, the place and what to do."""

    def __init__(self, message: str, *, file: str = "", line: int | None = None) -> None:
        super().__init__(message)
        self.file, self.line = file, line


@dataclass
class Component:
    """One placed part of a design.

    Attributes
    ----------
    ref : str
        Reference designator (``U3``).
    package : str
        The footprint / package name as the file has it.
    package_norm : str
        Normalised package (``0402``, ``SOT-23``, ``QFN-48 7x7``), or "" when unknown.
    pad_count : int
        Pads of the footprint.
    body_mm : (width, height) or None
        Body size from the footprint geometry (fab / courtyard / documentation layer), mm.
    cls : str
        One of :data:`COMPONENT_CLASSES`; "mechanical" parts (fiducials, test points, logos, holes,
        frames) are excluded from the inventory.
    attrs : dict
        LCA attributes: ``die_area_mm2``, ``node_nm``, ``core``, ``mass_g``, ``carbon_kg`` …
    inferred : set of str
        The names in ``attrs`` that were inferred rather than read or given by the user.
    """

    ref: str
    value: str = ""
    package: str = ""
    package_norm: str = ""
    pad_count: int = 0
    body_mm: tuple[float, float] | None = None
    mpn: str = ""
    manufacturer: str = ""
    layer: str = "top"
    #: placement on the board (mm, y up, as the outline), for drawing the board
    x_mm: float | None = None
    y_mm: float | None = None
    rotation_deg: float = 0.0
    cls: str = "unknown"
    excluded: str = ""  # why the part is not in the inventory ("" when it is)
    attrs: dict[str, Any] = field(default_factory=dict)
    inferred: set[str] = field(default_factory=set)
    sources: dict[str, str] = field(default_factory=dict)

    @property
    def body_area_mm2(self) -> float | None:
        return self.body_mm[0] * self.body_mm[1] if self.body_mm else None

    def to_dict(self) -> dict[str, Any]:
        return {"ref": self.ref, "value": self.value, "package": self.package, "package_norm": self.package_norm,
                "pad_count": self.pad_count, "body_mm": list(self.body_mm) if self.body_mm else None,
                "mpn": self.mpn, "manufacturer": self.manufacturer, "layer": self.layer, "x_mm": self.x_mm,
                "y_mm": self.y_mm, "rotation_deg": self.rotation_deg, "cls": self.cls,
                "excluded": self.excluded, "attrs": dict(self.attrs), "inferred": sorted(self.inferred),
                "sources": dict(self.sources)}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Component:
        return cls(ref=d["ref"], value=d.get("value", ""), package=d.get("package", ""),
                   package_norm=d.get("package_norm", ""), pad_count=int(d.get("pad_count", 0)),
                   body_mm=tuple(d["body_mm"]) if d.get("body_mm") else None, mpn=d.get("mpn", ""),
                   manufacturer=d.get("manufacturer", ""), layer=d.get("layer", "top"), x_mm=d.get("x_mm"),
                   y_mm=d.get("y_mm"), rotation_deg=float(d.get("rotation_deg", 0.0)), cls=d.get("cls", "unknown"),
                   excluded=d.get("excluded", ""), attrs=dict(d.get("attrs", {})),
                   inferred=set(d.get("inferred", [])), sources=dict(d.get("sources", {})))


@dataclass
class Board:
    """The bare board: outline (one or more closed polygons, mm), area, copper layers, thickness."""

    width_mm: float = 0.0
    height_mm: float = 0.0
    area_mm2: float = 0.0
    copper_layers: int = 2
    thickness_mm: float | None = None
    outline: list[list[tuple[float, float]]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {"width_mm": round(self.width_mm, 4), "height_mm": round(self.height_mm, 4),
                "area_mm2": round(self.area_mm2, 4), "copper_layers": self.copper_layers,
                "thickness_mm": self.thickness_mm,
                "outline": [[[round(x, 4), round(y, 4)] for x, y in loop] for loop in self.outline],
                "notes": list(self.notes)}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Board:
        return cls(width_mm=d["width_mm"], height_mm=d["height_mm"], area_mm2=d["area_mm2"],
                   copper_layers=d["copper_layers"], thickness_mm=d.get("thickness_mm"),
                   outline=[[tuple(p) for p in loop] for loop in d.get("outline", [])], notes=list(d.get("notes", [])))


@dataclass
class Design:
    """A parsed design: the board, the components, and what reading it warned of."""

    name: str
    source_format: str  # "eagle", "kicad", "bom"
    board: Board
    components: list[Component]
    warnings: list[str] = field(default_factory=list)

    @property
    def parts(self) -> list[Component]:
        """Components that are in the inventory (not excluded)."""
        return [c for c in self.components if not c.excluded]

    def counts_by_class(self) -> dict[str, int]:
        counts = {k: 0 for k in COMPONENT_CLASSES}
        for c in self.parts:
            counts[c.cls] = counts.get(c.cls, 0) + 1
        counts["excluded"] = sum(1 for c in self.components if c.excluded)
        return counts

    def get(self, ref: str) -> Component:
        for c in self.components:
            if c.ref == ref:
                return c
        raise KeyError(ref)

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "source_format": self.source_format, "board": self.board.to_dict(),
                "components": [c.to_dict() for c in self.components], "warnings": list(self.warnings),
                "counts_by_class": self.counts_by_class()}

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Design:
        return cls(name=d["name"], source_format=d["source_format"], board=Board.from_dict(d["board"]),
                   components=[Component.from_dict(c) for c in d["components"]], warnings=list(d.get("warnings", [])))
