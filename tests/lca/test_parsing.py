"""Every fixture board parses; counts, areas and layers checked by hand (see tests/fixtures/README.md)."""

import pytest

from ecofab.lca.classify import normalise_package, passive_size
from ecofab.lca.designs import parse_design
from ecofab.lca.model import COMPONENT_CLASSES, DesignFileError
from tests.lca.helpers import IOT, LEONARDO, MKR_FOX, OLIMEX_A, PRO_MICRO, UNO_WIFI, design

# (file, parts in the inventory, excluded elements, width mm, height mm, area mm², copper layers)
HAND_CHECKED = [
    (IOT, 16, 0, 25.0, 25.0, 625.0, 2),
    (MKR_FOX, 72, 29, 67.63, 25.0, 1686.41, 4),
    (UNO_WIFI, 120, 25, 68.58, 53.34, 3610.45, 2),
    (LEONARDO, 47, 10, 68.58, 53.34, None, 2),
    (OLIMEX_A, None, None, 27.94, 38.10, 1064.51, 2),
    (PRO_MICRO, 26, 7, 17.78, 33.02, None, 2),
]


@pytest.mark.parametrize("name,parts,excluded,w,h,area,layers", HAND_CHECKED)
def test_boards_parse_to_the_hand_checked_figures(name, parts, excluded, w, h, area, layers):
    d = design(name)
    b = d.board
    assert b.copper_layers == layers
    assert b.width_mm == pytest.approx(w, rel=0.01) and b.height_mm == pytest.approx(h, rel=0.01)
    if area is not None:
        assert b.area_mm2 == pytest.approx(area, rel=0.01)
    assert 0 < b.area_mm2 <= b.width_mm * b.height_mm + 1e-6
    if parts is not None:
        assert len(d.parts) == parts
        assert sum(1 for c in d.components if c.excluded) == excluded
    counts = d.counts_by_class()
    assert set(counts) == set(COMPONENT_CLASSES) | {"excluded"}
    assert sum(v for k, v in counts.items() if k != "excluded") == len(d.parts)
    assert all(c.cls in COMPONENT_CLASSES for c in d.components)


def test_what_is_not_a_part_is_left_out_with_its_reason():
    mkr = design(MKR_FOX)
    why = {c.ref: c.excluded for c in mkr.components if c.excluded}
    assert "fiducial" in why["FD1"] and "DNP" in why["J5"] and "no pads" in why["U$5"]
    assert "test point" in why["VUSB"]
    assert not mkr.get("PB1").excluded  # a push button whose package name says NO_HOLES is still a part
    leo = design(LEONARDO)
    assert leo.get("U2").excluded.startswith("marked DNP")  # KiCad's (attr ... dnp)


def test_classes_and_packages_of_known_parts():
    uno = design(UNO_WIFI)
    assert uno.get("U901").cls == "ic" and uno.get("U901").package_norm.startswith("TQFP-48")
    assert uno.get("L801").cls == "ferrite"  # BLM18PG471: a bead, although its prefix says inductor
    assert uno.get("DL301").cls == "led" and uno.get("X801").cls == "crystal"
    assert uno.get("Q301").cls == "transistor" and uno.get("USB801").cls == "connector"
    assert uno.get("C901").package_norm == "0402" and uno.get("C901").cls == "capacitor"
    leo = design(LEONARDO)
    assert leo.get("FB1").cls == "ferrite" and leo.get("Z1").cls == "diode"  # 1kΩ@100MHz is not a crystal
    assert leo.get("U1").mpn == "" and leo.get("U1").value.startswith("ATMEGA32U4")


@pytest.mark.parametrize("package,size", [("0402-1005X55N", "0402"), ("RESC1608X55", "0603"),
                                          ("C_0805_2012Metric", "0805"), ("R0402", "0402"), ("SOT23", "")])
def test_passive_sizes(package, size):
    assert passive_size(package) == size


@pytest.mark.parametrize("package,norm", [("SOT23-5", "SOT-23-5"), ("SOT223", "SOT-223"),
                                          ("QFN50P700X700X90-49XN", "QFN-49 7x7"), ("TSSOP24", "TSSOP-24"),
                                          ("0603-1608X90N", "0603")])
def test_package_names_are_normalised(package, norm):
    assert normalise_package(package) == norm


@pytest.mark.parametrize("package,norm,body", [
    ("PinSocket_1x08_P2.54mm_Vertical", "header 1x8 P2.54", (20.32, 2.54)),
    ("PinHeader_2x03_P2.54mm_Vertical", "header 2x3 P2.54", (7.62, 5.08)),
    ("1X18_", "header 1x18 P2.54", (45.72, 2.54)),    # Eagle's pin-head library: 0.1 inch unless it says
    ("2X03", "header 2x3 P2.54", (7.62, 5.08)),
    ("1X04_1.25MM", "header 1x4 P1.25", (5.0, 1.25)),
    ("DFN-6 2X2MM", "DFN-6", None),                    # a package size is not a grid of pins
])
def test_pin_headers_are_named_and_sized_by_their_grid(package, norm, body):
    from ecofab.lca.classify import header_body

    assert normalise_package(package, 6) == norm and header_body(package) == body


