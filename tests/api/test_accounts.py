"""Accounts mode (issue 23): sign-in with hashed passwords, session cookies with a CSRF token, personal API
tokens, login rate limits, the admin role for the shared factor database, and every stored thing scoped to its
owner — user B gets exactly what a made-up id gets (never the thing) for each of user A's resources through
every path of the OpenAPI document."""

import hashlib
import io
import re
import time
import uuid
from pathlib import Path

import pytest

from ecofab import users
from ecofab.app import create_app
from ecofab.config import load_settings
from ecofab.errors import Conflict, NotFound, ValidationFailed
from ecofab.runtime import build_runtime
from ecofab.store.migrate import upgrade
from ecofab.store.owner import SYSTEM
from tests.conftest import make_settings
from tests.lca.helpers import IOT, PRO_MICRO, board_bytes

PASSWORD = "correct horse battery"
DEMO = (Path(__file__).resolve().parents[2] / "examples" / "hacks" / "demo.fabhal").read_text()
PNG = (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x00\x01\x00\x00\x00\x01\x08\x06\x00\x00\x00\x1f\x15\xc4\x89"
       b"\x00\x00\x00\rIDATx\x9cc\xf8\xff\xff?\x00\x05\xfe\x02\xfe\xa7V\xbd\xfa\x00\x00\x00\x00IEND\xaeB`\x82")


@pytest.fixture
def site(tmp_path):
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://", mode="accounts", progress_throttle_s=0.0))
    upgrade(rt.db)
    users.add_user(rt.uow(SYSTEM), "ann", PASSWORD, admin=True)
    users.add_user(rt.uow(SYSTEM), "bob", PASSWORD)
    app = create_app(runtime=rt)
    yield app, rt
    rt.close()


@pytest.fixture
def any_site(tmp_path, backend):
    """``site`` on SQLite and on PostgreSQL (when the services are set): sessions, tokens and removal are SQL."""
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://", mode="accounts", progress_throttle_s=0.0,
                                     database_url=backend.database_url))
    upgrade(rt.db)
    users.add_user(rt.uow(SYSTEM), "ann", PASSWORD, admin=True)
    users.add_user(rt.uow(SYSTEM), "bob", PASSWORD)
    yield create_app(runtime=rt), rt
    rt.close()


def signed_in(app, name):
    client = app.test_client()
    resp = client.post("/api/auth/login", json={"name": name, "password": PASSWORD})
    assert resp.status_code == 200, resp.get_json()
    return client, {"X-CSRF-Token": resp.get_json()["csrf"]}


def test_nothing_is_served_to_someone_not_signed_in_but_health_the_pages_and_sign_in(site):
    app, _ = site
    anon = app.test_client()
    resp = anon.get("/api/lca/designs")
    assert resp.status_code == 401 and resp.mimetype == "application/problem+json"
    assert "sign in" in resp.get_json()["detail"]
    assert anon.get("/api/health").get_json()["mode"] == "accounts"
    assert anon.get("/api/auth/me").get_json() == {"mode": "accounts", "user": None, "admin": False, "csrf": None}
    assert anon.get("/api/openapi.json").status_code == 200


def test_a_session_cookie_is_httponly_and_lax_and_a_change_needs_its_csrf_token(site):
    app, _ = site
    client = app.test_client()
    resp = client.post("/api/auth/login", json={"name": "Ann", "password": PASSWORD})
    assert resp.status_code == 200 and resp.get_json()["user"] == "ann" and resp.get_json()["admin"]
    cookies = resp.headers.getlist("Set-Cookie")
    session = next(c for c in cookies if c.startswith("ecofab_session="))
    assert "HttpOnly" in session and "SameSite=Lax" in session
    assert any(c.startswith("ecofab_csrf=") and "HttpOnly" not in c for c in cookies)
    body = {"file": (io.BytesIO(PNG), "a.png")}
    refused = client.post("/api/files", data=body, content_type="multipart/form-data")
    assert refused.status_code == 403 and refused.get_json()["reason"] == "csrf_token_missing"
    ok = client.post("/api/files", data={"file": (io.BytesIO(PNG), "a.png")}, content_type="multipart/form-data",
                     headers={"X-CSRF-Token": resp.get_json()["csrf"]})
    assert ok.status_code == 201 and ok.get_json()["owner"] == "ann"
    assert client.post("/api/auth/logout").status_code == 403  # a page elsewhere cannot sign you out either
    assert client.post("/api/auth/logout", headers={"X-CSRF-Token": resp.get_json()["csrf"]}).status_code == 204
    assert client.get("/api/lca/designs").status_code == 401


