"""The textures from the stitch dictionaries and cables through the whole chain: each chart is what its dictionary
writes (the written rows turned into right-side view here, by hand), the chart alphabet's cable crosses are
validated, a cable row's stitches are worked from crossed loops where the chart says (and only over a row of the
same count), the machine programs cross them by transfers that both checks accept (the virtual machine with its
warnings as errors, and our stitch-graph check, which compares every stitch's loops with the pattern's), the
virtual machine's braid model puts the right half on top, and the hand instructions say C4F / C4B on those rows.

Kept cheap: a 22x30 tube and flat sheet (the hat at half size, its crown turned) through the virtual machine, one
18x24 tube for the braid, the rest our own check (microseconds a line)."""

from __future__ import annotations

import os
import re
import tempfile
import warnings

import pytest

from ecofab.knit.layout.labelling import LabelError, complete_labelling
from ecofab.knit.layout.patch_grid import patch_layout
from ecofab.knit.mesh.surface import surface_from_arrays
from ecofab.knit.pattern.charts import CHART_COLOURS, chart_svg
from ecofab.knit.pattern.hand_pattern import ABBREVIATIONS, hand_pattern
from ecofab.knit.pattern.knitout import MachineLimitError, knitout_programs, validate_knitout
from ecofab.knit.pattern.machine_check import check_program
from ecofab.knit.pattern.stitches import Gauge, knit_pattern
from ecofab.knit.pattern.textures import TEXTURES, TextureError, crosses, parse_chart
from ecofab.knit.pipeline import labelling_of
from ecofab.knit.services import build_grid_map
from tests.knit.test_hand_pattern_text import _read
from tests.knit.test_machine_programs import FLAT_CROWN, _scaled

# --- the charts are what the dictionaries say ------------------------------------------------------------------

#: each texture as its dictionary writes it: (stitch multiple, plus, whether Row 1 is a right-side row, the rows
#: in order as (head, repeat, tail) — "head, *repeat; rep from *, tail" — in the dictionary's own words.
#: Walker = Barbara G. Walker, A Treasury of Knitting Patterns (1968). C2B in baby cable ribbing is Walker's
#: "k2 tog but leave on needle, knit the 1st st again, slip both": a right twist, the left stitch crossing in front.
DICTIONARY: dict[str, tuple[int, int, bool, list[tuple[str, str, str]]]] = {
    # Walker p. 11: rows 1 and 2 *k2, p2; rows 3 and 4 *p2, k2 (Row 1 taken as the right side)
    "double-seed": (4, 0, True, [("", "k2 p2", ""), ("", "k2 p2", ""), ("", "p2 k2", ""), ("", "p2 k2", "")]),
    # Walker p. 12: row 1 (RS) k1, *p1, k1; row 2 purl
    "broken-rib": (2, 1, True, [("k1", "p1 k1", ""), ("", "p1", "")]),
    # Walker p. 12: rows 1 and 3 (WS) knit; row 2 *k1, p1; row 4 *p1, k1
    "sand": (2, 0, False, [("", "k1", ""), ("", "k1 p1", ""), ("", "k1", ""), ("", "p1 k1", "")]),
    # Walker p. 12, the other side of sand: rows 1 and 3 (RS) knit; row 2 *k1, p1; row 4 *p1, k1
    "dot": (2, 0, True, [("", "k1", ""), ("", "k1 p1", ""), ("", "k1", ""), ("", "p1 k1", "")]),
    # Walker: rows 1, 3, 5 k2, *p2, k2; rows 2, 4, 6 p2, *k2, p2; rows 7, 9, 11 p2, *k2, p2; rows 8, 10, 12 k2,
    # *p2, k2 (Row 1 taken as the right side)
    "elongated-rib-check": (4, 2, True, [("k2", "p2 k2", ""), ("p2", "k2 p2", "")] * 3
                            + [("p2", "k2 p2", ""), ("k2", "p2 k2", "")] * 3),
    # Walker p. 24 (Row 1 taken as the right side)
    "diagonal-rib": (8, 6, True, [("k1", "p4 k4", "p4 k1"), ("k4", "p4 k4", "p2"), ("k3", "p4 k4", "p3"),
                                  ("k2", "p4 k4", "p4"), ("p1", "k4 p4", "k4 p1"), ("p4", "k4 p4", "k2"),
                                  ("p3", "k4 p4", "k3"), ("p2", "k4 p4", "k4")]),
    # Walker p. 40: every row *k2, p2; end k2, p1
    "mistake-rib": (4, 3, True, [("", "k2 p2", "k2 p1"), ("", "k2 p2", "k2 p1")]),
    # Walker p. 40: rows 1 and 3 (WS) k2, *p2, k2; row 2 p2, *k2, p2; row 4 p2, *right twist, p2
    "baby-cable-rib": (4, 2, False, [("k2", "p2 k2", ""), ("p2", "k2 p2", ""), ("k2", "p2 k2", ""),
                                     ("p2", "C2B p2", "")]),
    # the rope cable: rows 1 and 3 (RS) p2, k4, p2; rows 2, 4, 6 k2, p4, k2; row 5 p2, C4F (C4B), p2
    "cable-4-front": (8, 0, True, [("", "p2 k4 p2", ""), ("", "k2 p4 k2", "")] * 2
                      + [("", "p2 C4F p2", ""), ("", "k2 p4 k2", "")]),
    "cable-4-back": (8, 0, True, [("", "p2 k4 p2", ""), ("", "k2 p4 k2", "")] * 2
                     + [("", "p2 C4B p2", ""), ("", "k2 p4 k2", "")]),
}
#: how a cable abbreviation is charted (right-side view, in the order the stitches are met)
CHARTED = {"C4F": "FFff", "C4B": "BBbb", "C2B": "Bb"}


