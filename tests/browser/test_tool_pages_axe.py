"""Issue 36: axe-core finds no violation on the first screen of each tool page — /lca/, /knit/, /hacks/ and
/scraps/ — at 1280×800 and 390×844, nor on FabHacks once a gallery program (the demo) is solved. Each run prints
its screen's results (tests/browser/axe.py), so the test output holds the axe results per screen."""

from __future__ import annotations

import re

import pytest
from playwright.sync_api import expect

from ecofab.hacks.limits import SOLVE_TIME_LIMIT_S
from tests.browser.axe import run_axe, summary
from tests.browser.conftest import _page
from tests.conftest import LiveServer

pytestmark = pytest.mark.browser

WIDTHS = {1280: {"width": 1280, "height": 800}, 390: {"width": 390, "height": 844}}
SOLVE_WAIT_MS = (SOLVE_TIME_LIMIT_S + 30) * 1000  # bounded by the solve job's own limit, never a pass condition

#: what each page shows once its first screen is drawn (loaded from the server, not the bare shell)
FIRST_SCREEN = {
    "lca": lambda page: page.get_by_label(re.compile("Drop or choose design A")),
    "knit": lambda page: page.get_by_role("list", name="Composition rules").get_by_role("button").first,
    "hacks": lambda page: page.get_by_label("Open from the gallery").locator("option[value=demo]"),
    "scraps": lambda page: page.get_by_label("New set name"),
}


@pytest.fixture(scope="module")
def newcomer_server(tmp_path_factory):
    """A server with a fresh data dir: the first screen a newcomer sees. On the suite's shared server DeltaLCA
    reopens the designs an earlier test left (its tables are a later screen, not yet covered: issue 36)."""
    s = LiveServer(tmp_path_factory.mktemp("axe-first-screens") / "var", workers=1)
    yield s
    s.stop()


def _first_screen(page, tool: str) -> None:
    page.goto(f"/{tool}/")
    page.evaluate("localStorage.clear()")  # a newcomer's page, not one a test before left a design in
    page.reload()
    shown = FIRST_SCREEN[tool](page)
    if tool == "hacks":
        expect(shown).to_be_attached()
    else:
        expect(shown).to_be_visible()
    expect(page.get_by_role("main")).to_be_visible()


@pytest.mark.parametrize("width", WIDTHS)
@pytest.mark.parametrize("tool", FIRST_SCREEN)
def test_the_first_screen_of_each_tool_has_no_axe_violation(browser, newcomer_server, tool, width):
    with _page(browser, newcomer_server, viewport=WIDTHS[width]) as page:
        _first_screen(page, tool)
        violations = run_axe(page, f"{tool} first screen at {width} px")
        assert violations == [], summary(violations)


@pytest.mark.parametrize("width", WIDTHS)
def test_hacks_with_the_demo_solved_has_no_axe_violation(browser, newcomer_server, width):
    with _page(browser, newcomer_server, viewport=WIDTHS[width]) as page:
        _first_screen(page, "hacks")
        page.get_by_label("Open from the gallery").select_option("demo")
        # the demo's verdict for this program (not a dimmed one of an earlier version), or the solve's error
        page.wait_for_function(
            """() => document.querySelector('.hacks-solve [role=alert]')
                 || document.querySelector('[data-testid=verdict][data-current=true]')""",
            timeout=SOLVE_WAIT_MS,
        )
        failed = page.locator(".hacks-solve [role=alert]")
        assert failed.count() == 0, f"the solve failed: {failed.all_inner_texts()}"
        page.wait_for_selector('[data-testid=workspace][data-parts~="PART_hanger"]', timeout=SOLVE_WAIT_MS)
        violations = run_axe(page, f"hacks with the demo solved at {width} px")
        assert violations == [], summary(violations)
