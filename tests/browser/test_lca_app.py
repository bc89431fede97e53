"""DeltaLCA in real Chromium: upload two boards, see the inventories, compare, add a rule that changes the verdict
and delete it, edit a part in its dialog, export JSON and PDF; the case-study pair UNO WiFi vs Leonardo proved
with no rule; a grouped rule line and the part editor on a phone-sized page. Screenshots go to
test-artifacts/browser/."""

import gzip
import io
import json
import re
import time

import pypdf
import pytest
from playwright.sync_api import expect

from tests.browser.conftest import both_modes, shot
from tests.conftest import FIXTURES

pytestmark = pytest.mark.browser
PCB = FIXTURES / "pcb"


@pytest.fixture
def boards(tmp_path):
    out = {}
    for name in ("arduino_UNOWiFiREV2V4.0.brd", "sabogalc_Arduino_Leonardo.kicad_pcb",
                 "olimex_ESP32-C3-DevKit-Lipo_Rev_A.kicad_pcb", "sparkfun_Pro_Micro_v13.brd"):
        path = tmp_path / name
        path.write_bytes(gzip.decompress((PCB / f"{name}.gz").read_bytes()))
        out[name.split("_")[1].split(".")[0].lower()] = str(path)
    # keys: unowifirev2v4 (EAGLE), arduino (Leonardo, KiCad 8), esp32-c3-devkit-lipo (KiCad 5), pro (EAGLE)
    return out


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


