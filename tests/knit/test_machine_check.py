"""The second machine check (knit/pattern/machine_check.py) on small knitout programs written here by hand, each
with its answer worked out in the comments (loops, floats, passes, the stitch graph), and against the independent
virtual knitting machine (knitout-interpreter, warnings as errors): both agree on the programs the generator writes,
and both refuse the same programs broken on purpose.

Line numbers in the hand programs are found in the text (``line_of``), not counted by the check; note that the
virtual machine names lines one lower than an editor does (it counts from 0), so only ours are compared."""

from __future__ import annotations

import re
import textwrap

import pytest

from ecofab.knit.layout.labelling import complete_labelling
from ecofab.knit.layout.patch_grid import patch_layout
from ecofab.knit.mesh.fixtures import fixture
from ecofab.knit.mesh.surface import surface_from_arrays
from ecofab.knit.pattern.knitout import knitout_programs, validate_knitout
from ecofab.knit.pattern.machine_check import MAX_FLOAT, MAX_LOOPS, MAX_RACK, check_program
from ecofab.knit.pattern.stitches import Gauge, knit_pattern
from ecofab.knit.pipeline import labelling_of
from ecofab.knit.services import build_grid_map

HEAD = ";!knitout-2\n;;Machine: SWG091N2\n;;Gauge: 15\n;;Carriers: 1 2 3 4 5 6 7 8 9 10\n;;Position: Center\n"


def program(body: str) -> str:
    return HEAD + textwrap.dedent(body).lstrip("\n")


def unlabelled(text: str) -> str:
    return re.sub(r" +;.*", "", text)


def line_of(text: str, op: str, nth: int = 1) -> int:
    """The editor line (from 1) of the ``nth`` line whose operation (comment left out) is ``op``."""
    hits = [i for i, line in enumerate(text.split("\n"), 1) if line.split(";")[0].strip() == op]
    return hits[nth - 1]


def vm_ok(text: str) -> bool:
    return validate_knitout(text)[0]


# four needles cast on by alternating tucks (hook released after the first, leftward, pass) and one row knit
# leftward over them: s0 on f4 … s3 on f1; the carrier ends at f1
CAST4 = """
    inhook 3
    tuck - f4 3 ;cast-on
    tuck - f2 3 ;cast-on
    releasehook 3
    tuck + f1 3 ;cast-on
    tuck + f3 3 ;cast-on
    knit - f4 3 ;s0
    knit - f3 3 ;s1
    knit - f2 3 ;s2
    knit - f1 3 ;s3
"""
FIRST4: list[tuple[int, ...]] = [(), (), (), ()]

# a 6-stitch flat swatch: tuck cast-on, row 0 leftward (s0 on f6 … s5 on f1), row 1 rightward (s6 on f1 … s11 on
# f6, each through the loop of its needle: s6 ← s5, s7 ← s4, … s11 ← s0), then a chain bind-off leftward (each
# loop moved onto its left neighbour through the back bed at rack −1 = F − B = 5 − 6, and knit through both), a
# 2-knit tail on f1, the yarn out, the tail dropped
SWATCH = program("""
    inhook 3
    tuck - f6 3 ;cast-on
    tuck - f4 3 ;cast-on
    tuck - f2 3 ;cast-on
    releasehook 3
    tuck + f1 3 ;cast-on
    tuck + f3 3 ;cast-on
    tuck + f5 3 ;cast-on
    knit - f6 3 ;s0
    knit - f5 3 ;s1
    knit - f4 3 ;s2
    knit - f3 3 ;s3
    knit - f2 3 ;s4
    knit - f1 3 ;s5
    knit + f1 3 ;s6
    knit + f2 3 ;s7
    knit + f3 3 ;s8
    knit + f4 3 ;s9
    knit + f5 3 ;s10
    knit + f6 3 ;s11
    xfer f6 b6
    rack -1
    xfer b6 f5
    rack 0
    knit - f5 3 ;bind-off
    xfer f5 b5
    rack -1
    xfer b5 f4
    rack 0
    knit - f4 3 ;bind-off
    xfer f4 b4
    rack -1
    xfer b4 f3
    rack 0
    knit - f3 3 ;bind-off
    xfer f3 b3
    rack -1
    xfer b3 f2
    rack 0
    knit - f2 3 ;bind-off
    xfer f2 b2
    rack -1
    xfer b2 f1
    rack 0
    knit - f1 3 ;bind-off
    knit + f1 3 ;tail
    knit - f1 3 ;tail
    outhook 3
    drop f1
""")
SWATCH_PARENTS: list[tuple[int, ...]] = [()] * 6 + [(5 - j,) for j in range(6)]


