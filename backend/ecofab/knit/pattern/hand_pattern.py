"""Hand-knitting instructions from the stitch graph (``stitches.py``), in the abbreviations of a printed pattern:
a section per part (a run of rows), "Rnd n" in the round and "Row n (RS/WS)" flat, shaping as k2tog / ssk / kfb,
cable crosses as C4F / C4B (C2F, C2B the one-over-one twists; worked from the wrong side C4Fp, C4Bp),
short rows as wrap-and-turn, stitch counts in parentheses at every row end, repeats folded
("*k6, k2tog; rep from * to end (42 sts)"), and how each part begins and ends (cast on, worked from the part
before, put on hold, bound off). :func:`parse_row` reads a row back into the stitches it takes and makes, so the
text can be checked against the graph it came from.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from ..defaults import DEFAULT_METRES_PER_100G
from ..layout.labelling import LEANS
from .materials import Materials, gauge_line, materials
from .sections import SECTION_KINDS, Section
from .stitches import KnitPattern, Row, Run

__all__ = ["ABBREVIATIONS", "SECTION_KINDS", "HandPattern", "Section", "hand_pattern", "letter", "parse_row",
           "seam_letters"]

ABBREVIATIONS = {
    "k": "knit", "p": "purl", "k2tog": "knit 2 together (a right-leaning decrease)",
    "ssk": "slip, slip, knit the 2 together through the back loops (a left-leaning decrease)",
    "p2tog": "purl 2 together", "ssp": "slip, slip, purl the 2 together through the back loops",
    "kfb": "knit into the front and back of a stitch (an increase)",
    "pfb": "purl into the front and back of a stitch", "w&t": "wrap and turn (a short row)",
    "CO": "cast on", "BO": "bind off", "pm": "place marker", "RS": "right side", "WS": "wrong side",
    "rnd": "round", "sts": "stitches", "rep": "repeat",
}


def _cable_words(n: int, side: str, wrong_side: bool) -> str:
    """What a cross of ``n`` stitches is, in the words of the usual abbreviation (Harmony Guides style)."""
    w = n // 2
    hold = "front" if side == "F" else "back"
    if wrong_side:  # worked from the wrong side: the half met first is the one that lies behind the right side's top
        return (f"on a wrong-side row: slip {w} to a cable needle, hold at the {hold} (the side facing you is the "
                f"wrong side), p{w}, then p{w} from the cable needle; on the right side it is C{n}{side}")
    lean = "left" if side == "F" else "right"
    if n == 2:
        return (f"slip 1 to a cable needle, hold at the {hold}, k1, then k1 from the cable needle (a {lean} twist, "
                "one stitch over one)")
    return (f"slip {w} to a cable needle, hold at the {hold}, k{w}, then k{w} from the cable needle (a cable "
            f"crossing to the {lean}, {w} stitches over {w})")


#: the cable crosses a chart can hold (textures.MAX_CROSS stitches a half)
for _n in (2, 4, 6, 8):
    for _side in ("F", "B"):
        ABBREVIATIONS[f"C{_n}{_side}"] = _cable_words(_n, _side, False)
        ABBREVIATIONS[f"C{_n}{_side}p"] = _cable_words(_n, _side, True)

#: (taken, made) loops of each token
_COST = {"k": (1, 1), "p": (1, 1), "k2tog": (2, 1), "ssk": (2, 1), "p2tog": (2, 1), "ssp": (2, 1), "kfb": (1, 2),
         "pfb": (1, 2)}
_CABLE = re.compile(r"C(\d)([FB])p?")


def _cost(token: str) -> tuple[int, int]:
    m = _CABLE.fullmatch(token)
    return (int(m.group(1)), int(m.group(1))) if m else _COST[token]


def _cable_token(kp: KnitPattern, s: int, wrong_side: bool) -> str:
    """The abbreviation of the cross that starts at stitch ``s``: C4F, C4B; from the wrong side C4Fp, C4Bp."""
    return f"C{kp.cross_width[s]}{'F' if kp.crossing[s] == 'front' else 'B'}{'p' if wrong_side else ''}"


@dataclass
class HandPattern:
    """The pattern: its text (every section, as a knitter reads it), the sections it is made of, the materials
    (the one yarn estimate) and the letters of its seams and markers (letter → what it is)."""

    text: str
    sections: list[Section]
    materials: Materials
    seam_letters: dict[str, str]
    #: the parts' sections as data (part, piece, rows …), numbered from 1 as in the text
    parts: list[dict[str, Any]] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {"text": self.text, "sections": [s.to_dict() for s in self.sections],
                "materials": self.materials.to_dict(), "seam_letters": self.seam_letters, "parts": self.parts,
                "abbreviations": ABBREVIATIONS}


def letter(k: int) -> str:
    """The k-th letter name (from 0): A … Z, then AA, AB … (a seam's or a marker's name)."""
    out = ""
    k += 1
    while k:
        k, r = divmod(k - 1, 26)
        out = chr(ord("A") + r) + out
    return out


def marker_keys(kp: KnitPattern) -> list[tuple[int, int, int]]:
    """The patch boundaries inside a course that get a marker, in the order the text first meets them: (piece,
    patch before, patch after) in knitting order. The boundary at the start of a round is the beginning-of-round
    marker, not lettered."""
    out: list[tuple[int, int, int]] = []
    for run in kp.runs:
        for row in run.full_rows:
            pats = [p for p, _ in row.segments]
            for a, b in zip(pats, pats[1:], strict=False):
                if (run.piece, a, b) not in out:
                    out.append((run.piece, a, b))
    return out


def seam_letters(kp: KnitPattern) -> dict[str, str]:
    """Letter → what it names: first the seams, in ``kp.seams`` order (seam k is ``letter(k)``: the schematic
    letters them the same way), then the markers placed at patch boundaries (``marker_keys`` order). Each
    description starts "Seam" or "Marker"."""
    out: dict[str, str] = {}
    for k, seam in enumerate(kp.seams):
        x, y = seam["joins"]
        out[letter(k)] = (f"Seam: the {x['edge']} of part {', '.join(map(str, x['parts']))} to the {y['edge']} of "
                          f"part {', '.join(map(str, y['parts']))} ({seam['length_cm']:g} cm)")
    n = len(kp.seams)
    for j, (piece, a, b) in enumerate(marker_keys(kp)):
        out[letter(n + j)] = f"Marker: piece {piece + 1}, where patch {a} ends and patch {b} begins"
    return out


def _tokens(kp: KnitPattern, row: Row, prev_loops: list[int], wrong_side: bool) -> list[str]:
    """The row as the knitter works it: one token per stitch made (a decrease or an increase as one token)."""
    out: list[str] = []
    lean_of = {p: LEANS[lab.lean or 0] for p, lab in kp.labels.labelling.patches.items()} \
        if kp.labels.labelling else {}
    children: dict[int, int] = {}
    for s in row.stitches:
        for x in kp.parents[s]:
            children[x] = children.get(x, 0) + 1
    seen: set[int] = set()
    skip = 0  # the rest of a cable cross already said
    for s in row.stitches:
        if skip:
            skip -= 1
            continue
        if s in kp.crossing:  # a cross is one token over its stitches (the row's order is the right side's)
            out.append(_cable_token(kp, s, wrong_side))
            skip = kp.cross_width[s] - 1
            continue
        kind = kp.kind[s]
        if wrong_side:  # a right-side knit is a purl from the wrong side
            kind = "p" if kind == "k" else "k"
        par = kp.parents[s]
        if len(par) == 2:
            # decreases stacked at the left end lean left (ssk), the others right (k2tog): an apparent seam
            left = lean_of.get(kp.stitch_patch[s]) == "left"
            out.append(("ssk" if left else "k2tog") if kind == "k" else ("ssp" if left else "p2tog"))
        elif len(par) == 1 and children.get(par[0], 0) == 2:
            if par[0] in seen:
                continue
            seen.add(par[0])
            out.append("kfb" if kind == "k" else "pfb")
        else:
            out.append(kind)
    if wrong_side:
        out.reverse()
    return out


def _runs_of(tokens: list[str]) -> list[tuple[str, int]]:
    out: list[tuple[str, int]] = []
    for t in tokens:
        if out and out[-1][0] == t:
            out[-1] = (t, out[-1][1] + 1)
        else:
            out.append((t, 1))
    return out


def _say(group: list[tuple[str, int]]) -> str:
    return ", ".join(f"{t}{n}" if t in ("k", "p") else (t if n == 1 else f"{t} {n} times") for t, n in group)


def fold(tokens: list[str]) -> str:
    """The tokens in pattern language, the longest repeat folded: "k to end", "*k6, k2tog; rep from * to end",
    "k3, *k6, k2tog; rep from * 4 more times, k5" (the repeat written once, then how many more)."""
    if not tokens:
        return ""
    if len(set(tokens)) == 1 and tokens[0] in ("k", "p"):
        return f"{tokens[0]} to end"
    runs = _runs_of(tokens)
    best = None  # (covered runs, start, unit length, times)
    for size in range(1, min(8, len(runs)) + 1):
        for start in range(0, len(runs) - size + 1):
            unit = runs[start: start + size]
            times = 1
            while runs[start + times * size: start + (times + 1) * size] == unit:
                times += 1
            if times >= 2 and (best is None or times * size > best[0]):
                best = (times * size, start, size, times)
    if best is None:
        return _say(runs)
    _, start, size, times = best
    head, unit, tail = runs[:start], runs[start: start + size], runs[start + size * times:]
    parts = [_say(head)] if head else []
    if not tail:
        parts.append(f"*{_say(unit)}; rep from * to end")
    else:
        parts.append(f"*{_say(unit)}; rep from * {times - 1} more time{'s' if times > 2 else ''}")
        parts.append(_say(tail))
    return ", ".join(parts)


_TOKEN = re.compile(r"(C\d[FB]p?|k2tog|ssk|p2tog|ssp|kfb|pfb|k|p)(\d*)(?: (\d+) times)?")


def parse_row(text: str, width: int) -> tuple[int, int, int | None]:
    """Read an instruction row back: (loops taken, stitches made, the count it states). ``width``: the loops on
    the needle before it (what "to end" means)."""
    stated = re.search(r"\((\d+) sts\)\s*\.?\s*$", text)
    body = text.split(":", 1)[1] if ":" in text else text
    body = re.sub(r"\(\d+ sts\)\s*\.?\s*$", "", body).strip().rstrip(".")
    body = re.sub(r"\s*w&t$", "", body)

    def cost(group: str) -> tuple[int, int]:
        taken = made = 0
        for piece in [g.strip() for g in group.split(",") if g.strip()]:
            m = _TOKEN.fullmatch(piece)
            if not m:
                raise ValueError(f"cannot read {piece!r}")
            t, n, times = m.group(1), m.group(2), m.group(3)
            count = int(n) if n else int(times) if times else 1
            a, b = _cost(t)
            taken, made = taken + a * count, made + b * count
        return taken, made

    if body.endswith(" to end") and "*" not in body:
        return width, width, int(stated.group(1)) if stated else None
    m = re.fullmatch(r"(?:(.*?),\s*)?\*(.*?); rep from \* (to end|(\d+) more times?)(?:,\s*(.*))?", body)
    if not m:
        taken, made = cost(body)
        return taken, made, int(stated.group(1)) if stated else None
    head, unit, tail = m.group(1) or "", m.group(2), m.group(5) or ""
    ht, hm = cost(head)
    ut, um = cost(unit)
    tt, tm = cost(tail)
    times = (width - ht - tt) // ut if m.group(3) == "to end" else int(m.group(4)) + 1
    return ht + times * ut + tt, hm + times * um + tm, int(stated.group(1)) if stated else None


def hand_pattern(kp: KnitPattern, title: str = "Knit pattern",
                 metres_per_100g: float = DEFAULT_METRES_PER_100G) -> HandPattern:
    """The instructions of a stitch graph: one section per run, in the order they are worked."""
    g = kp.gauge
    mat = materials(kp, metres_per_100g, markers=len(marker_keys(kp)) + 1,
                    circular=any(r.closed for r in kp.runs))
    lines = [title, "", "MATERIALS", *mat.lines(), "", "GAUGE", gauge_line(g), ""]
    sections: list[dict[str, Any]] = []
    children: dict[int, int] = {}
    for par in kp.parents:
        for x in par:
            children[x] = children.get(x, 0) + 1
    by_piece: dict[int, list[Run]] = {}
    for run in kp.runs:
        by_piece.setdefault(run.piece, []).append(run)
    part = {run.id: k + 1 for k, run in enumerate(kp.runs)}
    for piece, runs in sorted(by_piece.items()):
        lines.append(f"PIECE {piece + 1}")
        for run in runs:
            rows_text = []
            how = "in the round" if run.closed else "flat"
            head = f"Part {part[run.id]} (patches {', '.join(map(str, run.patches))}), worked {how}"
            lines.append(head)
            first = run.rows[0]
            cast = [p for p, src in run.starts.items() if src is None]
            cont = sorted({part[r] for src in run.starts.values() if src for r in src})
            if cont and cast:
                start = (f"Work the first {'round' if run.closed else 'row'} over the stitches left from part"
                         f"{'s' if len(cont) > 1 else ''} {', '.join(map(str, cont))}, casting on new stitches for "
                         f"patch{'es' if len(cast) > 1 else ''} {', '.join(map(str, cast))} where they come "
                         f"({first.count} sts).")
            elif cont:
                start = (f"Continue on the stitches of part{'s' if len(cont) > 1 else ''} {', '.join(map(str, cont))}"
                         f" ({first.count} sts).")
            else:
                start = f"CO {first.count} sts."
            if run.closed:
                start += " Join to work in the round without twisting; pm for the start of the round."
            rows_text.append(start)
            prev_count = None
            n_full = 0
            short_turn = 0
            for row in run.rows:
                if row is first and not cont:
                    prev_count = row.count  # the cast-on makes the first row's loops
                    continue
                if row.short is None:
                    n_full += 1
                    ws = (not run.closed) and n_full % 2 == 0
                    toks = _tokens(kp, row, [], ws)
                    label = f"Rnd {n_full}" if run.closed else f"Row {n_full} ({'WS' if ws else 'RS'})"
                    rows_text.append(f"{label}: {fold(toks)} ({row.count} sts).")
                    prev_count = row.count
                else:
                    back = short_turn % 2 == 1  # a pair: there on the right side, back on the wrong side
                    short_turn += 1
                    toks = _tokens(kp, row, [], back)
                    lo, hi = row.short
                    where = (f"sts {lo + 1}–{hi}" if not back else f"back over sts {hi}–{lo + 1}")
                    rows_text.append(f"Short row ({'WS' if back else 'RS'}, {where}): "
                                     f"{fold(toks) if len(set(toks)) > 1 else f'{toks[0]}{len(toks)}'}, w&t "
                                     f"({len(toks)} sts worked).")
            last = run.full_rows[-1]
            ends = [s for s in last.stitches if children.get(s, 0) == 0]
            going = [s for s in last.stitches if children.get(s, 0) > 0]
            if going and ends:
                rows_text.append(f"BO {len(ends)} sts; keep the other {len(going)} sts for the next part.")
            elif going:
                rows_text.append(f"Keep the {len(going)} sts on the needle (or a holder) for the next part.")
            else:
                rows_text.append(f"BO all {len(ends)} sts." if not run.closed or last.count > 12 else
                                 f"Break yarn, thread the tail through the remaining {len(ends)} sts and pull tight.")
            lines += ["  " + t for t in rows_text]
            lines.append("")
            sections.append({"part": part[run.id], "piece": piece + 1, "patches": run.patches, "closed": run.closed,
                             "rows": rows_text, "first_count": first.count, "last_count": prev_count})
    seams = kp.labels.seams
    if seams:
        lines.append("FINISHING")
        ratio = Fraction(g.rows_per_10cm / g.stitches_per_10cm).limit_denominator(4)
        lines.append("Sew each seam right sides out, matching the edges stitch for stitch; where row ends meet a "
                     f"row, about {ratio.numerator} row ends to every {ratio.denominator} stitch"
                     f"{'es' if ratio.denominator > 1 else ''} (the gauge):")
        for k, seam in enumerate(kp.seams):
            x, y = seam["joins"]
            lines.append(f"  Seam {k + 1} (side {seam['side']}, {seam['length_cm']:g} cm): the {x['edge']} of patch "
                         f"{x['patch']} (part {', '.join(map(str, x['parts']))}) to the {y['edge']} of patch "
                         f"{y['patch']} (part {', '.join(map(str, y['parts']))}).")
    lines.append("Weave in the ends.")
    # the cable abbreviations the rows use, said once under the gauge (a knitter needs them before Row 1)
    used = sorted({t for row in (r for sec in sections for r in sec["rows"])
                   for t in re.findall(r"\bC\d[FB]p?\b", row)})
    if used:
        lines.insert(4, "Cables: " + "; ".join(f"{c} = {ABBREVIATIONS[c]}" for c in used) + ".")
    out = [Section("Materials", mat.lines(), "materials"), Section("Gauge", [gauge_line(g)], "gauge")]
    out += [Section(f"Part {sec['part']}", sec["rows"], "piece") for sec in sections]
    return HandPattern("\n".join(lines) + "\n", out, mat, seam_letters(kp), parts=sections)
