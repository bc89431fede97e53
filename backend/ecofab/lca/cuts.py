"""Where to cut (beyond the paper): the parts that dominate each design's footprint, and for the larger design the
swaps that would close the gap to the other — fewer copper layers, passives of the same type in a smaller size.

Plain arithmetic on the partial LCI and the factor database; every figure a (low, central, high) interval in
kg CO2e. A part with no footprint of its own in the comparison (a connector, a discrete) takes the database's wide
per-piece range, as the absolute estimate does.
"""

from __future__ import annotations

from typing import Any

from .factors import Interval, board_cf, other_cf, passive_cf
from .inventory import LciPart, PartialLci

__all__ = ["TOP_PARTS", "where_to_cut"]

TOP_PARTS = 5
#: the next smaller standard copper layer count
FEWER_LAYERS = {2: 1, 4: 2, 6: 4, 8: 6, 10: 8, 12: 10}
#: a chip passive one size smaller (a value made in one size is mostly made in the next smaller one; bulk and
#: electrolytic bodies are not chip sizes and are left alone)
SMALLER = {"2512": "2010", "2010": "1210", "1812": "1210", "1210": "1206", "1206": "0805", "0805": "0603",
           "0603": "0402", "0402": "0201"}
NOTE = ("ACT counts an IC's package as one amount whatever its size, and an IC's die does not shrink with its "
        "package: a smaller package of the same chip saves nothing in this model, so only the board's layers and the "
        "passives' sizes are listed as swaps.")


def _part_cf(p: LciPart, db: dict[str, Any]) -> tuple[Interval, bool]:
    """(interval, estimated) of one part, for ranking."""
    if p.cf is not None:
        return p.cf, p.estimate
    if p.cls == "ic":
        pkg = db["factors"]["ic"]["package_kg"]
        return (pkg["low"], pkg["central"], pkg["high"]), True
    return other_cf(db, p.cls if p.cls in db["factors"]["other_kg_per_piece"] else "unknown")[0], True


def _dominant(lci: PartialLci, db: dict[str, Any]) -> tuple[list[dict[str, Any]], Interval]:
    rows = []
    total = [0.0, 0.0, 0.0]
    for p in lci.parts:
        iv, est = _part_cf(p, db)
        for k in range(3):
            total[k] += iv[k]
        rows.append((p, iv, est))
    rows.sort(key=lambda r: -r[1][1])
    top = [{"part": p.id, "name": p.name, "cls": p.cls, "quantity": p.quantity, "cf_kg": [round(v, 6) for v in iv],
            "share": round(iv[1] / total[1], 4) if total[1] else 0.0, "estimate": est}
           for p, iv, est in rows[:TOP_PARTS]]
    return top, (total[0], total[1], total[2])


def _swaps(lci: PartialLci, db: dict[str, Any]) -> list[tuple[str, list[str], Interval]]:
    out = []
    board = next((p for p in lci.parts if p.id == "Board" and p.kind == "board"), None)
    if board and board.attrs.get("area_mm2") and board.attrs.get("copper_layers") in FEWER_LAYERS:
        area, layers = float(board.attrs["area_mm2"]), int(board.attrs["copper_layers"])
        now, fewer = board_cf(db, area, layers)[0], board_cf(db, area, FEWER_LAYERS[layers])[0]
        saving: Interval = (max(0.0, now[0] - fewer[0]), max(0.0, now[1] - fewer[1]), max(0.0, now[2] - fewer[2]))
        if saving[1] > 0:
            out.append((f"the board in {FEWER_LAYERS[layers]} copper layer{'s' if FEWER_LAYERS[layers] > 1 else ''} "
                        f"instead of {layers}", ["Board"], saving))
    nonics = next((p for p in lci.parts if p.kind == "nonics"), None)
    if nonics:
        for key, n in sorted(nonics.passives.items()):
            cls, size = key.split(" ", 1)
            smaller = SMALLER.get(size)
            if smaller is None or key not in nonics.unit_cf or cls not in db["factors"]["passive_g_per_piece"]:
                continue
            small = passive_cf(db, cls, smaller)[0]
            unit = nonics.unit_cf[key]
            saving = (max(0.0, n * (unit[0] - small[0])), max(0.0, n * (unit[1] - small[1])),
                      max(0.0, n * (unit[2] - small[2])))
            if saving[1] > 0:
                out.append((f"{n} × {cls} {size} as {smaller} (the same part one size smaller)", ["NonICs"],
                            saving))
    out.sort(key=lambda s: -s[2][1])
    return out


def where_to_cut(lci_a: PartialLci, lci_b: PartialLci, db: dict[str, Any]) -> dict[str, Any]:
    """Where to cut: the top parts of each design and the larger design's swaps.

    Parameters
    ----------
    lci_a, lci_b : PartialLci
    db : dict
        The factor database (:func:`load_factors`).

    Returns
    -------
    dict
        ``totals_kg`` and ``dominant`` (share of the central total, interval kg CO2e) per design; the larger one,
        the gap (kg CO2e), and its swaps, each with the central savings so far and whether they close the gap.
    """
    dom_a, tot_a = _dominant(lci_a, db)
    dom_b, tot_b = _dominant(lci_b, db)
    larger, big, tot_big, tot_small = ("A", lci_a, tot_a, tot_b) if tot_a[1] >= tot_b[1] else ("B", lci_b, tot_b, tot_a)
    gap = tot_big[1] - tot_small[1]
    swaps, cumulative = [], 0.0
    for what, parts, saving in _swaps(big, db):
        cumulative += saving[1]
        swaps.append({"what": what, "parts": parts, "saving_kg": [round(v, 6) for v in saving],
                      "cumulative_kg": round(cumulative, 6), "closes_gap": cumulative >= gap})
    return {"totals_kg": {"a": [round(v, 6) for v in tot_a], "b": [round(v, 6) for v in tot_b]},
            "dominant": {"a": dom_a, "b": dom_b}, "larger": larger, "gap_kg": round(gap, 6), "swaps": swaps,
            "note": NOTE}
