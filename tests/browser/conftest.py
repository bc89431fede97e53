"""Headless Chromium (Debian's /usr/bin/chromium) driven by Playwright against a live ``ecofab serve``."""

import os
import shutil
from contextlib import contextmanager

import pytest
from playwright.sync_api import expect

from tests.conftest import REPO, LiveServer, require_or_skip

CHROMIUM = os.environ.get("ECOFAB_CHROMIUM", "/usr/bin/chromium")
ARGS = ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--disable-background-networking",
        "--disable-component-update", "--no-first-run", "--disable-sync", "--disable-quic"]


# the pages are checked on a shared, busy machine (and beside the backend suite): a check waits for what a person
# would see for up to 30 s instead of Playwright's 5 s; never a pass condition, only how long to keep looking
expect.set_options(timeout=30_000)


@pytest.fixture(scope="session")
def browser():
    if not shutil.which(CHROMIUM):
        require_or_skip(f"no Chromium at {CHROMIUM}: apt-get install -y chromium (make test does this as root)",
                        "ECOFAB_REQUIRE_BROWSER")
    if not (REPO / "frontend" / "dist" / "index.html").is_file():
        require_or_skip("the frontend is not built: run make build", "ECOFAB_REQUIRE_BROWSER")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, headless=True, args=ARGS)
        yield b
        b.close()


@pytest.fixture(scope="session")
def server(tmp_path_factory):
    s = LiveServer(tmp_path_factory.mktemp("browser") / "var", workers=2)
    yield s
    s.stop()


@contextmanager
def _page(browser, server, **options):
    """A page in a fresh browser context; any JavaScript error on it fails the test."""
    context = browser.new_context(base_url=server.url, **options)
    context.set_default_timeout(60_000)  # clicks and waits on a busy machine (Playwright's own default is 30 s)
    pg = context.new_page()
    errors: list[str] = []
    pg.on("pageerror", lambda e: errors.append(str(e)))
    # the pages must keep to the server's Content-Security-Policy: a refused script, style or image is a failure
    pg.on("console", lambda m: errors.append(m.text) if m.type == "error" and "Content Security Policy" in m.text
          else None)
    try:
        yield pg
    finally:
        context.close()
    assert errors == [], f"JavaScript errors or Content-Security-Policy violations on the page: {errors}"


#: the accounts-mode server's users (issue 23): the first admin from ECOFAB_ADMIN_PASSWORD, and one more
ADMIN_PASSWORD = "correct horse battery"
BOB_PASSWORD = "another long password"
CAROL_PASSWORD = "a third long password"  # carol's is changed by a test: the others sign in as bob


@pytest.fixture(scope="session")
def accounts_server(tmp_path_factory):
    """``ecofab serve`` in accounts mode: users sign in and see only their own things."""
    import subprocess
    import sys

    data = tmp_path_factory.mktemp("accounts") / "var"
    s = LiveServer(data, workers=1, ECOFAB_MODE="accounts", ECOFAB_ADMIN_PASSWORD=ADMIN_PASSWORD)
    env = {k: v for k, v in os.environ.items() if not k.startswith("ECOFAB_")}
    for name, password in (("bob", BOB_PASSWORD), ("carol", CAROL_PASSWORD)):
        added = subprocess.run([sys.executable, "-m", "ecofab.cli", "users", "add", name, "--password-stdin"],
                               input=password + "\n", capture_output=True, text=True, timeout=60,
                               env={**env, "ECOFAB_DATA_DIR": str(data)})
        assert added.returncode == 0, added.stderr
    yield s
    s.stop()


def _mode_of(request) -> str:
    """"accounts" when this fixture, or (for a second page a test opens itself) the test, runs in accounts mode."""
    if hasattr(request, "param"):
        return request.param
    callspec = getattr(request.node, "callspec", None)
    return "accounts" if callspec is not None and "accounts" in callspec.params.values() else "local"


@contextmanager
def mode_page(browser, request, **options):
    """A page on the local-mode server; parametrized indirectly with "accounts", on the accounts-mode server,
    signed in first as a person would (the form), so one test runs in both modes (issue 23)."""
    mode = _mode_of(request)
    srv = request.getfixturevalue("server" if mode == "local" else "accounts_server")
    with _page(browser, srv, **options) as pg:
        if mode == "accounts":
            pg.goto("/")
            pg.get_by_label("Name").fill("bob")
            pg.get_by_label("Password").fill(BOB_PASSWORD)
            pg.get_by_role("button", name="Sign in").click()
            expect(pg.get_by_test_id("account")).to_contain_text("Signed in as bob")
        yield pg


#: run a browser test in local mode and in accounts mode: ``@both_modes("desk")`` on a test taking that fixture
def both_modes(fixture: str = "page"):
    return pytest.mark.parametrize(fixture, ["local", "accounts"], indirect=True)


@pytest.fixture
def page(browser, request):
    with mode_page(browser, request, viewport={"width": 1200, "height": 900}) as pg:
        yield pg


@pytest.fixture
def desk(browser, request):
    """A 1280×800 page (the laptop size the issues name) that accepts downloads."""
    with mode_page(browser, request, viewport={"width": 1280, "height": 800}, accept_downloads=True) as pg:
        yield pg


ARTIFACTS = REPO / os.environ.get("ECOFAB_ARTIFACTS_DIR", "test-artifacts/browser")


def shot(page, name: str, full_page: bool = True) -> None:
    """Save a screenshot for reviewers under ``ARTIFACTS``."""
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(ARTIFACTS / name), full_page=full_page)
