"""The comparison program on hand-made inventories: the paper's toy problem (Figure 3.7 / Table 3.1),
cancellation, conflicts, conservative footprint sums, both directions, rules and explanations."""

import pytest

from ecofab.lca.compare import RuleError, compare, solve_direction
from ecofab.lca.inventory import LciPart, PartialLci


def part(pid, cls="ic", cf=None, **attrs):
    return LciPart(pid, "component", pid, cls, attrs=attrs, cf=cf,
                   body_area_mm2=attrs.pop("body", None) if "body" in attrs else None)


def test_the_toy_problem_of_table_3_1_covers_three_of_four():
    ten = (10.0, 10.0, 10.0)
    xs = [part("a1"), part("a2"), part("a3", cf=ten), part("a4", cf=ten), part("a5", cf=ten)]
    ys = [part("b1"), part("b2"), part("b3", cf=ten), part("b4", cf=ten)]
    links = [("h22", ["a2"], ["b2"], ""), ("h23", ["a2"], ["b3"], ""), ("h34", ["a3"], ["b4"], ""),
             ("h44", ["a4"], ["b4"], "")]
    r = solve_direction(xs, ys, links, "A")
    assert sorted(r.covered) == ["b2", "b3", "b4"] and r.unmatched_y == ["b1"] and not r.proven
    # each part of A is used once: by one edge or in the footprint sum, never both (eq. 3.3)
    used = [p for e in r.chosen_edges for p in e["x"]] + r.cf_x
    assert len(used) == len(set(used))
    assert r.cf_sums[0] >= r.cf_sums[1]  # eq. 3.4
    assert "b3" in r.cf_y or any("b3" in e["y"] for e in r.chosen_edges)


def test_the_footprint_sum_is_conservative_over_the_factor_ranges():
    # A's 1.0–3.0 kg cannot pay for B's 0.8–1.2 kg: at the ends of their ranges B could be larger
    r = solve_direction([part("a", cf=(1.0, 2.0, 3.0))], [part("b", cf=(0.8, 1.0, 1.2))], [], "A")
    assert not r.proven
    r = solve_direction([part("a", cf=(1.3, 2.0, 3.0))], [part("b", cf=(0.8, 1.0, 1.2))], [], "A")
    assert r.proven and r.cf_x == ["a"] and r.cf_y == ["b"]


def inv(name, *parts):
    return PartialLci(name, list(parts))


def test_same_core_chips_cancel_and_conflicting_heuristics_are_dropped():
    a = inv("A", part("U1", die_area_mm2=12.25, node_nm=90, core="AVR8 ATmega32U4"),
            part("U2", die_area_mm2=20.0, node_nm=180))
    b = inv("B", part("U7", die_area_mm2=23.0, node_nm=90, core="AVR8 ATmega32U4"),
            part("U8", die_area_mm2=5.0, node_nm=65))
    r = compare(a, b)
    assert [(c.a, c.b, c.heuristic) for c in r.cancelled] == [("U1", "U7", "same core")]
    # U2 has the larger die but U8 the more advanced node: the two edges conflict and are both removed
    assert [(c.a, c.b) for c in r.conflicts] == [("U2", "U8")]
    assert r.verdict == "undecided" and r.a_over_b.unmatched_y == ["U8"]
    why = r.explanations["a_over_b"][0]
    assert why["part"] == "U8" and any("disagree" in line for line in why["why"])


def test_a_clear_case_is_proven_in_one_direction_only():
    # D1's body (9.5 mm²) is within 10 % of U9's die, so "an IC's die larger than a discrete's body" does not apply
    a = inv("A", part("U1", die_area_mm2=30.0, node_nm=40), part("D1", "diode", body=9.5))
    b = inv("B", part("U9", die_area_mm2=10.0, node_nm=40), part("D9", "diode", body=2.0))
    r = compare(a, b)
    assert r.verdict == "A>B" and r.coverage_b == 1.0
    reasons = {e["label"]: e["reason"] for e in r.to_dict()["a_over_b"]["chosen_edges"]}
    assert reasons == {"die size": "A's U1's die (30.00 mm²) is more than 10% larger than B's U9's (10.00 mm²)",
                       "diode size": "A's D1's body (9.50 mm²) is more than 10% larger than B's D9's (2.00 mm²)"}
    assert not r.b_over_a.proven and sorted(r.b_over_a.unmatched_y) == ["D1", "U1"]
    reverse = compare(b, a)
    assert reverse.verdict == "B>A"


