"""Machine instructions (knitout, ``;!knitout-2``) for a V-bed machine from the stitch graph, and their check on an
independent virtual machine (PyPI ``knitout-interpreter`` + ``virtual-knitting-machine``, M. Hofmann, MIT) with
its warnings raised as errors.

One program per run (``stitches.Run``). A sheet is knit flat on the front bed in full gauge, a round as a tube in
half gauge (front loops on even needles, back loops on odd ones, so every loop has a free needle opposite for
transfers and purls). The program is correct by construction in these ways:

- **The carrier is tracked pass by pass.** Its position and direction are kept after every stitch; a flat row
  always starts where the last one ended and runs the other way (cast-on: a pass of tucks out, a pass back, then
  the first row out again), a round always continues the spiral. Short rows are worked inside the row they rise
  from, at the point the row has reached: the row is knit up to the end of the short row's span, turns, goes back
  over the span, turns again and goes on — so no turn leaves the yarn behind. Where the carrier still has to
  travel over stitches it does not knit (nested short rows), it tucks on held loops every ``FLOAT_STEP`` needles so
  no float exceeds the machine's ``MAX_FLOAT``.
- **Every loop stays on a needle.** Between rows each loop is moved to where its first child is made; moves go
  through the opposite bed in hops of at most ``MAX_RACK`` (all loops of a bed hop together, so their order is
  kept and only the intended pairs — decreases — meet). A round stays balanced (as many loops on the front as on
  the back, ±1), so the yarn's turn at each fold of the tube is short: loops that must change bed go round the
  tube's left fold one at a time, the other bed shifted by two needles to make room. Both edges of a piece move
  in by half the change, so the carrier is never left far from the first stitch of the next row.
- Increases tuck a new loop on the empty needle of the stitch they add; purls of a texture are knit on the
  opposite needle, moved there and back at rack 0.
- **Cable crosses** (``KnitPattern.crossing``) are made by transfers before the row's knit pass, the row's other
  loops held: the cross's loops go to the opposite bed at rack 0 and come back racked by the half's width (w
  needles on a sheet, 2w in a round's half gauge; within MAX_RACK), the half that lies on top first — see
  ``_RunWriter.cross`` for why that order puts it in front. A round whose balanced split between the beds would
  put a cross astride its left fold is split beside the cross for that row (the loops between go round the fold
  and back), so each cross is on one bed.

Programs start with an alternating-tuck cast-on on an inserting hook (released after the first pass) and end
with a chain bind-off from the carrier's end, a short tail, ``outhook`` and a drop. Every stitch a program makes
carries its stitch id as a comment (``;s152``; ``;cast-on``, ``;bind-off``, ``;tail``, ``;float-tuck`` for the
loops that are not the pattern's), so :mod:`.machine_check` can compare the program's stitch graph with the
pattern's. Knitout racking is R = F − B: at rack R front needle F faces back needle F − R.

A run that continues another (a crown worked from part of a hat's last round, legs joining a body) is cast on
here and sewn to the run it continues; the result lists those joins as machine seams.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
import typing
import warnings
import weakref
from dataclasses import dataclass, field
from typing import Any

from .stitches import KnitPattern, Row, Run, StitchError

__all__ = ["MACHINE_NEEDLES", "MAX_FLOAT", "MAX_RACK", "KnitoutProgram", "MachineLimitError", "knitout_programs",
           "validate_knitout"]

#: the machine the programs are written for: the virtual machine's default (Shima Seiki SWG091N2: 540 needles a bed,
#: racking at most ±4, floats of at most 20 needles; knitout-interpreter / virtual-knitting-machine, M. Hofmann)
MACHINE = "SWG091N2"
MACHINE_NEEDLES = 540
MAX_RACK = 4
MAX_FLOAT = 20
#: a carrier that must cross stitches it does not knit tucks on a held loop at least this often (needles)
FLOAT_STEP = 8
#: the carriers a program uses, in turn: each yarn brought in (a cast-on, a stretch bound off on its own, a run
#: knit on from held loops) is a carrier of its own, so no yarn floats from where another one was cut (the virtual
#: machine measures a float from a yarn's last loop still on a needle, cut or not); all hold the same yarn
CARRIERS = ("3", "4", "5", "6", "7", "8", "9", "10", "1", "2")
#: needles kept free at the left end: a round's loops go round its left fold two needles further left
MARGIN = 4

Pos = tuple[str, int]  # ("f" | "b", needle)


class MachineLimitError(StitchError):
    """A run that does not fit the machine (wider than its beds): said to the user as any stitch error is."""


@dataclass
class KnitoutProgram:
    run: int
    text: str
    passes: int = 0
    validated: bool = False
    error: str | None = None
    seconds: float = 0.0
    loops: int = 0
    notes: list[str] = field(default_factory=list)
    #: the stitches this program makes (for the stitch-graph check)
    stitches: list[int] = field(default_factory=list)
    #: the runs it knits, in order
    runs: list[int] = field(default_factory=list)

    def to_dict(self) -> dict[str, Any]:
        return {"run": self.run, "lines": self.text.count("\n"), "validated": self.validated, "error": self.error,
                "loops": self.loops, "seconds": round(self.seconds, 3), "notes": self.notes}


def _other(bed: str) -> str:
    return "b" if bed == "f" else "f"


class _Machine:
    """The program being written and what the machine holds: the loops on each needle, the rack, the carrier."""

    def __init__(self) -> None:
        self.lines = [";!knitout-2", f";;Machine: {MACHINE}", ";;Gauge: 15", ";;Carriers: 1 2 3 4 5 6 7 8 9 10",
                      ";;Position: Center"]
        self.rack = 0
        self.held: dict[Pos, int] = {}  # loops on each needle
        self.carrier: int | None = None  # the needle the carrier last stitched on
        #: the carrier is out: the next stitch brings it in on the inserting hook, released after that pass
        self.yarn_out = True
        self.hooked = False
        self.yarns = 0  # yarns brought in so far
        self.last_bed: str | None = None
        self.carrier_id = CARRIERS[0]

    def op(self, line: str) -> None:
        self.lines.append(line)

    def set_rack(self, r: int) -> None:
        if r != self.rack:
            if abs(r) > MAX_RACK:  # a planning bug, never the user's input: the plans keep every hop within it
                raise AssertionError(f"rack {r} is beyond the machine's ±{MAX_RACK}")
            self.op(f"rack {r}")
            self.rack = r

    def xfer(self, a: Pos, b: Pos) -> None:
        """One transfer between beds at the rack it needs (R = F − B); the loops of ``a`` join those of ``b``."""
        front, back = (a[1], b[1]) if a[0] == "f" else (b[1], a[1])
        self.set_rack(front - back)
        self.op(f"xfer {a[0]}{a[1]} {b[0]}{b[1]}")
        self.held[b] = self.held.get(b, 0) + self.held.pop(a, 0)

    def release(self) -> None:
        """Release the inserting hook after the first pass of a yarn (it blocks the needles near it)."""
        if self.hooked:
            self.op(f"releasehook {self.carrier_id}")
            self.hooked = False

    def cut(self) -> None:
        """Take the carrier out (the yarn is cut; a later stitch brings it in again)."""
        self.release()
        self.op(f"outhook {self.carrier_id}")
        self.yarn_out = True

    def make(self, kind: str, d: str, p: Pos, label: str) -> None:
        """Knit (the loops on ``p`` are pulled through and leave) or tuck (a loop is added) in direction ``d``;
        a carrier that is out comes in on the inserting hook (its first stitch must go leftward)."""
        self.set_rack(0)
        if self.hooked and self.last_bed is not None and p[0] != self.last_bed:
            self.release()  # the hook blocks the needles beside it: free them before the pass turns to that bed
        self.last_bed = p[0]
        if self.yarn_out:
            self.carrier_id = CARRIERS[self.yarns % len(CARRIERS)]
            self.yarns += 1
            self.op(f"inhook {self.carrier_id}")
            self.yarn_out, self.hooked = False, True
            # the hook brings the yarn in from the right: its first stitch goes leftward whatever the pass does
            d = "-"
        self.op(f"{kind} {d} {p[0]}{p[1]} {self.carrier_id} ;{label}")
        self.held[p] = 1 if kind == "knit" else self.held.get(p, 0) + 1
        self.carrier = p[1]


@dataclass
class _Row:
    """Where a row's loops are: ``pos[i]`` the needle of position ``i`` (positions in knitting order: a flat row
    right to left, a round front right to left then back left to right), ``ids[i]`` the stitch whose loop is there."""

    pos: list[Pos]
    ids: list[int]


def _needles(n: int, closed: bool, left: int, mirror: bool = False, front: int | None = None) -> list[Pos]:
    """Needles of a row of ``n`` stitches whose leftmost needle is ``left``: flat on the front bed (right to left,
    or left to right when ``mirror``), or a round with ``front`` stitches (by default ``(n + 1) // 2``) on the front
    (even needles from ``left``) and the rest on the back (odd)."""
    if not closed:
        return [("f", left + j) if mirror else ("f", left + n - 1 - j) for j in range(n)]
    a = (n + 1) // 2 if front is None else front
    return [("f", left + 2 * (a - 1 - j)) if j < a else ("b", left + 2 * (j - a) + 1) for j in range(n)]


def _split_clear_of(n: int, blocks: list[tuple[int, int, str]]) -> int | None:
    """The stitches of a round to put on the front bed so that no cable cross (``blocks``: first position, width)
    straddles the tube's left fold (a cross is done by racking one bed against the other, so its loops must be on
    one bed): the balanced split when it is clear, else the nearest clear one (None: the balanced split)."""
    a = (n + 1) // 2

    def clear(k: int) -> bool:
        return all(not (j0 < k < j0 + w) for j0, w, _ in blocks)

    if clear(a):
        return None
    for d in range(1, n):
        for k in (a - d, a + d):
            if 1 <= k <= n - 1 and clear(k):
                return k
    raise MachineLimitError(f"a round of {n} stitches with cable crosses all round: a tube turns at its fold "
                            "between two stitches that are not one cross; use fewer crosses or knit the part flat")


def _width(n: int, closed: bool) -> int:
    """Needles a row of ``n`` stitches spans."""
    return n if not closed else 2 * ((n + 1) // 2)


def _direction(p: Pos, forward: bool, mirror: bool = False) -> str:
    """The carriage direction at needle ``p`` when a pass goes forward (in knitting order) or back: forward is
    right to left on the front bed, left to right on the back (a round's spiral); a mirrored sheet the other way."""
    right_to_left = ((p[0] == "f") == forward) != mirror
    return "-" if right_to_left else "+"


def _in_pass_order(shorts: list[tuple[Row, Row]], order: list[int]) -> list[tuple[Row, Row]]:
    """Short-row pairs rising from one row, each run of pairs over separate spans (a wedge at each end) put in the
    order the pass meets their far ends, so the pass reaches each in turn; a pair over a span within the one
    before (the next step of a wedge) keeps its place after it."""
    out: list[tuple[Row, Row]] = []
    group: list[tuple[Row, Row]] = []
    rank = {i: k for k, i in enumerate(order)}

    def far(pair: tuple[Row, Row]) -> int:
        lo, hi = pair[0].short or (0, 0)
        return max(rank[lo], rank[hi - 1])

    def overlaps(a: tuple[Row, Row], b: tuple[Row, Row]) -> bool:
        (a0, a1), (b0, b1) = a[0].short or (0, 0), b[0].short or (0, 0)
        return a0 < b1 and b0 < a1

    for pair in shorts:
        if any(overlaps(pair, q) for q in group):
            out += sorted(group, key=far)
            group = []
        group.append(pair)
    return out + sorted(group, key=far)


class _Planning(Exception):
    """A join this writer cannot plan on the machine: the run is written as a program of its own instead."""


class _Piece:
    """One program: the machine, the stitches made, and the loops each finished run leaves on the needles for
    the runs that continue it."""

    def __init__(self, kp: KnitPattern) -> None:
        self.kp = kp
        self.m = _Machine()
        self.made: list[int] = []
        self.runs: list[int] = []
        #: a finished run's last row (where its loops are) and how it was laid out
        self.finished: dict[int, _RunWriter] = {}
        #: loops a decrease joins to another (never wrapped at a short row's turn)
        self.merged = {x for par in kp.parents if len(par) > 1 for x in par}

    def text(self) -> str:
        return "\n".join(self.m.lines) + "\n"


class _RunWriter:
    def __init__(self, piece: _Piece, run: Run, centre: float) -> None:
        self.piece, self.kp, self.run, self.closed = piece, piece.kp, run, run.closed
        self.m = piece.m
        self.mirror = False
        self.centre = centre
        self.left = self._left(run.full_rows[0].count)
        self.forward = True  # the direction of the next flat row
        self.row: _Row | None = None

    @staticmethod
    def needles_for(run: Run) -> int:
        """Needles the run spans at its widest; a round gets room to unfold onto one bed (a join)."""
        widest = max(_width(r.count, run.closed) for r in run.full_rows)
        return widest

    def _left(self, n: int) -> int:
        """The leftmost needle of a row of ``n`` stitches centred on the run's centre (even for a round: its
        front loops are on even needles)."""
        left = int(round(self.centre - _width(n, self.closed) / 2))
        return left - left % 2 if self.closed else left

    # --- passes ---------------------------------------------------------------------------------------------

    def _stitch(self, kind: str, p: Pos, forward: bool, label: str, purl: bool = False) -> None:
        q = (_other(p[0]), p[1]) if purl else p
        self.m.make(kind, _direction(p, forward, self.mirror), q, label)

    def _travel(self, row: _Row, start: int, stop: int) -> None:
        """Bring the carrier from position ``start`` to ``stop`` over loops it does not knit: a tuck on a held loop
        every FLOAT_STEP needles keeps each float within MAX_FLOAT (the loop is knit with it in the next row)."""
        if start == stop:
            return
        step = 1 if stop > start else -1
        forward = step > 0
        last = row.pos[start][1]
        for i in range(start + step, stop, step):
            if abs(row.pos[i][1] - last) >= FLOAT_STEP and abs(row.pos[stop][1] - last) > FLOAT_STEP:
                self._stitch("tuck", row.pos[i], forward, "float-tuck")
                last = row.pos[i][1]

    def _pass(self, row: _Row, span: list[int], forward: bool, kinds: dict[int, str], tucks: set[int],
              labels: dict[int, int]) -> None:
        """Knit (tuck at ``tucks``) the positions of ``span`` in order; a purl is knit on the opposite needle,
        moved there before the pass and back after it."""
        purls = [i for i in span if kinds.get(i) == "p" and i not in tucks]
        for i in purls:
            self.m.xfer(row.pos[i], (_other(row.pos[i][0]), row.pos[i][1]))
        for i in span:
            self._stitch("tuck" if i in tucks else "knit", row.pos[i], forward, f"s{labels[i]}", i in purls)
            self.piece.made.append(labels[i])
            row.ids[i] = labels[i]
        self.m.release()
        for i in purls:
            self.m.xfer((_other(row.pos[i][0]), row.pos[i][1]), row.pos[i])

    def cast_on(self, first: Row) -> _Row:
        row = _Row(_needles(first.count, self.closed, self.left), list(first.stitches))
        n = first.count
        for i in range(0, n, 2):  # every other needle going out …
            self._stitch("tuck", row.pos[i], True, "cast-on")
        self.m.release()
        for i in reversed(range(1, n, 2)):  # … and the others coming back
            self._stitch("tuck", row.pos[i], False, "cast-on")
        self.forward = True
        return row

    def knit_row(self, row: _Row, stitches: list[int], tucks: set[int], shorts: list[tuple[Row, Row]]) -> None:
        """One full row over ``row`` (its loops already where the row's stitches are made), with the short-row
        pairs that rise from it worked inside it: the row is knit up to the far end of a pair's span, the pair
        goes back over the span and out again, and the row goes on from there."""
        n = len(row.pos)
        forward = self.forward if not self.closed else True
        order = list(range(n)) if forward else list(range(n - 1, -1, -1))
        labels = dict(enumerate(stitches))
        kinds = {i: self.kp.kind[s] for i, s in labels.items()}
        done = 0  # positions of this row knit so far, in pass order
        shorts = _in_pass_order(shorts, order)
        for there, back in shorts:
            lo, hi = there.short or (0, n)
            near, far = (lo, hi - 1) if forward else (hi - 1, lo)
            at = order.index(far)
            if at >= done:
                self._pass(row, order[done: at + 1], forward, kinds, tucks, labels)
                done = at + 1
            else:  # a nested pair: the carrier goes back over stitches already knit
                self._travel(row, order[done - 1], far)
            # each turn wraps the held loop just past it (a tuck the next row knits with that loop), so the turn
            # leaves no hole: the machine knitter's "tuck at the turn"
            self._wrap(row, order, order.index(far) + 1, forward)
            self._short(row, there, far, near, not forward)
            self._wrap(row, order, order.index(near) - 1, not forward)
            self._short(row, back, near, far, forward)
            self._travel(row, far, order[done - 1])
        self._pass(row, order[done:], forward, kinds, tucks, labels)
        if not self.closed:
            self.forward = not forward

    def _wrap(self, row: _Row, order: list[int], at: int, forward: bool) -> None:
        """A tuck on the loop held at ``order[at]`` (if there is one, with room for another loop), going in
        direction ``forward``, before the pass turns back."""
        if 0 <= at < len(order):
            p = row.pos[order[at]]
            # not on a loop a decrease will join to another: with both wrapped, the needle would hold 4 loops
            if 0 < self.m.held.get(p, 0) < 2 and row.ids[order[at]] not in self.piece.merged:
                self._stitch("tuck", p, forward, "wrap")

    def _short(self, row: _Row, short: Row, start: int, stop: int, forward: bool) -> None:
        lo, hi = short.short or (0, 0)
        step = 1 if forward else -1
        span = list(range(start, stop + step, step))
        labels = {lo + j: s for j, s in enumerate(short.stitches)}
        kinds = {i: self.kp.kind[s] for i, s in labels.items()}
        if set(span) != set(labels):  # a planning bug: a short row's span is its stitches
            raise AssertionError(f"short row over {lo}–{hi} worked over {start}–{stop}")
        self._pass(row, span, forward, kinds, set(), labels)

    # --- transfers ------------------------------------------------------------------------------------------

    def _move_bed(self, cur: dict[Any, Pos], dest: dict[Any, Pos], bed: str) -> None:
        """Move every loop on ``bed`` (``cur``: loop → needle now) to its destination on the same bed through the
        opposite bed, all of them hopping together by at most MAX_RACK; their order is kept and only intended
        pairs (decreases) meet."""
        m, other = self.m, _other(bed)
        mine = [k for k in cur if cur[k][0] == bed]
        while any(cur[k][1] != dest[k][1] for k in mine):
            at = {cur[k][1] for k in mine}
            for x in sorted(at):
                m.xfer((bed, x), (other, x))
            hop = {k: max(-MAX_RACK, min(MAX_RACK, dest[k][1] - cur[k][1])) for k in mine}
            moved: set[int] = set()
            for shift in sorted(set(hop.values())):
                for k in sorted(mine, key=lambda k: cur[k][1]):
                    x = cur[k][1]
                    if hop[k] == shift and x not in moved:
                        m.xfer((other, x), (bed, x + shift))
                        moved.add(x)
            for k in mine:
                cur[k] = (bed, cur[k][1] + hop[k])
            m.set_rack(0)

    def _shift_bed(self, cur: dict[Any, Pos], bed: str, by: int) -> None:
        self._move_bed(cur, {k: (p[0], p[1] + (by if p[0] == bed else 0)) for k, p in cur.items()}, bed)

    def _round_the_fold(self, cur: dict[Any, Pos], dest: dict[Any, Pos]) -> None:
        """Loops whose bed changes go round the tube's left fold. Keeping the knitting order means they are the
        leftmost loops of one bed, and they arrive on the other bed in reverse order, so they go one at a time:
        the first to the needle left of the other bed's leftmost loop (rack ±1), then the rest of them shift left
        (through the opposite bed) until the next faces the needle left of that, and so on."""
        wrong = [k for k in cur if cur[k][0] != dest[k][0]]
        if not wrong:
            return
        beds = {cur[k][0] for k in wrong}
        if len(beds) > 1:
            raise _Planning("loops changing bed both ways")
        src_bed = beds.pop()
        to = _other(src_bed)
        on_src = sorted((k for k in cur if cur[k][0] == src_bed), key=lambda k: cur[k][1])
        crossing = on_src[: len(wrong)]
        if set(crossing) != set(wrong):  # only the leftmost loops of a bed may change bed
            raise _Planning("a loop must change bed away from the fold")
        m = self.m
        # the turned loops reach two needles further left each: make room first, shifting everything right,
        # or (where the other bed is empty) turn them over in place
        lowest = min(p[1] for p in cur.values())
        short = MARGIN + 2 * len(crossing) + 2 - lowest
        if short > 0:
            short += short % 2  # front loops stay on even needles
            highest = max(p[1] for p in cur.values())
            mine = set(cur.values())
            if highest + short >= MACHINE_NEEDLES or any(
                    lowest <= q[1] <= highest + short and q not in mine and n for q, n in m.held.items()):
                if any(cur[q][0] == to for q in cur):
                    raise _Planning(f"no room to turn {len(crossing)} loops round the fold: needles "
                                    f"{lowest}–{highest} would shift {short} right")
                self._turn_in_place(cur, crossing, to)
                return
            moved = {q: (p[0], p[1] + short) for q, p in cur.items()}
            self._move_bed(cur, moved, "f")
            self._move_bed(cur, moved, "b")
        for j, k in enumerate(crossing):
            there = [cur[q][1] for q in cur if cur[q][0] == to]
            target = min(min(there) - 2, cur[k][1] - 1) if there else cur[k][1] - 1
            shift = target + 1 - cur[k][1]
            if shift:
                rest = {q: cur[q] for q in crossing[j:]}
                self._move_bed(rest, {q: (src_bed, p[1] + shift) for q, p in rest.items()}, src_bed)
                cur.update(rest)
            if target < 1:
                raise _Planning("no room to turn the loops round the fold")
            m.xfer(cur[k], (to, target))
            m.set_rack(0)
            cur[k] = (to, target)

    def _turn_in_place(self, cur: dict[Any, Pos], crossing: list[Any], to: str) -> None:
        """Turn the loops ``crossing`` (a bed's leftmost, left to right) over onto the empty bed ``to`` in
        reverse order within their own needles: the j-th goes to the needle beside the one the j-th from the end
        held. The first half slide right on ``to`` after crossing, the second half slide left on their own bed
        (emptied by then) before crossing, so no loop passes another."""
        k = len(crossing)
        xs = [cur[q][1] for q in crossing]
        src = cur[crossing[0]][0]
        for j, q in enumerate(crossing):
            target = xs[k - 1 - j] + 1
            if target >= cur[q][1] + 1:
                self.m.xfer(cur[q], (to, cur[q][1] + 1))
                self.m.set_rack(0)
                cur[q] = (to, cur[q][1] + 1)
                one = {q: cur[q]}
                self._move_bed(one, {q: (to, target)}, to)
            else:
                one = {q: cur[q]}
                self._move_bed(one, {q: (src, target - 1)}, src)
                self.m.xfer(one[q], (to, target))
                self.m.set_rack(0)
            cur[q] = (to, target)

    def _place(self, cur: dict[Any, Pos], first_child: dict[Any, int], n_new: int,
               front: int | None = None) -> tuple[_Row, set[int]]:
        """Move loops (``cur``: loop → needle) to the needles of a new row of ``n_new`` stitches where their first
        children are made (a round with ``front`` of them on the front bed, by default half); the positions no loop
        reaches get a tuck (an increase's second stitch)."""
        self.left = self._left(n_new)
        new = _needles(n_new, self.closed, self.left, self.mirror, front)
        goal = {k: new[j] for k, j in first_child.items()}
        if self.closed:
            self._round_the_fold(cur, goal)
        self._move_bed(cur, goal, "f")
        self._move_bed(cur, goal, "b")
        made = set(first_child.values())
        return _Row(new, [-1] * n_new), {j for j in range(n_new) if j not in made}

    def transition(self, row: _Row, nxt: Row) -> tuple[_Row, set[int]]:
        """Move the loops of ``row`` to where their first children in ``nxt`` are made — the loops of a cable
        cross to where they stand uncrossed (:meth:`cross` crosses them after), and in a round with no cross
        astride the left fold."""
        index = {s: i for i, s in enumerate(row.ids)}
        blocks = self.crosses_of(nxt)
        # a cross's stitches stand on its loops one to one, the two halves swapped: uncrossed, the t-th stitch of
        # the block is worked from the t-th of its loops in the row below
        uncrossed: dict[int, int] = {}
        for j0, width, _ in blocks:
            loops = sorted((self.kp.parents[nxt.stitches[j]][0] for j in range(j0, j0 + width)), key=index.__getitem__)
            uncrossed.update({j0 + t: x for t, x in enumerate(loops)})
        first_child: dict[Any, int] = {}
        for j, s in enumerate(nxt.stitches):
            for x in (uncrossed[j],) if j in uncrossed else self.kp.parents[s]:
                first_child.setdefault(index[x], j)
        front = _split_clear_of(nxt.count, blocks) if self.closed and blocks else None
        return self._place({i: row.pos[i] for i in first_child}, first_child, nxt.count, front)

    def crosses_of(self, nxt: Row) -> list[tuple[int, int, str]]:
        """The cable crosses of a row: (first position, stitches, "front" or "back"), in the row's order."""
        out: list[tuple[int, int, str]] = []
        j = 0
        while j < nxt.count:
            s = nxt.stitches[j]
            if s in self.kp.crossing:
                out.append((j, self.kp.cross_width[s], self.kp.crossing[s]))
                j += self.kp.cross_width[s]
            else:
                j += 1
        return out

    def cross(self, row: _Row, nxt: Row) -> None:
        """Cross the loops of each cable cross of ``nxt`` before its knit pass (the row's other loops stay held).

        A cross of 2w loops (each half w neighbours, all on one bed) goes over to the opposite bed at rack 0 (the
        needles facing them are free: a sheet has nothing on the back between passes, a round's other bed is on the
        other parity); the machine racks by the half's width in needles (w on a sheet, 2w in a round's half gauge),
        one half comes back onto the needles of the other, the machine racks the other way, the second half comes
        back. Which half lies on top is the order: a loop moved while others are held on the bed it goes to passes
        behind them (their legs already run up to that bed, between it and the moving loop), and one moved past
        loops still held on the bed it leaves passes in front of them — so the half brought back first lies on the
        fabric's face on that bed (the right side: the front bed's outer face on a sheet and a round's front, the
        back bed's outer face on a round's back), the virtual machine's braid model agrees. C4F (front): the
        first two loops of the four, held in front by hand, come back first; C4B: the last two come back first."""
        m = self.m
        for j0, width, side in self.crosses_of(nxt):
            w = width // 2
            pos = row.pos[j0: j0 + width]
            bed = pos[0][0]
            if any(p[0] != bed for p in pos):  # a planning bug: transition keeps each cross on one bed
                raise AssertionError(f"a cable cross at positions {j0}–{j0 + width - 1} spans both beds")
            rack = abs(pos[w][1] - pos[0][1])
            if rack > MAX_RACK:
                raise MachineLimitError(
                    f"part {self.run.id + 1}: a {width}-stitch cable cross needs a rack of {rack} needles "
                    f"({'in a round knit in half gauge' if self.closed else 'flat'}); the machine racks at most "
                    f"{MAX_RACK}: use a narrower cable{' or knit the part flat' if self.closed else ''}")
            other = _other(bed)
            for p in pos:
                m.xfer(p, (other, p[1]))
            first, second = list(range(w)), list(range(w, width))
            for half in ((first, second) if side == "front" else (second, first)):
                for t in half:  # a half's loops land on the other half's needles, all at one rack
                    m.xfer((other, pos[t][1]), pos[t + w] if t < w else pos[t - w])
            m.set_rack(0)

    # --- joins ---------------------------------------------------------------------------------------------

    def gather(self, first: Row) -> tuple[_Row, set[int]]:
        """Bring the loops a continuing run's first row is worked from (the last rows of runs finished in this
        program) onto the needles of that row: each source's stretch is laid out flat on the front bed (a round's
        back loops turned round its left fold, or moved straight across), the stretches side by side in the order
        the row takes them, then placed like any row. Stitches of the row worked from no loop (a patch cast on
        beside one that continues) are tucked on their empty needles."""
        kp, piece = self.kp, self.piece
        order: list[int] = []
        first_child: dict[Any, int] = {}
        for j, s in enumerate(first.stitches):
            for x in kp.parents[s]:
                if x not in first_child:
                    first_child[x] = j
                    order.append(x)
        blocks: list[tuple[_RunWriter, list[int]]] = []
        for x in order:
            src = piece.finished.get(kp.stitch_row[x][0])
            if src is None or src.row is None:
                raise _Planning("a source not in this program")
            if blocks and blocks[-1][0] is src:
                blocks[-1][1].append(src.row.ids.index(x))
            else:
                blocks.append((src, [src.row.ids.index(x)]))
        cur: dict[Any, Pos] = {}
        mirrored = set()
        back_from = (first.count + 1) // 2  # a round's positions from here on are on the back bed
        for src, positions in blocks:
            if positions != list(range(positions[0], positions[0] + len(positions))):
                raise _Planning("a source's loops not taken in order")
            ids = [src.row.ids[i] for i in positions]  # type: ignore[union-attr]
            if self.closed and src.closed and all(first_child[x] >= back_from for x in ids):
                # a stretch the round knits on its back bed: laid there directly (its front loops turned round
                # the source's left fold onto the back, in order), not flattened onto the front and turned again
                flat = self._onto_back(src, positions)
                mirror = False
            else:
                flat, mirror = self._flatten(src, positions)
            mirrored.add(mirror)
            for x, p in zip(ids, flat, strict=True):
                cur[x] = p
        if len(mirrored) > 1 or (True in mirrored and (self.closed or len(blocks) > 1)):
            raise _Planning("stretches that cannot be laid side by side")
        self.mirror = True in mirrored
        # side by side in the row's order, never overlapping: right to left on the front (left to right when
        # mirrored), left to right on the back
        for bed in ("f", "b"):
            xs = [cur[x][1] for x in order if cur[x][0] == bed]
            steps = [b - a for a, b in zip(xs, xs[1:], strict=False)]
            if any((d <= 0) if (self.mirror or bed == "b") else (d >= 0) for d in steps):
                raise _Planning("stretches in the wrong order on the bed")
        xs = [cur[x][1] for x in order]
        # centred on the loops it is worked from (stitches cast on beside them are tucked on empty needles), as
        # far as the machine's width allows
        w = self.needles_for(self.run)
        self.centre = min(max((min(xs) + max(xs)) / 2, MARGIN + w / 2), MACHINE_NEEDLES - MARGIN - w / 2)
        self.forward = not self.mirror  # the first pass brings the yarn in leftward
        return self._place(cur, first_child, first.count)

    def _onto_back(self, src: _RunWriter, positions: list[int]) -> list[Pos]:
        """Lay a stretch of a finished round's last row on the back bed, left to right in its order: a stretch on
        the back already stays; one that starts on the front has its front loops turned round the left fold."""
        row = src.row
        assert row is not None
        cur = {i: row.pos[i] for i in positions}
        if any(cur[i][0] == "f" for i in positions):
            on_front = [i for i in positions if cur[i][0] == "f"]
            if on_front != positions[: len(on_front)]:
                raise _Planning("a stretch across the round's start")
            self._round_the_fold(cur, {i: ("b", 0) for i in positions})
        return [cur[i] for i in positions]

    def _flatten(self, src: _RunWriter, positions: list[int]) -> tuple[list[Pos], bool]:
        """Lay a stretch of a finished run's last row flat on the front bed, in its order: → the needles and
        whether they run left to right (mirrored)."""
        row = src.row
        assert row is not None
        cur = {i: row.pos[i] for i in positions}
        beds = {cur[i][0] for i in positions}
        if beds == {"f"}:
            return [cur[i] for i in positions], src.mirror
        if beds == {"b"}:  # straight across at rack 0 onto the free odd needles: left to right
            for i in positions:
                self.m.xfer(cur[i], ("f", cur[i][1]))
            return [("f", cur[i][1]) for i in positions], True
        # front then back: the back loops turn round the left fold one by one onto the front's left end; the
        # back stretch is moved left first so every turn is a rack of at most MAX_RACK
        front = [i for i in positions if cur[i][0] == "f"]
        back = [i for i in positions if cur[i][0] == "b"]
        if front[-1] > back[0]:
            raise _Planning("a stretch across the round's start")
        for i in back:
            target = min(cur[k][1] for k in cur if cur[k][0] == "f") - 2
            want = target + 1
            if cur[i][1] != want:
                mine = {k: cur[k] for k in back if cur[k][0] == "b"}
                shift = want - cur[i][1]
                self._move_bed(mine, {k: ("b", p[1] + shift) for k, p in mine.items()}, "b")
                cur.update(mine)
            if target < 1:
                raise _Planning("no room to unfold")
            self.m.xfer(cur[i], ("f", target))
            self.m.set_rack(0)
            cur[i] = ("f", target)
        return [cur[i] for i in positions], False

    # --- the end -------------------------------------------------------------------------------------------

    def bind_off(self, row: _Row, positions: list[int], forward: bool) -> None:
        """A chain bind-off over ``positions`` (neighbours, in order): each loop onto the next, which is knit
        through both; a short tail secures the last loop, then the yarn is cut."""
        m = self.m
        for a, b in zip(positions, positions[1:], strict=False):
            src, dst = row.pos[a], row.pos[b]
            if a == positions[0]:
                self._stitch("knit", src, forward, "bind-off")  # a yarn brought in starts on the first loop
                m.release()
            if src[0] == dst[0]:
                m.xfer(src, (_other(src[0]), src[1]))
                m.xfer((_other(src[0]), src[1]), dst)
            else:
                m.xfer(src, dst)
            self._stitch("knit", dst, forward, "bind-off")
        last = row.pos[positions[-1]]
        if len(positions) == 1:
            self._stitch("knit", last, forward, "bind-off")
            m.release()
        for k in range(2):
            self._stitch("knit", last, (k % 2 == 0) != forward, "tail")
        m.cut()
        m.op(f"drop {last[0]}{last[1]}")
        m.held.pop(last, None)

    def finish(self, row: _Row, continued: set[int]) -> None:
        """The end of the run: loops continued by a later run stay on their needles; the rest are bound off —
        all of them from the carrier's end, or each stretch between continued loops with a yarn brought in."""
        self.row = row
        n = len(row.pos)
        if not continued:
            forward = True if self.closed else self.forward
            self.bind_off(row, list(range(n)) if forward else list(range(n - 1, -1, -1)), forward)
            return
        self.m.cut()
        free = [i for i in range(n) if row.ids[i] not in continued]
        if not free:
            return
        # stretches of neighbours (a round's stretch may run on past its last position to its first)
        stretches: list[list[int]] = []
        for i in free:
            if stretches and stretches[-1][-1] == i - 1:
                stretches[-1].append(i)
            else:
                stretches.append([i])
        if self.closed and len(stretches) > 1 and stretches[0][0] == 0 and stretches[-1][-1] == n - 1:
            stretches[0] = stretches.pop() + stretches[0]
        for stretch in stretches:
            self.bind_off(row, stretch, True)

    def write(self, continued: set[int], start: str) -> None:
        """Knit the run: cast on, or gather the loops it continues (``start``), then its rows, then
        :meth:`finish`."""
        rows = self.run.rows
        full = [(k, r) for k, r in enumerate(rows) if r.short is None]
        row: _Row
        tucks: set[int] = set()
        if start == "cast-on":
            row = self.cast_on(rows[0])
        else:
            row, tucks = self.gather(rows[0])
        for f, (k, r) in enumerate(full):
            stop = full[f + 1][0] if f + 1 < len(full) else len(rows)
            shorts = rows[k + 1: stop]
            pairs = list(zip(shorts[0::2], shorts[1::2], strict=False))
            if f:
                row, tucks = self.transition(row, r)
                self.cross(row, r)
            self.knit_row(row, list(r.stitches), tucks, pairs)
        self.finish(row, continued)
        self.piece.finished[self.run.id] = self
        self.piece.runs.append(self.run.id)


def _continued(kp: KnitPattern, runs: list[Run]) -> dict[int, set[int]]:
    """Per run, the loops of its last row that later runs' first rows are worked from."""
    out: dict[int, set[int]] = {r.id: set() for r in runs}
    for r in runs:
        for s in r.rows[0].stitches:
            for x in kp.parents[s]:
                src = kp.stitch_row[x][0]
                if src in out:
                    out[src].add(x)
    return out


def _joined(run: Run, ids: set[int], joins: bool) -> bool:
    """Whether ``run`` is knit on from loops of runs in the same program."""
    return joins and any(src in ids for v in run.starts.values() if v for src in v)


def _program_of(kp: KnitPattern, runs: list[Run], joins: bool) -> tuple[_Piece, list[str]]:
    """One program knitting ``runs`` in order; a run continuing runs of the program is worked from their loops
    when ``joins`` (else cast on)."""
    piece = _Piece(kp)
    ids = {r.id for r in runs}
    continued = _continued(kp, runs) if joins else {r.id: set() for r in runs}
    notes: list[str] = []
    for r in runs:
        w = _RunWriter.needles_for(r)
        if w + 2 * MARGIN > MACHINE_NEEDLES:
            raise MachineLimitError(
                f"part {r.id + 1} needs {w} needles at its widest ({max(q.count for q in r.full_rows)} stitches"
                f"{', knit as a tube in half gauge' if r.closed else ''}); the machine has {MACHINE_NEEDLES}: "
                "use a finer machine gauge or a smaller size")
    # runs side by side from the right in the order they are first needed; a continuing run takes the room of
    # what it continues, and a round continued by another gets room to unfold onto one bed
    x = MARGIN
    centres: dict[int, float] = {}
    for r in reversed(runs):
        if not _joined(r, ids, joins):
            w = _RunWriter.needles_for(r)
            room = 2 * w if r.closed and continued[r.id] else w
            centres[r.id] = x + room - w / 2
            x += room + MARGIN
    if x > MACHINE_NEEDLES:
        raise _Planning("not enough needles for the runs side by side")
    for r in runs:
        joined = _joined(r, ids, joins)
        w = _RunWriter.needles_for(r)
        writer = _RunWriter(piece, r, centres.get(r.id, MARGIN + w / 2))
        writer.write(continued[r.id], "gather" if joined else "cast-on")
    return piece, notes


def _pieces(kp: KnitPattern) -> list[list[Run]]:
    out: dict[int, list[Run]] = {}
    for r in kp.runs:
        out.setdefault(r.piece, []).append(r)
    return list(out.values())


def _memoise_protocol_members() -> bool:
    """Make Python 3.11's ``isinstance`` against a ``runtime_checkable`` Protocol as cheap as 3.12's; True when the
    memo is in place (now or before).

    The virtual machine checks its values against its protocols all the time, and on 3.11 each such check walks the
    protocol's whole MRO again (``typing._get_protocol_attrs``): 72 % of a run's CPU (10.5 of 14.4 s for the pants
    at 22x30 under cProfile). A protocol's members are fixed once its class is made — Python 3.12 computes them
    then, once (``__protocol_attrs__``) — so the walk is memoised per class, as 3.12 does: the same answers, about
    3x faster runs. Process-wide and idempotent; keyed weakly, so a class made at run time is not kept alive. On
    3.12 and later there is nothing to do."""
    walk = getattr(typing, "_get_protocol_attrs", None)
    if sys.version_info >= (3, 12) or walk is None:
        return False
    if getattr(walk, "_ecofab_memo", False) or hasattr(walk, "cache_info"):  # ours, or an equivalent cache
        return True
    memo: weakref.WeakKeyDictionary[type, frozenset[str]] = weakref.WeakKeyDictionary()

    def protocol_attrs(cls: type) -> frozenset[str]:
        try:
            return memo[cls]
        except KeyError:
            attrs = memo[cls] = frozenset(walk(cls))
            return attrs
        except TypeError:  # not weakly referable: no memo for it
            return frozenset(walk(cls))

    protocol_attrs._ecofab_memo = True  # type: ignore[attr-defined]
    protocol_attrs.__wrapped__ = walk  # type: ignore[attr-defined]
    typing._get_protocol_attrs = protocol_attrs  # type: ignore[attr-defined]
    return True


def validate_knitout(text: str) -> tuple[bool, str | None, int, float]:
    """Run a program on the virtual machine with its warnings as errors: (passed, the first error, loops made,
    seconds). The error names the line."""
    _memoise_protocol_members()
    from knitout_interpreter.run_knitout import run_knitout
    from virtual_knitting_machine.knitting_machine_warnings.Knitting_Machine_Warning import Knitting_Machine_Warning

    t0 = time.perf_counter()
    fd, path = tempfile.mkstemp(suffix=".k")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        with warnings.catch_warnings():
            warnings.simplefilter("error", Knitting_Machine_Warning)
            try:
                _, _, graph = run_knitout(path, relax_violations=False)
            except Exception as exc:  # noqa: BLE001 — every refusal of the machine is the answer, said in words
                cause = exc.__cause__ or exc
                return False, f"{type(cause).__name__}: {str(exc).strip()}"[:600], 0, time.perf_counter() - t0
        return True, None, int(getattr(graph, "loop_count", 0) or 0), time.perf_counter() - t0
    finally:
        os.unlink(path)


def _program(kp: KnitPattern, runs: list[Run], joins: bool) -> KnitoutProgram:
    piece, notes = _program_of(kp, runs, joins)
    prog = KnitoutProgram(runs[0].id, piece.text(), stitches=piece.made, notes=notes)
    prog.runs = [r.id for r in runs]
    ids = set(prog.runs)
    for r in runs:
        srcs = sorted({s for v in r.starts.values() if v for s in v})
        inside = [s for s in srcs if s in ids and joins]
        outside = [s for s in srcs if s not in inside]
        if inside:
            prog.notes.append(f"part {r.id + 1} is knit on from part{'s' if len(inside) > 1 else ''} "
                              f"{', '.join(str(s + 1) for s in inside)} on the machine")
        if outside:
            prog.notes.append(f"part {r.id + 1} is cast on: sew it to part{'s' if len(outside) > 1 else ''} "
                              f"{', '.join(str(s + 1) for s in outside)} (a seam by hand)")
    return prog


def knitout_piece(kp: KnitPattern, runs: list[Run]) -> list[KnitoutProgram]:
    """The programs of one piece: one program with every join on the machine where this writer can plan it
    and the program passes :func:`.machine_check.check_program`, else one program per run (each cast on, the
    joins sewn by hand).

    Raises :class:`MachineLimitError` when a run does not fit the machine."""
    from .machine_check import check_program

    if len(runs) > 1:
        try:
            prog = _program(kp, runs, joins=True)
        except (_Planning, AssertionError):
            prog = None
        if prog is not None and check_program(prog.text, kp.parents, prog.stitches).ok:
            return [prog]
    return [_program(kp, [r], joins=False) for r in runs]


def knitout_programs(kp: KnitPattern, validate: bool = True) -> list[KnitoutProgram]:
    """The knitout programs of ``kp``: one per piece where its joins can be knit on the machine, else one per run;
    each run on the virtual machine when ``validate``."""
    out = []
    for runs in _pieces(kp):
        for prog in knitout_piece(kp, runs):
            if validate:
                prog.validated, prog.error, prog.loops, prog.seconds = validate_knitout(prog.text)
            out.append(prog)
    return out
