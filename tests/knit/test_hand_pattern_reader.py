"""A knitter's reading of a hand pattern (used by test_hand_pattern_text.py; its own tests at the end), written
from the pattern's abbreviations (not from the writer's code):
every row is worked on a simulated pair of needles — stitches and named markers on the left needle, worked one
abbreviation at a time onto the right — so a row that takes more or fewer stitches than the needle holds, a count
that is not what the row makes, a marker slipped where there is none or passed over, a held stitch count that
does not match where it is picked up, or a seam that names a marker never placed, fails the reading.

What each abbreviation takes from the left needle and makes on the right, from the pattern's own ABBREVIATIONS
section (standard: Craft Yarn Council's knitting abbreviations list): k, p 1 → 1; k2tog, ssk, p2tog, ssp 2 → 1;
kfb, pfb 1 → 2; incN 1 → N; CnF, CnB (and …p) n → n; CO n 0 → n; pm places a marker, sm slips one. "k to end"
works every stitch left, slipping markers on the way ("slip markers as you come to them"); "to m" works to the
next marker; "*…; rep from * to end / to m / N more times" repeats the unit.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import pytest

#: taken, made — typed from the abbreviation list, not imported from the writer
COST = {"k": (1, 1), "p": (1, 1), "k2tog": (2, 1), "ssk": (2, 1), "p2tog": (2, 1), "ssp": (2, 1),
        "kfb": (1, 2), "pfb": (1, 2)}

_NUM = r"\d+(?:\.\d+)?[¼½¾]?"


class ReadError(AssertionError):
    pass


@dataclass
class Needle:
    """The stitches on the needle in working order: "s" a stitch, "m:X" marker X."""

    items: list[str]

    @property
    def stitches(self) -> int:
        return sum(1 for x in self.items if x == "s")

    def markers(self) -> list[str]:
        return [x[2:] for x in self.items if x.startswith("m:")]

    def between(self, left: str, right: str) -> int:
        """Stitches between two markers (or the ends), in this needle's order."""
        items = self.items
        i = 0 if left in ("beg of rnd", "the right edge") else items.index(f"m:{left}") + 1
        j = len(items) if right in ("end of rnd", "the left edge") else items.index(f"m:{right}")
        if j < i:
            raise ReadError(f"{left} is not before {right}")
        return sum(1 for x in items[i:j] if x == "s")


@dataclass
class PartRead:
    number: int
    closed: bool
    cast_on: bool
    #: stitches between markers in every full row, in right-side order (rows numbered from 1)
    segments: list[list[int]] = field(default_factory=list)
    counts: list[int] = field(default_factory=list)
    #: the words worked in each full row (a stretch of rows alike expanded: one entry a row)
    row_words: list[str] = field(default_factory=list)
    short_rows: list[int] = field(default_factory=list)  # stitches worked in each short row
    placed: set[str] = field(default_factory=set)
    first_row: Needle | None = None  # the needle after the first row (its markers placed), right-side order
    #: the stitches the first row took from the needle between its markers (the cast-on edge's sections)
    first_taken: list[int] = field(default_factory=list)
    end_needle: Needle | None = None  # before the bind-off, right-side order
    bound_off: int = 0
    held_for: dict[int, int] = field(default_factory=dict)
    rows_worked: int = 0


