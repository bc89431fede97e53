"""Hand-knitting instructions from the stitch graph (``stitches.py``), laid out as a designer's published pattern:
MATERIALS (the yarn's weight class and how much of the chosen yarn, the needle for the gauge, the notions), GAUGE,
FINISHED MEASUREMENTS, ABBREVIATIONS (only those the text uses), NOTES, then the parts piece by piece, then
FINISHING.

The rows. "Rnd n" in the round and "Row n (RS/WS)" flat; shaping as k2tog / ssk / kfb (increases worked into one
stitch several times as inc3 …), cable crosses as C4F / C4B (C4Fp, C4Bp from the wrong side); short rows by wrap
and turn (w&t), named and explained in the notes. Every row ends with its stitch count. A marker is placed (``pm
D``) on a part's first row at every boundary between two patches of the course and slipped (``sm``) after; a row
is written segment by segment between markers, each folded into its longest repeat ("k1, *k8, k2tog; rep from * 5
more times, k2, sm, …", "*k1, p1; rep from * to m") — the stitch graph spaces shaping evenly as a designer does
(``stitches._even_starts``), so shaping rows read as repeats. Rows alike in a stretch are said once ("Rnds 5–63: k
to end (68 sts). Work even until the piece measures 21 cm from the cast-on edge."; flat "Rows 5–62: on RS rows k
to end; on WS rows p to end (68 sts)."). Each part says how it begins (cast on, or the stitches held from the part
named) and ends (bound off, or held for the part named, by markers), so every seam in FINISHING is named by its
letter and its edge between markers with its stitch count.

Parts and pieces are numbered from 1 (the API's ``runs[].part``, the CLI and the page say the same). Graded sizes
(:func:`hand_pattern_sizes`): the same writer for each size's stitch graph, then merged line by line — a line
whose words agree in every size says each differing number as "110 (120, 132)"; where the sizes' rows cannot be
aligned (fewer than ``ALIGNED`` of a section's lines agree), each size's lines are given as a block, every line
tagged with its size ("[54 cm] Rnd 7: …").
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

from ..defaults import DEFAULT_METRES_PER_100G
from ..layout.labelling import Lean
from .materials import Materials, gauge_line, materials
from .sections import SECTION_KINDS, Section
from .stitches import KnitPattern, Row, Run

__all__ = ["ABBREVIATIONS", "SECTION_KINDS", "HandPattern", "Section", "fold", "hand_pattern", "hand_pattern_sizes",
           "letter", "marker_keys", "parse_row", "seam_letters"]

ABBREVIATIONS = {
    "k": "knit", "p": "purl", "k2tog": "knit 2 together (a right-leaning decrease)",
    "ssk": "slip, slip, knit the 2 together through the back loops (a left-leaning decrease)",
    "p2tog": "purl 2 together", "ssp": "slip, slip, purl the 2 together through the back loops",
    "kfb": "knit into the front and back of a stitch (an increase)",
    "pfb": "purl into the front and back of a stitch", "w&t": "wrap and turn (a short row; see the notes)",
    "CO": "cast on", "BO": "bind off", "pm": "place marker", "sm": "slip marker", "m": "marker",
    "RS": "right side", "WS": "wrong side", "rnd(s)": "round(s)", "st(s)": "stitch(es)", "rep": "repeat",
    "beg": "beginning",
}
for _n in range(3, 10):
    ABBREVIATIONS[f"inc{_n}"] = (f"work {_n} stitches into one stitch (knit into its front and back loops "
                                 "alternately): a picked-up edge")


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

#: how to find each abbreviation in the text (it is listed only when used)
_USED = {a: re.compile(rf"(?<![\w&]){re.escape(a)}(?:\d+)?(?![\w&])") for a in ("k", "p")}
_USED.update({a: re.compile(rf"(?<![\w&]){re.escape(a)}(?![\w&])") for a in ABBREVIATIONS if a not in ("k", "p")})
_USED.update({"rnd(s)": re.compile(r"\bRnds?\b"), "st(s)": re.compile(r"\bsts?\b"),
              "m": re.compile(r"\b(?:to|before) m\b"), "beg": re.compile(r"\bbeg\b")})

#: (taken, made) loops of each token
_COST = {"k": (1, 1), "p": (1, 1), "k2tog": (2, 1), "ssk": (2, 1), "p2tog": (2, 1), "ssp": (2, 1), "kfb": (1, 2),
         "pfb": (1, 2)}
_CABLE = re.compile(r"C(\d)([FB])p?")
_INC = re.compile(r"inc(\d)")


def _cost(token: str) -> tuple[int, int]:
    m = _CABLE.fullmatch(token)
    if m:
        return int(m.group(1)), int(m.group(1))
    m = _INC.fullmatch(token)
    return (1, int(m.group(1))) if m else _COST[token]


def _cable_token(kp: KnitPattern, s: int, wrong_side: bool) -> str:
    """The abbreviation of the cross that starts at stitch ``s``: C4F, C4B; from the wrong side C4Fp, C4Bp."""
    return f"C{kp.cross_width[s]}{'F' if kp.crossing[s] == 'front' else 'B'}{'p' if wrong_side else ''}"


@dataclass
class HandPattern:
    """The pattern: its text (every section, as a knitter reads it), the sections it is made of, the materials
    (the one yarn estimate; of the first size when graded) and the letters of its seams and markers (letter →
    what it is)."""

    text: str
    sections: list[Section]
    materials: Materials
    seam_letters: dict[str, str]
    #: the parts as data (part, piece, rows …), numbered from 1 as in the text
    parts: list[dict[str, Any]] = field(default_factory=list)
    #: graded: each size's name and materials, in the order of the "(…)" numbers
    sizes: list[tuple[str, Materials]] = field(default_factory=list)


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
        pats = [p for p, _ in run.rows[0].segments]
        for a, b in zip(pats, pats[1:], strict=False):
            if (run.piece, a, b) not in out:
                out.append((run.piece, a, b))
    return out


def _marker_names(kp: KnitPattern) -> dict[tuple[int, int, int], str]:
    """Each patch boundary's marker letter: after the seams' letters (seams are A, B, … in ``kp.seams`` order)."""
    return {key: letter(len(kp.seams) + j) for j, key in enumerate(marker_keys(kp))}


def _run_markers(kp: KnitPattern, run: Run) -> list[str]:
    """The markers between the segments of a run's rows, in knitting (right-side) order."""
    names = _marker_names(kp)
    pats = [p for p, _ in run.rows[0].segments]
    return [names[(run.piece, a, b)] for a, b in zip(pats, pats[1:], strict=False)]


