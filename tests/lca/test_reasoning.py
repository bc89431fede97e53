"""Issue 37's reasoning, each heuristic on a hand-made inventory whose figures are worked out here: the bare-board
surplus, pooled passives, the die surplus, the package bound for ICs of unknown die or node, the same part family
by stem; rules that say whether the proof used them and why not; the tolerance as a setting."""

import pytest

from ecofab.lca.compare import compare
from ecofab.lca.factors import load_factors
from ecofab.lca.heuristics import HEURISTICS, TOLERANCE, part_stem
from ecofab.lca.inventory import LciPart, PartialLci, enrich, partial_lci
from ecofab.lca.model import Board, Component, Design


def inv(name, *parts):
    return PartialLci(name, list(parts))


def board(area, layers, cf):
    return LciPart("Board", "board", "Board", "board", attrs={"area_mm2": area, "copper_layers": layers}, cf=cf)


def part(pid, cls="ic", cf=None, body=None, **attrs):
    return LciPart(pid, "component", attrs.pop("name", pid), cls, attrs=attrs, cf=cf, body_area_mm2=body,
                   package_norm=attrs.pop("package", ""))


# --- bare-board surplus ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("b_high, proved", [(0.0007, True), (0.0009, False)])
def test_the_larger_bare_board_pays_for_other_parts_with_its_surplus(b_high, proved):
    # A: 2000 mm² × 2 layers, low end 2 g (1 g per 2000 mm²·layer... 5e-7 kg per mm²·layer); B: 1000 mm² × 2,
    # low end 0.8 g (4e-7). At the lower of the two per-layer factors A's extra 2000 mm²·layer is worth at least
    # 2000 × 4e-7 = 0.8 g: enough for B's U1 at 0.7 g (its high end), not at 0.9 g
    a = inv("A", board(2000.0, 2, (0.002, 0.01, 0.05)))
    b = inv("B", board(1000.0, 2, (0.0008, 0.004, 0.02)), part("U1", cf=(0.0001, 0.0004, b_high)))
    r = compare(a, b, claim="A>B")
    edge = next(e for e in r.edges if e.heuristic == "board size")
    assert edge.balance_kg == pytest.approx(0.0008)
    assert "bare-board surplus" in edge.reason
    assert r.a_over_b.proven is proved
    if proved:
        assert r.a_over_b.cf_y == ["U1"] and r.a_over_b.cf_sums[0] == pytest.approx(0.0008)


# --- pooled passives -----------------------------------------------------------------------------------------------

def nonics(passives, units):
    return LciPart("NonICs", "nonics", "NonICs", "passives", passives=passives, unit_cf=units,
                   cf=tuple(sum(n * units[k][i] for k, n in passives.items()) for i in range(3)))


R0603, R0402, C0402 = (6e-5, 1.2e-4, 2.4e-4), (2e-5, 4e-5, 8e-5), (7e-5, 1.5e-4, 3e-4)


@pytest.mark.parametrize("u1_low, proved", [(3.0e-4, True), (2.9e-4, False)])
def test_passives_left_after_size_matching_are_paid_for_in_the_footprint_sum(u1_low, proved):
    # B's two 0402 resistors take A's two 0603 resistors (same type, larger); B's 0402 capacitor has no partner on
    # A: it is a deficit of its high end, 0.3 g, which A's U1 must pay (its low end). Paying for B's whole NonICs
    # instead would need 2 × 0.08 + 0.3 = 0.46 g against A's NonICs 0.12 g + U1: not enough at 0.3 g
    a = inv("A", nonics({"resistor 0603": 2}, {"resistor 0603": R0603}), part("U1", cf=(u1_low, 1e-3, 2e-3)))
    b = inv("B", nonics({"resistor 0402": 2, "capacitor 0402": 1}, {"resistor 0402": R0402, "capacitor 0402": C0402}))
    r = compare(a, b, claim="A>B")
    pooled = next(e for e in r.edges if e.heuristic == "pooled passives" and e.direction > 0)
    assert pooled.balance_kg == pytest.approx(-3e-4)
    assert "1 × capacitor 0402" in pooled.reason
    assert r.a_over_b.proven is proved


