"""What a person does first: open the hub, go to each tool, run a job and watch it finish."""

import re

import pytest
from playwright.sync_api import expect

from tests.browser.conftest import ARTIFACTS, both_modes
from tests.conftest import FIXTURES

pytestmark = pytest.mark.browser

TOOLS = [("lca", "DeltaLCA"), ("knit", "Knit templates"), ("hacks", "FabHacks"), ("scraps", "ScrapPack")]


BOTH_MODES = both_modes("page")


@BOTH_MODES
def test_hub_links_every_tool_and_shows_the_workers(page):
    page.goto("/")
    expect(page.get_by_role("heading", name="Make things with less waste")).to_be_visible()
    for _, name in TOOLS:
        expect(page.get_by_role("main").get_by_role("link", name=name)).to_be_visible()
    expect(page.get_by_role("status")).to_contain_text(re.compile(r"service ok, [12] workers? ready"))
    # the footer of every page says who can reach what is stored (issue 23)
    expect(page.get_by_test_id("server-mode")).to_contain_text(re.compile(
        "Local mode: one user on this computer, no sign-in|Accounts mode: each user sees only their own designs"))


@BOTH_MODES
@pytest.mark.parametrize("tool,name", TOOLS)
def test_each_tool_page_opens_on_the_tool_without_developer_scaffolding(page, tool, name):
    page.goto("/")
    page.get_by_role("main").get_by_role("link", name=name).click()
    expect(page).to_have_url(re.compile(f"/{tool}/$"))
    expect(page.get_by_role("heading", level=1)).to_have_text(name)
    main = page.get_by_role("main")
    expect(main).not_to_contain_text("Run demo job")
    expect(main).not_to_contain_text("Upload check")
    expect(main).not_to_contain_text("Until this tool")
    expect(main).not_to_contain_text("Job kinds")
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / f"page-{tool}.png"), full_page=True)


@BOTH_MODES
@pytest.mark.parametrize("tool,name", TOOLS)
def test_in_developer_mode_each_tool_page_runs_the_demo_job_to_100_percent(page, tool, name):
    # the browser tests' server runs with ECOFAB_DEBUG=1; the panel shows when the address asks for it
    page.goto(f"/{tool}/?debug=1")
    expect(page.get_by_role("heading", level=1)).to_have_text(name)
    expect(page.get_by_role("region", name="Tool status").get_by_role("status")).to_contain_text("service is up")

    page.get_by_role("button", name="Run demo job").click()
    bar = page.get_by_role("progressbar", name="Job progress")
    expect(bar).to_be_visible()
    expect(bar).to_have_attribute("aria-valuenow", "100", timeout=60_000)
    expect(page.get_by_text(re.compile(r"There are 25,997 primes below 300,000"))).to_be_visible()


def test_progress_moves_through_intermediate_values(page):
    page.goto("/knit/?debug=1")
    page.get_by_label("Count primes below").fill("2000000")
    # Record every value the bar shows from inside the page (a MutationObserver sees each render), so
    # the check does not depend on how often a busy machine lets the test poll.
    page.evaluate(
        """() => {
          window.__progressSeen = [];
          const note = (el) => {
            const v = el.getAttribute('aria-valuenow');
            if (v !== null) window.__progressSeen.push(Number(v));
          };
          new MutationObserver((records) => {
            for (const r of records) {
              const nodes = r.type === 'attributes' ? [r.target] : [...r.addedNodes].filter((n) => n.nodeType === 1);
              for (const n of nodes) {
                if (n.matches && n.matches('[role=progressbar]')) note(n);
                if (n.querySelectorAll) n.querySelectorAll('[role=progressbar]').forEach(note);
              }
            }
          }).observe(document.body,
                     { subtree: true, childList: true, attributes: true, attributeFilter: ['aria-valuenow'] });
        }"""
    )
    page.get_by_role("button", name="Run demo job").click()
    bar = page.get_by_role("progressbar", name="Job progress")
    expect(bar).to_have_attribute("aria-valuenow", "100", timeout=120_000)
    seen = set(page.evaluate("() => window.__progressSeen"))
    assert 100 in seen and any(0 < v < 100 for v in seen), sorted(seen)


def test_a_running_job_can_be_cancelled_from_the_page(page):
    page.goto("/hacks/?debug=1")
    page.get_by_label("Count primes below").fill("50000000")
    page.get_by_role("button", name="Run demo job").click()
    expect(page.get_by_text("Running")).to_be_visible(timeout=60_000)
    page.get_by_role("button", name="Cancel").click()
    expect(page.get_by_text("Cancelled", exact=True)).to_be_visible(timeout=60_000)


def test_invalid_input_shows_the_servers_explanation(page):
    page.goto("/scraps/?debug=1")
    page.get_by_label("Count primes below").fill("1")
    page.get_by_role("button", name="Run demo job").click()
    alert = page.get_by_role("alert")
    expect(alert).to_contain_text("not valid")
    expect(alert).to_contain_text("params.limit: Must be greater than or equal to 2")


def test_upload_widget_stores_a_file_and_refuses_a_wrong_type(page, tmp_path):
    page.goto("/lca/?debug=1")
    page.get_by_label(re.compile("Drop a file")).set_input_files(str(FIXTURES / "tiny.png"))
    expect(page.get_by_text(re.compile(r"stored \(0\.\d KiB\)"))).to_be_visible()
    bad = tmp_path / "notes.exe"
    bad.write_bytes(b"MZ")
    page.get_by_label(re.compile("Drop a file")).set_input_files(str(bad))
    expect(page.get_by_role("alert")).to_contain_text("not accepted")