class Reader:
    def __init__(self, text: str) -> None:
        self.text = text
        self.parts: dict[int, PartRead] = {}
        self.held: dict[tuple[int, int], int] = {}  # (from part, for part) → stitches
        self.sections = self._sections(text)
        self.tokens_used: set[str] = set()
        self.taken: list[int] = [0]  # stitches taken from the left needle in this row, per section between markers

    @staticmethod
    def _sections(text: str) -> list[tuple[str, list[str]]]:
        out: list[tuple[str, list[str]]] = []
        for line in text.splitlines()[1:]:
            if not line.strip():
                continue
            if line.startswith("  "):
                out[-1][1].append(line.strip())
            elif re.fullmatch(r"[A-Z][A-Z ]+", line) or re.match(r"Part \d+ \(", line):
                out.append((line, []))
            else:
                out[-1][1].append(line)
        return out

    # --- a row ---------------------------------------------------------------------------------------------

    def _items(self, body: str) -> list[tuple[str, str | None]]:
        """The body as (kind, text): ("rep", unit + how) or ("one", item)."""
        out: list[tuple[str, str | None]] = []
        pos = 0
        for m in re.finditer(r"\*(.*?); rep from \* (to end|to m|\d+ more times?)", body):
            out += [("one", x.strip()) for x in body[pos:m.start()].split(",") if x.strip()]
            out.append(("rep", m.group(1) + "|" + m.group(2)))
            pos = m.end()
        out += [("one", x.strip()) for x in body[pos:].split(",") if x.strip()]
        return out

    def _one(self, item: str, left: list[str], right: list[str], part: PartRead) -> None:
        m = re.fullmatch(r"pm ([A-Z]+)", item)
        if m:
            right.append(f"m:{m.group(1)}")
            self.taken.append(0)
            part.placed.add(m.group(1))
            self.tokens_used.add("pm")
            return
        if item == "sm":
            if not left or not left[0].startswith("m:"):
                raise ReadError(f"sm with no marker next ({left[:3]})")
            right.append(left.pop(0))
            self.taken.append(0)
            self.tokens_used.add("sm")
            return
        m = re.fullmatch(r"([kp]) to (?:last (\d+ sts|st)|(1 st|\d+ sts) before m)", item)
        if m:  # work until that many stitches are left before the end (or the next marker)
            self.tokens_used.add(m.group(1))
            if m.group(3):
                self.tokens_used.add("m")
            ahead = left.index(next(x for x in left if x.startswith("m:"))) if m.group(3) else len(left)
            if m.group(3) and not any(x.startswith("m:") for x in left):
                raise ReadError("worked to a marker that is not there")
            said = m.group(2) or m.group(3)
            n = 1 if said == "st" else int(said.split()[0])
            if any(x.startswith("m:") for x in left[:ahead]) or ahead < n:
                raise ReadError(f"{item}: {ahead} sts left")
            for _ in range(ahead - n):
                left.pop(0)
                right.append("s")
                self.taken[-1] += 1
            return
        m = re.fullmatch(r"([kp]) to (end|m)", item)
        if m:
            self.tokens_used.add(m.group(1))
            if m.group(2) == "m":
                self.tokens_used.add("m")
            while left and not (m.group(2) == "m" and left[0].startswith("m:")):
                x = left.pop(0)
                right.append(x)  # a marker on the way to the end is slipped
                if x.startswith("m:"):
                    self.taken.append(0)
                else:
                    self.taken[-1] += 1
            if m.group(2) == "m" and not left:
                raise ReadError("worked to a marker that is not there")
            return
        m = re.fullmatch(r"CO (\d+)", item)
        if m:
            right += ["s"] * int(m.group(1))
            self.tokens_used.add("CO")
            return
        m = re.fullmatch(r"(k2tog|ssk|p2tog|ssp|kfb|pfb|inc(\d)|C(\d)[FB]p?|k|p)(\d*)(?: (\d+) times)?", item)
        if not m:
            raise ReadError(f"cannot read {item!r}")
        tok = m.group(1)
        self.tokens_used.add(tok)
        if m.group(2):
            cost = (1, int(m.group(2)))
        elif m.group(3):
            cost = (int(m.group(3)), int(m.group(3)))
        else:
            cost = COST[tok]
        times = int(m.group(4)) if m.group(4) else int(m.group(5)) if m.group(5) else 1
        for _ in range(times):
            for _ in range(cost[0]):
                if not left or left[0] != "s":
                    raise ReadError(f"{item}: {'a marker is in the way' if left else 'no stitches left'}")
                left.pop(0)
                self.taken[-1] += 1
            right += ["s"] * cost[1]

    def work(self, body: str, needle: Needle, part: PartRead) -> Needle:
        """Work one row's words over the needle; → the right needle. Every stitch must be worked."""
        left, right = list(needle.items), []
        self.taken = [0]
        for kind, it in self._items(body):
            assert it is not None
            if kind == "one":
                self._one(it, left, right, part)
                continue
            unit, how = it.split("|")
            pieces = [x.strip() for x in unit.split(",")]
            self.tokens_used.add("rep")
            if how.endswith("more time") or how.endswith("more times"):
                n = int(how.split()[0]) + 1
                for _ in range(n):
                    for p in pieces:
                        self._one(p, left, right, part)
            else:
                stop = (lambda: not left) if how == "to end" else (lambda: not left or left[0].startswith("m:"))
                if how == "to m":
                    self.tokens_used.add("m")
                while not stop():
                    for p in pieces:
                        self._one(p, left, right, part)
                if how == "to m" and not left:
                    raise ReadError("repeated to a marker that is not there")
        if left:
            raise ReadError(f"row left {sum(1 for x in left if x == 's')} sts unworked: {body[:80]}")
        return Needle(right)

    # --- a part --------------------------------------------------------------------------------------------

    def read_part(self, heading: str, lines: list[str]) -> PartRead:
        m = re.match(r"Part (\d+) \(piece (\d+), (in the round|flat)\)", heading)
        if not m:
            raise ReadError(f"not a part heading: {heading}")
        number, closed = int(m.group(1)), m.group(3) == "in the round"
        start = lines[0]
        co = re.match(r"CO (\d+) sts\.", start)
        part = PartRead(number, closed, co is not None)
        if co:
            needle = Needle(["s"] * int(co.group(1)))
            self.tokens_used.add("CO")
        else:
            total = 0
            for n, src in re.findall(r"the (\d+) sts held from Part (\d+)", start):
                got = self.held.pop((int(src), number), None)
                if got != int(n):
                    raise ReadError(f"Part {number} takes {n} sts from Part {src}, which held {got} for it")
                total += int(n)
            stated = re.search(r"\((\d+) sts\)\.", start)
            if not stated or int(stated.group(1)) != total:
                raise ReadError(f"{start}: the held stitches add up to {total}")
            needle = Needle(["s"] * total)
        if closed and "pm for beg of rnd" not in start:
            raise ReadError(f"Part {number}: a round with no beginning-of-round marker")
        if "pm for beg of rnd" in start:
            self.tokens_used.add("pm")
        expect = 1
        rs_order = True  # the left needle holds the stitches in right-side order (flat: after a WS row)
        for line in lines[1:-1]:
            m = re.fullmatch(r"Short row \d+ \((RS|WS), (?:sts (\d+)–(\d+)|back over sts (\d+)–(\d+))\): (.*), w&t "
                             r"\((\d+) sts worked\)\.", line)
            if m:
                lo, hi = (int(m.group(2)), int(m.group(3))) if m.group(2) else (int(m.group(5)), int(m.group(4)))
                n = int(m.group(7))
                if n != hi - lo + 1 or not 1 <= lo <= hi <= needle.stitches:
                    raise ReadError(f"{line}: the span is not on the needle ({needle.stitches} sts)")
                span = Needle(["s"] * n)
                worked = self.work(m.group(6), span, part)
                if worked.stitches != n:
                    raise ReadError(f"{line}: makes {worked.stitches}")
                part.short_rows.append(n)
                self.tokens_used.add("w&t")
                continue
            m = re.fullmatch(r"(Rnds?|Rows?) (\d+)(?:–(\d+))?(?: \((RS|WS)\))?: (.*?) \((\d+) sts( at the end)?\)\."
                             r"(?: Work even "
                             r"until the piece measures (" + _NUM + r") cm from (?:the cast-on edge|the start of this "
                             r"part)\.)?", line)
            if not m:
                raise ReadError(f"cannot read the line {line!r}")
            a = int(m.group(2))
            b = int(m.group(3) or a)
            if a != expect:
                raise ReadError(f"Part {number}: {line[:20]} after row {expect - 1}")
            if m.group(1).startswith("Rnd") != closed:
                raise ReadError(f"{line[:20]}: rounds and rows mixed")
            body, stated = m.group(5), int(m.group(6))
            for n in range(a, b + 1):
                ws = not closed and n % 2 == 0
                if m.group(4) and (m.group(4) == "WS") != ws:
                    raise ReadError(f"{line[:20]}: row {n} is {'WS' if ws else 'RS'}")
                said = body
                alt = re.fullmatch(r"on RS rows (.*); on WS rows (.*)", body)
                if alt:
                    said = alt.group(2) if ws else alt.group(1)
                before = needle.markers()
                needle = self.work(said, needle, part)
                at_end = m.group(7) is not None  # "(34 sts at the end)": the count after the last of the rows
                if needle.stitches != stated and (not at_end or n == b):
                    raise ReadError(f"{line[:40]}: row {n} makes {needle.stitches}, says {stated}")
                if [x for x in needle.markers() if x in before] != before:
                    raise ReadError(f"{line[:40]}: markers lost or out of order")
                if not closed:  # the work is turned: the right needle is now the left, in the other order
                    needle = Needle(needle.items[::-1])
                    rs_order = not rs_order
                rs = needle if (closed or rs_order) else Needle(needle.items[::-1])
                if part.first_row is None:
                    part.first_row = rs
                    part.first_taken = list(self.taken)
                segs, k = [], 0
                for x in rs.items:
                    if x.startswith("m:"):
                        segs.append(k)
                        k = 0
                    else:
                        k += 1
                segs.append(k)
                part.segments.append(segs)
                part.counts.append(needle.stitches)
                part.row_words.append(said)
            expect = b + 1
            if m.group(8) is not None:  # the length it says is the rows worked at the gauge (checked by the caller)
                part.__dict__.setdefault("lengths", []).append((b, float(m.group(8).rstrip("¼½¾"))))
        part.rows_worked = expect - 1
        rs = needle if (closed or rs_order) else Needle(needle.items[::-1])
        part.end_needle = rs
        self._end(lines[-1], rs, part)
        return part

    def _end(self, line: str, needle: Needle, part: PartRead) -> None:
        n = needle.stitches
        m = re.fullmatch(r"BO all (\d+) sts(?:; remove markers)?\.", line) or re.fullmatch(
            r"Break yarn, leaving a 20 cm tail; thread it through the remaining (\d+) sts, pull tight and fasten "
            r"off\.", line)
        if m:
            if int(m.group(1)) != n:
                raise ReadError(f"{line}: the needle holds {n}")
            part.bound_off = n
            if line.startswith("BO"):
                self.tokens_used.add("BO")
            return
        m = re.fullmatch(r"Leave the (\d+) sts on the needle \(or a holder\) for Part (\d+)(?:; remove markers)?\.",
                         line)
        if m:
            if int(m.group(1)) != n:
                raise ReadError(f"{line}: the needle holds {n}")
            self.held[(part.number, int(m.group(2)))] = n
            part.held_for[int(m.group(2))] = n
            return
        m = re.fullmatch(r"(.*) \((\d+) sts\)(?:; remove markers)?\.", line)
        if not m or int(m.group(2)) != n:
            raise ReadError(f"cannot read the end {line!r} over {n} sts")
        total = 0
        for clause in m.group(1).split("; "):
            c = re.fullmatch(r"(?:BO|bO) (\d+) sts(?: between (.+?) and (.+))?", clause) or re.fullmatch(
                r"[Pp]lace (\d+) sts(?: between (.+?) and (.+?))? on a holder for Part (\d+)", clause)
            if not c:
                raise ReadError(f"cannot read {clause!r}")
            k = int(c.group(1))
            if c.group(2) and needle.between(c.group(2), c.group(3)) != k:
                raise ReadError(f"{clause}: {needle.between(c.group(2), c.group(3))} sts there")
            total += k
            if clause[0] in "Pp":
                to = int(c.group(4))
                self.held[(part.number, to)] = self.held.get((part.number, to), 0) + k
                part.held_for[to] = part.held_for.get(to, 0) + k
            else:
                part.bound_off += k
                self.tokens_used.add("BO")
        if total != n:
            raise ReadError(f"{line}: {total} of {n} sts accounted for")

    # --- the whole pattern ---------------------------------------------------------------------------------

    def read(self) -> Reader:
        for heading, lines in self.sections:
            if heading.startswith("Part "):
                part = self.read_part(heading, lines)
                self.parts[part.number] = part
        if self.held:
            raise ReadError(f"stitches held and never picked up: {self.held}")
        for heading, lines in self.sections:
            if heading == "FINISHING":
                for line in lines:
                    if line.startswith("Seam "):
                        self.seam(line)
        return self

    def edge(self, words: str) -> None:
        span = r"\((?:all (\d+) sts|between (.+?) and (.+?), (\d+) sts)\)"
        m = re.fullmatch(r"the (bound-off|cast-on) edge of Part (\d+) " + span, words) or re.fullmatch(
            r"the (sts cast on) in the first row of Part (\d+) " + span, words)
        if m:
            part = self.parts[int(m.group(2))]
            needle = part.end_needle if m.group(1) == "bound-off" else part.first_row
            assert needle is not None
            if m.group(1) == "cast-on":  # the cast-on edge's sections: what the first row took between its markers
                items: list[str] = []
                for k, n in enumerate(part.first_taken):
                    items += ["s"] * n
                    if k < len(part.first_taken) - 1:
                        items.append(f"m:{part.first_row.markers()[k]}")
                needle = Needle(items)
            for mk in (m.group(4), m.group(5)):
                if mk and mk not in ("beg of rnd", "end of rnd", "the right edge", "the left edge") \
                        and mk not in part.placed:
                    raise ReadError(f"{words}: marker {mk} is never placed in Part {part.number}")
            if m.group(3):
                if m.group(1) == "bound-off" and int(m.group(3)) != part.bound_off:
                    raise ReadError(f"{words}: Part {part.number} binds off {part.bound_off}")
            elif needle.between(m.group(4), m.group(5)) != int(m.group(6)):
                raise ReadError(f"{words}: {needle.between(m.group(4), m.group(5))} sts there")
            return
        m = re.fullmatch(r"the row ends at the (left|right) edge \(RS facing\) of Parts? ([\d, ]+) \((\d+) rows\)",
                         words)
        if not m:
            raise ReadError(f"cannot read the seam's edge {words!r}")
        parts = [self.parts[int(x)] for x in m.group(2).split(", ")]
        if any(p.closed for p in parts):
            raise ReadError(f"{words}: a round has no row ends")
        if sum(p.rows_worked for p in parts) != int(m.group(3)):
            raise ReadError(f"{words}: the parts work {sum(p.rows_worked for p in parts)} rows")

    def seam(self, line: str) -> None:
        m = re.fullmatch(r"Seam ([A-Z]+) \((" + _NUM + r") cm\): sew (.+) to (the .+)\.", line)
        if not m:
            raise ReadError(f"cannot read the seam {line!r}")
        self.edge(m.group(3))
        self.edge(m.group(4))