def test_wrong_passwords_are_refused_then_rate_limited(site):
    app, _ = site
    client = app.test_client()
    for _ in range(users.LOGIN_FAILURES_MAX):
        wrong = client.post("/api/auth/login", json={"name": "bob", "password": "not the password"})
        assert wrong.status_code == 401 and "do not match" in wrong.get_json()["detail"]
    limited = client.post("/api/auth/login", json={"name": "bob", "password": PASSWORD})
    assert limited.status_code == 429 and int(limited.headers["Retry-After"]) > 0
    # an unknown name is refused the same way as a wrong password
    unknown = client.post("/api/auth/login", json={"name": "nobody", "password": PASSWORD})
    assert unknown.status_code in (401, 429)


def test_the_limit_is_one_for_every_web_process_on_the_database(site, tmp_path):
    # a second app on the same database stands for another gunicorn worker: failures through either count
    app, _ = site
    other_rt = build_runtime(make_settings(tmp_path, queue_url="memory://", mode="accounts"))
    try:
        other = create_app(runtime=other_rt)
        for i in range(users.LOGIN_FAILURES_MAX):
            client = (app if i % 2 else other).test_client()
            assert client.post("/api/auth/login", json={"name": "bob", "password": "wrong"}).status_code == 401
        for each in (app, other):
            assert each.test_client().post("/api/auth/login",
                                           json={"name": "bob", "password": PASSWORD}).status_code == 429
    finally:
        other_rt.close()


def test_failures_count_per_name_and_address_and_an_address_has_a_far_higher_cap(site):
    _, rt = site
    limiter = users.LoginLimiter(rt.uow(SYSTEM), per_user=3, per_address=5, window_s=100.0)
    a, b = "10.0.0.1", "10.0.0.2"
    for t in (1000.0, 1010.0, 1020.0):
        assert limiter.wait_s("bob", a, now=t) == 0.0
        limiter.fail("bob", a, now=t)
    # the third failure closes the door for bob at this address until the first of the three is 100 s old …
    assert limiter.wait_s("bob", a, now=1030.0) == pytest.approx(70.0)
    # … and for nobody else: ann at the same address (3 < 5 there), bob elsewhere
    assert limiter.wait_s("ann", a, now=1030.0) == 0.0 and limiter.wait_s("bob", b, now=1030.0) == 0.0
    assert limiter.wait_s("bob", a, now=1100.5) == 0.0
    limiter.fail("bob", a, now=1101.0)  # 1010, 1020, 1101: closed again until 1010 leaves
    assert limiter.wait_s("bob", a, now=1105.0) == pytest.approx(5.0)
    limiter.succeeded("bob", a)
    assert limiter.wait_s("bob", a, now=1105.0) == 0.0
    # the address's own count stays: 1010, 1020, 1101 and two more names make its cap of 5
    limiter.fail("carol", a, now=1106.0)
    limiter.fail("dave", a, now=1107.0)
    assert limiter.wait_s("eve", a, now=1108.0) == pytest.approx(1010.0 + 100.0 - 1108.0)
    assert limiter.wait_s("eve", b, now=1108.0) == 0.0