def _bounds(kp: KnitPattern, run: Run, i: int) -> tuple[str, str]:
    """What segment ``i`` of a run lies between, as the text names it (right-side order)."""
    ms = _run_markers(kp, run)
    n = len(run.rows[0].segments)
    left = ms[i - 1] if i > 0 else ("beg of rnd" if run.closed else "the right edge")
    right = ms[i] if i < n - 1 else ("end of rnd" if run.closed else "the left edge")
    return left, right


def _where(kp: KnitPattern, run: Run, i: int) -> str:
    left, right = _bounds(kp, run, i)
    if len(run.rows[0].segments) == 1:
        return "all"
    return f"between {left} and {right}"


# --- one row in pattern language -------------------------------------------------------------------------------

def _lean_of(kp: KnitPattern) -> dict[int, str]:
    lab = kp.labels.labelling
    return {p: Lean(x.lean or Lean.EVEN).label for p, x in lab.patches.items()} if lab else {}


def _tokens(kp: KnitPattern, stitches: list[int], children: dict[int, int], wrong_side: bool,
            lean_of: dict[int, str]) -> list[str]:
    """Stitches as the knitter works them: one token per loop worked (a decrease, an increase, a cable cross as
    one token); "CO" for a stitch cast on within the row. ``stitches`` in right-side order; the tokens in the
    order worked (reversed on a wrong-side row)."""
    out: list[str] = []
    seen: set[int] = set()
    skip = 0  # the rest of a cable cross already said
    for s in stitches:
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
        if not par:
            out.append("CO")
        elif len(par) == 2:
            # decreases stacked at the left end lean left (ssk), the others right (k2tog): an apparent seam
            left = lean_of.get(kp.stitch_patch[s]) == "left"
            out.append(("ssk" if left else "k2tog") if kind == "k" else ("ssp" if left else "p2tog"))
        elif children.get(par[0], 0) >= 2:
            if par[0] in seen:
                continue
            seen.add(par[0])
            c = children.get(par[0], 0)
            out.append(("kfb" if kind == "k" else "pfb") if c == 2 else f"inc{c}")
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
    def one(t: str, n: int) -> str:
        if t in ("k", "p"):
            return f"{t}{n}"
        if t == "CO":
            return f"CO {n}"
        return t if n == 1 else f"{t} {n} times"

    return ", ".join(one(t, n) for t, n in group)