@both_modes("desk")
def test_compare_two_boards_with_rules_edits_and_exports(desk, server, boards, capsys):
    page = desk
    t0 = upload_pair(page, boards["unowifirev2v4"], boards["pro"])
    expect(page.get_by_test_id("board-A")).to_contain_text("3610 mm², 2 copper layers")
    expect(page.get_by_test_id("board-B")).to_contain_text("17.8 × 33.0 mm, 587 mm², 2 copper layers")
    expect(page.get_by_role("img", name=re.compile("^Board of design A"))).to_be_visible()
    expect(page.get_by_role("table", name="Inventory of design A")).to_contain_text("ATMEGA4809")
    run(page, "Compare", "^Undecided")
    seconds = time.perf_counter() - t0
    with capsys.disabled():
        print(f"\n[lca] two boards (120 and 26 parts), upload to verdict in the browser: {seconds:.2f} s")
    parts_b = page.get_by_role("table", name="Parts of design B")
    expect(parts_b.locator(".unmatched")).to_have_count(1)
    expect(parts_b.locator(".unmatched")).to_contain_text("Y1")
    # the explanation is sentences that name each design's parts (issue 22 item 7)
    missing = page.get_by_role("region", name="What is missing")
    expect(missing).to_contain_text("B's Y1 (16MHz, crystal) is not covered.")
    expect(missing).to_contain_text("It is the larger part against A's X801")
    # the undecided verdict is linked to the estimates beside it: what they suggest, why that is not a proof,
    # and the part that would settle it
    caveat = page.get_by_test_id("estimate-vs-verdict")
    expect(caveat).to_contain_text(re.compile(r"The estimates suggest A has the larger footprint \(A [\d.]+ kg CO2e"))
    expect(caveat).to_contain_text("That is not a proof")
    expect(caveat).to_contain_text("B's Y1 is not matched yet")
    shot(page, "lca-1-designs.png")
    # settle this with values: the part editor opens on B's Y1 with the asked value marked and focused
    missing.get_by_role("button", name="Settle B's Y1: give its known footprint (kg CO2e)").click()
    dialog = page.get_by_role("dialog", name="Edit Y1 of design B")
    expect(dialog.get_by_test_id("settle-needed")).to_contain_text("known footprint (kg CO2e)")
    expect(dialog.get_by_label("known footprint (kg CO2e) of Y1")).to_be_focused()
    dialog.get_by_role("button", name="Cancel").click()
    expect(dialog).to_be_hidden()

    # a rule that changes the verdict: the UNO's MCU against the Pro Micro's crystal (the crystals themselves are
    # no rule: B's is the larger body, so "=" or "≥" between them is left out, and the result says why)
    add_rule(page, ["U901"], ["Y1"], ">=", "an MCU against a crystal")
    add_rule(page, ["U701"], ["U2"], ">=", "not needed for the verdict")
    rules = page.get_by_role("table", name="Rule table")
    expect(rules.get_by_role("row")).to_have_count(2)
    expect(page.get_by_text("changed: press Update")).to_be_visible()
    run(page, "Update", "^A has the larger footprint")
    expect(parts_b.locator(".unmatched")).to_have_count(0)
    # each rule says whether the proof used it and, if not, why
    expect(rules.get_by_role("row").nth(0)).to_contain_text("used by the proof")
    expect(rules.get_by_role("row").nth(1)).to_contain_text("not used (")
    shot(page, "lca-2-comparison.png")

    # delete the rule that mattered: the verdict goes back
    rule_id = rules.get_by_role("row").first.locator("td").first.inner_text()
    page.get_by_role("button", name=f"Delete rule {rule_id}").click()
    expect(rules.get_by_role("row")).to_have_count(1)
    run(page, "Update", "^Undecided")

    # edit a part in its dialog: only the changed value becomes the user's; the inferred die area stays inferred
    page.get_by_role("button", name="Edit U701 of design A").click()
    dialog = page.get_by_role("dialog", name="Edit U701 of design A")
    expect(dialog).to_be_visible()
    expect(dialog.get_by_label("die area (mm²) of U701")).to_have_value("1.6875")
    dialog.get_by_label("process node (nm) of U701").fill("130")
    shot(page, "lca-2b-part-editor.png", full_page=False)
    dialog.get_by_role("button", name="Save U701").click()
    expect(dialog).to_be_hidden()
    inventory = page.get_by_role("table", name="Inventory of design A")
    row = inventory.get_by_role("row", name=re.compile(r"U701"))
    expect(row).to_contain_text("node_nm=130")
    expect(row).to_contain_text("die_area_mm2=1.6875*")
    expect(page.get_by_text("changed: press Update")).to_be_visible()

    # export: JSON with everything, and the PDF report (several pages: its first names the comparison)
    with page.expect_download() as dl:
        page.get_by_role("link", name="Export JSON").click()
    body = json.loads(open(dl.value.path()).read())
    assert body["comparison"]["rules"] and body["design_a"]["lci"] and body["comparison"]["result"]["verdict"]
    with page.expect_download() as dl:
        page.get_by_role("link", name="PDF report").click()
    pdf = pypdf.PdfReader(io.BytesIO(open(dl.value.path(), "rb").read()))
    assert "DeltaLCA comparison" in pdf.pages[0].extract_text()

    # the state lives on the server: a reload shows the same comparison
    page.reload()
    expect(page.get_by_role("table", name="Rule table").get_by_role("row")).to_have_count(1)
    expect(page.get_by_test_id("verdict")).to_contain_text("Undecided")
    page.get_by_role("heading", name="Absolute footprint estimate").scroll_into_view_if_needed()
    shot(page, "lca-3-footprint.png", full_page=False)
    # at 390 px the tables scroll inside their cards; the page itself does not scroll sideways
    page.set_viewport_size({"width": 390, "height": 844})
    expect(page.get_by_test_id("verdict")).to_be_visible()
    assert_no_sideways_scroll(page, "lca-4-phone.png")


def assert_no_sideways_scroll(page, screenshot: str) -> None:
    # (on failure: the elements that overflow without scrolling, widest content first)
    wide = page.evaluate("""() => [...document.querySelectorAll('body, body *')]
        .filter(e => e.scrollWidth > e.clientWidth + 1 && getComputedStyle(e).overflowX === 'visible').slice(0, 12)
        .map(e => e.tagName + '.' + e.className + ' ' + e.scrollWidth + '/' + e.clientWidth)""")
    shot(page, screenshot)
    assert page.evaluate("() => document.documentElement.scrollWidth") <= 390, wide


