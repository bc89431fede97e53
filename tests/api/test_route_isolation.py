"""Every route of the app's URL map, walked anonymously and as a second user in accounts mode (issue 34): none of
them answers with another user's ids, names or job counts, and none changes what the other user stored.

The routes come from ``app.url_map`` itself (not a list, not the OpenAPI document), so a route added later is
walked too; each path argument is filled with the first user's id of that name where she has one (a made-up value
otherwise), and every method a rule allows is sent.
"""

import json
import re

from sqlalchemy import text

from tests.api.test_accounts import _a_resources, signed_in, site  # noqa: F401 — site is the fixture

#: the methods every route answers for itself (Flask adds them): nothing of the route's own is behind them
_AUTOMATIC = {"HEAD", "OPTIONS"}
_INTS = {"integer", "number", "float"}


def _urls(app, ids):
    """(method, url, rule) for every method of every rule of the URL map, the path filled in."""
    for rule in sorted(app.url_map.iter_rules(), key=lambda r: r.rule):
        values = {}
        for name, converter in rule._converters.items():  # noqa: SLF001 — the converter of each argument
            kind = type(converter).__name__.removesuffix("Converter").lower()
            if kind in _INTS:
                values[name] = 0
            elif rule.rule.startswith("/api/hacks") and name == "design_id":
                values[name] = ids["hack_design_id"]
            elif rule.rule.startswith("/api/knit") and name == "design_id":
                values[name] = ids["knit_design_id"]
            else:
                values[name] = ids.get(name, ids["job_id"])  # an id of hers in every argument she has none of
        _, path = rule.build(values, append_unknown=False)  # this rule's own path (url_for may pick another)
        for method in sorted(rule.methods - _AUTOMATIC):
            yield method, path, rule


def _ann_marks(app, ids):
    """Everything that would show Ann's data: her ids, her name as an owner, her set's name, her files' hashes."""
    rt = app.extensions["ecofab"]
    with rt.db.engine.connect() as conn:
        hashes = [r[0] for r in conn.execute(text("SELECT sha256 FROM blobs WHERE owner = 'ann'"))]
        job_ids = [r[0] for r in conn.execute(text("SELECT id FROM jobs WHERE owner = 'ann'"))]
    values = {v for k, v in ids.items() if k not in ("ref", "scrap_id")} | set(hashes) | set(job_ids)
    return values, [re.compile(r'"owner":\s*"ann"'), re.compile("ann's")]


def _leaks(body: str, values: set[str], patterns) -> list[str]:
    found = [v for v in values if v in body]
    found += [p.pattern for p in patterns if p.search(body)]
    return found


def _counts_in(data) -> list[dict]:
    """Every ``jobs`` object of job counts (status → number) in a JSON answer (health's)."""
    out = []
    if isinstance(data, dict):
        jobs = data.get("jobs")
        if isinstance(jobs, dict) and all(isinstance(n, int) for n in jobs.values()):
            out.append(jobs)
        for v in data.values():
            out += _counts_in(v)
    elif isinstance(data, list):
        for v in data:
            out += _counts_in(v)
    return out


def test_no_route_shows_a_second_user_or_nobody_the_first_users_ids_or_counts(site):  # noqa: F811
    app, rt = site
    ann, ann_csrf, ids = _a_resources(app)
    versions = {u: ann.get(u).get_json()["version"] for u in (
        f"/api/lca/designs/{ids['design_id']}", f"/api/scraps/sets/{ids['set_id']}",
        f"/api/scraps/sessions/{ids['session_id']}", f"/api/hacks/designs/{ids['hack_design_id']}",
        f"/api/knit/saved-designs/{ids['knit_design_id']}")}
    values, patterns = _ann_marks(app, ids)
    bob, bob_csrf = signed_in(app, "bob")
    anonymous = app.test_client()
    walked, routes = 0, set()
    for method, url, rule in _urls(app, ids):
        if rule.rule.startswith("/api/auth/"):  # sign-out, a password change …: Bob signs in again before each
            bob, bob_csrf = signed_in(app, "bob")
        for who, client, headers in (("anonymous", anonymous, {}), ("bob", bob, bob_csrf)):
            kw = {} if method == "GET" else {"json": {}, "headers": headers}
            resp = client.open(url, method=method, buffered=False, **kw)
            try:
                if resp.mimetype == "text/event-stream" and resp.status_code == 200:
                    raise AssertionError(f"{who}: {method} {url} opened a stream of Ann's job")
                body = resp.get_data(as_text=True) if resp.mimetype.startswith(("application/", "text/")) else ""
            finally:
                resp.close()
            assert resp.status_code != 500, f"{who}: {method} {url} → 500"
            # Bob is signed in throughout: every answer he gets is the one a signed-in user gets
            assert who != "bob" or resp.status_code != 401 or rule.rule.startswith("/api/auth/"), f"{method} {url}"
            sent = {v for v in values if v in url}
            # a refusal may echo the id the caller sent ("no design with id …"); any other id of hers is a leak, and
            # so is any success on a path naming hers
            leaks = _leaks(body, values - sent, patterns)
            assert not leaks, f"{who}: {method} {url} ({rule.rule}) → {resp.status_code} shows Ann's {leaks}"
            assert not (sent and resp.status_code < 400), f"{who}: {method} {url} → {resp.status_code} on Ann's id"
            if resp.mimetype in ("application/json", "application/problem+json") and body:
                for counts in _counts_in(json.loads(body)):
                    assert counts == {}, f"{who}: {method} {url} counts jobs that are not theirs: {counts}"
            walked += 1
        routes.add(rule.rule)
    assert len(routes) == len({r.rule for r in app.url_map.iter_rules()})  # every rule of the map was walked
    assert walked >= 2 * 100, walked
    # nothing of Ann's changed, and she still sees it all
    assert {u: ann.get(u).get_json()["version"] for u in versions} == versions
    assert ann.get(f"/api/files/{ids['file_id']}/content").status_code == 200
    assert ann.get(f"/api/jobs/{ids['job_id']}").status_code == 200


def test_health_counts_the_callers_own_jobs_and_only_an_admin_every_users(site):  # noqa: F811
    app, rt = site
    ann, ann_csrf = signed_in(app, "ann")  # the admin
    bob, bob_csrf = signed_in(app, "bob")
    carl_name = "carl"
    from ecofab import users
    from ecofab.store.owner import SYSTEM

    users.add_user(rt.uow(SYSTEM), carl_name, "correct horse battery")
    carl, carl_csrf = signed_in(app, carl_name)
    for client, csrf, n in ((bob, bob_csrf, 2), (carl, carl_csrf, 1)):
        for _ in range(n):  # jobs run at submission here (memory:// queue): each ends succeeded
            assert client.post("/api/lca/jobs", json={"kind": "demo", "params": {"limit": 100}},
                               headers=csrf).status_code == 202
    with rt.db.engine.connect() as conn:  # the truth, counted by SQL of its own
        every = {s: n for s, n in conn.execute(text("SELECT status, COUNT(*) FROM jobs GROUP BY status"))}
    assert every == {"succeeded": 3}
    assert bob.get("/api/health").get_json()["jobs"] == {"succeeded": 2}
    assert carl.get("/api/health").get_json()["jobs"] == {"succeeded": 1}
    assert ann.get("/api/health").get_json()["jobs"] == every
    assert app.test_client().get("/api/health").get_json()["jobs"] == {}
    # the open paths that once answered with every user's jobs (an id "health" looked up as nobody in particular)
    for path in ("/api/jobs/health", "/api/files/health"):
        assert app.test_client().get(path).status_code == 401, path
        assert bob.get(path).status_code == 404, path
