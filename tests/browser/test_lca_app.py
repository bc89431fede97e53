"""DeltaLCA in real Chromium: upload an EAGLE and a KiCad board, see the inventories, compare, add a rule that
changes the verdict and delete it, edit a part, export JSON and PDF; the case-study pair UNO WiFi vs Leonardo
reaching its verdict through the UI with the designer's rules. Screenshots go to test-artifacts/browser/."""

import gzip
import io
import json
import re
import time

import pypdf
import pytest
from playwright.sync_api import expect

from tests.browser.conftest import shot
from tests.conftest import FIXTURES

pytestmark = pytest.mark.browser
PCB = FIXTURES / "pcb"


@pytest.fixture
def boards(tmp_path):
    out = {}
    for name in ("arduino_UNOWiFiREV2V4.0.brd", "sabogalc_Arduino_Leonardo.kicad_pcb",
                 "olimex_ESP32-C3-DevKit-Lipo_Rev_A.kicad_pcb"):
        path = tmp_path / name
        path.write_bytes(gzip.decompress((PCB / f"{name}.gz").read_bytes()))
        out[name.split("_")[1].split(".")[0].lower()] = str(path)
    return out  # keys: unowifirev2v4 (EAGLE), arduino (Leonardo, KiCad 8), esp32-c3-devkit-lipo (KiCad 5)


def upload_pair(page, a: str, b: str) -> float:
    t0 = time.perf_counter()
    page.goto("/lca/")
    page.get_by_label(re.compile("Drop or choose design A")).set_input_files(a)
    page.get_by_label(re.compile("Drop or choose design B")).set_input_files(b)
    expect(page.get_by_role("table", name="Inventory of design A")).to_be_visible(timeout=60_000)
    expect(page.get_by_role("table", name="Inventory of design B")).to_be_visible(timeout=60_000)
    return t0


def run(page, button: str, verdict: str) -> None:
    """Press Compare / Update and wait for the job and for the verdict that should follow."""
    page.get_by_role("button", name=button).click()
    done = page.get_by_role("region", name="Job progress").get_by_text("Done", exact=True)
    expect(done).to_be_visible(timeout=60_000)
    expect(page.get_by_test_id("verdict")).to_have_text(re.compile(verdict), timeout=60_000)


def add_rule(page, a_refs, b_refs, op=">=", note=""):
    """Tick the parts (by reference) on each side; parts grouped under one part number get a quantity."""
    for side, refs in (("A", a_refs), ("B", b_refs)):
        counts: dict[str, int] = {}
        for ref in refs:
            box = page.get_by_role("checkbox", name=re.compile(
                rf"^{side}: (.*\(.*\b{re.escape(ref)}\b.*\)|{re.escape(ref)})$"))
            if not box.count():
                shot(page, "lca-debug.png")
                labels = page.locator("input[type=checkbox]").evaluate_all("els => els.map(e => e.ariaLabel)")
                raise AssertionError(f"no checkbox for {side} {ref}; there are {labels}")
            label = box.get_attribute("aria-label")
            counts[label] = counts.get(label, 0) + 1
        for label, qty in counts.items():
            page.get_by_role("checkbox", name=label, exact=True).check()
            if qty > 1:
                group = label.split(": ", 1)[1]
                page.get_by_label(f"quantity of {group.rsplit(' (', 1)[0]} ({side})").select_option(str(qty))
    page.get_by_label("Comparator").select_option(op)
    page.get_by_label("Rule note").fill(note)
    page.get_by_role("button", name="Add rule").click()