def test_a_password_change_signs_out_other_sessions_and_tokens_serve_scripts(site):
    app, rt = site
    first, csrf1 = signed_in(app, "bob")
    second, csrf2 = signed_in(app, "bob")
    weak = second.post("/api/auth/password", json={"current": PASSWORD, "new": "short"}, headers=csrf2)
    assert weak.status_code == 422
    changed = second.post("/api/auth/password", json={"current": PASSWORD, "new": "a much longer one"},
                          headers=csrf2)
    assert changed.status_code == 204
    assert second.get("/api/lca/designs").status_code == 200  # the session that changed it stays
    assert first.get("/api/lca/designs").status_code == 401  # the older one is signed out
    token = second.post("/api/auth/tokens", json={"label": "ci"}, headers=csrf2).get_json()["token"]
    script = app.test_client()
    bearer = {"Authorization": f"Bearer {token}"}
    made = script.post("/api/files", data={"file": (io.BytesIO(PNG), "b.png")}, content_type="multipart/form-data",
                       headers=bearer)
    assert made.status_code == 201 and made.get_json()["owner"] == "bob"  # no CSRF token: no browser sends it
    assert script.get("/api/lca/designs", headers={"Authorization": "Bearer ecf_wrong"}).status_code == 401
    # the CLI's token is as good as one made in the page
    cli_token = users.create_token(rt.uow(SYSTEM), "bob", "cli")
    assert script.get("/api/lca/designs", headers={"Authorization": f"Bearer {cli_token}"}).status_code == 200


def test_only_an_admin_changes_the_shared_factor_database(site):
    app, _ = site
    change = {"factors": {"board.high_kg_per_m2_per_layer": 7.0}}
    bob, bob_csrf = signed_in(app, "bob")
    refused = bob.put("/api/lca/factors", json=change, headers=bob_csrf)
    assert refused.status_code == 403 and refused.get_json()["reason"] == "admin_only"
    ann, ann_csrf = signed_in(app, "ann")
    assert ann.put("/api/lca/factors", json=change, headers=ann_csrf).status_code == 200
    # shared: every user reads the admin's factors
    assert bob.get("/api/lca/factors").get_json()["factors"]["board"]["high_kg_per_m2_per_layer"] == 7.0


def _a_resources(app):
    """Ann's things, one of each kind the paths name, and her client."""
    ann, csrf = signed_in(app, "ann")

    def upload(path, name, data):
        resp = ann.post(path, data={"file": (io.BytesIO(data), name)}, content_type="multipart/form-data",
                        headers=csrf)
        assert resp.status_code in (200, 201), (path, resp.get_json())
        return resp.get_json()

    d1 = upload("/api/lca/designs", IOT, board_bytes(IOT))
    d2 = upload("/api/lca/designs", PRO_MICRO, board_bytes(PRO_MICRO))
    comparison = ann.post("/api/lca/comparisons", json={"design_a": d1["id"], "design_b": d2["id"],
                                                        "rules": [{"a": [{"part": "U1"}], "b": [{"part": "U3"}]}]},
                          headers=csrf).get_json()
    assert "id" in comparison, comparison
    scrap_set = ann.post("/api/scraps/sets", json={"name": "ann's"}, headers=csrf).get_json()
    ann.post(f"/api/scraps/sets/{scrap_set['id']}/csv", headers=csrf, content_type="multipart/form-data",
             data={"file": (io.BytesIO(b"name,width_in,height_in\na,4,3\nb,5,2\n"), "s.csv")})
    session = ann.post("/api/scraps/sessions", json={"set_id": scrap_set["id"]}, headers=csrf).get_json()
    file = upload("/api/files", "a.png", PNG)
    mesh = ann.post("/api/knit/fixture-meshes", json={"name": "tube"}, headers=csrf).get_json()["mesh"]
    knit = ann.post("/api/knit/saved-designs", headers=csrf, json={
        "name": "Sleeve", "mesh_id": mesh["id"], "annotations": {"grid_cm": 2.0, "rules": []},
        "labels": {"patches": []}, "gauge": "20x28"}).get_json()
    hack = ann.post("/api/hacks/designs", headers=csrf, json={"name": "Demo", "program": DEMO}).get_json()
    assert "id" in knit and "id" in hack, (knit, hack)
    ids = {"design_id": d1["id"], "knit_design_id": knit["id"], "hack_design_id": hack["id"], "mesh_id": mesh["id"],
           "cid": comparison["id"], "rule_id": comparison["rules"][0]["id"],
           "ref": "U1", "set_id": scrap_set["id"], "scrap_id": "s0", "session_id": session["id"],
           "file_id": file["id"], "job_id": comparison["job"]["id"]}
    return ann, csrf, ids


