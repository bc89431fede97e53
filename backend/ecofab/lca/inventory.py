"""Automated partial life-cycle inventory (seed section 3.2.2) of a parsed design.

``enrich`` fills LCA attributes: core and node from the known-IC table (read), die area from the package
body and the family ratio (inferred, marked so), never overwriting what the user gave. ``partial_lci``
makes the comparison's parts: ``Board`` (one part), ``NonICs`` (all passives, one part with their summed
footprint) and every other component, each with a carbon footprint interval where its information is
complete, else the attributes there are. ``footprint_estimate`` is the absolute estimate beside the
comparison, with a low–high range and a breakdown by category.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass, field
from typing import Any, cast

from .classify import CHIP_BODY_MM, passive_size
from .documents import FootprintCategoriesDoc, FootprintDoc
from .factors import (
    Interval,
    board_cf,
    die_bounds,
    die_ratio,
    ic_cf,
    ic_estimate,
    ic_per_mm2,
    known_ic,
    other_cf,
    package_body_range,
    passive_cf,
)
from .model import PASSIVE_CLASSES, Component, Design

__all__ = ["LciPart", "PartialLci", "enrich", "footprint_estimate", "module_parts", "nonics_cf", "partial_lci"]

USER = "user"


def enrich(design: Design, db: dict[str, Any]) -> Design:
    """Fill the LCA attributes of the design's parts in place (user-given values are kept).

    Parameters
    ----------
    design : Design
    db : dict
        The factor database (:func:`load_factors`).

    Returns
    -------
    Design
        The same design.
    """
    for c in design.parts:
        if c.cls != "ic":
            continue
        # inferred values follow the current factors: drop the old ones and infer again
        for key in list(c.inferred):
            c.attrs.pop(key, None)
            c.sources.pop(key, None)
        c.inferred.clear()
        entry = known_ic(db, c.mpn, c.value)
        if entry and entry.get("module") and c.sources.get("die_area_mm2") != USER:
            # a module is a small board with chips on it (partial_lci): its body is not one die
            for key in ("core", "node_nm"):
                if key in entry and c.sources.get(key) != USER:
                    c.attrs[key] = entry[key]
                    c.sources[key] = f"known-IC table: {entry['source']}"
            continue
        if entry:
            for key in ("core", "node_nm", "die_area_mm2"):
                if key in entry and c.sources.get(key) != USER:
                    c.attrs[key] = entry[key]
                    c.sources[key] = f"known-IC table: {entry['source']}"
                    c.inferred.discard(key)
        body, package = c.body_mm, c.package_norm
        if body is None and entry and entry.get("body_mm"):
            # a BOM row names the chip but draws no footprint: the table's package body (its data sheet's)
            body, package = tuple(entry["body_mm"]), entry.get("package", package)
        if c.sources.get("die_area_mm2") != USER and "die_area_mm2" not in c.attrs and body:
            r, family = die_ratio(db, package)
            c.attrs["die_area_mm2"] = round(body[0] * body[1] * r * r, 4)
            c.inferred.add("die_area_mm2")
            c.sources["die_area_mm2"] = (f"inferred: body {body[0]:g} × {body[1]:g} mm × r² "
                                         f"(r = {r:g} for {family})"
                                         # (a body other than the part's own came from the table's entry)
                                         + ("" if body == c.body_mm or entry is None
                                            else f"; package from the known-IC table: {entry['source']}"))
    return design


@dataclass
class LciPart:
    """A part of the comparison. ``cf`` (kg CO2e low, central, high) is set when its information is complete."""

    id: str
    kind: str  # "board", "nonics", "component"
    name: str
    cls: str
    attrs: dict[str, Any] = field(default_factory=dict)
    inferred: list[str] = field(default_factory=list)
    cf: Interval | None = None
    derivation: str = ""
    package_norm: str = ""
    body_area_mm2: float | None = None
    passives: dict[str, int] = field(default_factory=dict)  # NonICs: "resistor 0402" → count
    unit_cf: dict[str, Interval] = field(default_factory=dict)  # NonICs: footprint of one piece of each kind
    missing: list[str] = field(default_factory=list)
    pads: int = 0
    #: what the design calls the part (its MPN and value): a stock number on one board and the maker's part
    #: number on another can still name one chip (heuristics._same_chip)
    labels: tuple[str, ...] = ()
    #: ``cf`` is a wide estimate (an IC of unknown die or node, bounded by its package and pins), not a value
    estimate: bool = False
    #: an IC of known node: its die's footprint per mm² (kg CO2e, low and high, no package), for the die surplus
    die_kg_per_mm2: tuple[float, float] | None = None

    @property
    def quantity(self) -> int:
        """How many pieces the part stands for (NonICs: its passives)."""
        return sum(self.passives.values()) if self.kind == "nonics" else 1


@dataclass
class PartialLci:
    """A design's partial life-cycle inventory: the parts the comparison reads."""

    design: str
    parts: list[LciPart]

    def get(self, part_id: str) -> LciPart:
        for p in self.parts:
            if p.id == part_id:
                return p
        raise KeyError(part_id)