def _best_repeat(runs: list[tuple[str, int]]
                 ) -> tuple[list[tuple[str, int]], list[tuple[str, int]], int, list[tuple[str, int]]] | None:
    """The repeat covering most stitches: (runs before, the unit, how many times, runs after). The first and last
    unit may take their end run out of a longer run ("k8, k2tog, k5, k2tog" is "k3, *k5, k2tog" twice); among
    equal covers, a unit that begins with plain stitches and then the smaller unit."""
    best = None
    best_key: tuple[int, bool, int] | None = None
    n = len(runs)
    for size in range(1, min(8, n) + 1):
        for j in range(0, n - size + 1):
            unit = runs[j: j + size]
            lo = j
            while lo - size >= 0 and runs[lo - size: lo] == unit:
                lo -= size
            hi = j + size
            while runs[hi: hi + size] == unit:
                hi += size
            times = (hi - lo) // size
            head, tail = runs[:lo], runs[hi:]
            if size > 1 and lo - size >= 0 and runs[lo - size + 1: lo] == unit[1:] \
                    and runs[lo - size][0] == unit[0][0] and runs[lo - size][1] > unit[0][1]:
                head = runs[:lo - size] + [(unit[0][0], runs[lo - size][1] - unit[0][1])]
                times += 1
            if size > 1 and hi + size - 1 < n and runs[hi: hi + size - 1] == unit[:-1] \
                    and runs[hi + size - 1][0] == unit[-1][0] and runs[hi + size - 1][1] > unit[-1][1]:
                tail = [(unit[-1][0], runs[hi + size - 1][1] - unit[-1][1])] + runs[hi + size:]
                times += 1
            if times < 2:
                continue
            key = (times * sum(c for _, c in unit), unit[0][0] in ("k", "p"), -size)
            if best_key is None or key > best_key:
                best_key, best = key, (head, unit, times, tail)
    return best


def fold(tokens: list[str], to: str | None = "end") -> str:
    """The tokens in pattern language, the longest repeat folded: "k to end", "*k6, k2tog; rep from * to end",
    "k3, *k6, k2tog; rep from * 4 more times, k5" (the repeat written once, then how many more). ``to``: what the
    tokens run to, "end" (of the row) or "m" (the next marker); None: say the counts (where no marker is yet)."""
    if not tokens:
        return ""
    runs = _runs_of(tokens)
    if len(runs) == 1 and tokens[0] in ("k", "p") and to is not None:
        return f"{tokens[0]} to {to}"
    found = _best_repeat(runs)
    if found is None:
        return _say(runs)
    head, unit, times, tail = found
    parts = [_say(head)] if head else []
    if not tail and to is not None:
        parts.append(f"*{_say(unit)}; rep from * to {to}")
    else:
        parts.append(f"*{_say(unit)}; rep from * {times - 1} more time{'s' if times > 2 else ''}")
        if tail:
            parts.append(_say(tail))
    return ", ".join(parts)


def _to_the_shaping(seg: list[str], last: bool) -> str | None:
    """A section that is plain but for one shaping at an end, as a designer says it, in words that do not change
    with the size: "k to 2 sts before m, k2tog", "k to last st, kfb", "ssk, k to m"."""
    if len(seg) < 2:
        return None
    first, end = seg[0], seg[-1]
    takes = {"k2tog": 2, "ssk": 2, "p2tog": 2, "ssp": 2, "kfb": 1, "pfb": 1}
    plain = {"k2tog": "k", "ssk": "k", "kfb": "k", "p2tog": "p", "ssp": "p", "pfb": "p"}
    if end in takes and all(t == plain[end] for t in seg[:-1]):
        n = takes[end]  # "k to last st", "k to last 2 sts", "k to 1 st before m", "k to 2 sts before m"
        if last:
            return f"{plain[end]} to last {'st' if n == 1 else f'{n} sts'}, {end}"
        return f"{plain[end]} to {n} st{'s' if n > 1 else ''} before m, {end}"
    if first in takes and all(t == plain[first] for t in seg[1:]):
        return f"{first}, {plain[first]} to {'end' if last else 'm'}"
    return None


def _row_body(seg_tokens: list[list[str]], markers: list[str], place: bool) -> str:
    """A row's words, segment by segment in the order worked, with the markers between (placed with their letter
    on a part's first row, slipped after). A row of plain knits (or purls) across every marker is "k to end"."""
    flat = [t for seg in seg_tokens for t in seg]
    if not place and flat and len(set(flat)) == 1 and flat[0] in ("k", "p"):
        return f"{flat[0]} to end"
    out = []
    for i, seg in enumerate(seg_tokens):
        last = i == len(seg_tokens) - 1
        # placing the markers, the stitches up to each are counted (there is no marker yet to work to)
        said = None if place else _to_the_shaping(seg, last)
        out.append(said or fold(seg, "end" if last else None if place else "m"))
        if not last:
            out.append(f"pm {markers[i]}" if place else "sm")
    return ", ".join(out)


# --- reading a row back (the text's own check; tests read the text with a parser of their own) ---------------

_TOKEN = re.compile(r"(C\d[FB]p?|k2tog|ssk|p2tog|ssp|kfb|pfb|inc\d|k|p)(\d*)(?: (\d+) times)?")


def parse_row(text: str, width: int) -> tuple[int, int, int | None]:
    """Read an instruction row back: (loops taken, stitches made, the count it states). ``width``: the loops on
    the needle before it (what "to end" means). Rows without markers only."""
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


# --- the writer -------------------------------------------------------------------------------------------------