@both_modes("desk")
def test_the_case_study_pair_is_proved_through_the_ui_with_no_rule(desk, boards):
    page = desk
    upload_pair(page, boards["unowifirev2v4"], boards["arduino"])
    run(page, "Compare", r"^A has the larger footprint — all \d+ parts of B are covered\.$")
    expect(page.get_by_role("table", name="Rule table")).to_contain_text("No rules yet.")
    parts_b = page.get_by_role("table", name="Parts of design B")
    expect(parts_b.locator(".unmatched")).to_have_count(0)
    # each line says how it was matched: the Leonardo's shield sockets against the UNO's headers by their pins
    expect(parts_b.locator("[data-part=J3]")).to_contain_text("header pins at 2.54 mm")
    expect(parts_b.locator("[data-part=J6]")).to_contain_text("cancelled with SPI1")
    shot(page, "lca-4-case-study.png")


@both_modes("desk")
def test_a_grouped_rule_takes_the_whole_group_and_the_part_editor_works_on_a_phone(desk, boards):
    page = desk
    page.set_viewport_size({"width": 390, "height": 844})
    upload_pair(page, boards["esp32-c3-devkit-lipo"], boards["arduino"])
    run(page, "Compare", "^Undecided")
    # ticking a grouped line takes every part of it, and the page says how many
    group = page.get_by_role("checkbox", name="B: PPTC081LFBN-RC (J3, J4)")
    group.check()
    quantity = page.get_by_label("quantity of PPTC081LFBN-RC (B)")
    expect(quantity).to_have_value("2")
    expect(quantity.locator("option:checked")).to_have_text("all 2")
    expect(page.locator(".rule-quantity")).to_contain_text("of 2")
    page.get_by_role("checkbox", name=re.compile(r"^A: .*\bESP-PROG1\b|^A: ESP-PROG1$")).check()
    page.get_by_label("Comparator").select_option(">=")
    page.get_by_label("Rule note").fill("a 2 x 5 header against two 1 x 8 sockets")
    page.get_by_role("button", name="Add rule").click()
    rules = page.get_by_role("table", name="Rule table")
    expect(rules).to_contain_text("2 × PPTC081LFBN-RC")
    run(page, "Update", "^Undecided")
    expect(rules).to_contain_text("2 × PPTC081LFBN-RC (J3, J4)")
    parts_b = page.get_by_role("table", name="Parts of design B")
    # the rule took both sockets, and the result says why it was left out: each of them is the larger body
    expect(rules).to_contain_text("not used (contradicts a heuristic)")
    for ref in ("J3", "J4"):
        expect(rules).to_contain_text(f"B's {ref}'s body")

    # the part editor is a dialog whose Save is on screen at 390 px; a class is edited like any other value
    page.get_by_role("button", name="Edit Y1 of design B").click()
    dialog = page.get_by_role("dialog", name="Edit Y1 of design B")
    expect(dialog.get_by_role("button", name="Save Y1")).to_be_in_viewport()
    dialog.get_by_label("class of Y1").select_option("mechanical")
    shot(page, "lca-5-part-editor-phone.png", full_page=False)
    dialog.get_by_role("button", name="Save Y1").click()
    expect(dialog).to_be_hidden()
    row = page.get_by_role("table", name="Inventory of design B").get_by_role("row", name=re.compile(r"\bY1\b"))
    expect(row).to_contain_text("(left out)")
    expect(page.get_by_text("changed: press Update")).to_be_visible()
    run(page, "Update", "^Undecided")
    expect(parts_b.locator("[data-part=Y1]")).to_have_count(0)
    assert_no_sideways_scroll(page, "lca-6-phone-rules.png")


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