def _worked(part: str) -> list[str]:
    """The stitches a piece of a written row works, in order: "p2 C4F" → p, p, then the cross's four."""
    out: list[str] = []
    for tok in part.split():
        if tok in CHARTED:
            out += list(CHARTED[tok])
        else:
            out += [tok[0]] * int(tok[1:])
    return out


def _right_side_view(head: str, unit: str, tail: str, n: int, right_side: bool) -> str:
    """A written row over ``n`` stitches as the right side shows it, position 0 the first stitch of a right-side
    row: a wrong-side row is worked from the other end, and its knits show as purls."""
    h, u, t = _worked(head), _worked(unit), _worked(tail)
    times, rest = divmod(n - len(h) - len(t), len(u))
    assert rest == 0 and times >= 1
    row = h + u * times + t
    if right_side:
        return "".join(row)
    flip = {"k": "p", "p": "k"}
    return "".join(flip[c] for c in reversed(row))


@pytest.mark.parametrize("name", list(DICTIONARY))
def test_each_new_texture_is_its_dictionary_pattern(name):
    mult, plus, first_rs, rows = DICTIONARY[name]
    got = TEXTURES[name]
    assert len(got) == len(rows) and len(got[0]) == mult
    assert parse_chart(list(got), name) == got  # the library's charts are valid charts
    for n in (mult * 3 + plus, mult * 4 + plus):
        for k, (head, unit, tail) in enumerate(rows, start=1):
            rs = (k % 2 == 1) == first_rs  # rows alternate sides
            want = _right_side_view(head, unit, tail, n, rs)
            # Row k of the dictionary is chart row k (Row 1 on the right side) or k − 1 (Row 1 on the wrong side)
            chart_row = got[(k if first_rs else k - 1) % len(got)]
            assert "".join(chart_row[j % mult] for j in range(n)) == want, (name, k, n)
            if any(c in chart_row for c in "FfBb"):
                assert rs  # a cross on a right-side row of the dictionary stays one (odd chart row)
                assert (k if first_rs else k - 1) % len(got) % 2 == 1


def test_ten_new_textures_seven_knit_purl_and_three_cables():
    new = set(DICTIONARY)
    assert len(new) == 10 and new <= set(TEXTURES)
    cables = {n for n in new if any(crosses(r) for r in TEXTURES[n])}
    assert cables == {"baby-cable-rib", "cable-4-front", "cable-4-back"}


# --- the chart alphabet ------------------------------------------------------------------------------------------

def test_a_cross_is_its_letters_whole_within_the_row():
    assert crosses("ppFFffpp") == [(2, 2, "front")]
    assert crosses("FfFfBBbb") == [(0, 1, "front"), (2, 1, "front"), (4, 2, "back")]
    assert crosses("FFFFffff") == [(0, 4, "front")]
    assert parse_chart(["ppBBbbpp", "ppkkkkpp"]) == ("ppBBbbpp", "ppkkkkpp")
    for bad in ("FFf", "Ffff", "kkFF", "ffFF", "kFbk", "FFFFFfffff", "pFfF"):
        with pytest.raises(TextureError):
            parse_chart(["k" * len(bad), bad], "mine")
    with pytest.raises(TextureError, match=r"mine: row 2: the cross at column 3 needs 2 of 'f'"):
        parse_chart(["kkkkk", "kkFFf"], "mine")
    with pytest.raises(TextureError, match="row 1 must be"):
        parse_chart(["kpX"], "mine")