def test_missing_attributes_are_named_with_the_value_that_would_settle_them():
    a = inv("A", part("U1", die_area_mm2=30.0))
    b = inv("B", part("U9"))
    r = compare(a, b)
    assert r.verdict == "undecided"
    why = r.explanations["a_over_b"][0]
    assert "Its die area and process node are not known." in why["why"]
    assert any("die area below 27.27" in s for s in why["what_would_settle_it"])


def test_user_rules_cover_parts_and_are_checked():
    a = inv("A", part("J1", "connector"), part("J2", "connector"))
    b = inv("B", part("Q1", "transistor"), part("Q2", "transistor"), part("Q3", "transistor"))
    assert compare(a, b).verdict == "undecided"
    rules = [{"id": "usb", "a": [{"part": "J1"}], "b": [{"part": "Q1"}, {"part": "Q2"}], "op": ">="},
             {"id": "hdr", "a": [{"part": "J2"}], "b": [{"name": "Q3", "quantity": 1}], "op": ">="}]
    r = compare(a, b, rules)
    assert r.verdict == "A>B" and {c["label"] for c in r.to_dict()["a_over_b"]["chosen_edges"]} == {
        "user rule usb", "user rule hdr"}
    # a "<=" rule is evidence for the other direction only
    r = compare(a, b, [{"id": "x", "a": [{"part": "J1"}, {"part": "J2"}], "b": [{"part": "Q1"}, {"part": "Q2"},
                                                                              {"part": "Q3"}], "op": "<="}])
    assert r.verdict == "B>A"
    with pytest.raises(RuleError, match="has no part 'U5'"):
        compare(a, b, [{"a": [{"part": "U5"}], "b": [{"part": "Q1"}]}])
    with pytest.raises(RuleError, match="free part"):
        compare(a, b, [{"a": [{"name": "J1", "quantity": 2}], "b": [{"part": "Q1"}]}])


def test_an_a_part_in_two_rules_is_used_once_not_an_infeasible_program():
    a = inv("A", part("J1", "connector"))
    b = inv("B", part("Q1", "transistor"), part("Q2", "transistor"))
    rules = [{"id": "r1", "a": [{"part": "J1"}], "b": [{"part": "Q1"}]},
             {"id": "r2", "a": [{"part": "J1"}], "b": [{"part": "Q2"}]}]
    r = compare(a, b, rules)
    assert len(r.a_over_b.covered) == 1 and r.verdict == "undecided"


def test_same_size_passives_cancel_piece_by_piece_and_the_rest_is_compared_by_size():
    na = LciPart("NonICs", "nonics", "NonICs", "passives", passives={"resistor 0402": 10, "capacitor 0603": 2},
                 unit_cf={"resistor 0402": (1e-5, 4e-5, 8e-5), "capacitor 0603": (3e-4, 6e-4, 1.2e-3)})
    nb = LciPart("NonICs", "nonics", "NonICs", "passives", passives={"resistor 0402": 4, "capacitor 0402": 2},
                 unit_cf={"resistor 0402": (1e-5, 4e-5, 8e-5), "capacitor 0402": (7e-5, 1.5e-4, 3e-4)})
    r = compare(inv("A", na), inv("B", nb))
    assert r.cancelled[0].heuristic == "same-size passives" and "4 passives" in r.cancelled[0].reason
    # B keeps two 0402 capacitors, A six 0402 resistors and two 0603 capacitors: A dominates
    assert r.verdict == "A>B"
    assert any(e.heuristic == "passive package size" for e in r.edges)


def board(area_mm2, layers):
    return LciPart("Board", "board", "Board", "board", attrs={"area_mm2": area_mm2, "copper_layers": layers})


