"""Heuristics of seed section 3.2.3: cancelling identical parts, then edges "a has the larger footprint".

Cancellation (heuristics 1–3): same-type passives of the same size (counted out of both NonICs parts),
chips with the same core (differing only in package), the same MPN, and non-IC parts of the same class and
package with bodies within the tolerance ("equivalent process"). Edges: die size (4), process node (5),
diode size (6), package size of same-type passives (1, as dominance of what is left of NonICs), plus the
bare boards by area × layers and other same-class parts by package size. Two edges between the same pair
that disagree are both removed (the paper's conflict rule); the conflict is kept for explanations.
"""

from __future__ import annotations

import math
import re
from collections import Counter
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from .inventory import LciPart, nonics_cf
from .tolerances import AREA_EPS_MM2

__all__ = ["HEURISTICS", "MAX_TOLERANCE", "TOLERANCE", "Cancelled", "Conflict", "Edge", "Pool", "cancel_identical",
           "heuristic_edges", "heuristic_pools", "part_stem", "passive_match", "passives_dominate"]

#: the default relative difference below which two sizes count as equal (no edge; "equivalent" for cancellation).
#: The one definition: a comparison's ``tolerance`` (API, CLI, page) defaults to it.
TOLERANCE = 0.10
#: the largest tolerance a comparison may ask for (beyond it "equivalent" would pair parts twice each other's size)
MAX_TOLERANCE = 0.5

#: every heuristic by the name its edges and cancellations carry, with where it comes from (the PDF's sources and
#: the page's legend). "seed" is the thesis chapter 3 (DeltaLCA, Zhang et al., IMWUT 2024, section 3.2.3).
HEURISTICS: dict[str, str] = {
    "same-size passives": "seed 3.2.3 heuristic 1 (identical passives cancel)",
    "same core": "seed 3.2.3 heuristic 2 (the same silicon in another package)",
    "same part": "seed 3.2.3 (identical parts cancel)",
    "same chip, other part number": "ecofab: one chip named by a stock number and by its maker's part number",
    "same family": "ecofab: ICs whose part numbers share a stem before the ordering suffix (-AU, -MU, -3.3) are one "
                   "die in another package or grade; ACT counts a package alike whatever its size",
    "equivalent process": "seed 3.2.3 heuristic 3 (same node and die size, or same-class parts of one size)",
    "same board size": "ecofab: equal area x copper layers",
    "die size": "seed 3.2.3 heuristic 4 (a larger die at the same or a more advanced node)",
    "process node": "seed 3.2.3 heuristic 5 (a more advanced node takes more steps per area)",
    "diode size": "seed 3.2.3 heuristic 6",
    "passive package size": "seed 3.2.3 heuristic 1, extended to larger sizes of the same type",
    "pooled passives": "ecofab: the passives left after same-type size matching are paid for by the footprint sum "
                       "(A's left at their low ends, B's at their high ends)",
    "board size": "ecofab: bare boards by area x copper layers (one per-layer board factor for both)",
    "bare-board surplus": "ecofab: the larger board's surplus area x layers at the lowest per-layer board factor "
                          "(ACT-PCB) pays for the other design's parts in the footprint sum",
    "die surplus": "ecofab: a larger die at the same or a more advanced node: the die-area difference at the "
                   "smaller chip's lowest per-area factor (ACT logic model) pays into the footprint sum",
    "die against a discrete": "ecofab: a discrete's die is at most its body",
    "crystal package size": "ecofab: same-class package size (seed heuristic 1 carried to crystals); a module crystal "
                            "known by its upper bound",
    "transistor package size": "ecofab: same-class package size (seed heuristic 1 carried to transistors)",
    "connector package size": "ecofab: same-class package size (seed heuristic 1 carried to connectors)",
    "electromechanical package size": "ecofab: same-class package size (seed heuristic 1 carried to switches and "
                                      "relays)",
    "header pins": "ecofab: pin headers of one pitch by their summed pins",
    "package bound": "ecofab: an IC's die is no larger than its package body, and no smaller than its pins' bond pads "
                     "need (data/packages.json)",
}


