"""A second check of knitout programs (``;!knitout-2``), our own and independent of knitout-interpreter: one linear
pass over the text simulating a V-bed machine (the loops on every needle, each loop an id; the carriers; the rack)
that builds the program's stitch graph and says in words, with the line number, what a machine or the pattern
would refuse.

``knitout.validate_knitout`` runs the virtual knitting machine (PyPI ``virtual-knitting-machine``) on the same
text; that is thorough but slow (8–28 s a pattern). This is pure Python, a few microseconds a line, and it checks
what that machine does not know: that every loop is secured, and that the program makes the pattern's stitches
from the pattern's parents.

What is checked
---------------
* **Loops.** A knit makes a new loop on its needle whose parents are the loops that were there (they are
  consumed); a tuck adds a loop with no parents; ``xfer`` moves all loops of a needle to the aligned needle of the
  other bed; ``split`` is a knit whose old loops go to the other bed instead of being consumed. Every loop must be
  knitted through, bound off, or still held at the end (held loops are counted, not refused: a piece that
  continues elsewhere). A loop dropped before it was knitted through ladders: an error, except the tail (below).
  A knit, split or xfer on an empty needle expected a loop there: an error, unless the knit is labelled
  ``;cast-on``. More than ``max_loops`` loops on one needle, a rack beyond ±``max_rack``, a transfer between needles
  not aligned at the current rack (R = F − B: front needle F faces back needle F − R), a loop made on a slider:
  errors.
* **Carriers.** A carrier must be in (``in``/``inhook``) before it is used and out (``out``/``outhook``) at the end;
  the yarn inserting hook holds one carrier, must be released before ``outhook``, and its first stitch goes
  leftward (the virtual machine's rule for its SWG091N2).
* **Floats.** Between consecutive loops of one carrier the yarn spans the distance, in needle positions, from the
  carrier's last loop to the new one; a back needle b at rack R sits at position b + R (so facing needles share a
  position). The last loop is taken where it is now if it is still on a needle (a transfer carries the yarn end
  along, as the virtual machine measures it), else where it was made. Longer than ``max_float``: an error. The
  carrier's travel from where it stopped to the first stitch of each pass is reported too (``longest_travel``); a
  float at the first stitch of a pass that runs back against the pass's direction says so (two passes in the same
  direction: the yarn crosses back over the work).
* **The stitch graph.** With the pattern's ``parents``, against the labels the writer puts in trailing comments:
  ``;s<S>`` on the knit or tuck that makes stitch S, ``;cast-on``, ``;bind-off``, ``;tail`` (the last knits that
  secure the end), ``;float-tuck`` (a tuck that only breaks a long float); other ops carry none. Every expected
  stitch is made exactly once; a stitch made by a knit (or split) is knit through loops whose labels, leaving out
  cast-on and float-tuck loops, are its pattern parents (a first-row stitch: through cast-on loops only); a stitch
  tucked on an empty needle is an increase's second stitch, accepted when its one pattern parent also has another
  child (counted as ``increases_by_tuck``). When ``stitches`` names the piece this program makes, parents outside
  it are made by another program: this one casts on there (a join sewn by hand), so they are left out of the
  comparison.

The tail. The loop(s) left after a chain bind-off are dropped once the yarn is out; in a labelled program a drop
is the tail when every loop it drops was made by a ``;tail`` knit. In a program with no labels at all (the
writer before the labelling convention) the last drop is taken as the tail when it comes after every stitch and
leaves no loop on the machine.

Passes (a statistic; the rule is ours). Knit, tuck, split and miss form knitting passes; xfer, drop and amiss
form passes of their own kind. A new pass starts when the kind of op changes, the rack changes, a knitting pass
changes direction or carriers or steps back against its direction, or a needle is used twice in the pass (a loop
moved twice needs a second transfer pass).

Limits are the virtual knitting machine's defaults for its SWG091N2 (``Knitting_Machine_Specification``:
``maximum_float = 20``, ``maximum_rack = 4``, ``maximum_loop_hold = 4``); the language is the knitout
specification, https://textiles-lab.github.io/knitout/knitout.html. One difference in the loop limit: the virtual
machine already refuses a needle reaching 4 loops; here a needle may hold ``max_loops`` and more is refused. Line
numbers here count from 1, as an editor does; the virtual machine's messages count from 0 (one lower).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

__all__ = ["MAX_FLOAT", "MAX_LOOPS", "MAX_RACK", "ProgramCheck", "check_program"]

#: longest float, in needles, between two loops of one carrier (virtual-knitting-machine SWG091N2
#: ``maximum_float``); the product's limit
MAX_FLOAT = 20
#: largest racking either way (virtual-knitting-machine SWG091N2 ``maximum_rack``)
MAX_RACK = 4
#: most loops one needle holds (virtual-knitting-machine SWG091N2 ``maximum_loop_hold``)
MAX_LOOPS = 4
#: errors kept in words (the count says how many there were)
MAX_ERRORS = 20
#: stitch-graph mismatches listed one by one; the rest are counted in one line
MAX_MISMATCHES = 5

# loop labels that are not stitch ids (stitch ids are >= 0)
_CAST_ON, _FLOAT_TUCK, _BIND_OFF, _TAIL, _NONE = -1, -2, -3, -4, -5
#: a short row's ``wrap`` (a tuck on the held loop beyond its turn) is, like a float tuck, a loop the next knit on
#: that needle takes along, not one of the pattern's stitches
_LABELS = {"cast-on": _CAST_ON, "float-tuck": _FLOAT_TUCK, "wrap": _FLOAT_TUCK, "bind-off": _BIND_OFF, "tail": _TAIL}
_LABEL_WORDS = {_CAST_ON: "a cast-on loop", _FLOAT_TUCK: "a float tuck", _BIND_OFF: "a bind-off loop",
                _TAIL: "a tail loop", _NONE: "an unlabelled loop"}
_STITCH_LABEL = re.compile(r"s(\d+)")
_NEEDLE = re.compile(r"(fs|bs|f|b)(\d+)")
_OPS = {"in", "inhook", "releasehook", "out", "outhook", "rack", "knit", "tuck", "split", "xfer", "drop", "miss",
        "amiss", "pause", "stitch"}


@dataclass
class ProgramCheck:
    """What :func:`check_program` found.

    Attributes
    ----------
    ok : bool
        No error (held loops are not errors).
    errors : list of str
        Sentences starting "line N: " (N counted from 1, as an editor does), the first ``MAX_ERRORS`` in program
        order.
    loops : int
        Loops made (every knit, tuck and split makes one).
    passes : int
        Carriage passes, by the rule in the module docstring.
    longest_float : int
        The longest float of any carrier, in needles.
    max_loops_on_needle : int
        The most loops any needle held at once.
    held : int
        Loops still on the needles at the end.
    stitches_matched : int
        Stitches made as the pattern says (made once, from the pattern's parents).
    stitches_expected : int or None
        Stitches this program should make; None without a pattern.
    increases_by_tuck : int
        Of the matched stitches, those tucked on an empty needle beside a sibling.
    longest_travel : int
        The farthest a carrier moved from where it stopped to the first stitch of a pass.
    error_count : int
        Errors found, kept or not.
    """

    ok: bool
    errors: list[str]
    loops: int
    passes: int
    longest_float: int
    max_loops_on_needle: int
    held: int
    stitches_matched: int
    stitches_expected: int | None
    increases_by_tuck: int
    longest_travel: int = 0
    error_count: int = 0

    def summary(self) -> str:
        """One sentence: passed or refused (with the first error), and the counts.

        Returns
        -------
        str
            e.g. "Passed: 25 loops in 22 passes, longest float 2, at most 2 loops on a needle, none held at the
            end, 12 of 12 stitches as the pattern says."
        """
        held = "none held" if not self.held else f"{self.held} held"
        facts = (f"{self.loops} loops in {self.passes} passes, longest float {self.longest_float}, at most "
                 f"{self.max_loops_on_needle} loops on a needle, {held} at the end")
        if self.stitches_expected is not None:
            facts += f", {self.stitches_matched} of {self.stitches_expected} stitches as the pattern says"
            if self.increases_by_tuck:
                facts += f" ({self.increases_by_tuck} increases by tuck)"
        if self.ok:
            return f"Passed: {facts}."
        n = self.error_count or len(self.errors)
        first = self.errors[0] if self.errors else "no error kept"
        return f"Refused with {n} error{'s' if n != 1 else ''}, first at {first.rstrip('.')}; {facts}."


@dataclass
class _Carrier:
    in_line: int = 0  # line brought in (0: not in)
    assumed: bool = False  # used without being brought in: taken as in from there, so that is said once
    hooked: bool = False
    hook_line: int = 0  # the inhook whose first stitch must go leftward (0: none pending)
    slot: float | None = None  # where the carrier stopped
    direction: str = ""
    last_loop: int = -1


@dataclass
class _Drop:
    line: int
    needle: str
    loops: list[int]


@dataclass
class _State:
    rack: float = 0.0
    needles: dict[str, list[int]] = field(default_factory=dict)
    # per loop (by id): the line that made it, its label, where it was made, where it is now (None: off the needles)
    made_line: list[int] = field(default_factory=list)
    label: list[int] = field(default_factory=list)
    made_at: list[str] = field(default_factory=list)
    made_slot: list[float] = field(default_factory=list)
    on: list[str | None] = field(default_factory=list)
    carriers: dict[str, _Carrier] = field(default_factory=dict)
    declared: set[str] | None = None
    hook: str | None = None  # the carrier on the yarn inserting hook
    errors: list[tuple[int, str]] = field(default_factory=list)
    drops: list[_Drop] = field(default_factory=list)
    labelled: bool = False
    last_stitch_line: int = 0
    passes: int = 0
    pass_key: tuple[object, ...] = ()
    pass_slot: float | None = None
    pass_needles: set[str] = field(default_factory=set)
    longest_float: int = 0
    longest_travel: int = 0
    max_loops_on_needle: int = 0


Needle = tuple[bool, bool, int]  # (front bed, slider, index)
_needle_cache: dict[str, Needle | None] = {}


def _parse_needle(name: str) -> Needle | None:
    """(front bed, slider, index) of a needle name such as ``f12`` or ``bs3``; None if it is not one."""
    if name in _needle_cache:
        return _needle_cache[name]
    m = _NEEDLE.fullmatch(name)
    got = (m.group(1)[0] == "f", len(m.group(1)) == 2, int(m.group(2))) if m else None
    if len(_needle_cache) < 100_000:  # a bound, should a text name ever so many
        _needle_cache[name] = got
    return got


def _fmt_slot(x: float) -> str:
    return str(int(x)) if x == int(x) else f"{x:g}"


class _Graph:
    """The comparison of the program's stitch graph with the pattern's, one labelled stitch at a time."""

    def __init__(self, parents: Sequence[tuple[int, ...]] | None, stitches: Iterable[int] | None) -> None:
        self.parents = parents
        if stitches is not None:
            self.expected: set[int] | None = set(stitches)
        elif parents is not None:
            self.expected = set(range(len(parents)))
        else:
            self.expected = None
        self.children: dict[int, int] = {}
        if parents is not None:
            for par in parents:
                for p in par:
                    self.children[p] = self.children.get(p, 0) + 1
        self.made: dict[int, int] = {}  # stitch -> line
        self.matched = 0
        self.increases = 0
        self.mismatches: list[tuple[int, str]] = []
        self.other: list[tuple[int, str]] = []  # made twice, not in this piece

    def _pattern_parents(self, s: int) -> set[int]:
        assert self.parents is not None
        par = set(self.parents[s])
        # parents outside this program's piece are made elsewhere: this program casts on there (a sewn join)
        return par if self.expected is None else {p for p in par if p in self.expected}

    def _known(self, s: int, line: int) -> bool:
        """Record that ``s`` is made at ``line``; False when it cannot be compared (unknown, or made again)."""
        if self.expected is not None and s not in self.expected:
            self.other.append((line, f"line {line}: stitch {s} is not one of the stitches this program makes"))
            return False
        if self.parents is not None and s >= len(self.parents):
            self.other.append((line, f"line {line}: stitch {s} is not in the pattern ({len(self.parents)} stitches)"))
            return False
        if s in self.made:
            self.other.append((line, f"line {line}: stitch {s} is made again (first at line {self.made[s]})"))
            return False
        self.made[s] = line
        return True

    def knit(self, s: int, line: int, needle: str, old: list[int], st: _State) -> None:
        if self.expected is None or not self._known(s, line):
            return
        if self.parents is None:  # only the piece's stitch ids: made once is all that can be compared
            self.matched += 1
            return
        stitch_parents: set[int] = set()
        others: list[str] = []
        for lp in old:
            lab = st.label[lp]
            if lab >= 0:
                stitch_parents.add(lab)
            elif lab not in (_CAST_ON, _FLOAT_TUCK):
                others.append(f"{_LABEL_WORDS[lab]} (line {st.made_line[lp]})")
        want = self._pattern_parents(s)
        if stitch_parents == want and not others:
            self.matched += 1
            return
        got = [f"s{p}" for p in sorted(stitch_parents)] + others
        said = "cast-on loops only" if not got else ", ".join(got)
        wanted = "it is a first-row stitch (knit through cast-on loops only)" if not want else \
            ", ".join(f"s{p}" for p in sorted(want))
        self.mismatches.append((line, f"line {line}: stitch {s} is knit through {said} on {needle}; "
                                      f"the pattern says {wanted}"))

    def tuck(self, s: int, line: int, needle: str, empty: bool) -> None:
        if self.expected is None or not self._known(s, line):
            return
        if self.parents is None:
            self.matched += 1
            return
        want = self._pattern_parents(s)
        if not want:  # a loop with no parents, as the pattern says
            self.matched += 1
            return
        if empty and len(want) == 1 and len(self.parents[s]) == 1:
            (p,) = want
            if self.children.get(p, 0) >= 2:
                self.matched += 1
                self.increases += 1
                return
            why = f"the pattern says s{p}, whose only child it is: a tuck cannot make it"
        elif empty:
            why = f"the pattern says {', '.join(f's{p}' for p in sorted(want))}: a tuck makes a loop with no parents"
        else:
            why = (f"the needle holds loops and a tuck makes a loop with no parents; the pattern says "
                   f"{', '.join(f's{p}' for p in sorted(want))}")
        self.mismatches.append((line, f"line {line}: stitch {s} is tucked on {needle}; {why}"))

    def finish(self, last_line: int) -> list[tuple[int, str]]:
        out = list(self.other)
        out += self.mismatches[:MAX_MISMATCHES]
        if len(self.mismatches) > MAX_MISMATCHES:
            line = self.mismatches[MAX_MISMATCHES][0]
            out.append((line, f"line {line}: {len(self.mismatches) - MAX_MISMATCHES} more stitches differ from the "
                              "pattern"))
        if self.expected is not None:
            missing = sorted(self.expected - set(self.made))
            if missing:
                shown = ", ".join(str(s) for s in missing[:8]) + (", …" if len(missing) > 8 else "")
                out.append((last_line, f"line {last_line}: {len(missing)} of the {len(self.expected)} stitches are "
                                       f"never made (stitch {shown})"))
        return out


def check_program(text: str, parents: Sequence[tuple[int, ...]] | None = None, stitches: Iterable[int] | None = None,
                  *, max_float: int = MAX_FLOAT, max_rack: int = MAX_RACK, max_loops: int = MAX_LOOPS) -> ProgramCheck:
    """Check a knitout program by simulating a V-bed machine over it once, line by line.

    Parameters
    ----------
    text : str
        The program (``;!knitout-2`` first).
    parents : sequence of tuple of int, optional
        The pattern's stitch graph: ``parents[S]`` are stitch S's parent stitches (``()`` for a first row). With
        it, the program's labelled stitches (``;s<S>`` comments) are compared with the pattern's.
    stitches : iterable of int, optional
        The stitch ids this program should make (one piece of the pattern); default: every stitch of ``parents``.
    max_float : int
        Longest float allowed, in needles.
    max_rack : int
        Largest racking allowed either way.
    max_loops : int
        Most loops a needle may hold.

    Returns
    -------
    ProgramCheck
        ``ok`` and the errors in words ("line N: …"), with the counts (loops, passes, longest float, held loops,
        stitches matched).
    """
    st = _State()
    graph = _Graph(parents, stitches)
    lines = text.split("\n")
    if not lines or not lines[0].startswith(";!knitout-"):
        st.errors.append((1, "line 1: this is not a knitout program: the first line must be ';!knitout-2'"))
    err = st.errors.append
    for ln, raw in enumerate(lines, 1):
        code, _, comment = raw.partition(";")
        if not code or code.isspace():
            if comment.startswith(";Carriers:") and st.declared is None:
                st.declared = set(comment[len(";Carriers:"):].split())
            continue
        tok = code.split()
        op = tok[0]
        if op not in _OPS:
            if not op.startswith("x-"):  # extensions (x-stitch-number, x-speed-number, …) change no loop
                err((ln, f"line {ln}: '{op}' is not a knitout operation"))
            continue
        label = _NONE
        if comment:
            for word in comment.split():
                m = _STITCH_LABEL.fullmatch(word)
                if m:
                    label = int(m.group(1))
                    break
                if word in _LABELS:
                    label = _LABELS[word]
                    break
            if label != _NONE:
                st.labelled = True
        try:
            if op in ("knit", "tuck", "miss"):
                _stitch(st, graph, op, tok, label, ln, max_float, max_loops)
            elif op == "split":
                _stitch(st, graph, op, tok, label, ln, max_float, max_loops)
            elif op == "xfer":
                if len(tok) != 3:
                    raise _Bad("xfer takes two needles")
                _xfer(st, tok[1], tok[2], ln, max_loops, "xfer")
            elif op == "rack":
                if len(tok) != 2:
                    raise _Bad("rack takes one number")
                try:
                    r = float(tok[1])
                except ValueError:
                    raise _Bad(f"rack '{tok[1]}' is not a number") from None
                if abs(r) > max_rack:
                    err((ln, f"line {ln}: rack {tok[1]} is beyond the machine's ±{max_rack}"))
                st.rack = r
            elif op in ("drop", "amiss"):
                if len(tok) != 2 or _parse_needle(tok[1]) is None:
                    raise _Bad(f"{op} takes one needle")
                _new_pass(st, (op, st.rack), None, tok[1], None)
                if op == "drop":
                    _drop(st, tok[1], ln)
            elif op in ("in", "inhook", "out", "outhook", "releasehook"):
                _carrier_op(st, op, tok[1:], ln)
            # pause and the knitout-1 'stitch' change no loop
        except _Bad as exc:
            err((ln, f"line {ln}: {raw.strip()!r}: {exc}"))

    last_line = len(lines) if lines[-1].strip() else max(1, len(lines) - 1)
    # the tail, and every other drop: a loop off a needle before it was knitted through ladders
    tail = None
    if not st.labelled and st.drops:
        held_now = sum(len(v) for v in st.needles.values())
        d = st.drops[-1]
        if held_now == 0 and d.line > st.last_stitch_line:
            tail = d
    for d in st.drops:
        if d is tail:
            continue
        loose = [lp for lp in d.loops if not (st.labelled and st.label[lp] == _TAIL)]
        if loose:
            lp = loose[0]
            more = f" (and {len(loose) - 1} more loops)" if len(loose) > 1 else ""
            moved = "" if st.made_at[lp] == d.needle else f", now on {d.needle},"
            err((d.line, f"line {d.line}: the loop made at line {st.made_line[lp]} on {st.made_at[lp]}{moved} is "
                         f"dropped unsecured{more}: it will ladder"))
    for c, car in st.carriers.items():
        if car.in_line and not car.assumed:
            err((car.in_line, f"line {car.in_line}: carrier {c} is brought in here and never taken out "
                              "(out or outhook at the end)"))
    st.errors.extend(graph.finish(last_line))
    st.errors.sort(key=lambda e: e[0])  # stable: same-line errors keep the order they were found in
    held = sum(len(v) for v in st.needles.values())
    return ProgramCheck(
        ok=not st.errors, errors=[e for _, e in st.errors[:MAX_ERRORS]], loops=len(st.label), passes=st.passes,
        longest_float=st.longest_float, max_loops_on_needle=st.max_loops_on_needle, held=held,
        stitches_matched=graph.matched, stitches_expected=None if graph.expected is None else len(graph.expected),
        increases_by_tuck=graph.increases, longest_travel=st.longest_travel, error_count=len(st.errors))


class _Bad(ValueError):
    """A line that cannot be read as the operation it names."""


def _slot(st: _State, needle: str) -> float:
    """The needle's position in front-bed needles at the current rack (back needle b sits at b + R); ``needle``
    was read as a needle before."""
    p = _parse_needle(needle)
    assert p is not None
    return float(p[2]) if p[0] else p[2] + st.rack


def _new_pass(st: _State, key: tuple[object, ...], slot: float | None, needle: str, other: str | None) -> bool:
    """Count a new carriage pass when this op cannot join the current one (rule in the module docstring)."""
    new = key != st.pass_key or needle in st.pass_needles or (other is not None and other in st.pass_needles)
    if not new and slot is not None and st.pass_slot is not None:
        d = key[1]
        new = (d == "+" and slot < st.pass_slot) or (d == "-" and slot > st.pass_slot)
    if new:
        st.passes += 1
        st.pass_key = key
        st.pass_needles = set()
    st.pass_needles.add(needle)
    if other is not None:
        st.pass_needles.add(other)
    st.pass_slot = slot
    return new


def _hold(st: _State, needle: str, loops: list[int], ln: int, max_loops: int) -> None:
    """Put ``loops`` on ``needle``, refusing more than the machine's limit."""
    held = st.needles.setdefault(needle, [])
    held.extend(loops)
    for lp in loops:
        st.on[lp] = needle
    n = len(held)
    if n > st.max_loops_on_needle:
        st.max_loops_on_needle = n
    if n > max_loops and n - len(loops) <= max_loops:  # said once, when the limit is crossed
        st.errors.append((ln, f"line {ln}: {needle} now holds {n} loops, more than the machine's {max_loops}"))


def _take(st: _State, needle: str) -> list[int]:
    old = st.needles.pop(needle, [])
    for lp in old:
        st.on[lp] = None
    return old


def _aligned(st: _State, a: str, b: str, what: str) -> None:
    pa, pb = _parse_needle(a), _parse_needle(b)
    if pa is None or pb is None:
        raise _Bad(f"{what} takes needles such as f10 or b11")
    if pa[0] == pb[0]:
        raise _Bad(f"{a} and {b} are on the same bed: a {what} goes to the other bed")
    front, back = (pa[2], pb[2]) if pa[0] else (pb[2], pa[2])
    if front - back != st.rack:
        need = front - back
        raise _Bad(f"{a} and {b} are not aligned at rack {_fmt_slot(st.rack)} (they face each other at rack {need}: "
                   f"R = F − B)")


def _xfer(st: _State, a: str, b: str, ln: int, max_loops: int, what: str) -> None:
    try:
        _aligned(st, a, b, what)
    except _Bad as exc:
        if _parse_needle(a) is None or _parse_needle(b) is None:
            raise
        # said, and the loops moved as meant, so that what follows is checked on the intended state
        st.errors.append((ln, f"line {ln}: {what} {a} {b}: {exc}"))
    _new_pass(st, ("xfer", st.rack), None, a, b)
    old = _take(st, a)
    if not old:
        st.errors.append((ln, f"line {ln}: xfer from {a}, which holds no loop: a loop was expected there"))
        return
    _hold(st, b, old, ln, max_loops)


def _drop(st: _State, needle: str, ln: int) -> None:
    old = _take(st, needle)
    if old:
        st.drops.append(_Drop(ln, needle, old))


def _carrier_op(st: _State, op: str, cs: list[str], ln: int) -> None:
    if not cs:
        raise _Bad(f"{op} names no carrier")
    for c in cs:
        if st.declared is not None and c not in st.declared:
            st.errors.append((ln, f"line {ln}: carrier {c} is not one of the carriers the header declares"))
        car = st.carriers.setdefault(c, _Carrier())
        if op in ("in", "inhook"):
            if car.in_line:
                st.errors.append((ln, f"line {ln}: carrier {c} is brought in but it is already in (line "
                                      f"{car.in_line})"))
            car.in_line, car.assumed = ln, False
            if op == "inhook":
                if st.hook is not None and st.hook != c:
                    st.errors.append((ln, f"line {ln}: inhook {c} while the yarn inserting hook still holds carrier "
                                          f"{st.hook} (releasehook first)"))
                st.hook, car.hooked, car.hook_line = c, True, ln
        elif op == "releasehook":
            if not car.hooked:
                st.errors.append((ln, f"line {ln}: releasehook {c}, but carrier {c} is not on the yarn inserting "
                                      "hook"))
            car.hooked = False
            if st.hook == c:
                st.hook = None
        else:  # out, outhook
            if not car.in_line:
                st.errors.append((ln, f"line {ln}: {op} {c}, but carrier {c} is not in"))
            if car.hooked:
                st.errors.append((ln, f"line {ln}: {op} {c} while carrier {c} is still on the yarn inserting hook "
                                      "(releasehook first)"))
                car.hooked = False
                st.hook = None if st.hook == c else st.hook
            car.in_line = 0
            car.slot = None
            car.last_loop = -1
            car.hook_line = 0


def _stitch(st: _State, graph: _Graph, op: str, tok: list[str], label: int, ln: int, max_float: int,
            max_loops: int) -> None:
    """Knit, tuck, split or miss: move the carriers, make the loop, check floats and the stitch graph."""
    n_needles = 2 if op == "split" else 1
    if len(tok) < 2 + n_needles or tok[1] not in ("+", "-"):
        raise _Bad(f"{op} takes a direction (+ or -), {'two needles' if op == 'split' else 'a needle'} and "
                   "carriers")
    d, needle = tok[1], tok[2]
    p = _parse_needle(needle)
    if p is None:
        raise _Bad(f"'{needle}' is not a needle")
    other = tok[3] if op == "split" else None
    cs = tok[2 + n_needles:]
    if not cs:  # the specification's meaning of an op without yarn
        if op == "knit":
            _new_pass(st, ("drop", st.rack), None, needle, None)
            _drop(st, needle, ln)
        elif op == "split":
            _xfer(st, needle, other, ln, max_loops, "split")  # type: ignore[arg-type]
        else:
            _new_pass(st, ("amiss", st.rack), None, needle, None)
        return
    slot = _slot(st, needle)
    first = _new_pass(st, ("knit", d, tuple(cs), st.rack), slot, needle, other)
    for c in cs:
        car = st.carriers.get(c)
        if car is None or not car.in_line:
            if st.declared is not None and c not in st.declared:
                st.errors.append((ln, f"line {ln}: carrier {c} is not one of the carriers the header declares"))
            st.errors.append((ln, f"line {ln}: carrier {c} is used but it is not in (in or inhook first)"))
            car = st.carriers.setdefault(c, _Carrier())
            car.in_line, car.assumed = ln, True
        if car.hook_line:
            if d != "-":
                st.errors.append((ln, f"line {ln}: the first stitch after inhook {c} (line {car.hook_line}) goes "
                                      "rightward (+); the yarn inserting hook starts leftward (-)"))
            car.hook_line = 0
        if first and car.slot is not None:
            travel = round(abs(slot - car.slot))
            st.longest_travel = max(st.longest_travel, travel)
    if op == "miss":
        for c in cs:
            st.carriers[c].slot, st.carriers[c].direction = slot, d
        return
    if p[1]:
        raise _Bad(f"{needle} is a slider: sliders hold loops but cannot make them")

    # the floats, from each carrier's last loop (where it is now, if still on a needle) to this needle
    for c in cs:
        car = st.carriers[c]
        lp = car.last_loop
        if lp >= 0:
            now = st.on[lp]
            from_slot = _slot(st, now) if now is not None else st.made_slot[lp]
            length = round(abs(slot - from_slot))
            if length > st.longest_float:
                st.longest_float = length
            if length > max_float:
                where = now if now is not None else st.made_at[lp]
                why = ""
                if first and car.slot is not None and car.direction == d and \
                        ((d == "-" and slot > car.slot) or (d == "+" and slot < car.slot)):
                    why = (f"; this pass starts at the far end: the pass before also went {d}, so the yarn runs back "
                           "across the work")
                st.errors.append((ln, f"line {ln}: carrier {c} floats {length} needles from {where} (its last loop, "
                                      f"line {st.made_line[lp]}) to {needle}, longer than the machine's {max_float}"
                                      f"{why}"))
        car.slot, car.direction = slot, d

    held = st.needles.get(needle)
    empty = not held
    if op == "tuck":
        old: list[int] = []
    else:
        if empty and label != _CAST_ON:
            st.errors.append((ln, f"line {ln}: {op} on {needle}, which holds no loop: a loop was expected there "
                                  "(only a cast-on knits on an empty needle)"))
        if op == "split":
            _aligned_or_say(st, needle, other, ln)  # type: ignore[arg-type]
            old = _take(st, needle)
            if old:
                _hold(st, other, old, ln, max_loops)  # type: ignore[arg-type]
        else:
            old = _take(st, needle)
    # the new loop
    lp = len(st.label)
    st.made_line.append(ln)
    st.label.append(label)
    st.made_at.append(needle)
    st.made_slot.append(slot)
    st.on.append(None)
    _hold(st, needle, [lp], ln, max_loops)
    for c in cs:
        st.carriers[c].last_loop = lp
    st.last_stitch_line = ln
    if label >= 0:
        if op == "tuck":
            graph.tuck(label, ln, needle, empty)
        else:
            graph.knit(label, ln, needle, old, st)


def _aligned_or_say(st: _State, a: str, b: str, ln: int) -> None:
    try:
        _aligned(st, a, b, "split")
    except _Bad as exc:
        if _parse_needle(b) is None:
            raise
        st.errors.append((ln, f"line {ln}: split {a} {b}: {exc}"))