def test_a_flat_swatch_cast_on_knit_and_bound_off():
    r = check_program(SWATCH, SWATCH_PARENTS)
    assert r.ok, r.errors
    assert r.errors == [] and r.error_count == 0
    # 6 cast-on tucks + 12 stitches + 5 bind-off knits + 2 tail knits, every one knit through or the dropped tail
    assert r.loops == 25 and r.held == 0
    # the cast-on tucks every other needle: floats of 2; everything after steps one needle (the bind-off's
    # transfers carry the last loop along, so its knits float 0)
    assert r.longest_float == 2
    # a bind-off needle holds its own loop and its right neighbour's
    assert r.max_loops_on_needle == 2
    # tuck −, tuck +, knit −, knit +; 5 × (xfer at rack 0, xfer at rack −1, knit −); tail +, tail −; the drop
    assert r.passes == 4 + 5 * 3 + 2 + 1
    # every pass but one starts next to where the carrier stopped (the first tuck + is at f1, the carrier at f2)
    assert r.longest_travel == 1
    assert (r.stitches_matched, r.stitches_expected, r.increases_by_tuck) == (12, 12, 0)
    assert r.summary().startswith("Passed: 25 loops in 22 passes, longest float 2")
    assert "12 of 12 stitches" in r.summary()
    assert vm_ok(SWATCH)


def test_without_labels_the_last_drop_is_the_tail_but_an_earlier_one_is_not():
    plain = unlabelled(SWATCH)
    assert ";s" not in plain and ";;Carriers" in plain
    assert check_program(plain).ok
    # the same drop before the yarn is out and the bind-off is done: loops still on the needles, so not a tail
    early = plain.replace("xfer f6 b6\n", "drop f1\nxfer f6 b6\n", 1)
    r = check_program(early)
    assert not r.ok
    assert any(e.startswith(f"line {line_of(early, 'drop f1')}: the loop made at line "
                            f"{line_of(early, 'knit + f1 3')} on f1 is dropped unsecured") for e in r.errors), r.errors


TUBE = program("""
    inhook 3
    tuck - f3 3 ;cast-on
    tuck - f1 3 ;cast-on
    releasehook 3
    tuck + b2 3 ;cast-on
    tuck - f2 3 ;cast-on
    tuck + b1 3 ;cast-on
    tuck + b3 3 ;cast-on
    knit - f3 3 ;s0
    knit - f2 3 ;s1
    knit - f1 3 ;s2
    knit + b1 3 ;s3
    knit + b2 3 ;s4
    knit + b3 3 ;s5
    knit - f3 3 ;s6
    knit - f2 3 ;s7
    knit - f1 3 ;s8
    knit + b1 3 ;s9
    knit + b2 3 ;s10
    knit + b3 3 ;s11
    outhook 3
""")


def test_a_tube_knit_in_the_round_and_left_on_the_needles():
    # 6 needles round (f3 f2 f1 leftward, b1 b2 b3 rightward), every other one tucked, then the rest; 2 rounds,
    # each stitch through the one below it; the last round stays on the needles for a piece that continues
    parents = [()] * 6 + [(j,) for j in range(6)]
    r = check_program(TUBE, parents)
    assert r.ok, r.errors
    assert r.loops == 6 + 12 and r.held == 6  # held loops are counted, not refused
    assert r.longest_float == 2  # f3 → f1 and b1 → b3 in the cast-on; b3 and f3 face each other at rack 0
    assert r.max_loops_on_needle == 1
    assert r.passes == 8  # tuck −, tuck +, tuck −, tuck +, then 4 knit passes alternating
    assert r.stitches_matched == 12
    assert "6 held at the end" in r.summary()
    assert vm_ok(TUBE)