@dataclass(frozen=True)
class Edge:
    """``a`` (design A) and ``b`` (design B); ``direction`` +1: a's footprint is larger, -1: b's."""

    a: str
    b: str
    direction: int
    heuristic: str
    reason: str
    #: a lower bound (kg CO2e) on the larger part's footprint minus the smaller's, paid into the footprint sum
    #: (eq. 3.4) when the edge is used: positive is a surplus (a larger board), negative a deficit still to pay
    #: (passives left over on the smaller side). 0: the edge says only "at least as large".
    balance_kg: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"a": self.a, "b": self.b, "direction": "A>B" if self.direction > 0 else "B>A",
                "heuristic": self.heuristic, "reason": self.reason, "balance_kg": round(self.balance_kg, 6)}


@dataclass(frozen=True)
class Pool:
    """Parts whose footprint is proportional to one measure, so sums compare: any set of A's parts whose
    measures add up to at least those of a set of B's parts covers them (and the other way round).

    ``a`` / ``b``: part id → measure, in ``unit``. The one pool drawn today: pin headers of one pitch, strips
    of identical pin positions (material ∝ pins).
    """

    name: str
    unit: str
    a: dict[str, float]
    b: dict[str, float]
    why: str

    def reason(self, x_ids: list[str], y_ids: list[str], x: str) -> str:
        mx, my = (self.a, self.b) if x == "A" else (self.b, self.a)
        y = "B" if x == "A" else "A"
        return (f"{x}'s {', '.join(x_ids)} ({sum(mx[i] for i in x_ids):g} {self.unit}) against {y}'s "
                f"{', '.join(y_ids)} ({sum(my[i] for i in y_ids):g} {self.unit}): {self.why}")


@dataclass(frozen=True)
class Cancelled:
    """A pair of parts cancelled as identical, with the heuristic and its reason."""

    a: str
    b: str
    heuristic: str
    reason: str

    def to_dict(self) -> dict[str, Any]:
        return {"a": self.a, "b": self.b, "heuristic": self.heuristic, "reason": self.reason}


@dataclass(frozen=True)
class Conflict:
    """A pair whose heuristic edges point both ways: both left out."""

    a: str
    b: str
    edges: tuple[Edge, ...]

    def to_dict(self) -> dict[str, Any]:
        return {"a": self.a, "b": self.b, "edges": [e.to_dict() for e in self.edges]}


def _bigger(x: float, y: float, tol: float) -> bool:
    return x > y * (1 + tol)


def _same(x: float | None, y: float | None, tol: float) -> bool:
    return x is not None and y is not None and abs(x - y) <= tol * max(x, y)


@lru_cache(maxsize=65536)
def _norm(s: str) -> str:
    return "".join(ch for ch in s.upper() if ch.isalnum())