def test_a_header_is_as_large_as_its_grid_whatever_its_library_draws():
    # the UNO WiFi's Eagle 1X18 draws only its pads (46.1 x 1.4 mm); the Leonardo's KiCad socket its housing
    uno, leo = design(UNO_WIFI), design(LEONARDO)
    assert uno.get("JDIGITAL").body_mm == (45.72, 2.54) and uno.get("JDIGITAL").sources["body_mm"] == "pin header grid"
    assert leo.get("J3").body_mm == (20.32, 2.54)


@pytest.mark.parametrize("data,name,fragment", [
    (b"<?xml version='1.0'?><eagle><drawing><board><plain></plain>", "cut.brd", "broken at line"),
    (b"""<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;">]>
<eagle>&lol2;</eagle>""", "bomb.brd", "unsafe XML"),
    (b"<html><body>not a board</body></html>", "page.brd", "not an EAGLE board"),
    (b"\x00\x01binary", "old.brd", "EAGLE 6 or later"),
    (b"(kicad_pcb (version 20221018) (footprint", "cut.kicad_pcb", "broken"),
    (b"(kicad_sch (version 1))", "sheet.kicad_pcb", "KiCad board"),
    (b"reference;value\nR1;10k\n", "bom.csv", "line 1"),
    (b"", "empty.brd", "empty"),
    (b"x", "board.gbr", "unknown kind"),
])
def test_bad_files_name_the_file_and_the_problem(data, name, fragment):
    with pytest.raises(DesignFileError) as exc:
        parse_design(data, name)
    assert name in str(exc.value) and fragment in str(exc.value)


def test_a_bom_csv_is_an_inventory_without_a_board():
    csv = (b"Reference,Value,Footprint,MPN,Quantity\n"
           b"\"R1,R2\",10k,Resistor_SMD:R_0402_1005Metric,,\n"
           b"C1,100n,C_0603,,3\nU1,ATSAMD21G18A,QFN-48,ATSAMD21G18A-AU,1\n")
    d = parse_design(csv, "bom.csv")
    assert [c.ref for c in d.parts] == ["R1", "R2", "C1.1", "C1.2", "C1.3", "U1"]
    assert d.get("R1").package_norm == "0402" and d.get("U1").cls == "ic" and d.get("U1").mpn == "ATSAMD21G18A-AU"
    assert d.board.area_mm2 == 0 and "no board outline" in d.warnings[0]


@pytest.mark.parametrize("ref, value, package, pads, cls, excluded", [
    # issue 22 item 3: each a misclassification found on the boards
    ("X3", "VARISTOR 5.5V 3pF@1MHz", "0603", 2, "diode", ""),      # its capacitance spec read as a crystal's
    ("RV1", "CG0603MLC-05E", "R_0603_1608Metric", 2, "diode", ""),   # a ChipGuard varistor was "unknown"
    ("ICSP", "3x2 M", "2X03", 6, "connector", ""),                  # the programming header was an IC
    ("J2", "", "2X18", 36, "connector", ""),                        # a 2 × 18 socket
    ("J6", "1X09_CASTELLATED", "1X09_CASTELLATED", 18, "mechanical", "pads on the board itself"),
    ("JP14", "USB_SOLDER_PADS", "USB-SOLDER-PADS", 4, "mechanical", "pads on the board itself"),
    ("R5", "NA(10k)", "0402", 2, "resistor", "marked not assembled"),
    ("C7", "N/A", "0603", 2, "capacitor", "marked not assembled"),
    ("U7", "TPS2X1", "DFN-6 2X2MM", 6, "ic", ""),                   # a small package is not a header
    ("Y1", "16MHz", "CRYSTAL-SMD-2.0X1.6MM", 4, "crystal", ""),
    # chip fuses (resettable PTC ones too) are passive chips of their size, not switches
    ("F1", "MF-MSMF050-2", "Fuse_1812_4532Metric_Pad1.30x3.40mm_HandSolder", 2, "fuse", ""),
    ("F801", "0.5A", "0603-1608X90N", 2, "fuse", ""),
    ("F2", "PTC", "0603-1608X90N", 2, "fuse", ""),
    ("F3", "5x20mm", "FUSE_HOLDER_5X20", 2, "electromechanical", ""),  # a holder is not a chip
    # one push button under the names boards give it (it was "unknown" on one board, a switch on another)
    ("B1", "PUSH", "PTS645", 4, "electromechanical", ""),
    ("KEY1", "", "SMD-4P-6X6", 4, "electromechanical", ""),
    ("SW3", "", "SKQGABE010", 4, "electromechanical", ""),
    ("S4", "", "B3U-1000P", 2, "electromechanical", ""),
])
def test_parts_are_classed_by_their_evidence(ref, value, package, pads, cls, excluded):
    from ecofab.lca.classify import classify
    from ecofab.lca.model import Component

    got_cls, got_excluded = classify(Component(ref=ref, value=value, package=package, pad_count=pads))
    assert got_cls == cls and got_excluded.startswith(excluded) and bool(got_excluded) == bool(excluded)
