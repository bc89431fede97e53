"""Issue 36: the API docs page is served from the built folder (and says how to build it when it is missing); an
unknown page asked for by a browser is an HTML page with a link home, while API clients keep problem+json."""

import base64
import hashlib
import re

import pytest

from ecofab.app import create_app
from ecofab.runtime import build_runtime
from ecofab.store.migrate import upgrade
from tests.conftest import make_settings

# what a browser's navigation sends (Chromium), and what fetch() and API clients send
BROWSER = "text/html,application/xhtml+xml,application/xml;q=0.9,image/avif,image/webp,*/*;q=0.8"


def _client(tmp_path, dist):
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://", frontend_dir=dist))
    upgrade(rt.db)
    return rt, create_app(runtime=rt).test_client()


@pytest.fixture
def site(tmp_path):
    dist = tmp_path / "dist"
    (dist / "api-docs").mkdir(parents=True)
    (dist / "index.html").write_text("<h1>hub</h1>")
    for name in ("swagger-ui-bundle.js", "swagger-ui.css", "docs.js", "docs.css"):
        (dist / "api-docs" / name).write_text(f"/* {name} */")
    rt, client = _client(tmp_path, dist)
    yield client
    rt.close()


def test_the_docs_page_loads_each_of_its_assets_from_this_server(site):
    page = site.get("/api/docs")
    assert page.status_code == 200 and page.mimetype == "text/html"
    refs = re.findall(r'(?:src|href)="(/api/docs-assets/[^"]+)"', page.get_data(as_text=True))
    assert sorted(r.rsplit("/", 1)[1] for r in refs) == ["docs.css", "docs.js", "swagger-ui-bundle.js",
                                                         "swagger-ui.css"]
    for ref in refs:
        resp = site.get(ref)
        assert resp.status_code == 200 and resp.get_data(as_text=True) == f"/* {ref.rsplit('/', 1)[1]} */"
    assert site.get("/api/docs-assets/nothing.js").status_code == 404


def test_an_unbuilt_docs_page_says_how_to_build_it(tmp_path):
    (tmp_path / "dist").mkdir()
    rt, client = _client(tmp_path, tmp_path / "dist")
    resp = client.get("/api/docs")
    rt.close()
    assert resp.status_code == 503 and b"make build" in resp.data and b'href="/api/openapi.json"' in resp.data


@pytest.mark.parametrize("path", ["/nonexistent", "/nothing/here/", "/lca/no-such-page/"])
def test_a_browser_is_shown_an_html_page_with_a_link_home(site, path):
    resp = site.get(path, headers={"Accept": BROWSER})
    assert resp.status_code == 404 and resp.mimetype == "text/html"
    body = resp.get_data(as_text=True)
    assert '<a href="/">' in body and "<h1>" in body and '<html lang="en">' in body
    # the page's one inline style is allowed by its hash, and no script at all
    style = re.search(r"<style>(.*?)</style>", body, re.S).group(1)
    digest = base64.b64encode(hashlib.sha256(style.encode()).digest()).decode()
    csp = resp.headers["Content-Security-Policy"]
    assert f"'sha256-{digest}'" in csp and "<script" not in body and "script-src 'self';" in csp


def test_the_path_in_the_page_is_escaped(site):
    body = site.get("/%3Cb%3Ex", headers={"Accept": BROWSER}).get_data(as_text=True)
    assert "<b>x" not in body and "&lt;b&gt;x" in body


@pytest.mark.parametrize("path, accept", [
    ("/nonexistent", "application/json"),
    ("/nonexistent", "*/*"),
    ("/nonexistent", None),
    ("/api/nonexistent", BROWSER),  # an API address is answered as the API, whoever asks
    ("/api/lca/designs/999999", BROWSER),
])
def test_api_clients_keep_problem_json(site, path, accept):
    resp = site.get(path, headers={"Accept": accept} if accept else {})
    assert resp.status_code == 404 and resp.mimetype == "application/problem+json"
    assert resp.get_json()["status"] == 404


def test_a_write_to_an_unknown_page_stays_problem_json(site):
    resp = site.post("/nonexistent", headers={"Accept": BROWSER})
    assert resp.mimetype == "application/problem+json"