def select_size(text: str, i: int) -> str:
    """Size ``i`` (from 0) of a graded pattern: each "a (b, c)" read as its i-th number, the lines tagged for
    another size dropped and the tag of this size's taken off."""
    sizes = re.search(r"^Sizes: (.+?) \((.+?)\) ", text, re.M)
    assert sizes, "a graded pattern names its sizes"
    names = [sizes.group(1)] + sizes.group(2).split(", ")
    out = []
    group = re.compile(rf"({_NUM}) \(({_NUM}(?:, {_NUM})*)\)")
    for line in text.splitlines():
        tag = re.match(r"(\s*)\[([^\]]+)\] (.*)", line)
        if tag:
            if tag.group(2) != names[i]:
                continue
            line = tag.group(1) + tag.group(3)

        def pick(m: re.Match[str]) -> str:
            vals = [m.group(1)] + m.group(2).split(", ")
            if len(vals) != len(names):
                return m.group(0)
            return vals[i]

        out.append(group.sub(pick, line))
    return "\n".join(out) + "\n"


# --- the reader itself refuses what a knitter could not follow ------------------------------------------------

_GOOD = "\n".join([
    "T", "",
    "Part 1 (piece 1, in the round)",
    "  CO 12 sts. Join to work in the round, being careful not to twist; pm for beg of rnd.",
    "  Rnd 1: k6, pm D, k to end (12 sts).",
    "  Rnd 2: *k1, k2tog; rep from * to m, sm, k2, k2tog 2 times (8 sts).",
    "  Rnds 3–4: k to end (8 sts).",
    "  BO 4 sts between beg of rnd and D; place 4 sts between D and end of rnd on a holder for Part 2 (8 sts); "
    "remove markers.", "",
    "Part 2 (piece 1, flat)",
    "  Place on the needle the 4 sts held from Part 1 (4 sts).",
    "  Rows 1–4: on RS rows k to end; on WS rows p to end (4 sts).",
    "  BO all 4 sts.", "",
    "FINISHING",
    "Seam A (2 cm): sew the bound-off edge of Part 1 (between beg of rnd and D, 4 sts) to the row ends at the left "
    "edge (RS facing) of Part 2 (4 rows).", ""])


