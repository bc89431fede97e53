"""Local mode's guards (issue 23): a foreign Host (DNS rebinding) and cross-site writes are refused; every answer
carries nosniff, a referrer policy and a Content-Security-Policy the pages satisfy; uploads are never rendered."""

import io
import re

import pytest

from ecofab.api.security import host_allowed
from ecofab.app import create_app
from ecofab.runtime import build_runtime
from tests.conftest import make_settings

PNG = (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x00\x01\x00\x00\x00\x01\x08\x06\x00\x00\x00\x1f\x15\xc4\x89"
       b"\x00\x00\x00\rIDATx\x9cc\xf8\xff\xff?\x00\x05\xfe\x02\xfe\xa7V\xbd\xfa\x00\x00\x00\x00IEND\xaeB`\x82")


def upload(client, name, data, **headers):
    return client.post("/api/files", data={"file": (io.BytesIO(data), name)}, content_type="multipart/form-data",
                       headers=headers)


@pytest.mark.parametrize("host, ok", [
    ("localhost", True), ("localhost:5173", True), ("127.0.0.1:8000", True), ("[::1]:8000", True),
    ("LOCALHOST.", True), ("evil.example", False), ("evil.example:8000", False), ("127.0.0.1.evil.example", False),
    ("localhost@evil.example", False), ("", False),
])
def test_only_the_allowed_names_are_served_whatever_the_port(host, ok):
    assert host_allowed(host, ("localhost", "127.0.0.1", "::1")) is ok


def test_a_dns_rebinding_request_with_a_foreign_host_is_refused_before_anything_is_read(client):
    # a page on evil.example whose name now resolves to 127.0.0.1: the browser still sends its own name
    for path in ("/api/health", "/api/lca/designs", "/"):
        resp = client.get(path, headers={"Host": "evil.example:8000"})
        assert resp.status_code == 403 and resp.mimetype == "application/problem+json", path
        body = resp.get_json()
        assert body["reason"] == "host_not_allowed" and "ECOFAB_ALLOWED_HOSTS" in body["detail"]
    assert client.get("/api/health", headers={"Host": "127.0.0.1:8000"}).status_code == 200


def test_the_allowed_names_are_configurable(tmp_path):
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://", allowed_hosts=("ecofab.lan",)))
    client = create_app(runtime=rt).test_client()
    assert client.get("/api/health", headers={"Host": "ecofab.lan:8000"}).status_code == 200
    assert client.get("/api/health", headers={"Host": "localhost"}).status_code == 403
    rt.close()


@pytest.mark.parametrize("headers", [
    {"Origin": "http://evil.example"},
    {"Origin": "null"},
    {"Sec-Fetch-Site": "cross-site"},
    {"Sec-Fetch-Site": "same-site", "Origin": "http://other.localhost"},
])
def test_a_cross_origin_upload_is_refused_and_nothing_is_stored(client, headers):
    resp = upload(client, "tiny.png", PNG, **headers)
    assert resp.status_code == 403 and resp.get_json()["reason"] == "cross_site_request"
    assert client.delete("/api/lca/designs/x", headers=headers).status_code == 403
    assert client.get("/api/lca/designs").get_json() == []  # reads stay open to the same origin


def test_the_pages_own_writes_and_scripts_without_browser_headers_are_served(client):
    same = upload(client, "tiny.png", PNG, Origin="http://localhost", **{"Sec-Fetch-Site": "same-origin"})
    assert same.status_code == 201
    assert upload(client, "tiny.png", PNG).status_code == 201  # curl, the CLI: no Origin, no Sec-Fetch-Site


def test_every_answer_says_nosniff_no_framing_and_its_policy(client):
    page, api = client.get("/"), client.get("/api/health")
    for resp in (page, api):
        assert resp.headers["X-Content-Type-Options"] == "nosniff"
        assert resp.headers["Referrer-Policy"] == "same-origin"
        assert "frame-ancestors 'none'" in resp.headers["Content-Security-Policy"]
    csp = page.headers["Content-Security-Policy"]
    script_src = re.search(r"script-src ([^;]*)", csp).group(1)
    assert script_src == "'self'" and "unsafe" not in csp  # no inline script, no eval
    assert "sandbox" in api.headers["Content-Security-Policy"]


def test_the_api_docs_page_runs_only_scripts_of_its_own_origin(client):
    resp = client.get("/api/docs")
    assert resp.status_code == 200
    assert not re.findall(rb"<script(?![^>]*src=)[^>]*>(.*?)</script>", resp.data, re.S)  # no inline script
    assert all(src.startswith(b"/") for src in re.findall(rb'<script[^>]*src="([^"]+)"', resp.data))
    script_src = re.search(r"script-src ([^;]*)", resp.headers["Content-Security-Policy"]).group(1)
    assert "'unsafe-inline'" not in script_src and "http" not in script_src


@pytest.mark.parametrize("name, data, inline", [
    ("tiny.png", PNG, True),
    ("board.brd", b'<?xml version="1.0"?><html xmlns="http://www.w3.org/1999/xhtml"><script>alert(1)</script></html>',
     False),
    ("table.csv", b"<script>alert(1)</script>,1\n", False),
    ("data.json", b'{"a": "<script>alert(1)</script>"}', False),
])
def test_uploads_are_served_as_attachments_unless_they_are_images_the_pages_show(client, name, data, inline):
    made = upload(client, name, data)
    assert made.status_code == 201, made.get_json()
    resp = client.get(f"/api/files/{made.get_json()['id']}/content")
    assert resp.status_code == 200 and resp.headers["X-Content-Type-Options"] == "nosniff"
    assert resp.headers["Content-Disposition"].startswith("inline" if inline else "attachment")
    assert "sandbox" in resp.headers["Content-Security-Policy"]  # opened as a document anyway, it runs nothing