@pytest.mark.parametrize("a, b, cancels", [
    ((1000.0, 2), (1000.0, 2), True),    # the same board
    ((1000.0, 2), (1090.0, 2), True),    # 9 % apart: within the 10 % tolerance
    ((1000.0, 4), (2000.0, 2), True),    # equal area × layers
    ((1000.0, 2), (1120.0, 2), False),   # 12 % apart: B's board is the larger
    ((1000.0, 2), (1000.0, 4), False),   # twice the copper
])
def test_bare_boards_of_equal_area_times_layers_cancel(a, b, cancels):
    # issue 22 item 1: a board compared with itself stayed unmatched, so "equal" could not be reached
    r = compare(inv("A", board(*a)), inv("B", board(*b)))
    assert (r.verdict == "equal") == cancels
    assert [c.heuristic for c in r.cancelled] == (["same board size"] if cancels else [])
    if not cancels:  # then the size edge decides, the larger board's way
        assert r.verdict == "B>A" and [(e.heuristic, e.direction) for e in r.edges] == [("board size", -1)]


def test_every_fixture_board_compared_with_itself_is_equal():
    from tests.lca.helpers import IOT, LEONARDO, MKR_FOX, OLIMEX_A, PRO_MICRO, UNO_WIFI, lci

    for name in (UNO_WIFI, MKR_FOX, LEONARDO, IOT, OLIMEX_A, PRO_MICRO):
        r = compare(lci(name), lci(name))
        assert r.verdict == "equal", (name, r.sentence)
        assert r.coverage_a == r.coverage_b == 1.0


def chip(pid, labels, package="QFN-44 7.5x7", body=52.1, **attrs):
    return LciPart(pid, "component", labels[0], "ic", attrs=attrs, package_norm=package, body_area_mm2=body,
                   labels=tuple(labels))


def test_one_chip_under_another_part_number_cancels_and_names_the_candidate():
    # issue 22 item 2: SparkFun's Pro Micro v20 lists its ATmega32U4 as stock number IC-10828, value "32U4"
    a = chip("U3", ["ATMEGA32U4"], core="AVR8 ATmega32U4", node_nm=90)
    b = chip("U3", ["IC-10828", "32U4"])
    r = compare(inv("A", a), inv("B", b))
    assert [c.heuristic for c in r.cancelled] == ["same chip, other part number"]
    reason = r.cancelled[0].reason
    assert "A's U3 (ATMEGA32U4)" in reason and "B's U3 (IC-10828, 32U4)" in reason and "QFN-44" in reason
    assert r.verdict == "equal"


@pytest.mark.parametrize("b", [
    chip("U1", ["IC-10828", "32U4"], package="TQFP-44 10x10", body=100.0),   # another package
    chip("U1", ["IC-10828", "32U4"], body=70.0),                              # another body size
    chip("U1", ["IC-10999", "ATMEGA16U2"]),                                   # another chip's name
    chip("U1", ["IC-10828", "3V3"]),                                          # a value too short to name a chip
])
def test_no_such_cancellation_without_the_package_the_body_and_the_name(b):
    a = chip("U3", ["ATMEGA32U4"], core="AVR8 ATmega32U4", node_nm=90)
    r = compare(inv("A", a), inv("B", b))
    assert not r.cancelled


def header(pid, rows, pins, pitch=2.54):
    p = LciPart(pid, "component", pid, "connector", package_norm=f"header {rows}x{pins} P{pitch:g}",
                body_area_mm2=rows * pins * pitch * pitch)
    return p


def test_pin_headers_of_one_pitch_cover_by_their_summed_pins():
    # the case study's shield headers: 18 + 14 pins on one board, 10 + 8 + 8 + 6 on the other (32 each)
    a = inv("A", header("JD", 1, 18), header("JA", 1, 14))
    b = inv("B", header("J2", 1, 10), header("J3", 1, 8), header("J4", 1, 8), header("J5", 1, 6))
    r = compare(a, b, claim="A>B")
    assert r.verdict == "A>B"
    pool = [e for e in r.to_dict()["a_over_b"]["chosen_edges"] if e["label"].startswith("header pins")]
    assert pool and "32 pins" in pool[0]["reason"]  # every pin of B drawn against A's: 18 + 14 = 10 + 8 + 8 + 6
    # two more pins on B: 34 > 32, and no other part can pay for them
    r = compare(a, inv("B", *b.parts, header("J9", 1, 2)), claim="A>B")
    assert not r.a_over_b.proven and len(r.a_over_b.unmatched_y) == 1
    # another pitch is another pool: 2 mm pins do not pay for 2.54 mm ones
    r = compare(inv("A", header("JD", 1, 40, 2.0)), inv("B", header("J2", 1, 10)), claim="A>B")
    assert not any(e["label"].startswith("header pins") for e in r.to_dict()["a_over_b"]["chosen_edges"])