def _cm(x: float) -> str:
    """A length as a pattern gives it: to the half centimetre."""
    return f"{round(x * 2) / 2:g}"


def _inches(cm: float) -> str:
    """Centimetres in inches to the quarter inch (1 in = 2.54 cm exactly), "12¼"."""
    q = round(cm / 2.54 * 4)
    whole, frac = divmod(q, 4)
    mark = {0: "", 1: "¼", 2: "½", 3: "¾"}[frac]
    return f"{whole}{mark}" if whole or not mark else mark


def _uncounted(words: str) -> str:
    """A row's words without the count at its end."""
    return re.sub(r" \(\d+ sts\)\.$", "", words)


def _rows_worked(run: Run) -> int:
    """The full rows a part works (a cast-on part's row 0 is its cast-on)."""
    return len(run.full_rows) - (0 if any(run.starts.values()) else 1)


@dataclass
class _PartText:
    """One part's text: its heading, its lines and the data the API gives of it."""

    heading: str
    lines: list[str]
    data: dict[str, Any]


class _Writer:
    def __init__(self, kp: KnitPattern, metres_per_100g: float) -> None:
        self.kp = kp
        self.metres_per_100g = metres_per_100g
        self.lean_of = _lean_of(kp)
        self.part = {run.id: run.id + 1 for run in kp.runs}
        self.holders = 0
        self.short_rows = False
        self.stitch_run = [r for r, _ in kp.stitch_row]

    # each part's final loops (short rows after the last full row replace their span)
    def final_loops(self, run: Run) -> list[int]:
        needle: list[int] = []
        for row in run.rows:
            if row.short is None:
                needle = list(row.stitches)
            else:
                lo, hi = row.short
                needle[lo:hi] = row.stitches
        return needle

    def seg_slices(self, row: Row) -> list[tuple[int, int]]:
        out, at = [], 0
        for _, n in row.segments:
            out.append((at, at + n))
            at += n
        return out

    def row_line(self, run: Run, row: Row, label: str, wrong_side: bool, place: bool) -> str:
        kids = self.row_children(row.stitches)
        segs = [self._seg_tokens(row.stitches[a:b], wrong_side, kids) for a, b in self.seg_slices(row)]
        markers = _run_markers(self.kp, run)
        if wrong_side:
            segs.reverse()
            markers = markers[::-1]
        return f"{label}: {_row_body(segs, markers, place)} ({row.count} sts)."

    def row_children(self, stitches: list[int]) -> dict[int, int]:
        """How many of these stitches each loop below gives (an increase gives 2 in its row)."""
        out: dict[int, int] = {}
        for s in stitches:
            for x in self.kp.parents[s]:
                out[x] = out.get(x, 0) + 1
        return out

    def _seg_tokens(self, stitches: list[int], wrong_side: bool, kids: dict[int, int]) -> list[str]:
        return _tokens(self.kp, stitches, kids, wrong_side, self.lean_of)

    def start(self, run: Run) -> tuple[list[str], bool]:
        """How the part begins; → its lines and whether it is cast on (its row 0 is the cast-on)."""
        first = run.rows[0]
        sources = sorted({r for src in run.starts.values() if src for r in src})
        if not sources:
            line = f"CO {first.count} sts."
            if run.closed:
                line += " Join to work in the round, being careful not to twist; pm for beg of rnd."
            return [line], True
        held: dict[int, int] = {}
        # the loops each source part left for this part (counted once a loop)
        for r in sources:
            held[r] = sum(1 for x in self.final_loops(self.kp.runs[r])
                          if any(self.stitch_run[c] == run.id for c in self._kids(x)))
        said = ", then ".join(f"the {held[r]} sts held from Part {self.part[r]}" for r in sources)
        line = f"Place on the needle {said} ({sum(held.values())} sts)."
        if any(not self.kp.parents[s] for s in first.stitches):
            line += " Cast on the new sts where the first row says (backward-loop cast-on)."
        if run.closed:
            line += " Join to work in the round; pm for beg of rnd."
        return [line], False

    def _kids(self, x: int) -> list[int]:
        if not hasattr(self, "_kid_index"):
            idx: dict[int, list[int]] = {}
            for s, par in enumerate(self.kp.parents):
                for p in par:
                    idx.setdefault(p, []).append(s)
            self._kid_index = idx
        return self._kid_index.get(x, [])

    def end(self, run: Run) -> str:
        """How the part ends: bound off, or held for the parts that go on from it, named by markers."""
        loops = self.final_loops(run)
        slices = self.seg_slices(run.full_rows[-1])
        # (first segment, last segment, count, the part it goes on to or None): neighbouring segments alike merged
        spans: list[tuple[int, int, int, int | None]] = []
        for i, (a, b) in enumerate(slices):
            for s in loops[a:b]:
                kids = {self.stitch_run[c] for c in self._kids(s) if self.stitch_run[c] != run.id}
                to = min(kids) if kids else None
                if spans and spans[-1][3] == to:
                    spans[-1] = (spans[-1][0], i, spans[-1][2] + 1, to)
                else:
                    spans.append((i, i, 1, to))
        whole = len(spans) == 1
        fates = [("all" if whole else f"between {_bounds(self.kp, run, i)[0]} and {_bounds(self.kp, run, j)[1]}", k, to)
                 for i, j, k, to in spans]
        n = len(loops)
        going = sorted({t for _, _, t in fates if t is not None})
        drop = "" if len(slices) == 1 else "; remove markers"
        if not going:
            if run.closed and n <= 12:
                return (f"Break yarn, leaving a 20 cm tail; thread it through the remaining {n} sts, pull tight "
                        "and fasten off.")
            return f"BO all {n} sts{drop}."
        if all(t == going[0] for _, _, t in fates):
            return f"Leave the {n} sts on the needle (or a holder) for Part {self.part[going[0]]}{drop}."
        said = []
        for where, k, to in fates:
            w = "" if where == "all" else f" {where}"
            if to is None:
                said.append(f"BO {k} sts{w}")
            else:
                self.holders += 1
                said.append(f"place {k} sts{w} on a holder for Part {self.part[to]}")
        text = "; ".join(said)
        return text[0].upper() + text[1:] + f" ({n} sts){drop}."

    def part_text(self, run: Run) -> _PartText:
        kp = self.kp
        how = "in the round" if run.closed else "flat"
        heading = f"Part {self.part[run.id]} (piece {run.piece + 1}, {how})"
        lines, cast_on = self.start(run)
        rows = run.rows[1:] if cast_on else run.rows
        body: list[tuple[str, str, int, Row | None]] = []  # (label kind, body text, number, row)
        n_full = 0
        short_turn = 0
        placed = False
        for row in rows:
            if row.short is None:
                n_full += 1
                ws = (not run.closed) and n_full % 2 == 0
                label = f"Rnd {n_full}" if run.closed else f"Row {n_full} ({'WS' if ws else 'RS'})"
                text = self.row_line(run, row, label, ws, place=not placed)
                placed = True
                body.append(("row", text, n_full, row))
            else:
                self.short_rows = True
                back = short_turn % 2 == 1  # a pair: there on the right side, back on the wrong side
                short_turn += 1
                toks = self._seg_tokens(row.stitches, back, self.row_children(row.stitches))
                lo, hi = row.short
                where = f"sts {lo + 1}–{hi}" if not back else f"back over sts {hi}–{lo + 1}"
                said = fold(toks, None)
                body.append(("short", f"Short row {short_turn} ({'WS' if back else 'RS'}, {where}): {said}, w&t "
                                      f"({len(toks)} sts worked).", 0, None))
        lines += self._collapse(run, body, cast_on)
        lines.append(self.end(run))
        first, last = run.full_rows[0], run.full_rows[-1]
        data = {"part": self.part[run.id], "piece": run.piece + 1, "patches": run.patches, "closed": run.closed,
                "rows": lines, "first_count": first.count, "last_count": last.count,
                "markers": _run_markers(kp, run)}
        return _PartText(heading, lines, data)

    def _collapse(self, run: Run, body: list[tuple[str, str, int, Row | None]], cast_on: bool) -> list[str]:
        """Rows alike said once: in the round, consecutive rounds of the same words and count ("Rnds 5–63: …"); flat,
        a stretch where each row repeats the row two before ("Rows 5–62: on RS rows …; on WS rows …"). A stretch of
        rows alike has one count: it is worked even, to the length it says."""
        out: list[str] = []
        g = self.kp.gauge
        since = "from the cast-on edge" if cast_on else "from the start of this part"

        def words(k: int) -> str | None:
            kind, text, _, _ = body[k]
            return text.split(": ", 1)[1] if kind == "row" and "pm " not in text else None

        step, least = (1, 2) if run.closed else (2, 4)
        i = 0
        while i < len(body):
            # rows i … i+step-1 are the stretch's first round (or pair of rows); each after repeats the one step before
            e = i + step - 1 if all(words(k) is not None for k in range(i, min(i + step, len(body)))) else i
            while e + 1 < len(body) and words(e + 1) is not None and words(e + 1) == words(e + 1 - step):
                e += 1
            if words(i) is None or e - i + 1 < least:
                # rounds that repeat the same shaping (their words alike but for the count): said once, with the
                # count at the end ("Rnds 10–15: k to 2 sts before m, k2tog, … (34 sts at the end).")
                e = i
                first = words(i)
                while run.closed and first is not None and e + 1 < len(body) \
                        and _uncounted(words(e + 1) or "") == _uncounted(first):
                    e += 1
                end_row = body[e][3]
                if e > i and first is not None and end_row is not None:
                    out.append(f"Rnds {body[i][2]}–{body[e][2]}: {_uncounted(first)} ({end_row.count} sts at the end).")
                    i = e + 1
                    continue
                out.append(body[i][1])
                i += 1
                continue
            a, b = body[i][2], body[e][2]
            measure = f" Work even until the piece measures {_cm(b / g.rows_per_cm)} cm {since}."
            if run.closed:
                out.append(f"Rnds {a}–{b}: {words(i)}{measure}")
            else:
                rs, ws = (i, i + 1) if "(RS)" in body[i][1] else (i + 1, i)
                cnt = re.search(r" \((\d+) sts\)\.$", body[i][1])
                assert cnt is not None
                said = [re.sub(r" \(\d+ sts\)\.$", "", words(k) or "") for k in (rs, ws)]
                both = said[0] if said[0] == said[1] else f"on RS rows {said[0]}; on WS rows {said[1]}"
                out.append(f"Rows {a}–{b}: {both} ({cnt.group(1)} sts).{measure}")
            i = e + 1
        return out

    # --- seams -------------------------------------------------------------------------------------------------

    def join_words(self, join: dict[str, Any]) -> str:
        """One side of a seam, as the knitter finds it: an edge of a part between markers, with its count."""
        kp, p = self.kp, join["patch"]
        runs = [r for r in kp.runs if p in r.patches]
        if join["edge"] == "row ends":
            edge = "left" if join.get("end") == "end" else "right"
            rows = sum(_rows_worked(r) for r in runs)
            parts = ", ".join(str(self.part[r.id]) for r in runs)
            return f"the row ends at the {edge} edge (RS facing) of Part{'s' if len(runs) > 1 else ''} {parts} " \
                   f"({rows} rows)"
        run = runs[-1] if join["edge"] == "last row" else runs[0]
        i = run.patches.index(p)
        row = run.full_rows[-1] if join["edge"] == "last row" else run.rows[0]
        count = dict(row.segments)[p]
        where = _where(kp, run, i)
        w = f"all {count} sts" if where == "all" else f"{where}, {count} sts"
        if join["edge"] == "last row":
            return f"the bound-off edge of Part {self.part[run.id]} ({w})"
        cast_mid = any(kp.parents[s] for s in run.rows[0].stitches)
        if cast_mid:
            return f"the sts cast on in the first row of Part {self.part[run.id]} ({w})"
        return f"the cast-on edge of Part {self.part[run.id]} ({w})"

    def seams(self) -> list[str]:
        out = []
        for k, seam in enumerate(self.kp.seams):
            x, y = seam["joins"]
            out.append(f"Seam {letter(k)} ({_cm(seam['length_cm'])} cm): sew {self.join_words(x)} to "
                       f"{self.join_words(y)}.")
        return out

    # --- the whole pattern -------------------------------------------------------------------------------------

    def sections(self, title: str, size_line: str | None = None) -> tuple[list[Section], Materials,
                                                                         list[dict[str, Any]]]:
        kp, g = self.kp, self.kp.gauge
        parts = [self.part_text(run) for run in kp.runs]
        seams = self.seams()
        mat = materials(kp, self.metres_per_100g, markers=max((len(_run_markers(kp, r)) for r in kp.runs),
                                                              default=0) + any(r.closed for r in kp.runs),
                        holders=self.holders, circular=any(r.closed for r in kp.runs))
        measures = []
        if size_line:
            measures.append(size_line)
        for run in kp.runs:
            first, last = run.full_rows[0].count, run.full_rows[-1].count
            around = "around" if run.closed else "wide"
            w0, w1 = first / g.stitches_per_cm, last / g.stitches_per_cm
            h = _rows_worked(run) / g.rows_per_cm
            measures.append(f"Part {self.part[run.id]}: {_cm(w0)} cm ({_inches(w0)} in) {around} at the start, "
                            f"{_cm(w1)} cm ({_inches(w1)} in) at the end, {_cm(h)} cm ({_inches(h)} in) long.")
        widest = max(r.count for run in kp.runs for r in run.full_rows) / g.stitches_per_cm
        measures.append(f"Largest {'circumference' if any(r.closed for r in kp.runs) else 'width'}: {_cm(widest)} cm "
                        f"({_inches(widest)} in).")
        pieces = len({r.piece for r in kp.runs})
        notes = [f"The pattern is {pieces} piece{'s' if pieces > 1 else ''} in {len(kp.runs)} "
                 f"part{'s' if len(kp.runs) > 1 else ''}, numbered from 1, worked in the order given."]
        if any(_run_markers(kp, r) for r in kp.runs):
            notes.append("Markers are placed between the sections of a row (pm D) on a part's first row; slip them "
                         "as you come to them (sm). The seams in the finishing are found by them.")
        if self.short_rows:
            notes.append("Short rows are worked by wrap and turn (w&t): work the stitches the short row names (slip "
                         "the stitches before them purlwise, without working them), bring the yarn between the "
                         "needles, slip the next stitch purlwise, take the yarn back, return the slipped stitch to "
                         "the left needle and turn. On the next full row, work each wrap together with the stitch "
                         "it wraps.")
        notes.append("Shaping is spread evenly over each section between markers, as each row says; rows alike are "
                     "given once with the rows they cover.")
        notes += [n[0].upper() + n[1:] + "." for n in kp.notes]
        finishing = []
        if seams:
            ratio = Fraction(g.rows_per_10cm / g.stitches_per_10cm).limit_denominator(4)
            finishing.append("Sew each seam with the right side facing, matching the edges stitch for stitch; where "
                             f"row ends meet stitches, about {ratio.numerator} row ends to every {ratio.denominator} "
                             f"st{'s' if ratio.denominator > 1 else ''} (the gauge).")
            finishing += seams
        finishing.append("Weave in the ends. Block to the measurements.")
        piece_text = "\n".join(ln for pt in parts for ln in pt.lines) + "\n".join(finishing)
        used = used_abbreviations(piece_text)
        abbreviations = [f"{a} = {ABBREVIATIONS[a]}" for a in used]
        out = [Section("Materials", mat.lines(), "materials"), Section("Gauge", [gauge_line(g)], "gauge"),
               Section("Finished measurements", measures, "measurements"),
               Section("Abbreviations", abbreviations, "abbreviations"), Section("Notes", notes, "notes")]
        out += [Section(pt.heading, pt.lines, "piece") for pt in parts]
        out.append(Section("Finishing", finishing, "finishing"))
        return out, mat, [pt.data for pt in parts]