def test_a_pool_nonics_with_nothing_left_over_is_the_papers_dominance_with_its_surplus():
    # A's 0603 resistors cover B's 0402 ones piece by piece; A's third 0603 is a surplus of its low end
    a = inv("A", nonics({"resistor 0603": 3}, {"resistor 0603": R0603}))
    b = inv("B", nonics({"resistor 0402": 2}, {"resistor 0402": R0402}))
    r = compare(a, b)
    edge = next(e for e in r.edges if e.direction > 0)
    assert edge.heuristic == "passive package size" and edge.balance_kg == pytest.approx(6e-5)
    assert r.verdict == "A>B"


# --- die surplus ---------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("rest_high, proved", [(0.04, True), (0.041, False)])
def test_a_larger_die_at_the_same_node_pays_its_extra_area(rest_high, proved):
    # 20 against 10 mm² at 90 nm: the 10 mm² more are worth at least 10 × 4 g/mm² (the smaller chip's low end per
    # mm²) = 40 g, which pays for B's module rest up to 40 g
    u1 = part("U1", die_area_mm2=20.0, node_nm=90)
    u9 = part("U9", die_area_mm2=10.0, node_nm=90)
    u9.die_kg_per_mm2 = (0.004, 0.04)
    rest = LciPart("M1.rest", "component", "rest", "module rest", cf=(0.0, rest_high / 2, rest_high))
    r = compare(inv("A", u1), inv("B", u9, rest), claim="A>B")
    edge = next(e for e in r.edges if e.heuristic == "die size")
    assert edge.balance_kg == pytest.approx(0.04) and "die surplus" in edge.reason
    assert r.a_over_b.proven is proved


def test_no_die_surplus_when_the_larger_die_is_at_an_older_node():
    u1 = part("U1", die_area_mm2=20.0, node_nm=180)
    u9 = part("U9", die_area_mm2=10.0, node_nm=180)
    u9.die_kg_per_mm2 = (0.004, 0.04)
    u9.attrs["node_nm"] = 90  # the smaller chip is the more advanced: node and die disagree, a conflict
    r = compare(inv("A", u1), inv("B", u9))
    assert not any(e.balance_kg for e in r.edges) and r.conflicts


# --- the package bound ---------------------------------------------------------------------------------------------

# ACT's values from data/factors.json, written out: the legacy low end per cm² is (CI 301 × EPA 0.9 + GPA99 100 +
# MPA 500) / yield 0.95 × 0.5; the high end of an unknown node the 3 nm one, (725 × 3.25 + 470 + 500) / 0.8
LOW_PER_MM2 = (301 * 0.9 + 100 + 500) / 0.95 * 0.5 / 100 / 1000
HIGH_PER_MM2 = (725 * 3.25 + 470 + 500) / 0.8 / 100 / 1000
PKG_LOW, PKG_HIGH = 0.075, 0.3


def lci_of(*components):
    db = load_factors()
    d = Design("t", "bom", Board(10, 10, 100, 2), list(components))
    return partial_lci(enrich(d, db), db)


def test_an_ic_of_unknown_node_gets_a_wide_footprint_bounded_by_its_package_and_pins():
    # a 7 × 7 mm QFN-48 with its thermal pad (49 pads), no node: the die is at most the 49 mm² body and at least
    # what half its pads need as 35 µm bond pads along the die's edge: (49 × 0.5 × 0.035 / 4)² mm²
    u1 = Component("U1", value="XYZ123", package="QFN-48", package_norm="QFN-48 7x7", pad_count=49,
                   body_mm=(7.0, 7.0), cls="ic")
    p = lci_of(u1).get("U1")
    die_lo = (49 * 0.5 * 0.035 / 4) ** 2
    assert p.estimate and p.cf[0] == pytest.approx(die_lo * LOW_PER_MM2 + PKG_LOW)
    assert p.cf[2] == pytest.approx(49.0 * HIGH_PER_MM2 + PKG_HIGH)
    assert "estimate" in p.derivation and "node unknown" in p.derivation
    assert sorted(p.missing) == ["node_nm"]


def test_an_ic_named_only_by_its_package_takes_the_familys_largest_body():
    # a BOM's SOIC-8: the longest SOIC-8 is (8 / 2 + 1) × 1.27 mm pitch + 2 × 1 mm edge = 8.35 mm by 7.5 mm wide
    u2 = Component("U2", value="ABC77", package="SOIC-8", package_norm="SOIC-8", pad_count=0, cls="ic")
    p = lci_of(u2).get("U2")
    assert p.estimate and p.cf[2] == pytest.approx(8.35 * 7.5 * HIGH_PER_MM2 + PKG_HIGH)
    assert p.cf[0] == pytest.approx((8 * 0.5 * 0.035 / 4) ** 2 * LOW_PER_MM2 + PKG_LOW)