def _passive_key(c: Component) -> str:
    size = passive_size(c.package) or (c.package_norm if c.package_norm in CHIP_BODY_MM else "")
    if not size and c.body_mm:
        size = f"{c.body_mm[0]:g}x{c.body_mm[1]:g}mm"
    return f"{c.cls} {size or 'unknown size'}"


def _unit_cfs(db: dict[str, Any], comps: list[Component]) -> dict[str, Interval]:
    out: dict[str, Interval] = {}
    for c in comps:
        out.setdefault(_passive_key(c), passive_cf(db, c.cls, passive_size(c.package), c.body_mm)[0])
    return out


def nonics_cf(passives: dict[str, int], unit_cf: dict[str, Interval]) -> Interval:
    """The footprint of a multiset of passives.

    Parameters
    ----------
    passives : dict of str to int
        Passive key ("capacitor 0402") to count.
    unit_cf : dict of str to (low, central, high)
        Each key's footprint per piece, kg CO2e.

    Returns
    -------
    (low, central, high)
        kg CO2e.
    """
    return tuple(sum(n * unit_cf[k][i] for k, n in passives.items()) for i in range(3))  # type: ignore[return-value]


def _module(c: Component, db: dict[str, Any]) -> dict[str, Any] | None:
    """The known-IC table's description of a module, unless the user gave the part's footprint or die."""
    if c.cls != "ic" or c.attrs.get("carbon_kg") is not None or c.sources.get("die_area_mm2") == USER:
        return None
    entry = known_ic(db, c.mpn, c.value)
    return entry.get("module") if entry else None


def module_parts(c: Component, module: dict[str, Any], db: dict[str, Any]) -> list[LciPart]:
    """A module as the comparison's parts.

    Its board (the footprint's body, the table's or the default layer count), each chip the known-IC table lists
    (die from its package, like any IC) and the rest under its shield: its crystals (of a bounded size) and its
    passives and shield, known only by an upper bound (a footprint of (0, high/2, high)). Ids are ``"<ref>.board"``,
    ``"<ref>.<chip>"``, ``"<ref>.crystal<k>"`` and ``"<ref>.rest"``.

    Parameters
    ----------
    c : Component
        The module.
    module : dict
        Its known-IC table entry (its board size, layers, chips).
    db : dict
        The factor database.

    Returns
    -------
    list of LciPart
        Footprints kg CO2e.
    """
    f = db["factors"]["module"]
    label = c.mpn or c.value or c.package
    area = c.body_area_mm2 or 0.0
    layers = int(module.get("layers") or f["layers"])
    out = []
    board = LciPart(f"{c.ref}.board", "board", f"{c.ref} module board", "board",
                    attrs={"area_mm2": round(area, 2), "copper_layers": layers},
                    derivation=(f"the module's board: its {area:.0f} mm² footprint, {layers} layers "
                                f"({f['layers_source']})"))
    if area > 0:
        board.cf = board_cf(db, area, layers)[0]
    else:
        board.missing = ["area_mm2"]
    out.append(board)
    for chip in module.get("chips") or []:
        body = tuple(chip["body_mm"]) if chip.get("body_mm") else None
        attrs: dict[str, Any] = {k: chip[k] for k in ("node_nm",) if chip.get(k) is not None}
        inferred = []
        if body:
            r, family = die_ratio(db, chip.get("package", ""))
            attrs["die_area_mm2"] = round(body[0] * body[1] * r * r, 4)
            inferred.append("die_area_mm2")
        part = LciPart(f"{c.ref}.{chip.get('id', chip['name'])}", "component", f"{chip['name']} (in {c.ref})", "ic",
                       attrs=attrs,
                       inferred=inferred, package_norm=chip.get("package", ""),
                       body_area_mm2=body[0] * body[1] if body else None, labels=(chip["name"],),
                       derivation=f"a chip of the module ({module.get('source', 'known-IC table')})")
        if "die_area_mm2" in attrs and "node_nm" in attrs:
            part.cf, part.derivation = ic_cf(db, attrs["die_area_mm2"], float(attrs["node_nm"]))
        else:
            part.missing = [k for k in ("die_area_mm2", "node_nm") if k not in attrs]
        out.append(part)
    for k in range(int(module.get("crystals") or 0)):
        # its size is not published: only a bound, so it can be shown smaller than a crystal of known size
        # (named with the module: two boards' M1 of different modules must not cancel as "the same part")
        out.append(LciPart(f"{c.ref}.crystal{k + 1}", "component", f"crystal (in {c.ref}, {label})", "crystal",
                           attrs={"body_max_mm2": f["crystal_body_max_mm2"]}, missing=["body size"],
                           derivation=f"the module's crystal: at most {f['crystal_body_max_mm2']:g} mm² "
                                      f"({f['crystal_note']})"))
    cap = db["factors"]["passive_g_per_piece"]
    passive_high_kg = cap["capacitor"]["0402"] * cap["range"]["high"] / 1000.0
    high = (area / f["passive_area_mm2"] * passive_high_kg
            + (area / 100.0 * f["shield_kg_per_cm2_high"] if module.get("shielded") else 0.0))
    out.append(LciPart(f"{c.ref}.rest", "component", f"the rest of {c.ref} ({label}: passives, shield)", "module rest",
                       cf=(0.0, high / 2, high),
                       derivation=(f"known only by a bound: at most one passive per {f['passive_area_mm2']:g} mm² of "
                                   f"the {area:.0f} mm² module at the 0402 capacitor's high end"
                                   + (" and the shield" if module.get("shielded") else "") + "; its low end is 0")))
    return out


