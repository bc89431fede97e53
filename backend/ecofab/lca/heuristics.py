"""Heuristics of seed section 3.2.3: cancelling identical parts, then edges "a has the larger footprint".

Cancellation (heuristics 1–3): same-type passives of the same size (counted out of both NonICs parts),
chips with the same core (differing only in package), the same MPN, and non-IC parts of the same class and
package with bodies within the tolerance ("equivalent process"). Edges: die size (4), process node (5),
diode size (6), package size of same-type passives (1, as dominance of what is left of NonICs), plus the
bare boards by area × layers and other same-class parts by package size. Two edges between the same pair
that disagree are both removed (the paper's conflict rule); the conflict is kept for explanations.
"""

from __future__ import annotations

import re
from collections import Counter
from dataclasses import dataclass
from typing import Any

from .inventory import LciPart, nonics_cf

__all__ = ["Cancelled", "Conflict", "Edge", "Pool", "cancel_identical", "heuristic_edges", "heuristic_pools",
           "passives_dominate"]

#: relative difference below which two sizes count as equal (no edge; "equivalent" for cancellation)
TOLERANCE = 0.10


@dataclass(frozen=True)
class Edge:
    """``a`` (design A) and ``b`` (design B); ``direction`` +1: a's footprint is larger, -1: b's."""

    a: str
    b: str
    direction: int
    heuristic: str
    reason: str

    def to_dict(self) -> dict[str, Any]:
        return {"a": self.a, "b": self.b, "direction": "A>B" if self.direction > 0 else "B>A",
                "heuristic": self.heuristic, "reason": self.reason}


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
    a: str
    b: str
    heuristic: str
    reason: str

    def to_dict(self) -> dict[str, Any]:
        return {"a": self.a, "b": self.b, "heuristic": self.heuristic, "reason": self.reason}


@dataclass(frozen=True)
class Conflict:
    a: str
    b: str
    edges: tuple[Edge, ...]

    def to_dict(self) -> dict[str, Any]:
        return {"a": self.a, "b": self.b, "edges": [e.to_dict() for e in self.edges]}


def _bigger(x: float, y: float, tol: float) -> bool:
    return x > y * (1 + tol)


def _same(x: float | None, y: float | None, tol: float) -> bool:
    return x is not None and y is not None and abs(x - y) <= tol * max(x, y)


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


def _board_size(p: LciPart) -> float | None:
    """Area × copper layers (mm²), or None when the area is not known."""
    area, layers = p.attrs.get("area_mm2"), p.attrs.get("copper_layers")
    return None if area is None or not layers else float(area) * int(layers)


def cancel_identical(parts_a: list[LciPart], parts_b: list[LciPart], tol: float = TOLERANCE
                     ) -> tuple[list[LciPart], list[LciPart], list[Cancelled]]:
    """Remove the parts both designs have; returns what is left of A and of B and the cancelled pairs.

    Passives cancel piece by piece (type and size); a NonICs part left empty on one side is cancelled.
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
    """Can every passive of ``y`` be matched to a distinct passive of ``x`` of the same type and at least
    its size? (Heuristic 1 extended from equal to larger sizes.) Sizes compare by chip body area."""
    from .classify import CHIP_BODY_MM

    def area(key: str) -> float | None:
        size = key.split(" ", 1)[1]
        if size in CHIP_BODY_MM:
            return CHIP_BODY_MM[size][0] * CHIP_BODY_MM[size][1]
        if size.endswith("mm") and "x" in size:
            w, h = size[:-2].split("x")
            return float(w) * float(h)
        return None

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
                big = next((s for s in supply if s[1] > 0 and s[0] >= a_need - 1e-9), None)  # type: ignore[operator]
                if big is None:
                    return False
                take = min(big[1], n_need)
                big[1] -= take
                n_need -= take  # type: ignore[assignment]
    return True


_DISCRETES = frozenset({"transistor", "diode", "led"})
_HEADER = re.compile(r"^header (\d+)x(\d+) P([\d.]+)$")


def heuristic_pools(parts_a: list[LciPart], parts_b: list[LciPart]) -> list[Pool]:
    """Pools of parts on both sides whose sums compare (see :class:`Pool`): pin headers by pitch."""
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
            edge(+1 if ka > kb else -1, "board size",
                 f"{big[0]}'s {big[1].id} ({big[1].attrs['area_mm2']:.0f} mm² × {big[1].attrs['copper_layers']} "
                 f"layers) is more than {tol:.0%} larger than {small[0]}'s {small[1].id} "
                 f"({small[1].attrs['area_mm2']:.0f} mm² × {small[1].attrs['copper_layers']} layers)")
        return out
    if a.kind == "nonics" and b.kind == "nonics":
        if passives_dominate(a.passives, b.passives):
            edge(+1, "passive package size", "every passive left on B has a passive of its type at least as large on A")
        if passives_dominate(b.passives, a.passives):
            edge(-1, "passive package size", "every passive left on A has a passive of its type at least as large on B")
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
        if da is not None and db_ is not None:
            if _bigger(da, db_, tol):
                larger(+1, "die size", "die", da, db_)
            elif _bigger(db_, da, tol):
                larger(-1, "die size", "die", da, db_)
        na, nb = a.attrs.get("node_nm"), b.attrs.get("node_nm")
        if na is not None and nb is not None and na != nb:
            # a more advanced (smaller) node takes more process steps per area
            x, y = (f"A's {a.id}", f"B's {b.id}") if na < nb else (f"B's {b.id}", f"A's {a.id}")
            edge(+1 if na < nb else -1, "process node",
                 f"{x} is made at {min(na, nb):g} nm, a more advanced node than {y}'s {max(na, nb):g} nm")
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
    """All heuristic edges between the remaining parts, with conflicting pairs removed."""
    edges, conflicts = [], []
    for a in parts_a:
        for b in parts_b:
            pair = _pair_edges(a, b, tol)
            if {e.direction for e in pair} == {1, -1}:
                conflicts.append(Conflict(a.id, b.id, tuple(pair)))
                continue
            # one edge per direction and pair is enough; keep the first reason (die size before node)
            seen = set()
            for e in pair:
                if e.direction not in seen:
                    edges.append(e)
                    seen.add(e.direction)
    return edges, conflicts