DECREASE = program(CAST4 + """
    xfer f1 b1
    rack 1
    xfer b1 f2
    rack 0
    knit + f2 3 ;s4
    knit + f3 3 ;s5
    knit + f4 3 ;s6
    outhook 3
""")


def test_a_decrease_by_transfer_knits_two_loops_together():
    # s3's loop goes f1 → b1 → f2 (rack 1 = F − B = 2 − 1): s4 is knit through s2 and s3, s5 through s1, s6 s0
    parents = [*FIRST4, (2, 3), (1,), (0,)]
    r = check_program(DECREASE, parents)
    assert r.ok, r.errors
    assert r.max_loops_on_needle == 2 and r.loops == 4 + 7 and r.held == 3
    assert r.passes == 6  # tuck −, tuck +, knit −, xfer at rack 0, xfer at rack 1, knit +
    assert (r.stitches_matched, r.stitches_expected) == (7, 7)
    assert vm_ok(DECREASE)


def test_a_mislabelled_stitch_graph_is_said_stitch_by_stitch():
    line = line_of(DECREASE, "knit + f2 3")
    # the pattern wants the decrease one stitch further left: s4 from s1 and s2
    r = check_program(DECREASE, [*FIRST4, (1, 2), (1,), (0,)])
    assert not r.ok and (r.stitches_matched, r.stitches_expected) == (6, 7)
    assert r.errors == [f"line {line}: stitch 4 is knit through s2, s3 on f2; the pattern says s1, s2"]
    # the program's labels of s5 and s6 swapped: both differ from the pattern
    swapped = DECREASE.replace(";s5", ";sX").replace(";s6", ";s5").replace(";sX", ";s6")
    r = check_program(swapped, [*FIRST4, (2, 3), (1,), (0,)])
    assert r.stitches_matched == 5
    assert f"line {line + 1}: stitch 6 is knit through s1 on f3; the pattern says s0" in r.errors
    # a stitch of the pattern that the program never makes
    r = check_program(DECREASE, [*FIRST4, (2, 3), (1,), (0,), (6,)])
    assert not r.ok and r.stitches_expected == 8
    assert any("1 of the 8 stitches are never made (stitch 7)" in e for e in r.errors), r.errors
    # a stitch made twice
    twice = DECREASE.replace("knit + f4 3 ;s6", "knit + f4 3 ;s5")
    r = check_program(twice, [*FIRST4, (2, 3), (1,), (0,)])
    assert any(f"stitch 5 is made again (first at line {line + 1})" in e for e in r.errors), r.errors


def test_a_piece_cast_on_where_the_pattern_continues_another_piece():
    # stitches 0–3 of this program are worked in the pattern from 7–10, made by another program: with the
    # piece's stitches given, this program casts on there (a join sewn by hand) and that is accepted
    parents = [(7,), (8,), (9,), (10,), (2, 3), (1,), (0,), (), (), (), ()]
    assert check_program(DECREASE, parents, stitches=range(7)).ok
    r = check_program(DECREASE, parents)  # without: every stitch of the pattern is this program's
    assert not r.ok and r.stitches_matched == 3
    assert any("stitch 0 is knit through cast-on loops only on f4; the pattern says s7" in e for e in r.errors)
    assert any("4 of the 11 stitches are never made (stitch 7, 8, 9, 10)" in e for e in r.errors)


INCREASE = program("""
    inhook 3
    tuck - f3 3 ;cast-on
    tuck - f1 3 ;cast-on
    releasehook 3
    tuck + f2 3 ;cast-on
    knit - f3 3 ;s0
    knit - f2 3 ;s1
    knit - f1 3 ;s2
    knit + f1 3 ;s3
    knit + f2 3 ;s4
    knit + f3 3 ;s5
    tuck + f4 3 ;s6
    outhook 3
""")