def test_a_free_ic_of_unknown_node_pays_at_its_low_end_in_the_footprint_sum():
    # A's spare LDO pays for B's module rest (up to 70 g) with its package's low end, 75 g, and more
    ldo = Component("U5", value="LDO9", package="SOT-23-5", package_norm="SOT-23-5", pad_count=5,
                    body_mm=(2.9, 1.6), cls="ic")
    a = lci_of(ldo)
    a.parts = [p for p in a.parts if p.id != "Board"]
    rest = LciPart("M1.rest", "component", "rest", "module rest", cf=(0.0, 0.035, 0.07))
    r = compare(a, inv("B", rest), claim="A>B")
    assert r.a_over_b.proven and r.a_over_b.cf_x == ["U5"]


# --- the same part family ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("x, y, same", [
    ("ATMEGA328P-AU", "ATMEGA328P-MU", True),   # TQFP and QFN of one die
    ("LM1117-3.3", "LM1117-5.0", True),         # output voltages of one regulator
    ("ATMEGA32U4-AU", "ATMEGA328P-AU", False),  # two chips
    ("10k", "10k", False),                      # a value is no part number
    ("ESP32", "ESP32-C3", False),               # a model after the stem, not an ordering code
    ("ESP32-S3", "ESP32-C3", False),
])
def test_ics_of_one_part_family_cancel_by_their_stem(x, y, same):
    a = LciPart("U1", "component", x, "ic", package_norm="TQFP-32 7x7", labels=(x,))
    b = LciPart("U7", "component", y, "ic", package_norm="QFN-32 5x5", labels=(y,))
    r = compare(inv("A", a), inv("B", b))
    assert ([c.heuristic for c in r.cancelled] == ["same family"]) is same
    assert part_stem("ATmega328P-AU") == "ATMEGA328P" and part_stem("10k") == ""


def test_two_chips_the_known_ic_table_tells_apart_are_no_family():
    a = LciPart("U1", "component", "XYZ123-AU", "ic", attrs={"core": "core one"}, labels=("XYZ123-AU",))
    b = LciPart("U7", "component", "XYZ123-MU", "ic", attrs={"core": "core two"}, labels=("XYZ123-MU",))
    assert not [c for c in compare(inv("A", a), inv("B", b)).cancelled if c.heuristic == "same family"]
    b.attrs["core"] = "core one"
    assert [c.heuristic for c in compare(inv("A", a), inv("B", b)).cancelled] == ["same core"]


def test_discretes_of_one_family_in_other_packages_do_not_cancel():
    a = LciPart("Q1", "component", "BSS138-7-F", "transistor", body_area_mm2=2.9, labels=("BSS138-7-F",))
    b = LciPart("Q1", "component", "BSS138", "transistor", body_area_mm2=6.0, labels=("BSS138",))
    assert not compare(inv("A", a), inv("B", b)).cancelled


def test_every_heuristic_a_result_names_has_a_source():
    from tests.lca.helpers import LEONARDO, UNO_WIFI, lci

    r = compare(lci(UNO_WIFI), lci(LEONARDO))
    assert r.heuristics and all(h["source"] for h in r.heuristics)
    assert {h["name"] for h in r.heuristics} <= set(HEURISTICS) | {n for n in (h["name"] for h in r.heuristics)
                                                                     if n.startswith("header pins")}


# --- rules: used, or why not ---------------------------------------------------------------------------------------

def status(r, rid, direction=None):
    rule = next(x for x in r.rules if x["id"] == rid)
    return (rule["directions"][direction] if direction else rule)["status"]


def test_a_rule_the_proof_needs_is_used():
    a = inv("A", part("J1", "connector"))
    b = inv("B", part("Q1", "transistor"))
    r = compare(a, b, [{"id": "r", "a": [{"part": "J1"}], "b": [{"part": "Q1"}]}])
    assert r.verdict == "A>B" and r.rules[0]["used"] and status(r, "r") == "used" and r.rules[0]["reason"] is None