def test_compare_two_boards_with_rules_edits_and_exports(desk, server, boards, capsys):
    page = desk
    t0 = upload_pair(page, boards["unowifirev2v4"], boards["esp32-c3-devkit-lipo"])
    expect(page.get_by_test_id("board-A")).to_contain_text("3610 mm², 2 copper layers")
    expect(page.get_by_test_id("board-B")).to_contain_text("27.9 × 38.1 mm, 1065 mm², 2 copper layers")
    expect(page.get_by_role("img", name=re.compile("^Board of design A"))).to_be_visible()
    expect(page.get_by_role("table", name="Inventory of design A")).to_contain_text("ATMEGA4809")
    run(page, "Compare", "^Undecided")
    seconds = time.perf_counter() - t0
    with capsys.disabled():
        print(f"\n[lca] two boards (120 and 37 parts), upload to verdict in the browser: {seconds:.2f} s")
    parts_b = page.get_by_role("table", name="Parts of design B")
    expect(parts_b.locator("tr.unmatched")).to_have_count(1)
    expect(parts_b.locator("tr.unmatched")).to_contain_text("FET1")
    expect(page.get_by_role("region", name="What is missing")).to_contain_text("FET1")
    # the undecided verdict is linked to the estimates beside it: what they suggest, why that is not a proof,
    # and the part that would settle it (issue 22 item 7)
    caveat = page.get_by_test_id("estimate-vs-verdict")
    expect(caveat).to_contain_text(re.compile(r"The estimates suggest A has the larger footprint \(A [\d.]+ kg CO2e"))
    expect(caveat).to_contain_text("That is not a proof")
    expect(caveat).to_contain_text("B's FET1 is not matched yet")
    shot(page, "lca-1-designs.png")

    # a rule that changes the verdict: a P-MOSFET of A against the P-MOSFET of B
    add_rule(page, ["Q101"], ["FET1"], ">=", "a P-MOSFET in SC-70 against a P-MOSFET in SOT-23")
    add_rule(page, ["U901"], ["U2"], ">=", "an MCU against a buck converter (not needed for the verdict)")
    rules = page.get_by_role("table", name="Rule table")
    expect(rules.get_by_role("row")).to_have_count(2)
    expect(page.get_by_text("changed: press Update")).to_be_visible()
    run(page, "Update", "^A has the larger footprint")
    expect(parts_b.locator("tr.unmatched")).to_have_count(0)
    shot(page, "lca-2-comparison.png")

    # delete the rule that mattered: the verdict goes back
    rule_id = rules.get_by_role("row").first.locator("td").first.inner_text()
    page.get_by_role("button", name=f"Delete rule {rule_id}").click()
    expect(rules.get_by_role("row")).to_have_count(1)
    run(page, "Update", "^Undecided")

    # edit a part attribute: it persists and the comparison is marked stale
    page.get_by_role("button", name="Edit U701 of design A").click()
    page.get_by_label("process node (nm) of U701").fill("130")
    page.get_by_role("button", name="Save U701").click()
    inventory = page.get_by_role("table", name="Inventory of design A")
    expect(inventory.get_by_role("row", name=re.compile(r"U701"))).to_contain_text("node_nm=130")
    expect(page.get_by_text("changed: press Update")).to_be_visible()

    # export: JSON with everything, and a one-page PDF
    with page.expect_download() as dl:
        page.get_by_role("link", name="Export JSON").click()
    body = json.loads(open(dl.value.path()).read())
    assert body["comparison"]["rules"] and body["design_a"]["lci"] and body["comparison"]["result"]["verdict"]
    with page.expect_download() as dl:
        page.get_by_role("link", name="PDF report").click()
    pdf = pypdf.PdfReader(io.BytesIO(open(dl.value.path(), "rb").read()))
    assert len(pdf.pages) == 1 and "DeltaLCA comparison" in pdf.pages[0].extract_text()

    # the state lives on the server: a reload shows the same comparison
    page.reload()
    expect(page.get_by_role("table", name="Rule table").get_by_role("row")).to_have_count(1)
    expect(page.get_by_test_id("verdict")).to_contain_text("Undecided")
    page.get_by_role("heading", name="Absolute footprint estimate").scroll_into_view_if_needed()
    shot(page, "lca-3-footprint.png", full_page=False)
    # at 390 px the tables scroll inside their cards; the page itself does not scroll sideways
    page.set_viewport_size({"width": 390, "height": 844})
    expect(page.get_by_test_id("verdict")).to_be_visible()
    # (on failure: the elements that overflow without scrolling, widest content first)
    wide = page.evaluate("""() => [...document.querySelectorAll('body, body *')]
        .filter(e => e.scrollWidth > e.clientWidth + 1 && getComputedStyle(e).overflowX === 'visible').slice(0, 12)
        .map(e => e.tagName + '.' + e.className + ' ' + e.scrollWidth + '/' + e.clientWidth)""")
    shot(page, "lca-4-phone.png")
    assert page.evaluate("() => document.documentElement.scrollWidth") <= 390, wide


def test_the_case_study_pair_reaches_its_verdict_through_the_ui(desk, boards):
    page = desk
    upload_pair(page, boards["unowifirev2v4"], boards["arduino"])
    run(page, "Compare", "^Undecided")
    add_rule(page, ["JDIGITAL", "JANALOG"], ["J2", "J3", "J4", "J5"], "=", "32 pins against 32")
    add_rule(page, ["SPI1"], ["J6"], "=", "ICSP headers")
    add_rule(page, ["Q101", "Q102", "IC101"], ["Q1", "D2"], ">=", "two P-FETs and an LDO")
    add_rule(page, ["PB901", "F801"], ["S1", "F1"], ">=", "button and fuse")
    expect(page.get_by_role("table", name="Rule table").get_by_role("row")).to_have_count(4)
    run(page, "Update", "^A has the larger footprint — all 25 parts of B are covered.$")
    shot(page, "lca-4-case-study.png")


def test_a_bom_takes_the_board_size_and_a_bad_file_is_reported_in_place(desk, tmp_path):
    page = desk
    page.goto("/lca/")
    bom = tmp_path / "sensor-bom.csv"
    bom.write_text("Reference,Value,Footprint,MPN\nR1,10k,R_0402,\nR2,10k,R_0402,\nU1,BME280,LGA-8,BME280\n")
    page.get_by_label("Board width (mm) of design A").fill("25")
    page.get_by_label("Board height (mm) of design A").fill("20")
    page.get_by_label(re.compile("Drop or choose design A")).set_input_files(str(bom))
    expect(page.get_by_test_id("board-A")).to_contain_text("500 mm², 2 copper layers")
    bad = tmp_path / "truncated.brd"
    bad.write_text("<?xml version='1.0'?><eagle><drawing><board>")
    page.get_by_label(re.compile("Drop or choose design B")).set_input_files(str(bad))
    alert = page.get_by_role("region", name="Design B").get_by_role("alert")
    expect(alert).to_contain_text("truncated.brd")
    expect(alert).to_contain_text("broken at line")
