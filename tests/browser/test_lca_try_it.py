"""Issue 36, "nothing to try": a newcomer on DeltaLCA with no board file of their own presses "Try it with two
sample boards" on a server with a fresh data dir, and the page uploads the two boards it ships, compares them and
shows the verdict — the same verdict the CLI gives for the fixture boards the samples were copied from."""

from __future__ import annotations

import gzip
import subprocess
import sys

import pytest
from playwright.sync_api import expect

from tests.browser.conftest import _page
from tests.conftest import FIXTURES, REPO, LiveServer

pytestmark = pytest.mark.browser

SAMPLES = ("arduino_UNOWiFiREV2V4.0.brd", "arduino_MKRFox1200V2.0.brd")  # design A, design B


@pytest.fixture(scope="module")
def fresh_server(tmp_path_factory):
    """A server with nothing in it: no design nor comparison for the page to reopen."""
    s = LiveServer(tmp_path_factory.mktemp("lca-try-it") / "var", workers=1)
    yield s
    s.stop()


def test_the_shipped_samples_are_the_cited_fixture_boards():
    for name in SAMPLES:
        shipped = (REPO / "frontend" / "src" / "lca" / "samples" / name).read_bytes()
        assert shipped == gzip.decompress((FIXTURES / "pcb" / f"{name}.gz").read_bytes()), name


def test_try_it_uploads_two_sample_boards_and_shows_their_verdict(browser, fresh_server, tmp_path):
    for name in SAMPLES:
        (tmp_path / name).write_bytes(gzip.decompress((FIXTURES / "pcb" / f"{name}.gz").read_bytes()))
    cli = subprocess.run(
        [sys.executable, "-m", "ecofab.cli", "lca", "compare", *(str(tmp_path / n) for n in SAMPLES)],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )
    assert cli.returncode == 0, cli.stderr
    expected = cli.stdout.splitlines()[1]  # line 1 names A and B; line 2 is the verdict's sentence
    # the pair is the paper's kind of case: the full-size UNO WiFi Rev2 outweighs the MKR FOX 1200 with no rule
    assert expected.startswith("A has the larger footprint"), expected

    with _page(browser, fresh_server, viewport={"width": 1280, "height": 800}) as page:
        page.goto("/lca/")
        page.get_by_role("button", name="Try it with two sample boards").click()
        expect(page.get_by_role("heading", name="Design A: arduino_UNOWiFiREV2V4.0")).to_be_visible()
        expect(page.get_by_role("heading", name="Design B: arduino_MKRFox1200V2.0")).to_be_visible()
        expect(page.get_by_role("table", name="Inventory of design A")).to_be_visible()
        expect(page.get_by_role("table", name="Inventory of design B")).to_be_visible()
        # compared with no further click: the job runs and its verdict is shown
        done = page.get_by_role("region", name="Job progress").get_by_text("Done", exact=True)
        expect(done).to_be_visible(timeout=120_000)
        expect(page.get_by_test_id("verdict")).to_have_text(expected, timeout=60_000)
        # the offer is gone once there are designs
        expect(page.get_by_role("button", name="Try it with two sample boards")).to_have_count(0)
        # and the comparison is the server's: a reload reopens it
        page.reload()
        expect(page.get_by_test_id("verdict")).to_have_text(expected, timeout=60_000)