_BODIES = {"patch": {"claim": "A>B", "name": "x", "node_nm": 90}, "put": {"bins": {}, "width_in": 10,
           "height_in": 10, "threshold_in": 1}, "post": {}}


def test_user_b_gets_for_each_of_user_a_s_things_what_a_made_up_id_gets(site):
    app, _ = site
    ann, ann_csrf, ids = _a_resources(app)
    before = {k: ann.get(u).get_json()["version"] for k, u in (
        ("design", f"/api/lca/designs/{ids['design_id']}"), ("set", f"/api/scraps/sets/{ids['set_id']}"),
        ("session", f"/api/scraps/sessions/{ids['session_id']}"))}
    bob, bob_csrf = signed_in(app, "bob")
    spec = app.test_client().get("/api/openapi.json").get_json()
    swept = 0
    for path, ops in sorted(spec["paths"].items()):
        names = re.findall(r"{(\w+)}", path)
        # "design_id" names a different thing in each tool
        own = {**ids, "design_id": ids["hack_design_id"] if path.startswith("/api/hacks") else
               ids["knit_design_id"] if path.startswith("/api/knit") else ids["design_id"]}
        if not names or not set(names) <= set(own) or path.startswith("/api/hacks/parts"):
            continue  # the part library is shared; paths of ids Ann has none of ("run", "photo_id") are left out
        for method in ("get", "post", "put", "patch", "delete"):
            if method not in ops:
                continue
            mine = re.sub(r"{(\w+)}", lambda m, own=own: own[m.group(1)], path)
            made_up = re.sub(r"{(\w+)}", lambda m: "s999" if m.group(1) == "scrap_id" else uuid.uuid4().hex, path)
            kw = {} if method == "get" else {"json": _BODIES.get(method, {}), "headers": bob_csrf}
            got = getattr(bob, method)(mine, **kw).status_code
            expected = getattr(bob, method)(made_up, **kw).status_code
            assert got == expected and got >= 400, f"{method.upper()} {path}: Ann's id {got}, a made-up one {expected}"
            if method in ("get", "delete"):
                assert got == 404, f"{method.upper()} {path}: {got}"  # not there, as far as Bob can tell
            swept += 1
    assert swept >= 57, swept  # every method of every path naming only ids Ann has
    # nothing of Ann's changed, and she still sees it all
    after = {k: ann.get(u).get_json()["version"] for k, u in (
        ("design", f"/api/lca/designs/{ids['design_id']}"), ("set", f"/api/scraps/sets/{ids['set_id']}"),
        ("session", f"/api/scraps/sessions/{ids['session_id']}"))}
    assert after == before
    assert ann.get(f"/api/files/{ids['file_id']}/content").status_code == 200
    assert ann.get(f"/api/jobs/{ids['job_id']}").status_code == 200
    # and the lists: Bob's are empty
    for url in ("/api/lca/designs", "/api/lca/comparisons", "/api/scraps/sets",
                "/api/hacks/designs", "/api/knit/saved-designs"):
        assert bob.get(url).get_json() == [], url
        assert ann.get(url).status_code == 200, url