def used_abbreviations(text: str) -> list[str]:
    """The abbreviations ``text`` uses, in the order of :data:`ABBREVIATIONS`."""
    return [a for a, rx in _USED.items() if a in ABBREVIATIONS and rx.search(text)]


def render(title: str, sections: list[Section]) -> str:
    """The pattern's text: the title, then each section's heading in capitals and its lines (a part's rows
    indented)."""
    lines = [title, ""]
    for sec in sections:
        lines.append(sec.heading.upper() if sec.kind != "piece" else sec.heading)
        pad = "  " if sec.kind == "piece" else ""
        lines += [pad + ln for ln in sec.lines]
        lines.append("")
    return "\n".join(lines).rstrip("\n") + "\n"


def seam_letters(kp: KnitPattern) -> dict[str, str]:
    """Letter → what it names: first the seams, in ``kp.seams`` order (seam k is ``letter(k)``: the schematic
    letters them the same way), then the markers placed at patch boundaries (``marker_keys`` order). Each
    description starts "Seam" or "Marker" and is the text's own words."""
    w = _Writer(kp, DEFAULT_METRES_PER_100G)
    out = {letter(k): "Seam " + line.split(" ", 1)[1] for k, line in enumerate(w.seams())}
    for (piece, a, b), name in _marker_names(kp).items():
        parts = [w.part[r.id] for r in kp.runs if r.piece == piece and a in r.patches and b in r.patches]
        out[name] = (f"Marker {name}: in Part{'s' if len(parts) > 1 else ''} {', '.join(map(str, parts))}, where "
                     f"patch {a} ends and patch {b} begins")
    return out


