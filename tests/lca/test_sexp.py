"""The KiCad S-expression reader gives exactly what sexpdata (the maintained reference reader) gives, on the
fixture boards and on hand-made corner cases, and says where broken files break."""

import gzip

import pytest
import sexpdata

from ecofab.lca.sexp import SexpError, Symbol, read_sexp
from tests.lca.helpers import PCB


def _same(ours, ref) -> bool:
    if isinstance(ref, list):
        return isinstance(ours, list) and len(ours) == len(ref) and all(map(_same, ours, ref))
    if isinstance(ref, sexpdata.Symbol):
        return isinstance(ours, Symbol) and str(ours) == str(ref)
    return type(ours) is type(ref) and ours == ref


@pytest.mark.parametrize("text", [
    '(a 1 -2 +3 1.5 -0.25 .5 1e3 "s t" b (c yes) "" "with \\"quotes\\"" "a\\nb" "back\\\\slash")',
    "(kicad_pcb (version 20221018) (layers (0 \"F.Cu\" signal) (31 \"B.Cu\" signal)))",
    "(x -inf 1_000 1.2.3 - + 12abc inch)",
    "  (nested (deeply (very (much))))  \n",
])
def test_hand_made_expressions_read_as_sexpdata_reads_them(text):
    assert _same(read_sexp(text), sexpdata.loads(text))


@pytest.mark.parametrize("name", sorted(p.name for p in PCB.glob("*.kicad_pcb.gz")))
def test_the_fixture_boards_read_as_sexpdata_reads_them(name):
    text = gzip.decompress((PCB / name).read_bytes()).decode()
    assert _same(read_sexp(text), sexpdata.loads(text))


@pytest.mark.parametrize("text, says", [
    ("(a (b c)", "1 parenthesis(es) not closed"),
    ("(a b))", "text after the end of the expression at line 1"),
    (")", "unmatched ')' at line 1"),
    ('(a "b c)\n', "unclosed quote"),
    ("(a)\n(b)", "text after the end of the expression at line 2"),
    ("   ", "no S-expression"),
])
def test_broken_expressions_say_what_and_where(text, says):
    with pytest.raises(SexpError, match=says.replace("(", r"\(").replace(")", r"\)")):
        read_sexp(text)


SKIP = frozenset({"segment", "gr_text"})


def _without(tree, skip):
    return [tree[0], *(x for x in tree[1:] if not (isinstance(x, list) and str(x[0]) in skip))]


@pytest.mark.parametrize("name", sorted(p.name for p in PCB.glob("*.kicad_pcb.gz")))
def test_a_board_read_without_its_tracks_is_the_whole_read_less_those_items(name):
    from ecofab.lca.parse_kicad import _NOT_READ
    from ecofab.lca.sexp import read_board

    text = gzip.decompress((PCB / name).read_bytes()).decode()
    assert _same(read_board(text, _NOT_READ), _without(sexpdata.loads(text), _NOT_READ))


@pytest.mark.parametrize("text, by_items", [
    # KiCad's own layouts: tab (KiCad 7+) and two-space (KiCad 5/6) indents; a skipped text holding a quote and
    # a parenthesis that does not close
    ('(kicad_pcb (version 3)\n\t(segment (start 0 0) (end 1 1))\n\t(footprint "R" (pad "1"))\n'
     '\t(gr_text "a\\"(b" x)\n)', True),
    ('(kicad_pcb (version 3)\n  (gr_text "x" (at 1 2))\n  (module R (pad 1))\n  (segment (start 0 0))\n)\n', True),
    # not KiCad's layout: all on one line, or a nested item at the top level's indent — read whole
    ('(kicad_pcb (version 3) (segment (start 0 0)) (footprint "R"))', False),
    ('(kicad_pcb (version 3)\n  (footprint "R"\n  (pad "1"))\n  (segment (x))\n)', False),
])
def test_a_board_read_by_items_equals_the_whole_read_or_falls_back_to_it(text, by_items):
    from ecofab.lca.sexp import read_board

    whole = sexpdata.loads(text)
    assert _same(read_board(text, SKIP), _without(whole, SKIP) if by_items else whole)


def test_a_broken_board_read_by_items_is_still_an_error_with_its_line():
    from ecofab.lca.sexp import read_board

    with pytest.raises(SexpError, match="not closed"):
        read_board('(kicad_pcb (version 3)\n\t(footprint "R" (pad "1")\n\t(segment (x))\n', SKIP)
    with pytest.raises(SexpError, match="text after the end"):
        read_board('(kicad_pcb (version 3)\n\t(footprint "R")\n)\n(extra)', SKIP)