def test_a_rule_whose_parts_the_heuristics_cover_is_already_matched():
    # U9 is covered by U1's larger die and J9 by J1's larger body; J1 spent on U9 would strand J9
    a = inv("A", part("U1", die_area_mm2=30.0), part("J1", "connector", body=50.0))
    b = inv("B", part("U9", die_area_mm2=10.0), part("J9", "connector", body=20.0))
    r = compare(a, b, [{"id": "r", "a": [{"part": "J1"}], "b": [{"part": "U9"}]}], claim="A>B")
    assert r.verdict == "A>B" and not r.rules[0]["used"]
    assert status(r, "r") == "already matched" and "B's U9 by die size" in r.rules[0]["reason"]


def test_a_rule_against_a_heuristic_is_left_out_and_says_so():
    # the rule claims A's U1 >= B's U9, but U9's die is three times U1's
    a = inv("A", part("U1", die_area_mm2=10.0))
    b = inv("B", part("U9", die_area_mm2=30.0))
    r = compare(a, b, [{"id": "r", "a": [{"part": "U1"}], "b": [{"part": "U9"}], "op": ">="}])
    assert r.verdict == "B>A"
    assert status(r, "r", "a_over_b") == "contradicts a heuristic" and not r.rules[0]["directions"]["a_over_b"]["used"]
    assert "B's U9's die (30.00 mm²) is more than 10% larger" in r.rules[0]["directions"]["a_over_b"]["reason"]
    assert not r.a_over_b.proven


def test_an_equal_rule_outside_the_tolerance_holds_only_the_other_way():
    a = inv("A", part("U1", die_area_mm2=10.0))
    b = inv("B", part("U9", die_area_mm2=30.0))
    r = compare(a, b, [{"id": "r", "a": [{"part": "U1"}], "b": [{"part": "U9"}], "op": "="}])
    assert status(r, "r", "a_over_b") == "outside tolerance"
    assert r.verdict == "B>A"  # not "equal": the '=' did not make U1 cover U9


def test_a_rule_of_the_other_direction_and_one_whose_part_is_spent():
    a = inv("A", part("JH", "connector", package="header 1x20 P2.54", body=129.0))
    b = inv("B", part("J1", "connector", package="header 1x8 P2.54", body=51.6),
            part("J2", "connector", package="header 1x8 P2.54", body=51.6), part("Q9", "transistor", body=3.0))
    rules = [{"id": "spent", "a": [{"part": "JH"}], "b": [{"part": "Q9"}]},
             {"id": "back", "a": [{"part": "JH"}], "b": [{"part": "J1"}], "op": "<="}]
    r = compare(a, b, rules, claim="A>B")
    # the 20 header pins pay for B's 8 + 8 (two parts); JH on Q9 would cover one
    assert status(r, "spent") == "parts used elsewhere" and "header pins at 2.54 mm" in r.rules[0]["reason"]
    assert status(r, "back") == "other direction"
    assert r.rules[1]["directions"]["b_over_a"]["status"] == "not asked"


def test_a_rule_may_take_what_is_left_of_a_nonics_pool_after_cancellation():
    # issue 37: the page's "settle this" on B's pooled non-ICs: NonICs is cancelled in part (two 0402 resistors on
    # both), and what is left of it can be named in a rule
    a = inv("A", nonics({"resistor 0402": 2}, {"resistor 0402": R0402}), part("U1", die_area_mm2=5.0))
    b = inv("B", nonics({"resistor 0402": 2, "capacitor 0402": 4}, {"resistor 0402": R0402, "capacitor 0402": C0402}))
    r0 = compare(a, b, claim="A>B")
    assert "NonICs" in r0.a_over_b.unmatched_y
    assert any(t["part"] == "NonICs" and t["pooled"] and t["quantity"] == 4 for t in r0.rule_targets["b"])
    r = compare(a, b, [{"id": "pool", "a": [{"part": "U1"}], "b": [{"part": "NonICs"}]}], claim="A>B")
    assert r.verdict == "A>B" and r.rules[0]["used"]


# --- the tolerance -------------------------------------------------------------------------------------------------