def test_an_increase_by_tuck_on_the_empty_needle_beside():
    # s0 has two children: s5 knit through it on f3, s6 tucked on the empty f4 next to it
    r = check_program(INCREASE, [(), (), (), (2,), (1,), (0,), (0,)])
    assert r.ok, r.errors
    assert (r.stitches_matched, r.increases_by_tuck, r.held) == (7, 1, 4)
    assert vm_ok(INCREASE)
    # a tuck cannot make a stitch whose parent has no other child
    r = check_program(INCREASE, [(), (), (), (2,), (1,), (0,), (5,)])
    assert r.increases_by_tuck == 0 and r.stitches_matched == 6
    assert r.errors == [f"line {line_of(INCREASE, 'tuck + f4 3')}: stitch 6 is tucked on f4; the pattern says s5, "
                        "whose only child it is: a tuck cannot make it"]


def test_a_long_float_is_refused_with_its_length_and_ends():
    text = program(CAST4 + "tuck + f26 3\nouthook 3\n")
    line = line_of(text, "tuck + f26 3")
    r = check_program(text)
    # the carrier's last loop is s3 on f1: 25 needles to f26
    assert r.longest_float == 25 and r.longest_travel == 25
    assert r.errors == [f"line {line}: carrier 3 floats 25 needles from f1 (its last loop, line "
                        f"{line_of(text, 'knit - f1 3')}) to f26, longer than the machine's 20"]
    assert not vm_ok(text)
    assert check_program(text, max_float=25).ok  # the limit is a parameter: 25 is allowed, 24 is not
    assert not check_program(text, max_float=24).ok
    assert MAX_FLOAT == 20 and MAX_RACK == 4 and MAX_LOOPS == 4


def test_two_passes_in_the_same_direction_float_back_across_the_work():
    # issue 31's wide flat part: a 24-needle row knit leftward twice, so the yarn runs from f1 back to f24
    odd, even = range(1, 24, 2), range(24, 0, -2)
    body = (["inhook 3"] + [f"tuck - f{n} 3" for n in even] + ["releasehook 3"] + [f"tuck + f{n} 3" for n in odd]
            + [f"knit - f{n} 3" for n in range(24, 0, -1)] * 2 + ["outhook 3"])
    text = HEAD + "\n".join(body) + "\n"
    r = check_program(text)
    assert r.longest_float == 23
    assert len(r.errors) == 1
    assert r.errors[0].startswith(f"line {line_of(text, 'knit - f24 3', 2)}: carrier 3 floats 23 needles from f1")
    assert "the pass before also went -, so the yarn runs back across the work" in r.errors[0]
    assert not vm_ok(text)


def test_a_knit_on_an_empty_needle_unless_it_casts_on():
    text = program(CAST4 + "knit - f5 3\nouthook 3\n")
    r = check_program(text)
    assert r.errors == [f"line {line_of(text, 'knit - f5 3')}: knit on f5, which holds no loop: a loop was expected "
                        "there (only a cast-on knits on an empty needle)"]
    assert not vm_ok(text)
    assert check_program(program(CAST4 + "knit - f5 3 ;cast-on\nouthook 3\n")).ok


def test_a_transfer_between_needles_that_do_not_face_each_other():
    text = program(CAST4 + "xfer f2 b3\nouthook 3\n")
    r = check_program(text)
    assert len(r.errors) == 1
    # at rack 0 f2 faces b2; b3 faces it at rack F − B = 2 − 3 = −1
    assert r.errors[0] == (f"line {line_of(text, 'xfer f2 b3')}: xfer f2 b3: f2 and b3 are not aligned at rack 0 "
                           "(they face each other at rack -1: R = F − B)")
    assert not vm_ok(text)
    racked = program(CAST4 + "rack -1\nxfer f2 b3\nrack 0\nouthook 3\n")
    assert check_program(racked).ok and vm_ok(racked)
    same_bed = check_program(program(CAST4 + "xfer f2 f3\nouthook 3\n"))
    assert "are on the same bed" in same_bed.errors[0]
    empty = program(CAST4 + "xfer f7 b7\nouthook 3\n")
    assert check_program(empty).errors == [f"line {line_of(empty, 'xfer f7 b7')}: xfer from f7, which holds no loop: "
                                           "a loop was expected there"]