def _identical(a: LciPart, b: LciPart, tol: float, loose: bool = True) -> tuple[str, str] | None:
    """Why ``a`` and ``b`` are the same part, or None. ``loose=False`` asks for an identity (same board size,
    core, part or chip); ``loose=True`` also accepts parts of one class whose sizes are within the tolerance."""
    if a.kind == "board" and b.kind == "board":
        # bare boards of equal area × copper layers (within the tolerance) have the same footprint: without this a
        # board compared with itself stayed unmatched and "equal" could never be reached
        sa, sb = _board_size(a), _board_size(b)
        # "the same" is exactly "neither is the larger" of the board-size edge below, so no pair is both
        if sa is not None and sb is not None and not _bigger(sa, sb, tol) and not _bigger(sb, sa, tol):
            return "same board size", (f"board A {a.attrs['area_mm2']:.0f} mm² × {a.attrs['copper_layers']} layers "
                                       f"and board B {b.attrs['area_mm2']:.0f} mm² × {b.attrs['copper_layers']} "
                                       f"layers are within {tol:.0%} of each other")
        return None
    if a.kind != "component" or b.kind != "component" or a.cls != b.cls:
        return None
    if a.cls == "ic":
        ca, cb = a.attrs.get("core"), b.attrs.get("core")
        if ca and cb and _norm(str(ca)) == _norm(str(cb)):
            return "same core", (f"both are {ca} (the same silicon in {a.package_norm or '?'} and "
                                 f"{b.package_norm or '?'})")
        if _norm(a.name) and _norm(a.name) == _norm(b.name) and a.package_norm == b.package_norm:
            return "same part", f"both are {a.name} in {a.package_norm or 'the same package'}"
        same = _same_chip(a, b, tol)
        if same:
            return "same chip, other part number", same
        family = _same_family(a, b)
        if family:
            return "same family", family
        if not loose:
            return None
        na, nb = a.attrs.get("node_nm"), b.attrs.get("node_nm")
        if na is not None and na == nb and _same(a.attrs.get("die_area_mm2"), b.attrs.get("die_area_mm2"), tol):
            return "equivalent process", (f"same {na:g} nm node and the same die size "
                                          f"({a.attrs['die_area_mm2']:.2f} / {b.attrs['die_area_mm2']:.2f} mm²)")
        return None
    if _norm(a.name) and _norm(a.name) == _norm(b.name) and a.package_norm == b.package_norm:
        return "same part", f"both are {a.name} in {a.package_norm or 'the same package'}"
    if not loose:
        return None
    # the package-size heuristics below draw no edge between sizes within the tolerance: such parts of one class
    # are the same as far as the method can tell (a 9-pad and a 3-pad footprint of one barrel jack size)
    if _same(a.body_area_mm2, b.body_area_mm2, tol):
        pkg = (f"{a.package_norm}" if a.package_norm and a.package_norm == b.package_norm
               else f"{a.package_norm or f'{a.pads}-pad'} and {b.package_norm or f'{b.pads}-pad'} packages")
        return "equivalent process", (f"A's {a.id} and B's {b.id} are both {a.cls}s ({pkg}) of sizes within "
                                      f"{tol:.0%} of each other: {a.body_area_mm2:.1f} and {b.body_area_mm2:.1f} mm²")
    return None


def _identities(p: LciPart) -> list[str]:
    """The part's names that can identify a chip: its MPN, value and known core, as letters and digits only,
    at least 4 long with both a letter and a digit ("32U4", "ATMEGA32U4"; not "3V3", "LDO" or "0603")."""
    out = []
    for text in (*p.labels, p.name, str(p.attrs.get("core") or "")):
        n = _norm(text)
        if len(n) >= 4 and any(ch.isdigit() for ch in n) and any(ch.isalpha() for ch in n):
            out.append(n)
    return out


def _same_chip(a: LciPart, b: LciPart, tol: float) -> str | None:
    """One chip under two part numbers (a maker's stock number on one board, the vendor's on the other): the same
    package, a body of the same size, and one's name contained in the other's ("32U4" in "ATMEGA32U4"). The
    reason names both parts, so the user can check the candidate."""
    if not (a.package_norm and a.package_norm == b.package_norm and _same(a.body_area_mm2, b.body_area_mm2, tol)):
        return None
    for x in _identities(a):
        for y in _identities(b):
            if x != y and (x in y or y in x):
                short, long_ = (x, y) if len(x) < len(y) else (y, x)
                return (f"A's {a.id} ({', '.join(a.labels) or a.name}) and B's {b.id} ({', '.join(b.labels) or b.name})"
                        f" name one chip — {short} is in {long_} — in the same {a.package_norm} package of the same "
                        f"size ({a.body_area_mm2:.1f} / {b.body_area_mm2:.1f} mm²)")
    return None


_STEM_SPLIT = re.compile(r"[-/#,()\s.]")