def test_a_user_chart_with_cables_is_a_label_and_a_broken_cross_is_refused(layouts):
    layout = layouts["tube"]
    ok = labelling_of({"patches": [{"patch": 0, "texture": "mine"}], "textures": {"mine": ["pFfp", "pkkp"]}},
                         layout)
    assert ok.textures["mine"] == ("pFfp", "pkkp")
    with pytest.raises(LabelError, match="cross"):
        labelling_of({"textures": {"mine": ["pFFp"]}}, layout)


# --- stitches, machine and hand on a tube and a sheet ------------------------------------------------------------

@pytest.fixture(scope="module")
def layouts():
    out = {}
    for key, (name, k) in {"tube": ("tube", 0.5), "hat": ("hat", 0.5)}.items():
        V, F, rules = _scaled(name, k)
        grid = build_grid_map(surface_from_arrays(V, F, name), rules).to_dict()
        out[key] = patch_layout(grid["quad_mesh"], grid["coarse_mesh"])
    return out


def _pattern(layouts, name: str, labels: dict, gauge: Gauge):  # noqa: ANN001, ANN202
    layout = layouts[name]
    done = complete_labelling(layout, labelling_of(labels, layout))
    assert done.sat, done.explanation
    return knit_pattern(layout, done, gauge)


def _rope_crosses(n: int) -> list[int]:
    """Where the rope cable's crosses are in a segment of ``n`` (its 8-stitch repeat p2, C4, p2 from column 0):
    columns 2, 10, 18, … while the four fit."""
    return [c for c in range(2, n, 8) if c + 4 <= n]


def _check_crossed_parents(kp, patch: int, side: str) -> tuple[int, int]:  # noqa: ANN001
    """Walk every row of ``patch`` with the loops below each position: on a rope-cable row (row 5 of 6, the
    part's rows counted as the hand instructions do) over a row of the same count, the two halves of each cross
    are worked from each other's loops and recorded with ``side``; every other stitch over a same-count row stands
    on the loop below it and is no cross. → (crosses found, cable rows knit plain because the count changed)."""
    found = plain = 0
    for run in kp.runs:
        if patch not in run.patches:
            continue
        shift = 1 if any(run.starts.values()) else 0
        below: list[int] | None = None  # the loops the next row is worked from, in the row's positions
        below_off = last_n = 0
        for row in run.rows:
            off = sum(m for q, m in row.segments[: run.patches.index(patch)])
            n = dict(row.segments)[patch]
            if row.short is not None:  # a short row: the loops of its span are now the short row's
                assert not any(s in kp.crossing for s in row.stitches)
                assert below is not None
                below[row.short[0]: row.short[1]] = row.stitches
                continue
            seg = row.stitches[off: off + n]
            cable_row = (row.index + shift) % 6 == 5
            if below is not None and last_n == n:
                under = below[below_off: below_off + n]
                cols = _rope_crosses(n) if cable_row else []
                inside = {c + t for c in cols for t in range(4)}
                for c in cols:
                    for t in range(2):
                        assert kp.parents[seg[c + t]] == (under[c + 2 + t],)
                        assert kp.parents[seg[c + 2 + t]] == (under[c + t],)
                    assert all(kp.crossing[s] == side and kp.cross_width[s] == 4 for s in seg[c: c + 4])
                    found += 1
                for j, s in enumerate(seg):
                    if j not in inside:
                        assert kp.parents[s] == (under[j],) and s not in kp.crossing
            else:
                assert not any(s in kp.crossing for s in seg)
                plain += bool(cable_row and below is not None and _rope_crosses(n))
            below, below_off, last_n = list(row.stitches), off, n
    return found, plain


def _programs_pass_both_checks(kp) -> list:  # noqa: ANN001
    programs = knitout_programs(kp, validate=False)
    for prog in programs:
        ours = check_program(prog.text, kp.parents, prog.stitches)
        assert ours.ok, ours.summary() + "\n" + "\n".join(ours.errors[:5])
        assert ours.stitches_matched == ours.stitches_expected == len(prog.stitches)
        ok, error, loops, _ = validate_knitout(prog.text)
        assert ok, error
        assert loops == ours.loops
    return programs


