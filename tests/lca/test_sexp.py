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