@lru_cache(maxsize=65536)
def part_stem(text: str) -> str:
    """A part number's stem: what comes before its first separator, letters and digits only.

    Parameters
    ----------
    text : str
        An MPN or value ("ATmega328P-AU", "LM1117-3.3").

    Returns
    -------
    str
        "ATMEGA328P", "LM1117"; "" unless at least 5 long with both letters and digits (a value like "10k" or
        "LDO").
    """
    head = _norm(_STEM_SPLIT.split(text.strip(), maxsplit=1)[0])
    return head if len(head) >= 5 and any(c.isdigit() for c in head) and any(c.isalpha() for c in head) else ""


_MODEL_SUFFIX = re.compile(r"^[A-Z]\d")


def _ordering_suffix(text: str) -> bool:
    """Whether what follows the stem is an ordering code (-AU, -MU, -3.3, -7-F, -QFAA, or nothing) rather than a
    model (-C3, -S3 of ESP32-C3, ESP32-S3: a letter and a digit, which is also how a grade like -Q1 starts — left
    out)."""
    parts = _STEM_SPLIT.split(text.strip().upper(), maxsplit=1)
    return len(parts) == 1 or not _MODEL_SUFFIX.match(parts[1])


def _same_family(a: LciPart, b: LciPart) -> str | None:
    """Two ICs whose part numbers share a stem and differ only after it: the maker's ordering code for the package,
    temperature grade or output voltage (ATmega328P-AU / -MU, LM1117-3.3 / -5.0) — one die. Only for ICs: ACT counts
    an IC's package as one amount whatever its size, while a discrete in a larger package is more material."""
    ca, cb = a.attrs.get("core"), b.attrs.get("core")
    if ca and cb and _norm(str(ca)) != _norm(str(cb)):
        return None  # the known-IC table names two chips (ESP32 and ESP32-C3 share the stem "ESP32")
    sa = {part_stem(x): x for x in (*a.labels, a.name) if part_stem(x) and _ordering_suffix(x)}
    sb = {part_stem(x): x for x in (*b.labels, b.name) if part_stem(x) and _ordering_suffix(x)}
    for stem in sorted(set(sa) & set(sb)):
        return (f"A's {a.id} ({sa[stem]}) and B's {b.id} ({sb[stem]}) are one part family, {stem}: the same die in "
                f"{a.package_norm or 'one package'} and {b.package_norm or 'another'}")
    return None


def _board_size(p: LciPart) -> float | None:
    """Area × copper layers (mm²), or None when the area is not known."""
    area, layers = p.attrs.get("area_mm2"), p.attrs.get("copper_layers")
    return None if area is None or not layers else float(area) * int(layers)


def cancel_identical(parts_a: list[LciPart], parts_b: list[LciPart], tol: float = TOLERANCE
                     ) -> tuple[list[LciPart], list[LciPart], list[Cancelled]]:
    """Remove the parts both designs have.

    Passives cancel piece by piece (type and size); a NonICs part left empty on one side is cancelled.

    Parameters
    ----------
    parts_a, parts_b : list of LciPart
    tol : float
        The relative size difference below which two parts count as the same size.

    Returns
    -------
    left_a, left_b : list of LciPart
        What is left of each.
    cancelled : list of Cancelled
        The cancelled pairs, with the heuristic and reason.
    """
    left_a, left_b, cancelled = list(parts_a), list(parts_b), []
    na = next((p for p in left_a if p.kind == "nonics"), None)
    nb = next((p for p in left_b if p.kind == "nonics"), None)
    if na and nb:
        ca, cb = Counter(na.passives), Counter(nb.passives)
        common = ca & cb
        if common:
            ra, rb = ca - common, cb - common
            n = sum(common.values())
            kinds = ", ".join(f"{v} × {k}" for k, v in sorted(common.items()))
            cancelled.append(Cancelled("NonICs", "NonICs", "same-size passives", f"{n} passives on both: {kinds}"))
            for side, part, rest in (("a", na, ra), ("b", nb, rb)):
                target = left_a if side == "a" else left_b
                idx = target.index(part)
                if rest:
                    residual = dict(sorted(rest.items()))
                    target[idx] = LciPart(part.id, "nonics", "NonICs (not cancelled)", "passives",
                                          passives=residual, unit_cf=part.unit_cf,
                                          cf=nonics_cf(residual, part.unit_cf),
                                          derivation=f"{sum(rest.values())} passives left after cancelling {n}")
                else:
                    target.pop(idx)
    used_a: set[str] = set()
    # identities first, so a part is not spent on a merely equivalent one while its twin is on the other board
    for loose in (False, True):
        for b in list(left_b):
            for a in left_a:
                if a.id in used_a:
                    continue
                why = _identical(a, b, tol, loose)
                if why:
                    cancelled.append(Cancelled(a.id, b.id, *why))
                    used_a.add(a.id)
                    left_b.remove(b)
                    break
    left_a = [a for a in left_a if a.id not in used_a]
    return left_a, left_b, cancelled