def test_a_session_holds_whatever_the_machines_time_zone(site, monkeypatch):
    # SQLite returns the password-change time without its zone: read as local time, it moved by the zone's
    # offset and every session west of Greenwich looked older than the password
    import time

    app, _ = site
    monkeypatch.setenv("TZ", "America/Los_Angeles")
    time.tzset()
    try:
        client, _ = signed_in(app, "bob")
        assert client.get("/api/lca/designs").status_code == 200
    finally:
        monkeypatch.undo()
        time.tzset()


# --- tokens and sessions that end (issue 34 item 3) -----------------------------------------------------------

def _bearer(app, token, path="/api/lca/designs"):
    return app.test_client().get(path, headers={"Authorization": f"Bearer {token}"}).status_code


def test_tokens_are_listed_without_their_secret_and_revoked_one_by_one(any_site):
    app, _ = any_site
    bob, csrf = signed_in(app, "bob")
    made = [bob.post("/api/auth/tokens", json={"label": label}, headers=csrf) for label in ("ci", "laptop")]
    assert [m.status_code for m in made] == [201, 201]
    ci, laptop = (m.get_json() for m in made)
    # the id is the head of the token's SHA-256, worked out here from the token itself
    assert ci["id"] == hashlib.sha256(ci["token"].encode()).hexdigest()[:users.TOKEN_ID_LENGTH]
    listed = bob.get("/api/auth/tokens")
    assert [(t["id"], t["label"]) for t in listed.get_json()] == [(ci["id"], "ci"), (laptop["id"], "laptop")]
    assert ci["token"] not in listed.get_data(as_text=True) and "token" not in listed.get_json()[0]
    assert all(t["last_used_at"] is None for t in listed.get_json())
    assert _bearer(app, ci["token"]) == 200
    used = {t["label"]: t["last_used_at"] for t in bob.get("/api/auth/tokens").get_json()}
    assert used["ci"] is not None and used["laptop"] is None
    # another user can neither see nor revoke them: the id is not found
    ann, ann_csrf = signed_in(app, "ann")
    assert ann.get("/api/auth/tokens").get_json() == []
    assert ann.delete(f"/api/auth/tokens/{ci['id']}", headers=ann_csrf).status_code == 404
    assert _bearer(app, ci["token"]) == 200
    assert bob.delete(f"/api/auth/tokens/{ci['id']}").status_code == 403  # a cookie's change needs its CSRF token
    assert bob.delete(f"/api/auth/tokens/{ci['id']}", headers=csrf).status_code == 204
    assert _bearer(app, ci["token"]) == 401 and _bearer(app, laptop["token"]) == 200
    assert [t["label"] for t in bob.get("/api/auth/tokens").get_json()] == ["laptop"]
    gone = bob.delete(f"/api/auth/tokens/{ci['id']}", headers=csrf)
    assert gone.status_code == 404 and gone.mimetype == "application/problem+json"
    # a script revokes its own token with it (no browser, no CSRF token)
    script = app.test_client()
    assert script.delete(f"/api/auth/tokens/{laptop['id']}",
                         headers={"Authorization": f"Bearer {laptop['token']}"}).status_code == 204
    assert _bearer(app, laptop["token"]) == 401


def test_a_password_change_revokes_every_token_of_the_user_and_only_theirs(any_site):
    app, rt = any_site
    bob, csrf = signed_in(app, "bob")
    web = bob.post("/api/auth/tokens", json={"label": "ci"}, headers=csrf).get_json()["token"]
    cli = users.create_token(rt.uow(SYSTEM), "bob", "laptop")
    anns = users.create_token(rt.uow(SYSTEM), "ann", "ann's")
    assert [_bearer(app, t) for t in (web, cli, anns)] == [200, 200, 200]
    assert bob.post("/api/auth/password", json={"current": PASSWORD, "new": "a much longer one"},
                    headers=csrf).status_code == 204
    assert [_bearer(app, t) for t in (web, cli, anns)] == [401, 401, 200]
    assert bob.get("/api/auth/tokens").get_json() == []  # the session that changed it stays
    # an admin's reset does the same, and ends every session too
    again = users.create_token(rt.uow(SYSTEM), "bob", "after")
    assert users.reset_password(rt.uow(SYSTEM), "bob", "set by the admin") == {"sessions": 1, "tokens": 1}
    assert _bearer(app, again) == 401 and bob.get("/api/lca/designs").status_code == 401