def test_an_ic_die_larger_than_a_discrete_body_covers_it_and_never_the_reverse():
    ic = part("U1", die_area_mm2=3.5)
    small, big = part("Q1", "transistor", body=2.72), part("Q2", "transistor", body=40.0)
    r = compare(inv("A", ic), inv("B", small))
    assert r.verdict == "A>B" and r.edges[0].heuristic == "die against a discrete"  # 3.5 > 2.72 × 1.1
    assert compare(inv("A", part("U1", die_area_mm2=2.9)), inv("B", small)).verdict == "undecided"  # < 2.99
    # a discrete with a body 11 times the IC's die says nothing about its own die: no edge either way
    r = compare(inv("A", big), inv("B", ic))
    assert r.verdict == "undecided" and r.edges == []


def test_a_module_crystal_known_by_a_bound_is_covered_only_by_a_larger_crystal():
    bounded = LciPart("M1.crystal1", "component", "crystal", "crystal", attrs={"body_max_mm2": 8.0})
    r = compare(inv("A", part("X1", "crystal", body=10.05)), inv("B", bounded))
    assert r.verdict == "A>B"  # 10.05 > 8 × 1.1
    r = compare(inv("A", part("X1", "crystal", body=8.5)), inv("B", bounded))
    assert r.verdict == "undecided"  # 8.5 is within the tolerance of the bound
    # on the larger side the bound proves nothing
    assert compare(inv("A", bounded), inv("B", part("X1", "crystal", body=1.0))).verdict == "undecided"


def test_identities_cancel_before_parts_that_are_only_of_equivalent_size():
    # B's J1 is the same part as A's J1 and within 10 % of A's J2 (50 / 55 mm²): taken by A's J2, it would
    # strand B's J2 (58 mm², 14 % larger than A's J1); cancelled with its twin, it leaves J2 for J2 (55 / 58)
    a = inv("A", part("J2", "connector", body=55.0), part("J1", "connector", body=50.0))
    b = inv("B", part("J1", "connector", body=50.0), part("J2", "connector", body=58.0))
    a.parts[1].name = b.parts[0].name = "PJ-102AH"
    a.parts[0].name, b.parts[1].name = "PPTC081LFBN", "M20-9980345"
    r = compare(a, b)
    assert sorted((c.a, c.b, c.heuristic) for c in r.cancelled) == [("J1", "J1", "same part"),
                                                                    ("J2", "J2", "equivalent process")]
    assert r.verdict == "equal"


def test_explanations_name_each_design_and_the_tolerance_in_sentences():
    r = compare(inv("A", part("U1", die_area_mm2=10.0)), inv("B", part("U2", die_area_mm2=10.5)))
    why = r.explanations["a_over_b"][0]["why"]
    assert "A's U1 (die 10.00 mm²) and B's U2 (10.50 mm²) are within the 10% tolerance of each other, so neither " \
           "counts as the larger." in why
    assert "Its process node is not known." in why
    assert all(line[0].isupper() and line.endswith(".") for line in why + r.explanations["a_over_b"][0][
        "what_would_settle_it"])
    # an edge used elsewhere is named with its design
    a = inv("A", part("U1", die_area_mm2=30.0))
    b = inv("B", part("U8", die_area_mm2=5.0), part("U9", die_area_mm2=6.0))
    line = compare(a, b).explanations["a_over_b"][0]["why"][0]
    assert line.startswith("A's U1 would cover it (A's U1's die (30.00 mm²) is more than 10% larger than B's")
    assert line.endswith("but A's U1 is already used for another part.")