def _hand_rows_say_the_crosses(kp, word: str) -> int:  # noqa: ANN001
    """Every instruction row, worked on a knitter's needles (:class:`Reader`), makes the count the stitch graph
    has, and says ``word`` (C4F / C4B, C4Fp / C4Bp on a wrong-side row) exactly on the rows whose stitches cross.
    → rows that say it."""
    text = hand_pattern(kp).text
    read = _read(text)
    said = 0
    for run in kp.runs:
        part = read.parts[run.id + 1]
        rows = run.full_rows[1:] if part.cast_on else run.full_rows
        assert part.counts == [r.count for r in rows]
        assert len(part.row_words) == len(rows)  # one entry a full row (a stretch of rows alike expanded)
        for n, (words, row) in enumerate(zip(part.row_words, rows, strict=True), start=1):
            crossed = any(s in kp.crossing for s in row.stitches)
            ws = not run.closed and n % 2 == 0  # rows are numbered from 1, the right side first
            assert (re.search(rf"\b{word}{'p' if ws else ''}\b", words) is not None) == crossed, (n, words)
            said += crossed
    assert f"{word} = {ABBREVIATIONS[word]}" in text  # the cross is in the abbreviations
    return said


def test_a_tube_in_a_rope_cable_crosses_every_sixth_round(layouts):
    kp = _pattern(layouts, "tube", {"patches": [{"patch": 0, "texture": "cable-4-front"}]}, Gauge(22, 30))
    (run,) = kp.runs
    n = run.full_rows[0].count
    assert all(r.count == n for r in run.full_rows)
    found, plain = _check_crossed_parents(kp, 0, "front")
    # rounds 5, 11, 17, 23 and 29 of 30, each with every cross that fits
    assert found == len(range(5, len(run.rows), 6)) * len(_rope_crosses(n)) > 0 and plain == 0
    assert len(kp.crossing) == 4 * found
    _programs_pass_both_checks(kp)
    assert _hand_rows_say_the_crosses(kp, "C4F") == len(range(5, len(run.rows), 6))
    assert "Rnd 5: p2, *C4F, p4; rep from *" in hand_pattern(kp).text
    svg = chart_svg(kp, 0)
    assert svg.count(CHART_COLOURS["front"]) == 4 * found and svg.count("<line") == found


def test_a_flat_sheet_in_a_rope_cable_crosses_over_rows_of_one_count(layouts):
    labels = {"patches": [{**FLAT_CROWN, "texture": "cable-4-back"}]}
    kp = _pattern(layouts, "hat", labels, Gauge(22, 30))
    assert all(not r.closed for r in kp.runs if 4 in r.patches)
    found, plain = _check_crossed_parents(kp, 4, "back")
    assert found > 0
    assert len(kp.crossing) == 4 * found  # only the crown's stitches cross
    notes = [n for n in kp.notes if "cable cross" in n]
    assert len(notes) <= 1 and all(n.startswith("patch 4: ") for n in notes)  # once for the patch, if at all
    assert (plain > 0) <= bool(notes)
    _programs_pass_both_checks(kp)
    assert _hand_rows_say_the_crosses(kp, "C4B") > 0
    flat = hand_pattern(kp).text
    assert re.search(r"Row \d*[13579] \(RS\): [^\n]*C4B", flat) and not re.search(r"\(WS\)[^\n]*C4B", flat)


def _vm_braid(text: str) -> set[tuple[int, int]]:
    """The virtual machine's braid: (stitch over, stitch under) seen from the front of the machine, for the loops
    the program labels. Its loops are numbered as they are made, one per knit, tuck or split."""
    from knitout_interpreter.run_knitout import run_knitout
    from virtual_knitting_machine.knitting_machine_warnings.Knitting_Machine_Warning import Knitting_Machine_Warning

    label: dict[int, int] = {}
    made = 0
    for line in text.splitlines():
        op = line.split(";")[0].split()
        if op and op[0] in ("knit", "tuck", "split"):
            m = re.search(r";s(\d+)", line)
            if m:
                label[made] = int(m.group(1))
            made += 1
    fd, path = tempfile.mkstemp(suffix=".k")
    try:
        with os.fdopen(fd, "w") as fh:
            fh.write(text)
        with warnings.catch_warnings():
            warnings.simplefilter("error", Knitting_Machine_Warning)
            _, _, graph = run_knitout(path, relax_violations=False)
    finally:
        os.unlink(path)
    over = set()
    for a, b, direction in graph.braid_graph.edge_iter:
        x, y = label.get(a.loop_id), label.get(b.loop_id)
        if x is not None and y is not None:
            over.add((x, y) if str(direction) == "+" else (y, x))
    return over