def test_the_reader_follows_a_pattern_written_by_hand():
    r = Reader(_GOOD).read()
    assert r.parts[1].counts == [12, 8, 8, 8] and r.parts[1].segments == [[6, 6], [4, 4], [4, 4], [4, 4]]
    assert r.parts[2].counts == [4] * 4 and r.parts[2].bound_off == 4


@pytest.mark.parametrize("broken", [
    ("2 times (8 sts)", "2 times (9 sts)"),  # a wrong count
    ("k2, k2tog 2 times (8 sts)", "k2, k2tog (7 sts)"),  # stitches left unworked
    ("sm, k2", "k2"),  # a marker passed over
    ("(between beg of rnd and D, 4 sts) to", "(between beg of rnd and E, 4 sts) to"),  # a marker never placed
    ("Part 2 (4 rows)", "Part 2 (5 rows)"),  # row ends miscounted
    ("the 4 sts held from Part 1 (4 sts)", "the 5 sts held from Part 1 (5 sts)"),  # not what was held
])
def test_the_reader_refuses_a_pattern_a_knitter_could_not_follow(broken):
    old, new = broken
    assert old in _GOOD
    with pytest.raises(ReadError):
        Reader(_GOOD.replace(old, new)).read()


def test_the_reader_works_to_the_last_stitches_and_to_a_marker():
    text = "\n".join(["T", "", "Part 1 (piece 1, flat)", "  CO 6 sts.", "  Row 1 (RS): k3, pm D, k to end (6 sts).",
                      "  Row 2 (WS): p to last st, pfb, sm, p to 2 sts before end (6 sts).", "  BO all 7 sts.", ""])
    with pytest.raises(ReadError):  # "2 sts before end" is not a phrase of the list
        Reader(text).read()
    good = text.replace("p to last st, pfb, sm, p to 2 sts before end (6 sts)", "p to 1 st before m, pfb, sm, p to "
                        "last st, pfb (8 sts)").replace("BO all 7 sts", "BO all 8 sts")
    r = Reader(good).read()
    assert r.parts[1].counts == [6, 8] and r.parts[1].segments[-1] == [4, 4]