def test_a_loop_dropped_before_it_is_knitted_through_ladders():
    text = program(CAST4 + "drop f2\nouthook 3\n")
    expected = (f"line {line_of(text, 'drop f2')}: the loop made at line {line_of(text, 'knit - f2 3')} on f2 is "
                "dropped unsecured: it will ladder")
    r = check_program(text)
    assert r.errors == [expected] and r.held == 3
    # without labels too: loops are still held after it, so it is no tail
    assert check_program(unlabelled(text)).errors == [expected]
    # a transferred loop is said where it was made and where it fell from
    moved = program(CAST4 + "xfer f2 b2\ndrop b2\nouthook 3\n")
    assert "on f2, now on b2, is dropped unsecured" in check_program(moved).errors[0]
    assert vm_ok(text)  # the virtual machine lets a loop fall: this is what the second check adds


def test_a_split_knits_a_new_loop_and_moves_the_old_one_across():
    text = program(CAST4 + "split + f2 b2 3 ;s4\nouthook 3\n")
    r = check_program(text, [*FIRST4, (2,)])
    assert r.ok, r.errors
    assert r.loops == 9 and r.held == 4 + 1  # s2 moved to b2, s4 on f2, the other three in place
    assert vm_ok(text)
    assert "not aligned" in check_program(program(CAST4 + "split + f2 b3 3\nouthook 3\n")).errors[0]


def test_carriers_are_in_before_use_and_out_at_the_end():
    other = program(CAST4 + "knit - f3 4\nouthook 3\n")
    assert check_program(other).errors == [f"line {line_of(other, 'knit - f3 4')}: carrier 4 is used but it is not "
                                           "in (in or inhook first)"]
    assert not vm_ok(other)
    left_in = program(CAST4)
    assert check_program(left_in).errors == [f"line {line_of(left_in, 'inhook 3')}: carrier 3 is brought in here and "
                                             "never taken out (out or outhook at the end)"]
    hooked = program(CAST4.replace("releasehook 3\n", "") + "outhook 3\n")
    assert any("still on the yarn inserting hook" in e for e in check_program(hooked).errors)
    assert not vm_ok(hooked)
    rightward = program(CAST4.replace("tuck - f4 3", "tuck + f4 3"))
    assert any("goes rightward (+); the yarn inserting hook starts leftward" in e
               for e in check_program(rightward + "outhook 3\n").errors)
    assert any("not one of the carriers the header declares" in e
               for e in check_program(program("in 11\ntuck - f2 11\nout 11\n")).errors)


def test_racking_and_loops_per_needle_have_limits():
    text = program(CAST4 + "rack 5\nrack 0\nouthook 3\n")
    assert check_program(text).errors == [f"line {line_of(text, 'rack 5')}: rack 5 is beyond the machine's ±4"]
    assert check_program(program(CAST4 + "rack -4\nrack 0\nouthook 3\n")).ok
    assert check_program(text, max_rack=5).ok
    # f2 holds s2; 3 tucks make 4 loops (allowed), a 4th makes 5 (refused once, where the limit is crossed)
    four = program(CAST4 + "tuck + f2 3\ntuck - f2 3\ntuck + f2 3\nouthook 3\n")
    r = check_program(four)
    assert r.ok and r.max_loops_on_needle == 4
    five = program(CAST4 + "tuck + f2 3\ntuck - f2 3\ntuck + f2 3\ntuck - f2 3\nouthook 3\n")
    r = check_program(five)
    assert r.max_loops_on_needle == 5
    assert r.errors == [f"line {line_of(five, 'tuck - f2 3', 3)}: f2 now holds 5 loops, more than the machine's 4"]


def test_the_text_is_read_as_knitout():
    text = program(CAST4 + "x-stitch-number 5\npause\nfrobnicate f2\nouthook 3\n")
    assert check_program(text).errors == [f"line {line_of(text, 'frobnicate f2')}: 'frobnicate' is not a knitout "
                                          "operation"]
    assert check_program("knit - f1 3\n").errors[0].startswith("line 1: this is not a knitout program")
    bad = check_program(program(CAST4 + "knit ? f2 3\nouthook 3\n"))
    assert "takes a direction" in bad.errors[0]