def test_the_half_that_lies_on_top_is_the_one_the_chart_says(layouts):
    # the 18x24 tube: crosses on both beds, none astride the fold; a C4F's first two loops (held in front by hand)
    # must lie over the other two on the right side: over from the front on the front bed, under from the front
    # on the back bed (the back bed's right side faces away from the front of the machine)
    kp = _pattern(layouts, "tube", {"patches": [{"patch": 0, "texture": "cable-4-front"}]}, Gauge(18, 24))
    (prog,) = knitout_programs(kp, validate=False)
    over = _vm_braid(prog.text)
    bed = {int(m.group(2)): m.group(1) for m in re.finditer(r"knit [+-] ([fb])\d+ \S+ ;s(\d+)", prog.text)}
    beds = set()
    for row in kp.runs[0].full_rows:
        st = row.stitches
        for j in _rope_crosses(len(st)):
            if st[j] not in kp.crossing:
                continue
            top = [kp.parents[x][0] for x in st[j + 2: j + 4]]  # the first half's loops, now the cross's last two
            under = [kp.parents[x][0] for x in st[j: j + 2]]
            beds.add(bed[st[j]])
            for a in top:
                for b in under:
                    assert ((a, b) if bed[st[j]] == "f" else (b, a)) in over, (a, b, bed[st[j]])
    assert beds == {"f", "b"}


# --- where a cross cannot be ---------------------------------------------------------------------------------------

def test_a_cross_astride_the_tubes_fold_is_moved_onto_one_bed(layouts):
    # a cable whose cross falls on the stitches where the round's two halves meet (8x10: 13 sts a round, the
    # fold after 7): the round is split beside the cross for that row; our check finds every stitch's loops
    chart = ["ppppkkkk"] * 5 + ["ppppFFff"]
    kp = _pattern(layouts, "tube", {"patches": [{"patch": 0, "texture": "mine"}], "textures": {"mine": chart}},
                  Gauge(8, 10))
    n = kp.runs[0].full_rows[0].count
    assert 4 < (n + 1) // 2 < 8 <= n  # the balanced split is inside the cross at 4–7
    assert kp.crossing
    (prog,) = knitout_programs(kp, validate=False)
    ours = check_program(prog.text, kp.parents, prog.stitches)
    assert ours.ok and ours.stitches_matched == kp.stitches, ours.summary()
    ok, error, _, _ = validate_knitout(prog.text)
    assert ok, error


def test_a_cross_wider_than_the_rack_in_a_round_is_refused_in_words(layouts):
    chart = ["kkkkkk"] * 3 + ["FFFfff"]  # a C6F: 6 needles apart in half gauge; the machine racks 4
    kp = _pattern(layouts, "tube", {"patches": [{"patch": 0, "texture": "mine"}], "textures": {"mine": chart}},
                  Gauge(18, 24))
    assert "C6F" in hand_pattern(kp).text  # a hand knitter crosses it
    with pytest.raises(MachineLimitError, match="6-stitch cable cross needs a rack of 6"):
        knitout_programs(kp, validate=False)


def test_crosses_the_patch_edge_cuts_are_knit_plain_and_said(layouts):
    # 34 sts a round at 22x30 and an 8-stitch repeat with its cross at 0–3: the cross at 32 would run past the end
    chart = ["kkkkpppp"] * 5 + ["BBbbpppp"]
    kp = _pattern(layouts, "tube", {"patches": [{"patch": 0, "texture": "mine"}], "textures": {"mine": chart}},
                  Gauge(22, 30))
    n = kp.runs[0].full_rows[0].count
    cable_rows = len(range(5, len(kp.runs[0].rows), 6))
    whole = len([c for c in range(0, n, 8) if c + 4 <= n])
    assert len(kp.crossing) == 4 * whole * cable_rows
    cut = cable_rows * (len(range(0, n, 8)) - whole)
    assert cut and kp.notes == [f"patch 0: {cut} cable crosses of its texture knit plain — {cut} cut by the "
                                "patch's edges (the repeat does not fit the width)"]