def test_sign_out_ends_the_session_on_the_server_so_a_copied_cookie_stops_working(any_site):
    app, _ = any_site
    bob, csrf = signed_in(app, "bob")
    cookie = bob.get_cookie("ecofab_session").value
    copy = app.test_client()
    copy.set_cookie("ecofab_session", cookie)
    assert copy.get("/api/lca/designs").status_code == 200 and copy.get("/api/auth/me").get_json()["user"] == "bob"
    other, _ = signed_in(app, "bob")  # bob on another device: signing out here leaves it signed in
    assert bob.post("/api/auth/logout", headers=csrf).status_code == 204
    assert copy.get("/api/lca/designs").status_code == 401
    assert copy.get("/api/auth/me").get_json()["user"] is None
    assert other.get("/api/lca/designs").status_code == 200
    # the copy stays dead after bob signs in again: that is a new session
    signed_in(app, "bob")
    fresh = app.test_client()
    fresh.set_cookie("ecofab_session", cookie)
    assert fresh.get("/api/lca/designs").status_code == 401


def test_a_signed_cookie_without_a_live_session_is_worth_nothing(site):
    # what the cookie held before sessions lived on the server: the name, signed with the app's own key. Signed
    # correctly, it is still refused — only a session row lets a cookie in
    app, _ = site
    forged = app.session_interface.get_signing_serializer(app).dumps(
        {"user": "ann", "since": time.time() + 3600, "csrf": "x"})
    client = app.test_client()
    client.set_cookie("ecofab_session", forged)
    assert client.get("/api/lca/designs").status_code == 401
    made_up = app.session_interface.get_signing_serializer(app).dumps({"sid": "not a session", "csrf": "x"})
    client.set_cookie("ecofab_session", made_up)
    assert client.get("/api/lca/designs").status_code == 401


# --- the sign-in limiter and proxies (issue 34 item 4) ---------------------------------------------------------

def _accounts_app(tmp_path, **settings):
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://", mode="accounts", **settings))
    upgrade(rt.db)
    users.add_user(rt.uow(SYSTEM), "ann", PASSWORD)
    users.add_user(rt.uow(SYSTEM), "bob", PASSWORD)
    return create_app(runtime=rt), rt


def _login(app, name, password, peer, forwarded=None):
    headers = {"X-Forwarded-For": forwarded} if forwarded else {}
    return app.test_client().post("/api/auth/login", json={"name": name, "password": password},
                                  environ_base={"REMOTE_ADDR": peer}, headers=headers).status_code


def _counted_keys(rt):
    from ecofab.store.models import LoginFailureRecord

    with rt.db.session() as s:
        return {r.key for r in s.query(LoginFailureRecord)}


def test_behind_a_declared_proxy_bad_passwords_lock_out_only_that_name_at_that_client(tmp_path):
    app, rt = _accounts_app(tmp_path, trusted_proxies=1)
    proxy, client, elsewhere = "172.18.0.5", "203.0.113.7", "198.51.100.9"
    try:
        for _ in range(users.LOGIN_FAILURES_MAX):
            assert _login(app, "bob", "not the password", proxy, client) == 401
        assert _login(app, "bob", PASSWORD, proxy, client) == 429
        assert _login(app, "bob", PASSWORD, proxy, elsewhere) == 200  # bob at another client
        assert _login(app, "ann", PASSWORD, proxy, client) == 200  # another user at the same client
        # what was counted: the client's address (from the proxy's X-Forwarded-For), never the proxy's
        assert _counted_keys(rt) == {f"user:bob@{client}", f"addr:{client}"}
    finally:
        rt.close()


