"""Issue 36: a first-time user's hub, the API docs and a mistyped address, in Chromium at 1280 and 390 px — axe-core
finds no violation on any of them, the docs render the OpenAPI 3.1 document, and an unknown page links home."""

import json
import re
import urllib.request

import pytest
from playwright.sync_api import expect

from tests.browser.axe import run_axe, summary
from tests.browser.conftest import _page
from tests.conftest import REPO

pytestmark = pytest.mark.browser

SCREENSHOTS = REPO / "docs" / "screenshots"
WIDTHS = {1280: {"width": 1280, "height": 800}, 390: {"width": 390, "height": 844}}
TOOL_NAMES = ["DeltaLCA", "Knit templates", "FabHacks", "ScrapPack"]


def _document(server) -> dict:
    with urllib.request.urlopen(server.url + "/api/openapi.json", timeout=30) as resp:
        return json.load(resp)


@pytest.mark.parametrize("width", WIDTHS)
def test_the_hub_says_what_each_tool_needs_and_axe_finds_nothing(browser, server, width):
    with _page(browser, server, viewport=WIDTHS[width]) as page:
        page.goto("/")
        main = page.get_by_role("main")
        expect(page.get_by_role("status")).to_contain_text("ready")
        # one line per tool on what the user brings, in the card that links to the tool
        needs = {"DeltaLCA": ".brd", "Knit templates": "STL", "FabHacks": "gallery", "ScrapPack": "square"}
        for name, word in needs.items():
            link = main.get_by_role("link", name=name, exact=True)
            expect(link).to_have_attribute("href", re.compile(r"^/(lca|knit|hacks|scraps)/$"))
            card = main.get_by_role("listitem").filter(has=page.get_by_role("link", name=name, exact=True))
            expect(card.get_by_test_id("tool-needs")).to_contain_text("You bring:")
            expect(card.get_by_test_id("tool-needs")).to_contain_text(word)
        # no card is wider than the screen (at 390 px the grid is one column)
        assert page.evaluate("document.documentElement.scrollWidth") <= width
        violations = run_axe(page, f"hub at {width} px")
        SCREENSHOTS.joinpath("hub").mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SCREENSHOTS / "hub" / f"hub-{width}.png"), full_page=True)
        assert violations == [], summary(violations)


def test_keyboard_focus_is_drawn_at_least_2_px_wide(browser, server):
    with _page(browser, server, viewport=WIDTHS[1280]) as page:
        page.goto("/")
        expect(page.get_by_role("status")).to_contain_text("ready")
        seen = []
        for _ in range(7):  # the header's five links, then the tool cards
            page.keyboard.press("Tab")
            seen.append(page.evaluate("""() => {
                const el = document.activeElement, s = getComputedStyle(el)
                return { text: el.textContent.trim().slice(0, 30), style: s.outlineStyle,
                         width: parseFloat(s.outlineWidth), card: el.closest('.tool-card') !== null }
            }"""))
        assert all(s["style"] == "solid" and s["width"] >= 2 for s in seen), seen
        assert [s["text"] for s in seen if s["card"]] == ["DeltaLCA", "Knit templates"], seen
        page.screenshot(path=str(SCREENSHOTS / "hub" / "hub-keyboard-focus-1280.png"))


@pytest.mark.parametrize("width", WIDTHS)
def test_api_docs_render_the_openapi_document_and_list_every_path(browser, server, width):
    paths = set(_document(server)["paths"])
    assert len(paths) > 20  # the document itself: every tool's resources
    with _page(browser, server, viewport=WIDTHS[width]) as page:
        page.goto("/api/docs")
        expect(page.get_by_role("heading", name=re.compile("^ecofab"))).to_be_visible()
        expect(page.locator(".opblock").first).to_be_visible()
        expect(page.get_by_text("Unable to render this definition")).to_have_count(0)
        shown = set(page.locator(".opblock-summary-path").evaluate_all(
            "els => els.map((e) => e.getAttribute('data-path'))"))
        assert shown == paths
        # an operation opens with its parameters and responses
        page.locator(".opblock-summary-path[data-path='/api/health']").first.click()
        expect(page.locator(".opblock.is-open .responses-wrapper").first).to_be_visible()
        page.locator(".opblock-summary-path[data-path='/api/health']").first.click()
        violations = run_axe(page, f"/api/docs at {width} px")
        SCREENSHOTS.joinpath("api-docs").mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SCREENSHOTS / "api-docs" / f"api-docs-{width}.png"))
        assert violations == [], summary(violations)


@pytest.mark.parametrize("width", WIDTHS)
def test_an_unknown_address_in_a_browser_is_a_page_with_a_link_home(browser, server, width):
    with _page(browser, server, viewport=WIDTHS[width]) as page:
        resp = page.goto("/nonexistent")
        assert resp.status == 404 and resp.headers["content-type"].startswith("text/html")
        expect(page.get_by_role("heading", level=1)).to_have_text("There is no page here")
        violations = run_axe(page, f"/nonexistent at {width} px")
        SCREENSHOTS.joinpath("hub").mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SCREENSHOTS / "hub" / f"not-found-{width}.png"))
        assert violations == [], summary(violations)
        page.get_by_role("link", name=re.compile("home page")).click()
        expect(page).to_have_url(server.url + "/")
        expect(page.get_by_role("heading", name="Make things with less waste")).to_be_visible()
        # while the API's own answer to a script stays problem+json
        api = page.request.get("/api/nonexistent")
        assert api.status == 404 and api.headers["content-type"] == "application/problem+json"