def passives_dominate(x: dict[str, int], y: dict[str, int]) -> bool:
    """Whether every passive of ``y`` can be matched to a distinct passive of ``x`` of its type and size or larger.

    Heuristic 1 extended from equal to larger sizes; sizes compare by chip body area.

    Parameters
    ----------
    x, y : dict of str to int
        Passive key ("capacitor 0402") to count.

    Returns
    -------
    bool
    """
    area = _passive_area
    if not y:
        return False
    by_type: dict[str, list[tuple[float, int]]] = {}
    for key, n in x.items():
        a = area(key)
        if a is None:
            continue
        by_type.setdefault(key.split(" ", 1)[0], []).append((a, n))
    for kind in {k.split(" ", 1)[0] for k in y}:
        need = sorted(((area(k), n) for k, n in y.items() if k.startswith(kind + " ")), reverse=True)
        if any(a is None for a, _ in need):
            return False
        have = sorted(by_type.get(kind, []), reverse=True)
        # greedy from the largest: a B passive takes the largest free A passive (optimal for this order)
        supply = [[a, n] for a, n in have]
        for a_need, n_need in need:
            while n_need:
                big = next((s for s in supply if s[1] > 0 and s[0] >= a_need - AREA_EPS_MM2), None)  # type: ignore[operator]
                if big is None:
                    return False
                take = min(big[1], n_need)
                big[1] -= take
                n_need -= take  # type: ignore[assignment]
    return True


def _passive_area(key: str) -> float | None:
    """A passive's chip body area (mm²) from its pool key ("<type> <size>": an EIA size or "<w>x<h>mm")."""
    from .classify import CHIP_BODY_MM

    size = key.split(" ", 1)[1]
    if size in CHIP_BODY_MM:
        return CHIP_BODY_MM[size][0] * CHIP_BODY_MM[size][1]
    if size.endswith("mm") and "x" in size:
        w, h = size[:-2].split("x")
        return float(w) * float(h)
    return None