def hand_pattern(kp: KnitPattern, title: str = "Knit pattern",
                 metres_per_100g: float = DEFAULT_METRES_PER_100G) -> HandPattern:
    """The pattern of a stitch graph knit in a yarn of ``metres_per_100g``: materials, gauge, measurements,
    abbreviations, notes, one section per part in the order they are worked, finishing."""
    secs, mat, parts = _Writer(kp, metres_per_100g).sections(title)
    return HandPattern(render(title, secs), secs, mat, seam_letters(kp), parts=parts)


# --- graded sizes -------------------------------------------------------------------------------------------------

#: the abbreviations with a digit (kept as they are) and the numbers a size can change ("52" of "k52", "2.5 cm",
#: "12¼ in")
_NUMBER = re.compile(r"(k2tog|p2tog|C\d[FB]p?|inc\d)|(\d+(?:\.\d+)?[¼½¾]?|[¼½¾])")


def _template(line: str) -> tuple[str, list[str]]:
    """A line's words with its numbers taken out, and the numbers ("more time" and "more times" alike)."""
    nums: list[str] = []

    def take(m: re.Match[str]) -> str:
        if m.group(1):
            return m.group(1)
        nums.append(m.group(2))
        return "\0"

    tpl = _NUMBER.sub(take, line)
    return re.sub(r"more times?", "more times", tpl), nums