def test_a_larger_tolerance_covers_fewer_parts():
    # A's three 10 mm² dies against B's 9.8, 9.3 and 8.5: "more than tol larger" holds for 9.3 and 8.5 at 5 %
    # (10 > 9.765, 10 > 8.925), for 8.5 only at 10 % (9.35; not 10.23), for none at 20 % (10.2)
    a = inv("A", *(part(f"U{k}", die_area_mm2=10.0) for k in (1, 2, 3)))
    b = inv("B", *(part(f"V{k}", die_area_mm2=d) for k, d in ((1, 9.8), (2, 9.3), (3, 8.5))))
    cover = {tol: compare(a, b, claim="A>B", tolerance=tol).coverage_b for tol in (0.05, 0.10, 0.20)}
    assert cover == {0.05: pytest.approx(2 / 3), 0.10: pytest.approx(1 / 3), 0.20: 0.0}
    assert compare(a, b).tolerance == TOLERANCE == 0.10
    with pytest.raises(ValueError, match="tolerance"):
        compare(a, b, tolerance=0.9)


def test_the_counts_say_how_the_inventory_became_the_compared_parts():
    from tests.lca.helpers import LEONARDO, UNO_WIFI, design, lci

    r = compare(lci(UNO_WIFI), lci(LEONARDO))
    b = r.counts["b"]
    inventory = len(design(LEONARDO).parts)
    assert b["inventory"] == inventory and b["parts"] == len(lci(LEONARDO).parts)
    assert b["left"] == b["parts"] - b["cancelled"] and b["covered"] == len(r.a_over_b.covered)
    assert f"{inventory} parts in the inventory" in b["sentence"] and "passives pooled" in b["sentence"]
    # the per-part table has every compared part, each with its status
    assert [row["part"] for row in r.parts["b"]] == [p.id for p in lci(LEONARDO).parts]
    assert {row["status"] for row in r.parts["b"]} <= {"cancelled", "covered"}


# --- the offline inventory -----------------------------------------------------------------------------------------

def test_every_known_ic_has_a_source_and_none_is_shadowed_by_an_earlier_prefix():
    parts = load_factors()["known_ics"]["parts"]
    assert len(parts) >= 150
    matches = [p["match"].upper() for p in parts]
    for k, entry in enumerate(parts):
        assert entry.get("source"), entry["match"]
        # the first entry whose match prefixes a name wins: one after a prefix of itself would never be read
        assert not any(matches[k].startswith(m) for m in matches[:k]), entry["match"]
        for c in (entry.get("module") or {}).get("chips", []):
            assert c["name"]


def test_a_bom_row_naming_a_known_chip_takes_its_package_from_the_table():
    # a BOM names an RP2040 but draws no footprint: the table's QFN-56 7 x 7 mm gives the die (× 0.5² for a QFN,
    # 12.25 mm²) and its 40 nm node a footprint of its own, not an estimate
    rp = Component("U1", value="RP2040", package="", cls="ic")
    p = lci_of(rp).get("U1")
    assert p.attrs["die_area_mm2"] == pytest.approx(12.25) and p.attrs["node_nm"] == 40
    assert p.cf is not None and not p.estimate
    # an ordering code fixes the package: ATmega328P-MU is the 5 x 5 mm VQFN
    mu = lci_of(Component("U2", value="ATMEGA328P-MU", cls="ic")).get("U2")
    assert mu.attrs["die_area_mm2"] == pytest.approx(6.25) and mu.estimate  # (no node published)


def test_each_unmatched_part_says_what_settle_this_opens():
    a = inv("A", part("J1", "connector", body=10.0))
    b = inv("B", nonics({"capacitor 0402": 4}, {"capacitor 0402": C0402}), part("U9", die_area_mm2=4.0),
            LciPart("M1.crystal1", "component", "crystal", "crystal", missing=["body size"]))
    r = compare(a, b, claim="A>B")
    acts = {e["part"]: e["settle"] for e in r.explanations["a_over_b"]}
    # the pool: only a rule (it is no part of the design to edit), with NonICs ticked on B's side against A's
    assert acts["NonICs"] == [{"action": "rule", "side": "b", "part": "NonICs", "fields": [], "pooled": True,
                               "against": "a"}]
    # an IC of unknown node: its node or a known footprint, or a rule
    assert acts["U9"][0] == {"action": "values", "side": "b", "part": "U9", "fields": ["node_nm", "carbon_kg"],
                             "pooled": False}
    assert acts["U9"][1]["action"] == "rule"
    # a module's crystal is not a part of the design: a rule only
    assert [x["action"] for x in acts["M1.crystal1"]] == ["rule"]
    # a board of unknown size: the design edit's fields (PATCH designs/<id>)
    sizeless = LciPart("Board", "board", "Board", "board", attrs={"copper_layers": 2}, missing=["area_mm2"])
    r = compare(a, inv("B", sizeless), claim="A>B")
    assert r.explanations["a_over_b"][0]["settle"][0] == {"action": "values", "side": "b", "part": "Board",
                                                         "fields": ["board_width_mm", "board_height_mm", "layers"],
                                                         "pooled": False}