def passive_match(x: LciPart, y: LciPart) -> tuple[int, dict[str, int], dict[str, int], float]:
    """Match ``y``'s passives (NonICs) to distinct passives of ``x`` of the same type and at least their size.

    Heuristic 1: largest first, each to the smallest that fits, and only where the match pays — a B piece at its
    high end must cost more than the A piece it takes at its low end.

    Parameters
    ----------
    x, y : LciPart
        The two NonICs parts.

    Returns
    -------
    matched : int
        Pieces matched.
    x_left, y_left : dict of str to int
        The passives of each left unmatched.
    balance : float
        x's left at their low ends minus y's left at their high ends, kg CO2e: a lower bound on x's passives minus
        y's, on the heuristic's own assumption that a larger passive of a type is the larger footprint.
    """
    supply: list[list[Any]] = []  # [type, area, key, count]
    for key, n in x.passives.items():
        area = _passive_area(key)
        if area is not None and n > 0:
            supply.append([key.split(" ", 1)[0], area, key, n])
    supply.sort(key=lambda s: s[1])
    left_x, left_y = dict(x.passives), dict(y.passives)
    matched = 0
    need = sorted(((k, _passive_area(k), n) for k, n in y.passives.items()), key=lambda t: -(t[1] or -1.0))
    for key, area, n in need:
        if area is None:
            continue
        kind = key.split(" ", 1)[0]
        hi = y.unit_cf[key][2] if key in y.unit_cf else 0.0
        for s in supply:
            if not n:
                break
            if s[0] != kind or s[3] <= 0 or s[1] < area - AREA_EPS_MM2:
                continue
            if x.unit_cf.get(s[2], (0.0, 0.0, 0.0))[0] > hi:
                continue  # paying for it in the footprint sum costs less than spending this piece on it
            take = min(s[3], n)
            s[3] -= take
            n -= take
            matched += take
            left_x[s[2]] -= take
            left_y[key] -= take
    left_x = {k: v for k, v in left_x.items() if v > 0}
    left_y = {k: v for k, v in left_y.items() if v > 0}
    balance = (sum(x.unit_cf[k][0] * v for k, v in left_x.items() if k in x.unit_cf)
               - sum(y.unit_cf[k][2] * v if k in y.unit_cf else math.inf for k, v in left_y.items()))
    return matched, left_x, left_y, balance


def _count(d: dict[str, int]) -> str:
    return ", ".join(f"{v} × {k}" for k, v in sorted(d.items())) or "none"


_DISCRETES = frozenset({"transistor", "diode", "led"})
_HEADER = re.compile(r"^header (\d+)x(\d+) P([\d.]+)$")


def heuristic_pools(parts_a: list[LciPart], parts_b: list[LciPart]) -> list[Pool]:
    """Pools of parts on both sides whose sums compare (see :class:`Pool`): pin headers by pitch.

    Parameters
    ----------
    parts_a, parts_b : list of LciPart
        What cancellation left.

    Returns
    -------
    list of Pool
    """
    pools = []
    pitches: dict[str, tuple[dict[str, float], dict[str, float]]] = {}
    for side, parts in ((0, parts_a), (1, parts_b)):
        for p in parts:
            m = _HEADER.match(p.package_norm) if p.cls == "connector" else None
            if m:
                pitches.setdefault(m.group(3), ({}, {}))[side][p.id] = int(m.group(1)) * int(m.group(2))
    for pitch, (a, b) in sorted(pitches.items()):
        if a and b:
            pools.append(Pool(f"header pins at {pitch} mm", "pins", a, b,
                              f"pin headers and sockets of one {pitch} mm pitch are strips of identical pin "
                              "positions, so their material grows with their pins"))
    return pools


