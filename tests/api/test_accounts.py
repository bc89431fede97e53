"""Accounts mode (issue 23): sign-in with hashed passwords, session cookies with a CSRF token, personal API
tokens, login rate limits, the admin role for the shared factor database, and every stored thing scoped to its
owner — user B gets exactly what a made-up id gets (never the thing) for each of user A's resources through
every path of the OpenAPI document."""

import io
import re
import uuid
from pathlib import Path

import pytest

from ecofab import users
from ecofab.app import create_app
from ecofab.runtime import build_runtime
from ecofab.store.migrate import upgrade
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
    users.add_user(rt.db, "ann", PASSWORD, admin=True)
    users.add_user(rt.db, "bob", PASSWORD)
    app = create_app(runtime=rt)
    yield app, rt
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


def test_failures_leave_the_window_and_a_good_sign_in_clears_its_name(site):
    _, rt = site
    limiter = users.LoginLimiter(rt.db, limit=3, window_s=100.0)
    keys = ["name:bob", "addr:10.0.0.1"]
    for t in (1000.0, 1010.0, 1020.0):
        assert limiter.wait_s(keys, now=t) == 0.0
        limiter.fail(keys, now=t)
    # the third failure closes the door until the first of the three is 100 s old
    assert limiter.wait_s(keys, now=1030.0) == pytest.approx(70.0)
    assert limiter.wait_s(keys, now=1100.5) == 0.0
    limiter.fail(keys, now=1101.0)  # 1010, 1020, 1101: closed again until 1010 leaves
    assert limiter.wait_s(keys, now=1105.0) == pytest.approx(5.0)
    limiter.clear("name:bob")
    assert limiter.wait_s(["name:bob"], now=1105.0) == 0.0
    assert limiter.wait_s(["addr:10.0.0.1"], now=1105.0) == pytest.approx(5.0)  # the address still counts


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
    cli_token = users.create_token(rt.db, "bob", "cli")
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
