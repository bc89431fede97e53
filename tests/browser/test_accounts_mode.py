"""The pages in accounts mode (issue 23): a person signs in first, works with a tool, and sees only their own
things; wrong passwords, sign-out and a password change as they look in the page."""

import gzip
import re

import pytest
from playwright.sync_api import expect

from tests.browser.conftest import ADMIN_PASSWORD, BOB_PASSWORD, CAROL_PASSWORD, shot
from tests.conftest import FIXTURES

pytestmark = pytest.mark.browser
@pytest.fixture
def visitor(browser, accounts_server):
    from tests.browser.conftest import _page

    with _page(browser, accounts_server, viewport={"width": 1280, "height": 800}) as pg:
        yield pg


def sign_in(page, name, password):
    page.get_by_label("Name").fill(name)
    page.get_by_label("Password").fill(password)
    page.get_by_role("button", name="Sign in").click()


def test_sign_in_first_then_work_and_see_only_your_own_designs(visitor, tmp_path):
    page = visitor
    page.goto("/lca/")
    expect(page.get_by_role("heading", name="Sign in")).to_be_visible()
    expect(page.get_by_test_id("server-mode")).to_contain_text("Accounts mode")
    sign_in(page, "admin", "not the password")
    expect(page.get_by_role("alert")).to_contain_text("do not match")
    shot(page, "accounts-1-sign-in.png")
    sign_in(page, "admin", ADMIN_PASSWORD)
    expect(page.get_by_test_id("account")).to_contain_text("Signed in as admin (admin)")
    board = tmp_path / "arduino_IoT_temp_sensor.brd"
    board.write_bytes(gzip.decompress((FIXTURES / "pcb" / "arduino_IoT_temp_sensor.brd.gz").read_bytes()))
    page.get_by_label(re.compile("Drop or choose design A")).set_input_files(str(board))
    expect(page.get_by_role("table", name="Inventory of design A")).to_contain_text("NRF52832")
    shot(page, "accounts-2-working.png")
    page.get_by_role("button", name="Sign out").click()
    expect(page.get_by_role("heading", name="Sign in")).to_be_visible()

    # another user: the admin's design is not theirs to see
    sign_in(page, "bob", BOB_PASSWORD)
    expect(page.get_by_test_id("account")).to_contain_text("Signed in as bob")
    listed = page.evaluate("() => fetch('/api/lca/designs').then(r => r.json())")
    assert listed == []
    expect(page.get_by_role("table", name="Inventory of design A")).to_have_count(0)


def test_a_password_change_in_the_page(visitor):
    page = visitor
    page.goto("/scraps/")
    sign_in(page, "carol", CAROL_PASSWORD)
    page.get_by_test_id("account").get_by_role("button", name="Change password").click()
    form = page.get_by_role("form", name="Change your password")
    form.get_by_label("Current password").fill(CAROL_PASSWORD)
    form.get_by_label(re.compile("New password")).fill("short")
    form.get_by_role("button", name="Change password").click()
    expect(form.get_by_role("alert")).to_contain_text("10–256 characters")
    form.get_by_label(re.compile("New password")).fill(CAROL_PASSWORD + " 2")
    form.get_by_role("button", name="Change password").click()
    expect(form.get_by_role("status")).to_contain_text("Your password is changed")
    # the page keeps working in this session; after signing out the old password is refused, the new one works
    page.get_by_role("button", name="Sign out").click()
    sign_in(page, "carol", CAROL_PASSWORD)
    expect(page.get_by_role("alert")).to_contain_text("do not match")
    sign_in(page, "carol", CAROL_PASSWORD + " 2")
    expect(page.get_by_test_id("account")).to_contain_text("Signed in as carol")


def test_signing_out_leaves_nothing_of_yours_for_the_next_person_in_this_browser(visitor):
    page = visitor
    page.goto("/hacks/")
    sign_in(page, "bob", BOB_PASSWORD)
    page.get_by_role("button", name="Start on this rod").click()
    # the scene draws bob's rod (the primitives' handles show only while connecting: the drawn parts are the sign)
    expect(page.locator('[data-testid=workspace][data-parts~="rod"]')).to_have_count(1)
    # the page keeps bob's unsaved fixture in this browser while he works
    page.wait_for_function("() => localStorage.getItem('ecofab.hacks.draft') !== null")
    page.get_by_role("button", name="Sign out").click()
    assert page.evaluate("() => Object.keys(localStorage).filter(k => k.startsWith('ecofab.'))") == []
    sign_in(page, "admin", ADMIN_PASSWORD)
    expect(page.get_by_test_id("account")).to_contain_text("Signed in as admin")
    expect(page.get_by_role("button", name="Start on this rod")).to_be_visible()  # an empty scene, not bob's
    expect(page.locator('[data-testid=workspace][data-parts~="rod"]')).to_have_count(0)