def test_errors_are_kept_to_twenty_and_counted():
    # 26 knits on the empty needles f5 … f30, rightward from the carrier at f1 (no float longer than 4)
    text = program(CAST4 + "".join(f"knit + f{n} 3\n" for n in range(5, 31)) + "outhook 3\n")
    r = check_program(text)
    assert r.error_count == 26 and len(r.errors) == 20
    assert all(re.match(r"line \d+: ", e) for e in r.errors)
    assert r.summary().startswith(f"Refused with 26 errors, first at line {line_of(text, 'knit + f5 3')}: knit on f5")


# --- agreement with the virtual machine on the programs the generator writes --------------------------------

COARSE = Gauge(8, 10)


@pytest.fixture(scope="module")
def generated():
    out = []
    for name in ("tube", "hat"):
        V, F, rules = fixture(name)
        grid = build_grid_map(surface_from_arrays(V, F, name), rules).to_dict()
        layout = patch_layout(grid["quad_mesh"], grid["coarse_mesh"])
        done = complete_labelling(layout, labelling_of({}, layout))
        out += knitout_programs(knit_pattern(layout, done, COARSE), validate=True)
    return out


def test_both_checks_agree_on_the_generated_programs(generated):
    assert len(generated) >= 2
    for prog in generated:
        r = check_program(prog.text)
        assert r.ok == prog.validated, (prog.run, prog.error, r.errors)
        if prog.validated:
            # two independent machines count the same loops
            assert r.loops == prog.loops


def _drop_a_returning_transfer(text: str) -> tuple[str, str] | None:
    """Delete a transfer that brings a loop back to a front needle ``fj`` emptied since the last knit, when nothing
    else touches ``fj`` before it is knit: that knit then finds it empty."""
    lines = text.split("\n")
    ops = [line.split(";")[0].strip() for line in lines]
    last_knit = -1
    for k, op in enumerate(ops):
        if op.startswith(("knit ", "tuck ")):
            last_knit = k
        m = re.fullmatch(r"xfer b(\d+) f(\d+)", op)
        if not m or m[1] == m[2]:
            continue
        dest = f"f{m[2]}"
        if f"xfer {dest} b{m[2]}" not in ops[last_knit + 1:k]:
            continue
        later = ops[k + 1:]
        knit = next((i for i, o in enumerate(later) if o.startswith("knit ") and o.split()[2] == dest), None)
        if knit is not None and not any(dest in o.split() for o in later[:knit]):
            return "\n".join(lines[:k] + lines[k + 1:]), dest
    return None


def test_both_refuse_a_generated_program_with_a_transfer_deleted(generated):
    broken = [b for b in (_drop_a_returning_transfer(p.text) for p in generated if p.validated) if b]
    assert broken, "no program with a decrease by transfer"
    text, dest = min(broken, key=lambda b: len(b[0]))  # the shortest: the virtual machine runs up to the error
    r = check_program(text)
    assert not r.ok and any(f"knit on {dest}, which holds no loop" in e for e in r.errors), r.errors
    assert not vm_ok(text)


def test_both_refuse_a_generated_program_with_a_stitch_moved_30_needles(generated):
    prog = min((p for p in generated if p.validated), key=lambda p: len(p.text))
    lines = prog.text.split("\n")
    knits = [k for k, line in enumerate(lines) if re.fullmatch(r"knit [+-] f\d+ \S+", line.split(";")[0].strip())]
    k = knits[len(knits) // 2]
    _, d, needle, carrier = lines[k].split(";")[0].split()
    moved = f"f{int(needle[1:]) + 30}"
    # a tuck there: the loop below stays for the next row, so only the float is wrong (≥ 29 needles: its
    # neighbours in the pass are at most 2 needles from the old one)
    lines[k] = f"tuck {d} {moved} {carrier}"
    text = "\n".join(lines)
    r = check_program(text)
    assert not r.ok and r.longest_float >= 29
    assert any(e.startswith(f"line {k + 1}: carrier {carrier} floats") for e in r.errors), r.errors
    ok, error, _, _ = validate_knitout(text)
    assert not ok and "Long float" in error