@pytest.mark.parametrize("package, pins", [("QFN-48 7x7", 48), ("SOT-23-5", 5), ("SOT-23", 3), ("SOIC-8", 8),
                                           ("", 0), ("header 1x8 P2.54", 0)])
def test_the_pins_a_package_name_says(package, pins):
    from ecofab.lca.inventory import _package_pins

    assert _package_pins(package) == pins


def test_a_bom_ic_in_a_sot_package_without_pads_gets_its_bound():
    # a BOM row's SOT-23-5 regulator with a body but no pads: five pins (the name's suffix), not "23-5"
    u = Component("U2", value="LDO77", package="SOT-23-5", package_norm="SOT-23-5", pad_count=0,
                  body_mm=(2.9, 1.6), cls="ic")
    p = lci_of(u).get("U2")
    assert p.estimate and p.cf[0] == pytest.approx((5 * 0.5 * 0.035 / 4) ** 2 * LOW_PER_MM2 + PKG_LOW)


def bom_design(rows, w, h, layers=2):
    from ecofab.lca.designs import parse_design

    db = load_factors()
    csv = "Reference,Value,Footprint\n" + "".join(f"{r},{v},{f}\n" for r, v, f in rows)
    d = parse_design(csv.encode(), "board.csv", Board(width_mm=w, height_mm=h, area_mm2=w * h, copper_layers=layers))
    return partial_lci(enrich(d, db), db)


def test_a_full_size_board_with_four_times_the_parts_is_proved_larger_than_a_small_one_of_its_family():
    # issue 37's case: a 101.6 × 53.3 mm two-layer board with a 100-pin MCU, a USB bridge, three more ICs and 50
    # passives against a 68.6 × 53.3 mm one with a 48-pin MCU, a regulator and 15 passives — one of them (a 1210
    # inductor) larger than any of A's, so the passives were never covered. A's three spare ICs each pay at least
    # their package's low end (75 g: the package bound), far more than B's leftover passives at their high ends
    big = [("U1", "ATMEGA2560-16AU", "TQFP-100"), ("U2", "ATMEGA16U2-MU", "QFN-32"),
           ("U3", "NCP1117ST50T3G", "SOT-223"), ("U4", "LMV358IDGKR", "VSSOP-8"), ("U5", "LP2985-33DBVR", "SOT-23-5")]
    big += [(f"C{k}", "100n", "C_0603") for k in range(1, 25)] + [(f"R{k}", "10k", "R_0603") for k in range(1, 25)]
    big += [(f"L{k}", "BLM", "L_0805") for k in range(1, 3)]
    small = [("U1", "ATSAMD21G18A-AU", "TQFP-48"), ("U2", "AP2112K-3.3", "SOT-23-5")]
    small += [(f"C{k}", "100n", "C_0402") for k in range(1, 10)] + [(f"R{k}", "10k", "R_0402") for k in range(1, 6)]
    small += [("L1", "2.2u", "L_1210")]
    a, b = bom_design(big, 101.6, 53.3), bom_design(small, 68.6, 53.3)
    r = compare(a, b)
    assert r.verdict == "A>B", r.sentence
    d = r.a_over_b
    assert d.cf_sums[0] >= d.cf_sums[1] and set(d.cf_x) <= {"U3", "U4", "U5", "NonICs"}
    # the spare ICs' footprints are estimates, flagged as such
    assert all(a.get(pid).estimate for pid in d.cf_x if pid.startswith("U"))
    assert compare(b, a).verdict == "B>A"  # and the mirror


# --- no decision the footprints can contradict (brute force) --------------------------------------------------------