def _merge_line(lines: list[str]) -> str:
    """One line of every size, its words the same: each number that differs as "110 (120, 132)"."""
    values = [_template(x)[1] for x in lines]
    slot = iter(range(len(values[0])))

    def put(m: re.Match[str]) -> str:
        if m.group(1):
            return m.group(1)
        k = next(slot)
        vals = [v[k] for v in values]
        return vals[0] if len(set(vals)) == 1 else f"{vals[0]} ({', '.join(vals[1:])})"

    text = _NUMBER.sub(put, lines[0])

    def plural(m: re.Match[str]) -> str:
        nums = [int(x) for x in re.findall(r"\d+", m.group(1))]
        return f"{m.group(1)} more time{'s' if any(n != 1 for n in nums) else ''}"

    return re.sub(r"(\d+(?: \([\d, ]+\))?) more times?", plural, text)


#: the share of a section's lines that must agree across the sizes for them to be interleaved line by line
ALIGNED = 0.8


def _merge_lines(per_size: list[list[str]], names: list[str]) -> list[str]:
    """The lines of one section in every size, merged: lines whose words agree in order in every size are one line
    with the numbers of each; between them, the lines only some sizes have or whose words differ are given per
    size, each tagged with its size ("[54 cm] Rnd 7: …")."""
    keys = [[_template(x)[0] for x in lines] for lines in per_size]
    if all(k == keys[0] for k in keys):
        return [_merge_line([lines[i] for lines in per_size]) for i in range(len(per_size[0]))]
    # anchors: lines of the first size matched, in order, in every other size
    maps: list[dict[int, int]] = []
    for k in keys[1:]:
        sm = difflib.SequenceMatcher(a=keys[0], b=k, autojunk=False)
        m: dict[int, int] = {}
        for a, b, n in sm.get_matching_blocks():
            for t in range(n):
                m[a + t] = b + t
        maps.append(m)
    anchors = [i for i in range(len(keys[0])) if all(i in m for m in maps)]
    if len(anchors) < ALIGNED * max(len(x) for x in per_size):
        # too little in common to interleave: the lines that agree at the start and the end merged, each size's
        # lines between given as a block of its own (easier to follow than sizes taking turns line by line)
        head = 0
        while head < min(map(len, keys)) and all(k[head] == keys[0][head] for k in keys):
            head += 1
        tail = 0
        while tail < min(map(len, keys)) - head and all(k[-1 - tail] == keys[0][-1 - tail] for k in keys):
            tail += 1
        block = [_merge_line([lines[i] for lines in per_size]) for i in range(head)]
        for name, lines in zip(names, per_size, strict=True):
            block += [f"[{name}] {line}" for line in lines[head: len(lines) - tail]]
        return block + [_merge_line([lines[len(lines) - tail + i] for lines in per_size]) for i in range(tail)]
    out: list[str] = []
    prev = [-1] * len(per_size)
    for i in [*anchors, None]:
        at = [len(per_size[0]) if i is None else i] + [len(per_size[s + 1]) if i is None else maps[s][i]
                                                       for s in range(len(maps))]
        for s, lines in enumerate(per_size):
            for line in lines[prev[s] + 1: at[s]]:
                out.append(f"[{names[s]}] {line}")
        if i is not None:
            out.append(_merge_line([per_size[s][at[s]] for s in range(len(per_size))]))
        prev = at
    return out