def _pair_edges(a: LciPart, b: LciPart, tol: float) -> list[Edge]:
    out = []

    def edge(direction: int, name: str, reason: str) -> None:
        out.append(Edge(a.id, b.id, direction, name, reason))

    def larger(direction: int, name: str, what: str, va: float, vb: float, unit: str = "mm²") -> None:
        """An edge whose reason is a sentence naming each design's part and the tolerance."""
        (x, xv), (y, yv) = (f"A's {a.id}", va), (f"B's {b.id}", vb)
        if direction < 0:
            (x, xv), (y, yv) = (y, yv), (x, xv)
        edge(direction, name,
             f"{x}'s {what} ({xv:.2f} {unit}) is more than {tol:.0%} larger than {y}'s ({yv:.2f} {unit})")

    if a.kind == "board" and b.kind == "board":
        ka = a.attrs.get("area_mm2", 0) * a.attrs.get("copper_layers", 0)
        kb = b.attrs.get("area_mm2", 0) * b.attrs.get("copper_layers", 0)
        if ka and kb and (_bigger(ka, kb, tol) or _bigger(kb, ka, tol)):
            big, small = (("A", a), ("B", b)) if ka > kb else (("B", b), ("A", a))
            # bare-board surplus: both boards at one per-layer factor (the assumption of this very edge), so the
            # larger is the smaller plus its extra area x layers at that factor, at least the lowest of the two
            # boards' own low ends per mm² x layer (ACT's table, which is lower per layer for 4 layers than for 2)
            surplus = 0.0
            if a.cf and b.cf:
                per = min(a.cf[0] / ka, b.cf[0] / kb)
                surplus = abs(ka - kb) * per
            edge(+1 if ka > kb else -1, "board size",
                 f"{big[0]}'s {big[1].id} ({big[1].attrs['area_mm2']:.0f} mm² × {big[1].attrs['copper_layers']} "
                 f"layers) is more than {tol:.0%} larger than {small[0]}'s {small[1].id} "
                 f"({small[1].attrs['area_mm2']:.0f} mm² × {small[1].attrs['copper_layers']} layers)"
                 + (f"; its surplus {abs(ka - kb):.0f} mm² × layer is at least {surplus * 1000:.3g} g CO2e "
                    "(bare-board surplus)" if surplus else ""))
            if surplus:
                out[-1] = Edge(a.id, b.id, out[-1].direction, out[-1].heuristic, out[-1].reason, surplus)
        return out
    if a.kind == "nonics" and b.kind == "nonics":
        for direction, x, y, xs, ys in ((+1, a, b, "A", "B"), (-1, b, a, "B", "A")):
            matched, left_x, left_y, balance = passive_match(x, y)
            if not matched or not math.isfinite(balance):
                continue
            if not left_y:
                out.append(Edge(a.id, b.id, direction, "passive package size",
                                f"every passive left on {ys} has a passive of its type at least as large on {xs}"
                                + (f"; {xs}'s {sum(left_x.values())} passives beyond them are at least "
                                   f"{balance * 1000:.3g} g CO2e" if left_x else ""), balance))
            else:
                out.append(Edge(a.id, b.id, direction, "pooled passives",
                                f"{matched} passives of {ys} have one of their type at least as large on {xs}; "
                                f"{ys}'s other {sum(left_y.values())} ({_count(left_y)}) at their high end, less "
                                f"{xs}'s {sum(left_x.values())} left at their low end, make "
                                + (f"a deficit of {-balance * 1000:.3g} g CO2e for the footprint sum" if balance < 0
                                   else f"a surplus of {balance * 1000:.3g} g CO2e"), balance))
        return out
    if a.kind != "component" or b.kind != "component":
        return out
    if {a.cls, b.cls} & {"ic"} and {a.cls, b.cls} & _DISCRETES:
        # an IC against a discrete semiconductor: the discrete's die is no larger than its whole body, and its
        # process (a diode's or transistor's few masks) takes less per area than a logic chip's. Only "IC larger"
        # follows; a discrete with the larger body says nothing about its die.
        ic, other, direction = (a, b, +1) if a.cls == "ic" else (b, a, -1)
        die, body = ic.attrs.get("die_area_mm2"), other.body_area_mm2
        if die is not None and body is not None and _bigger(die, body, tol):
            side, oside = ("A", "B") if direction > 0 else ("B", "A")
            edge(direction, "die against a discrete",
                 f"{side}'s {ic.id} has a {die:.2f} mm² die, more than {tol:.0%} larger than the whole {body:.2f} mm² "
                 f"body of {oside}'s {other.id} (a {other.cls}, whose die is at most its body)")
        return out
    if a.cls == "ic" and b.cls == "ic":
        da, db_ = a.attrs.get("die_area_mm2"), b.attrs.get("die_area_mm2")
        na, nb = a.attrs.get("node_nm"), b.attrs.get("node_nm")
        if da is not None and db_ is not None:
            if _bigger(da, db_, tol):
                larger(+1, "die size", "die", da, db_)
            elif _bigger(db_, da, tol):
                larger(-1, "die size", "die", da, db_)
            if out and na is not None and nb is not None:
                # die surplus: the larger die at the same or a more advanced node is the smaller one's footprint
                # plus the extra area at (at least) the smaller chip's per-area low end; packages alike (ACT)
                # (names of their own: big and small are the board check's (side, part) pairs above, for mypy)
                hi, lo = (a, b) if out[-1].direction > 0 else (b, a)
                if (hi.attrs["node_nm"] <= lo.attrs["node_nm"] and lo.die_kg_per_mm2 is not None):
                    extra = (hi.attrs["die_area_mm2"] - lo.attrs["die_area_mm2"]) * lo.die_kg_per_mm2[0]
                    e = out[-1]
                    out[-1] = Edge(e.a, e.b, e.direction, e.heuristic,
                                   e.reason + f"; the extra die is at least {extra * 1000:.3g} g CO2e (die surplus)",
                                   extra)
        if na is not None and nb is not None and na != nb:
            # a more advanced (smaller) node takes more process steps per area
            newer, older = (f"A's {a.id}", f"B's {b.id}") if na < nb else (f"B's {b.id}", f"A's {a.id}")
            edge(+1 if na < nb else -1, "process node",
                 f"{newer} is made at {min(na, nb):g} nm, a more advanced node than {older}'s {max(na, nb):g} nm")
        return out
    sa, sb = a.body_area_mm2, b.body_area_mm2
    if a.cls == b.cls == "crystal":
        # a crystal whose size is only bounded (a module's) is smaller than one larger than its bound
        ma, mb = a.attrs.get("body_max_mm2"), b.attrs.get("body_max_mm2")
        if sa is None and ma and sb is not None and _bigger(sb, ma, tol):
            edge(-1, "crystal package size", f"B's {b.id} ({sb:.2f} mm²) is more than {tol:.0%} larger than A's "
                                             f"{a.id}, which is at most {ma:g} mm²")
        if sb is None and mb and sa is not None and _bigger(sa, mb, tol):
            edge(+1, "crystal package size", f"A's {a.id} ({sa:.2f} mm²) is more than {tol:.0%} larger than B's "
                                             f"{b.id}, which is at most {mb:g} mm²")
    if sa is None or sb is None:
        return out
    if a.cls in ("diode", "led") and b.cls in ("diode", "led"):
        name = "diode size"
    elif a.cls == b.cls and a.cls in ("transistor", "crystal", "connector", "electromechanical"):
        name = f"{a.cls} package size"
    else:
        return out
    if _bigger(sa, sb, tol):
        larger(+1, name, "body", sa, sb)
    elif _bigger(sb, sa, tol):
        larger(-1, name, "body", sa, sb)
    return out


def heuristic_edges(parts_a: list[LciPart], parts_b: list[LciPart], tol: float = TOLERANCE
                    ) -> tuple[list[Edge], list[Conflict]]:
    """All heuristic edges "a has the larger footprint" between the remaining parts, conflicting pairs removed.

    Parameters
    ----------
    parts_a, parts_b : list of LciPart
        What cancellation left.
    tol : float
        The relative size difference below which two parts count as the same size.

    Returns
    -------
    edges : list of Edge
        One per direction and pair (the first reason), with its balance, kg CO2e.
    conflicts : list of Conflict
        Pairs whose heuristics point both ways (left out).
    """
    edges, conflicts = [], []
    for a in parts_a:
        for b in parts_b:
            pair = _pair_edges(a, b, tol)
            # (the passives' two directions each carry their own balance: both can hold, so no conflict)
            if {e.direction for e in pair} == {1, -1} and a.kind != "nonics":
                conflicts.append(Conflict(a.id, b.id, tuple(pair)))
                continue
            # one edge per direction and pair is enough; keep the first reason (die size before node)
            seen = set()
            for e in pair:
                if e.direction not in seen:
                    edges.append(e)
                    seen.add(e.direction)
    return edges, conflicts