def test_without_a_declared_proxy_forwarded_addresses_are_not_believed_and_others_still_sign_in(tmp_path):
    # the docker-compose case before ECOFAB_TRUSTED_PROXIES: everyone arrives from the proxy's one address
    app, rt = _accounts_app(tmp_path)
    proxy = "172.18.0.5"
    try:
        for i in range(users.LOGIN_FAILURES_MAX):
            # a guesser writing a new X-Forwarded-For each time gains nothing: the header is ignored
            assert _login(app, "bob", "not the password", proxy, f"192.0.2.{i}") == 401
        assert _login(app, "bob", PASSWORD, proxy, "192.0.2.99") == 429
        assert _counted_keys(rt) == {f"user:bob@{proxy}", f"addr:{proxy}"}
        # one user's mistakes do not lock everyone behind the same address out (it was 5 for all, 5 minutes)
        assert _login(app, "ann", PASSWORD, proxy) == 200
    finally:
        rt.close()


def test_the_trusted_proxy_setting_is_off_by_default_and_read_from_the_environment(tmp_path):
    assert make_settings(tmp_path).trusted_proxies == 0
    read = load_settings({"data_dir": tmp_path}, environ={"ECOFAB_TRUSTED_PROXIES": "1"})
    assert read.trusted_proxies == 1
    with pytest.raises(ValueError, match="ECOFAB_TRUSTED_PROXIES"):
        load_settings({"data_dir": tmp_path}, environ={"ECOFAB_TRUSTED_PROXIES": "-1"})


# --- removing a user (issue 34 item 2: a new user of the same name inherits nothing) ----------------------------

def _stores_things(app, name):
    client, csrf = signed_in(app, name)
    assert client.post("/api/files", data={"file": (io.BytesIO(PNG), "a.png")}, content_type="multipart/form-data",
                       headers=csrf).status_code == 201
    assert client.post("/api/scraps/sets", json={"name": f"{name}'s"}, headers=csrf).status_code == 201
    bom = b"reference,footprint,quantity\nR1,0603,3\n"
    assert client.post("/api/lca/designs", data={"file": (io.BytesIO(bom), "bom.csv")},
                       content_type="multipart/form-data", headers=csrf).status_code == 201
    return client


def _owned(rt, name):
    from ecofab.store.users import OwnedRows

    with rt.db.session() as s:
        return OwnedRows(s).count(name)


def _lists(client):
    return [client.get(u).get_json() for u in ("/api/scraps/sets", "/api/lca/designs")]


def test_removing_a_user_hands_on_or_deletes_what_they_stored_and_a_new_user_of_the_name_starts_empty(any_site):
    app, rt = any_site
    bob = _stores_things(app, "bob")
    had = _owned(rt, "bob")
    assert {"blobs", "scrap_sets", "lca_designs"} <= set(had)
    with pytest.raises(Conflict, match="--delete-data"):
        users.remove_user(rt.uow(SYSTEM), "bob")  # neither said: nothing happens
    assert bob.get("/api/lca/designs").status_code == 200 and _owned(rt, "bob") == had
    ann_before = _owned(rt, "ann")
    out = users.remove_user(rt.uow(SYSTEM), "bob", reassign_to="ann")
    assert out["reassigned"] == had and out["to"] == "ann"
    assert _owned(rt, "bob") == {}
    assert _owned(rt, "ann") == {t: ann_before.get(t, 0) + had.get(t, 0) for t in set(ann_before) | set(had)}
    assert bob.get("/api/lca/designs").status_code == 401  # the removed user's session is over
    ann, _ = signed_in(app, "ann")
    assert "bob's" in [s["name"] for s in ann.get("/api/scraps/sets").get_json()]
    # a new bob: nothing of the old one's
    users.add_user(rt.uow(SYSTEM), "bob", PASSWORD)
    new_bob = _stores_things(app, "bob")
    assert [len(x) for x in _lists(new_bob)] == [1, 1]
    mine = _owned(rt, "bob")
    out = users.remove_user(rt.uow(SYSTEM), "bob", delete_data=True)
    assert out["deleted"] == mine and _owned(rt, "bob") == {}
    users.add_user(rt.uow(SYSTEM), "bob", PASSWORD)
    newest, _ = signed_in(app, "bob")
    assert _lists(newest) == [[], []]
    assert "bob's" in [s["name"] for s in ann.get("/api/scraps/sets").get_json()]  # the handed-on set stays ann's