def partial_lci(design: Design, db: dict[str, Any]) -> PartialLci:
    """The comparison's parts of a design: the board, the passives pooled as NonICs, and the rest.

    Parameters
    ----------
    design : Design
        Enriched (call :func:`enrich` first).
    db : dict
        The factor database (:func:`load_factors`).

    Returns
    -------
    PartialLci
        Each part with its attributes and footprint interval, kg CO2e.
    """
    parts: list[LciPart] = []
    b = design.board
    if b.area_mm2 > 0:
        cf, how = board_cf(db, b.area_mm2, b.copper_layers)
        parts.append(LciPart("Board", "board", "Board", "board", attrs={"area_mm2": round(b.area_mm2, 2),
                             "copper_layers": b.copper_layers}, cf=cf, derivation=how))
    else:
        parts.append(LciPart("Board", "board", "Board", "board", attrs={"copper_layers": b.copper_layers},
                             missing=["area_mm2"]))
    passives = [c for c in design.parts if c.cls in PASSIVE_CLASSES]
    if passives:
        counts = dict(sorted(Counter(_passive_key(c) for c in passives).items()))
        units = _unit_cfs(db, passives)
        parts.append(LciPart("NonICs", "nonics", "NonICs", "passives", passives=counts, unit_cf=units,
                             cf=nonics_cf(counts, units),
                             derivation=f"{len(passives)} passives summed by type and size (DeltaLCA-code factors)"))
    for c in design.parts:
        if c.cls in PASSIVE_CLASSES:
            continue
        module = _module(c, db)
        if module:
            parts += module_parts(c, module, db)
            continue
        part = LciPart(c.ref, "component", c.mpn or c.value or c.package, c.cls, attrs=dict(c.attrs),
                       inferred=sorted(c.inferred), package_norm=c.package_norm, body_area_mm2=c.body_area_mm2,
                       pads=c.pad_count, labels=tuple(x for x in (c.mpn, c.value) if x))
        if c.attrs.get("carbon_kg") is not None:
            v = float(c.attrs["carbon_kg"])
            part.cf, part.derivation = (v, v, v), "carbon footprint given by the user"
        elif c.cls == "ic":
            die, node = c.attrs.get("die_area_mm2"), c.attrs.get("node_nm")
            if die is not None and node is not None:
                part.cf, part.derivation = ic_cf(db, float(die), float(node))
        if c.cls == "ic" and c.attrs.get("node_nm") is not None:
            per = ic_per_mm2(db, float(c.attrs["node_nm"]))
            part.die_kg_per_mm2 = (per[0], per[2])
        if c.cls == "ic" and part.cf is None:
            part.missing = [k for k in ("die_area_mm2", "node_nm") if c.attrs.get(k) is None]
            est = _ic_estimate(c, db, b.area_mm2)
            if est:
                part.cf, part.derivation = est
                part.estimate = True
        elif c.cls in ("diode", "led") and part.body_area_mm2 is None:
            part.missing = ["body size"]
        parts.append(part)
    return PartialLci(design.name, parts)