def hand_pattern_sizes(kps: list[KnitPattern], names: list[str], title: str = "Knit pattern",
                       metres_per_100g: float = DEFAULT_METRES_PER_100G, measure: str = "largest circumference"
                       ) -> HandPattern:
    """One pattern for several sizes of the same layout and labelling (``kps``, smallest first, named by
    ``names`` such as "54 cm"): each number that differs given per size, "CO 110 (120, 132) sts"."""
    if len(kps) < 2:
        raise ValueError("graded: give at least two sizes")
    names_line = f"Sizes: {names[0]} ({', '.join(names[1:])}) {measure}. The numbers for the larger sizes are in " \
                 "parentheses; where a line is for some sizes only it begins with its size in brackets."
    writers = [_Writer(kp, metres_per_100g) for kp in kps]
    made = [w.sections(title, names_line) for w in writers]
    secs0 = made[0][0]
    if any(len(m[0]) != len(secs0) for m in made):
        raise ValueError("graded: the sizes are not the same layout")
    merged = []
    for k, sec in enumerate(secs0):
        per = [m[0][k].lines for m in made]
        lines = per[0] if sec.kind == "abbreviations" else _merge_lines(per, names)
        if sec.kind == "abbreviations":  # every size's abbreviations
            lines = [f"{a} = {ABBREVIATIONS[a]}" for a in
                     used_abbreviations("\n".join(ln for m in made for s in m[0] if s.kind in ("piece", "finishing")
                                                  for ln in s.lines))]
        merged.append(Section(_merge_line([m[0][k].heading for m in made]), lines, sec.kind))
    sizes = [(n, m[1]) for n, m in zip(names, made, strict=True)]
    return HandPattern(render(title, merged), merged, made[0][1], seam_letters(kps[0]), parts=made[0][2],
                       sizes=sizes)