def test_a_name_with_things_left_under_it_is_not_given_to_a_new_user_until_they_are_cleared(any_site):
    # rows an earlier user left (removed before removal took their data) under a name now free
    from ecofab.store.models import JobRecord, ScrapSetRecord

    app, rt = any_site
    with rt.db.session() as s:
        s.add(ScrapSetRecord(id=uuid.uuid4().hex, owner="carol", data={}, version=1, name="left over"))
    with pytest.raises(Conflict, match="earlier user"):
        users.add_user(rt.uow(SYSTEM), "carol", PASSWORD)
    with rt.db.session() as s:
        s.add(JobRecord(id=uuid.uuid4().hex, tool="scraps", kind="options", owner="carol", status="running",
                        time_limit_s=60.0))
    with pytest.raises(Conflict, match="queued or running"):
        users.remove_user(rt.uow(SYSTEM), "carol", delete_data=True)  # its results would land under the name afterwards
    with rt.db.session() as s:
        s.query(JobRecord).filter_by(owner="carol").update({"status": "cancelled"})
    assert users.remove_user(rt.uow(SYSTEM), "carol", delete_data=True)["deleted"] == {"jobs": 1, "scrap_sets": 1}
    users.add_user(rt.uow(SYSTEM), "carol", PASSWORD)
    carol, _ = signed_in(app, "carol")
    assert _lists(carol) == [[], []]
    with pytest.raises(NotFound):
        users.remove_user(rt.uow(SYSTEM), "nobody", delete_data=True)
    # local mode's rows belong to no user: they cannot be removed as one
    with rt.db.session() as s:
        s.add(ScrapSetRecord(id=uuid.uuid4().hex, owner="local", data={}, version=1, name="local mode's"))
    with pytest.raises(ValidationFailed, match="local mode's data"):
        users.remove_user(rt.uow(SYSTEM), "local", delete_data=True)
    assert _owned(rt, "local") == {"scrap_sets": 1}


def test_a_session_unused_for_its_lifetime_ends_and_its_row_goes(any_site):
    from datetime import timedelta

    from ecofab.store.models import UserSessionRecord, utcnow
    from ecofab.store.users import UserRepository

    _, rt = any_site
    sid = users.start_session(rt.uow(SYSTEM), "bob")
    idle = timedelta(seconds=users.SESSION_IDLE_S)
    with rt.db.session() as s:
        repo = UserRepository(s)
        assert repo.user_of_session(users.token_digest(sid), idle, now=utcnow() + idle / 2).name == "bob"
    with rt.db.session() as s:  # used at half its life: it lives a whole one from then
        repo = UserRepository(s)
        assert repo.user_of_session(users.token_digest(sid), idle, now=utcnow() + idle * 1.2) is not None
    with rt.db.session() as s:
        assert UserRepository(s).user_of_session(users.token_digest(sid), idle, now=utcnow() + idle * 2.5) is None
    with rt.db.session() as s:
        assert s.get(UserSessionRecord, users.token_digest(sid)) is None
