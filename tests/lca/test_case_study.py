"""The paper's case study (seed 3.2.4, appendix A.1): Arduino UNO WiFi (3), Leonardo (1), MKR FOX 1200 (2).

Expected ranking (3) > (1) = (2) with at most 4 user rules per pair. The rules are what an electronics
designer would write for the parts the program leaves unmatched (each with its reason). We read "=" as
"the method does not separate them": neither Leonardo > MKR FOX nor the reverse can be shown.
"""

import pytest

from ecofab.lca.compare import compare
from tests.lca.helpers import LEONARDO, MKR_FOX, UNO_WIFI, lci


def parts(*ids):
    return [{"part": i} for i in ids]


UNO_OVER_LEONARDO = [
    {"id": "headers", "a": parts("JDIGITAL", "JANALOG"), "b": parts("J2", "J3", "J4", "J5"), "op": "=",
     "note": "32 header pins against 32 socket pins of the same 2.54 mm pitch"},
    {"id": "icsp", "a": parts("SPI1"), "b": parts("J6"), "op": "=",
     "note": "a 2x3 ICSP header against a 2x3 ICSP header"},
    {"id": "semis", "a": parts("Q101", "Q102", "IC101"), "b": parts("Q1", "D2"), "op": ">=",
     "note": "two P-MOSFETs and an LDO in SOT-223 against one P-MOSFET and a MiniMELF diode"},
    {"id": "switch", "a": parts("PB901", "F801"), "b": parts("S1", "F1"), "op": ">=",
     "note": "push button and fuse against push button and fuse"},
]
UNO_OVER_MKR = [
    {"id": "radio", "a": parts("U301"), "b": parts("M1"), "op": ">=",
     "note": "the NINA-W132 Wi-Fi/BT module against the Sigfox module"},
    {"id": "fets", "a": parts("Q301", "Q105", "IC1", "IC2"), "b": parts("Q3", "Q4", "Q5", "Q6", "Q7", "Q8"), "op": ">=",
     "note": "two dual MOSFETs and two logic buffers against six small single MOSFETs"},
]
LEONARDO_VS_MKR = [
    {"id": "mcu", "a": parts("U1"), "b": parts("U1"), "op": "=",
     "note": "two 90 nm microcontrollers in 7 x 7 mm QFN packages"},
]


@pytest.fixture(scope="module")
def boards():
    return {name: lci(name) for name in (UNO_WIFI, LEONARDO, MKR_FOX)}


def test_automatic_coverage_and_no_automatic_proof(boards, capsys):
    figures = []
    for a, b in ((UNO_WIFI, LEONARDO), (UNO_WIFI, MKR_FOX), (LEONARDO, MKR_FOX)):
        r = compare(boards[a], boards[b])
        assert r.verdict == "undecided"  # as in the paper, the designer's rules are needed
        figures.append((a, b, r.coverage_b, r.coverage_a))
        assert r.coverage_b >= 0.6  # most parts of B are covered without any rule
    with capsys.disabled():
        for a, b, cb, ca in figures:
            print(f"\n[lca] {a} > {b}: automatic coverage of B {cb:.0%} (of A in reverse {ca:.0%})", end="")


def test_uno_wifi_is_larger_than_leonardo_with_four_rules(boards):
    r = compare(boards[UNO_WIFI], boards[LEONARDO], UNO_OVER_LEONARDO)
    assert len(UNO_OVER_LEONARDO) <= 4
    assert r.verdict == "A>B" and r.coverage_b == 1.0
    used = {e["label"] for e in r.to_dict()["a_over_b"]["chosen_edges"] if e["label"].startswith("user rule")}
    assert used == {f"user rule {x['id']}" for x in UNO_OVER_LEONARDO}  # every rule is needed


def test_uno_wifi_is_larger_than_mkr_fox_with_two_rules(boards):
    r = compare(boards[UNO_WIFI], boards[MKR_FOX], UNO_OVER_MKR)
    assert r.verdict == "A>B" and r.coverage_b == 1.0
    assert not r.b_over_a.proven


def test_leonardo_and_mkr_fox_are_not_separated(boards):
    r = compare(boards[LEONARDO], boards[MKR_FOX], LEONARDO_VS_MKR)
    assert r.verdict == "undecided"
    assert r.a_over_b.unmatched_y and r.b_over_a.unmatched_y
    # every unmatched part is explained with what would settle it
    for key in ("a_over_b", "b_over_a"):
        assert len(r.explanations[key]) == len(getattr(r, key).unmatched_y)
        assert all(e["what_would_settle_it"] for e in r.explanations[key])