def _world(seed):
    """A random pair of inventories of boards, passives, ICs of known die and node, ICs known only by their bounds
    and module rests, with their true footprints as functions of one scenario: a per-layer board factor, one level
    of the ACT logic model for every chip, one package level, one passive scale (the common factors the heuristics
    assume), and each part known only by an interval at its worst end for the claim."""
    import random

    from ecofab.lca.factors import board_cf, ic_cf, ic_estimate, ic_per_mm2, passive_cf

    db = load_factors()
    rng = random.Random(seed)
    kinds = [f"{c} {s}" for c in ("resistor", "capacitor") for s in ("0402", "0603", "0805")]

    def design(tag):
        parts, truth = [], []
        area, layers = rng.uniform(500, 6000), rng.choice([2, 4])
        parts.append(board(area, layers, board_cf(db, area, layers)[0]))
        truth.append(("board", area * layers))
        counts = {k: rng.randint(1, 12) for k in rng.sample(kinds, rng.randint(1, 4))}
        units = {k: passive_cf(db, k.split()[0], k.split()[1])[0] for k in counts}
        parts.append(nonics(counts, units))
        truth.append(("passives", sum(n * units[k][1] for k, n in counts.items())))
        for j in range(rng.choice([0, 0, 1, 2])):
            die, node = round(rng.uniform(1, 40), 2), rng.choice([28, 40, 90, 180])
            p = part(f"{tag}U{j}", die_area_mm2=die, node_nm=node, cf=ic_cf(db, die, node)[0])
            per = ic_per_mm2(db, node)
            p.die_kg_per_mm2 = (per[0], per[2])
            parts.append(p)
            truth.append(("ic", die, node))
        for j in range(rng.choice([0, 0, 0, 1])):
            body = rng.uniform(2, 60)
            lo = rng.uniform(0, 0.5)
            p = part(f"{tag}E{j}", cf=ic_estimate(db, lo, body, body / 4, None)[0])
            p.estimate = True
            parts.append(p)
            truth.append(("bounded", p.cf))
        if rng.random() < 0.5:
            hi = rng.uniform(0.0005, 0.02)
            parts.append(LciPart(f"{tag}M.rest", "component", f"the rest of {tag}'s module", "module rest",
                                 cf=(0.0, hi / 2, hi)))
            truth.append(("bounded", parts[-1].cf))
        return PartialLci(tag, parts), truth

    return db, design("a"), design("b")


def _true_total(db, truth, scenario, worst):
    from ecofab.lca.factors import ic_per_mm2

    f_board, level, pkg_level, scale = scenario
    pkg = db["factors"]["ic"]["package_kg"][pkg_level]
    total = 0.0
    for item in truth:
        if item[0] == "board":
            total += item[1] * f_board
        elif item[0] == "passives":
            total += item[1] * scale
        elif item[0] == "ic":
            total += item[1] * ic_per_mm2(db, item[2])[("low", "central", "high").index(level)] + pkg
        else:  # known only by its interval: at the end worst for the claim
            total += item[1][0] if worst == "low" else item[1][2]
    return total


def test_no_proof_is_contradicted_by_any_scenario_of_the_factors():
    import itertools

    proofs = with_balance = 0
    for seed in range(200):
        db, (la, ta), (lb, tb) = _world(seed)
        r = compare(la, lb, tolerance=0.0)
        if r.verdict not in ("A>B", "B>A"):
            continue
        proofs += 1
        d = r.a_over_b if r.verdict == "A>B" else r.b_over_a
        with_balance += any(link["balance_kg"] for link in d.chosen_edges)
        big, small = (ta, tb) if r.verdict == "A>B" else (tb, ta)
        # one per-layer board factor between ACT's lowest per layer (0.41 kg/m² for 2 layers, halved) and DeltaLCA's
        # 6.125, and every level of the other factors
        for f, level, pkg, scale in itertools.product((0.205e-6, 1e-6, 6.125e-6), ("low", "central", "high"),
                                                      ("low", "central", "high"), (0.5, 1.0, 2.0)):
            scenario = (f, level, pkg, scale)
            assert _true_total(db, big, scenario, "low") >= _true_total(db, small, scenario, "high") - 1e-12, (
                seed, r.verdict, scenario)
    # the check saw proofs, and proofs that rest on the balances (surpluses, pooled passives), not none
    assert proofs >= 20 and with_balance >= 10, (proofs, with_balance)
