"""DeltaLCA in real Chromium (issue 37): an undecided verdict is settled from the verdict itself — its "settle
this" opens the rule editor with B's pool of passives ticked — and the verdict changes; the counts are explained;
the matching view reads at 1280 and at 390 px (each part's "matched by" sentence full width, no sideways scroll);
the tolerance is the server's until changed; where to cut is on the page; the PDF downloads.

The pair: OLIMEX ESP32-C3-DevKit-Lipo Rev C (A) against Rev A (B), two revisions of one board whose proof A > B
leaves only B's pooled passives open (tests/fixtures/README.md)."""

import gzip
import io
import re

import pypdf
import pytest
from playwright.sync_api import expect

from tests.browser.conftest import shot
from tests.browser.test_lca_app import assert_no_sideways_scroll, run
from tests.conftest import FIXTURES

pytestmark = pytest.mark.browser
PCB = FIXTURES / "pcb"


@pytest.fixture
def revisions(tmp_path):
    out = []
    for path in (PCB / "browser" / "olimex_ESP32-C3-DevKit-Lipo_Rev_C.kicad_pcb.gz",
                 PCB / "olimex_ESP32-C3-DevKit-Lipo_Rev_A.kicad_pcb.gz"):
        target = tmp_path / path.name.removesuffix(".gz")
        target.write_bytes(gzip.decompress(path.read_bytes()))
        out.append(str(target))
    return out


def why_width(page, side: str) -> float:
    """The width of the first part's "matched by" sentence in the matching view (px)."""
    table = page.get_by_role("table", name=f"Parts of design {side}")
    return table.locator("[data-part]:not([hidden]) .why").first.evaluate("e => e.getBoundingClientRect().width")


def test_settle_bs_pool_from_the_verdict_and_the_verdict_changes(desk, revisions):
    page = desk
    page.goto("/lca/")
    page.get_by_label(re.compile("Drop or choose design A")).set_input_files(revisions[0])
    page.get_by_label(re.compile("Drop or choose design B")).set_input_files(revisions[1])
    inventory_b = page.get_by_role("table", name="Inventory of design B")
    expect(inventory_b).to_be_visible(timeout=60_000)
    # a new comparison takes the server's tolerance: the field is empty until the server has answered
    expect(page.get_by_label("Size tolerance")).to_have_value("")
    run(page, "Compare", "^Undecided")
    expect(page.get_by_label("Size tolerance")).not_to_have_value("")
    server_default = float(page.get_by_label("Size tolerance").input_value())
    assert 0 < server_default <= 0.5

    # the counts explained: B's sentence starts from its inventory, the rows of its inventory table on the page
    rows_b = inventory_b.locator("tbody tr").count()
    expect(page.get_by_test_id("counts-b")).to_contain_text(f"B: {rows_b} parts in the inventory")
    expect(page.get_by_test_id("counts-b")).to_contain_text("passives pooled as one NonICs part")
    expect(page.get_by_test_id("counts-b")).to_contain_text("cancelled as identical")

    # the one part left open is B's pool; the rule editor offers the pools on both sides
    missing = page.get_by_role("region", name="What is missing")
    expect(missing).to_contain_text("B's NonICs")
    parts_b = page.get_by_role("table", name="Parts of design B")
    expect(parts_b.locator(".unmatched")).to_have_count(1)
    expect(parts_b.locator(".unmatched")).to_have_attribute("data-part", "NonICs")
    expect(page.get_by_role("checkbox", name="A: NonICs", exact=True)).to_be_visible()
    # the matching view's sentences are full width at 1280 (three columns squeezed them to ~90 px)
    assert why_width(page, "B") > 800, why_width(page, "B")
    shot(page, "lca-settle-1-undecided.png")

    # settle this: the rule editor, B's pool ticked, A's parts to pick from, A ≥ B chosen
    missing.get_by_role("button", name="Settle B's NonICs with a rule against A's parts").click()
    expect(page.get_by_test_id("rule-settling")).to_contain_text("B's NonICs is ticked")
    expect(page.get_by_role("checkbox", name="B: NonICs", exact=True)).to_be_checked()
    expect(page.get_by_label("Comparator")).to_have_value(">=")
    focused = page.evaluate("() => document.activeElement.closest('fieldset')?.querySelector('legend')?.textContent")
    assert focused == "Parts of A", focused
    shot(page, "lca-settle-2-rule-editor.png", full_page=False)
    page.get_by_role("checkbox", name="A: NonICs", exact=True).check()
    page.get_by_label("Rule note").fill("Rev C keeps every passive of Rev A and adds its own")
    page.get_by_role("button", name="Add rule").click()
    rules = page.get_by_role("table", name="Rule table")
    expect(rules).to_contain_text("NonICs ≥ NonICs")
    expect(rules).to_contain_text("not run yet")

    run(page, "Update", "^A has the larger footprint")
    expect(parts_b.locator(".unmatched")).to_have_count(0)
    expect(rules).to_contain_text("used by the proof")
    expect(page.get_by_role("region", name="What is missing")).to_have_count(0)

    # where to cut: each board's top parts with share and interval, and the swaps table
    cut = page.get_by_role("region", name="Where to cut")
    top_a = cut.get_by_role("table", name="Top parts of design A")
    expect(top_a.locator("tbody tr").first).to_contain_text("%")
    assert 1 <= top_a.locator("tbody tr").count() <= 5
    expect(cut.get_by_role("table", name="Swaps")).to_be_visible()
    shot(page, "lca-settle-3-decided.png")

    # the tolerance is the comparison's: a tighter one is sent with the next run and the result says it
    page.get_by_label("Size tolerance").fill("0.05")
    run(page, "Update", ".")
    expect(page.get_by_text(re.compile(r"size tolerance 5 %"))).to_be_visible()
    page.reload()
    expect(page.get_by_label("Size tolerance")).to_have_value("0.05")

    # the PDF downloads and names the verdict on page 1
    with page.expect_download() as dl:
        page.get_by_role("link", name="PDF report").click()
    pdf = pypdf.PdfReader(io.BytesIO(open(dl.value.path(), "rb").read()))
    first = pdf.pages[0].extract_text()
    assert "DeltaLCA comparison" in first

    # at 390 px: stacked, the sentences full width, nothing scrolls sideways
    page.set_viewport_size({"width": 390, "height": 844})
    expect(page.get_by_test_id("verdict")).to_be_visible()
    assert why_width(page, "B") > 300, why_width(page, "B")
    assert_no_sideways_scroll(page, "lca-settle-4-phone.png")


def test_a_boms_board_size_is_editable_after_upload(desk, tmp_path):
    page = desk
    page.goto("/lca/")
    bom = tmp_path / "sensor-bom.csv"
    bom.write_text("Reference,Value,Footprint,MPN\nR1,10k,R_0402,\nU1,BME280,LGA-8,BME280\n")
    page.get_by_label("Board width (mm) of design A").fill("25")
    page.get_by_label("Board height (mm) of design A").fill("20")
    page.get_by_label(re.compile("Drop or choose design A")).set_input_files(str(bom))
    board = page.get_by_test_id("board-A")
    expect(board).to_contain_text("500 mm², 2 copper layers")
    page.get_by_role("button", name="Edit the board of design A").click()
    page.get_by_label("Board width (mm) of design A, after upload").fill("50")
    page.get_by_label("Copper layers of design A, after upload").fill("4")
    page.get_by_role("button", name="Save board").click()
    # 50 × 20 mm = 1000 mm², and the layers as given
    expect(board).to_contain_text("50.0 × 20.0 mm, 1000 mm², 4 copper layers")