def _package_pins(package_norm: str) -> int:
    """Pins a normalised package name says: QFN-48 → 48, SOT-23-5 → 5, SOT-23 → 3 (a SOT's number is its name, its
    pins the suffix or three); 0 when it says none."""
    m = re.match(r"^([A-Z]+)-(\d+)(?:-(\d+))?", package_norm.upper())
    if not m:
        return 0
    if m.group(1) == "SOT":
        return int(m.group(3)) if m.group(3) else 3
    return int(m.group(2))


def _ic_estimate(c: Component, db: dict[str, Any], board_area_mm2: float = 0.0) -> tuple[Interval, str] | None:
    """The package bound (heuristics.HEURISTICS): an IC of unknown die or node gets a wide footprint interval — its
    die no smaller than its pins' bond pads and no larger than its package body (the footprint's, or the family's
    largest for its pins), an unknown node over every node — so it can pay (low end) or be paid for (high end) in
    the footprint sum. None when neither a body nor the package's pins are known."""
    body = c.body_area_mm2
    how = ""
    entry = known_ic(db, c.mpn, c.value) if body is None else None
    if entry and entry.get("body_mm"):
        body = float(entry["body_mm"][0]) * float(entry["body_mm"][1])
        how = f"; the package from the known-IC table ({entry['source']})"
    if body is None:
        rng = package_body_range(db, c.package_norm)
        if rng is not None:
            body, how = rng[1], f"; {rng[2]}"
        elif board_area_mm2:
            # nothing says the package: the die is still no larger than the board (a bound, far from the die)
            body, how = board_area_mm2, f"; no package known: at most the {board_area_mm2:.0f} mm² board"
        else:
            return None
    known_die = c.attrs.get("die_area_mm2") is not None and "die_area_mm2" not in c.inferred
    node = c.attrs.get("node_nm")
    if known_die:
        die = float(c.attrs["die_area_mm2"])
        lo = hi = mid = die
    else:
        pins = c.pad_count or _package_pins(c.package_norm)
        lo, _ = die_bounds(db, pins, body)
        hi = body
        mid = float(c.attrs.get("die_area_mm2") or body * 0.25)
    iv, derivation = ic_estimate(db, lo, hi, min(max(mid, lo), hi), None if node is None else float(node))
    return iv, derivation + how


def footprint_estimate(design: Design, db: dict[str, Any]) -> FootprintDoc:
    """The absolute carbon footprint of a design, in total and by category.

    Parts without complete information still count: an IC without a node takes the legacy-node range, one without
    a die area its package-only value; discretes and connectors take wide per-piece ranges.

    Parameters
    ----------
    design : Design
        Enriched.
    db : dict
        The factor database (:func:`load_factors`).

    Returns
    -------
    FootprintDoc
        ``total_kg`` and ``by_category_kg`` as (low, central, high) kg CO2e, what it leaves out, the factors'
        version.
    """
    cats = {k: [0.0, 0.0, 0.0] for k in ("board", "ics", "passives", "other")}
    partial = []

    def add(cat: str, iv: Interval) -> None:
        for k in range(3):
            cats[cat][k] += iv[k]

    b = design.board
    if b.area_mm2 > 0:
        add("board", board_cf(db, b.area_mm2, b.copper_layers)[0])
    else:
        partial.append("Board (no outline)")
    for c in design.parts:
        module = _module(c, db)
        if c.cls in PASSIVE_CLASSES:
            add("passives", passive_cf(db, c.cls, passive_size(c.package), c.body_mm)[0])
        elif module:
            for mp in module_parts(c, module, db):
                if mp.cf:
                    add("board" if mp.kind == "board" else "ics" if mp.cls == "ic" else "other", mp.cf)
                else:
                    ic = db["factors"]["ic"]["package_kg"]
                    add("ics", (ic["low"], ic["central"], ic["high"]))
                    partial.append(f"{mp.id} (no die area: package only)")
        elif c.cls == "ic":
            die = c.attrs.get("die_area_mm2")
            node = c.attrs.get("node_nm")
            if die is None:
                partial.append(f"{c.ref} (no die area: package only)")
                ic = db["factors"]["ic"]["package_kg"]
                add("ics", (ic["low"], ic["central"], ic["high"]))
            else:
                if node is None or "die_area_mm2" in c.inferred:
                    partial.append(f"{c.ref} ({'node unknown' if node is None else 'die area inferred'})")
                add("ics", ic_cf(db, float(die), None if node is None else float(node))[0])
        else:
            add("other", other_cf(db, c.cls)[0])
    total = [sum(cats[k][i] for k in cats) for i in range(3)]
    return {"total_kg": [round(v, 4) for v in total],
            "by_category_kg": cast(FootprintCategoriesDoc, {k: [round(x, 4) for x in v] for k, v in cats.items()}),
            "partial": partial, "factors_version": db["factors"]["version"]}
