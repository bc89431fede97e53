"""The paper's case study (seed 3.2.4, appendix A.1): Arduino UNO WiFi (3), Leonardo (1), MKR FOX 1200 (2).

Expected ranking (3) > (1) = (2). The paper needed its designers' rules for every pair (94 % of B covered
automatically); here UNO WiFi > Leonardo and UNO WiFi > MKR FOX are proved with no rule, by inventory and
heuristics each checked by hand below. We read "=" as "the method does not separate them": neither
Leonardo > MKR FOX nor the reverse is shown, with or without the designers' rule.
"""

import itertools

import pytest

from ecofab.lca.compare import compare
from ecofab.lca.factors import load_factors
from ecofab.lca.inventory import enrich, footprint_estimate
from tests.lca.helpers import IOT, LEONARDO, MKR_FOX, OLIMEX_A, PRO_MICRO, UNO_WIFI, design, lci


def parts(*ids):
    return [{"part": i} for i in ids]


LEONARDO_VS_MKR = [
    {"id": "mcu", "a": parts("U1"), "b": parts("U1"), "op": "=",
     "note": "two 90 nm microcontrollers in 7 x 7 mm QFN packages"},
]


@pytest.fixture(scope="module")
def boards():
    return {name: lci(name) for name in (UNO_WIFI, LEONARDO, MKR_FOX)}


def chosen(result, direction="a_over_b"):
    return result.to_dict()[direction]["chosen_edges"]


def test_uno_wifi_is_larger_than_leonardo_with_no_rule(boards):
    r = compare(boards[UNO_WIFI], boards[LEONARDO])
    assert r.verdict == "A>B" and r.coverage_b == 1.0 and not r.b_over_a.proven
    cancelled = {(c.a, c.b): c.heuristic for c in r.cancelled}
    # both ICSP headers are 2 x 3 at 2.54 mm (Eagle's "2X03", KiCad's "PinHeader_2x03_P2.54mm")
    assert cancelled[("SPI1", "J6")] == "equivalent process"
    # the Leonardo's four shield sockets (10 + 8 + 8 + 6 = 32 pins) are paid for by the UNO's 1x18 and 1x14
    # headers, whatever else covers them: no Leonardo header is left
    for link in chosen(r):
        if link["label"].startswith("header pins"):
            pins = {"JDIGITAL": 18, "JANALOG": 14, "JP1": 1, "J2": 10, "J3": 8, "J4": 8, "J5": 6}
            assert sum(pins[p] for p in link["x"]) >= sum(pins[p] for p in link["y"])
    # the Leonardo's 1812 PTC fuse is a passive chip (in NonICs), not a switch to pair with the push button
    assert design(LEONARDO).get("F1").cls == "fuse"
    # the 0603 ESD suppressor Z2 (1.32 mm²) is smaller than the die of an IC of the UNO (> 1.45 mm²)
    z2 = next(link for link in chosen(r) if "Z2" in link["y"])
    assert z2["label"] in ("die against a discrete", "diode size")


def test_uno_wifi_is_larger_than_mkr_fox_with_no_rule(boards):
    r = compare(boards[UNO_WIFI], boards[MKR_FOX])
    assert r.verdict == "A>B" and r.coverage_b == 1.0 and not r.b_over_a.proven
    # the Sigfox module is a small board with its chip, crystal, passives and shield, not one 119 mm² die
    m1 = [p.id for p in boards[MKR_FOX].parts if p.id.startswith("M1")]
    assert sorted(m1) == ["M1.ATA8520E", "M1.board", "M1.crystal1", "M1.rest"]
    assert boards[MKR_FOX].get("M1.ATA8520E").attrs["die_area_mm2"] == pytest.approx(6.25)  # 5 x 5 QFN, r = 0.5
    # what the shield hides is known only by its upper bound, so it is paid for in the footprint sum (eq. 3.4)
    d = r.a_over_b
    assert "M1.rest" in d.cf_y and d.cf_sums[0] >= d.cf_sums[1]
    assert sum(boards[UNO_WIFI].get(i).cf[0] for i in d.cf_x) >= sum(boards[MKR_FOX].get(i).cf[2] for i in d.cf_y)


def test_leonardo_and_mkr_fox_are_not_separated(boards):
    for rules in ([], LEONARDO_VS_MKR):
        r = compare(boards[LEONARDO], boards[MKR_FOX], rules)
        assert r.verdict == "undecided"
        assert r.a_over_b.unmatched_y and r.b_over_a.unmatched_y
        # every unmatched part is explained with what would settle it
        for key in ("a_over_b", "b_over_a"):
            assert len(r.explanations[key]) == len(getattr(r, key).unmatched_y)
            assert all(e["what_would_settle_it"] for e in r.explanations[key])


FIXTURE_BOARDS = (UNO_WIFI, LEONARDO, MKR_FOX, IOT, OLIMEX_A, PRO_MICRO)


def test_no_pair_of_fixture_boards_is_proved_both_ways_or_against_its_estimate():
    """No false proof: swapping A and B mirrors every verdict (a proof of A > B never comes with one of B > A
    unless both hold, "equal"), and a strict proof never contradicts the absolute estimates (whose central
    values come from the factor tables, not from the heuristics)."""
    db = load_factors()
    lcis = {n: lci(n, db) for n in FIXTURE_BOARDS}
    estimate = {n: footprint_estimate(enrich(design(n), db), db)["total_kg"] for n in FIXTURE_BOARDS}
    central = {n: v[1] for n, v in estimate.items()}
    mirror = {"A>B": "B>A", "B>A": "A>B", "equal": "equal", "undecided": "undecided"}
    proved = 0
    for a, b in itertools.permutations(FIXTURE_BOARDS, 2):
        ab, ba = compare(lcis[a], lcis[b]), compare(lcis[b], lcis[a])
        assert ba.verdict == mirror[ab.verdict], (a, b)
        if ab.verdict == "A>B":
            proved += 1
            assert central[a] > central[b], (a, b)
            # and never against the absolute intervals: A's high end below B's low end would refute it
            assert estimate[a][2] >= estimate[b][0], (a, b)
    assert proved >= 4  # the UNO WiFi over the Leonardo, the MKR FOX, the IoT board, and more


def test_every_explanation_is_of_the_part_it_names():
    """The page lists "why not" per unmatched part by its ``part``: each explanation is of exactly that part, in
    the order the solver left them, for every fixture pair and both directions."""
    lcis = {n: lci(n) for n in FIXTURE_BOARDS}
    for a, b in itertools.permutations(FIXTURE_BOARDS, 2):
        out = compare(lcis[a], lcis[b]).to_dict()
        for direction in ("a_over_b", "b_over_a"):
            named = [e["part"] for e in out["explanations"][direction]]
            assert named == out[direction]["unmatched_y"], (a, b, direction)
