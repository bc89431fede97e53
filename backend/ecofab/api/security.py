"""Who may talk to the server, and what a browser may do with its answers.

In **local** mode (the default: one user on one machine, bound to 127.0.0.1) there is no login, so the
server must not be reachable from web pages the user happens to visit:

- the ``Host`` header must be one of ``ECOFAB_ALLOWED_HOSTS`` (default: the loopback names). A page on
  ``evil.example`` whose name is rebound to 127.0.0.1 (DNS rebinding) sends ``Host: evil.example`` and is
  refused, so it can read nothing;
- a state-changing request (POST, PUT, PATCH, DELETE) must come from the app's own origin: a browser says
  where a request comes from in ``Sec-Fetch-Site`` and ``Origin``, and a cross-site one is refused. Scripts
  and the CLI send neither and are served.

Every answer carries ``X-Content-Type-Options: nosniff``, a ``Referrer-Policy`` and a Content-Security-Policy:
the built pages load only their own scripts, styles and data (no inline script: Vite emits none), and no page
may frame ours (``frame-ancestors 'none'``). API answers get ``default-src 'none'; sandbox``, so a file
served by the API and opened as a document runs nothing.
"""

from __future__ import annotations

import base64
import hashlib
import re

from flask import Flask, Response, request

from ..errors import Forbidden

__all__ = ["API_CSP", "INLINE_MEDIA_TYPES", "PAGE_CSP", "UNSAFE_METHODS", "host_allowed", "init_app"]

PAGE_CSP = ("default-src 'self'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; "
            "connect-src 'self'; worker-src 'self' blob:; font-src 'self'; object-src 'none'; base-uri 'none'; "
            "form-action 'self'; frame-ancestors 'none'")
API_CSP = "default-src 'none'; frame-ancestors 'none'; sandbox"
#: uploaded files the pages show as they are (raster images); every other upload is served as an attachment, so
#: an HTML, SVG or XML file is saved, never rendered as a document of this origin
INLINE_MEDIA_TYPES = frozenset({"image/png", "image/jpeg", "image/webp", "image/gif"})
#: the methods that change something: cross-site checks here, the CSRF token in accounts mode
UNSAFE_METHODS = frozenset({"POST", "PUT", "PATCH", "DELETE"})
_INLINE_SCRIPT = re.compile(rb"<script(?![^>]*\bsrc=)[^>]*>(.*?)</script>", re.S | re.I)


def host_allowed(host: str, allowed: tuple[str, ...]) -> bool:
    """Is ``host`` (a Host header: ``name``, ``name:port``, ``[v6]:port``) one of ``allowed`` (names, any port;
    ``*`` allows every name)?"""
    name = host.strip().lower()
    if name.startswith("["):
        name = name[1:name.find("]")] if "]" in name else name
    elif name.count(":") == 1:
        name = name.split(":", 1)[0]
    return "*" in allowed or name.rstrip(".") in {a.strip().lower().strip("[]") for a in allowed}


def _guard() -> None:
    from .context import runtime

    settings = runtime().settings
    host = request.headers.get("Host", "")
    # local mode has no sign-in, so the name the server is asked by is what keeps other sites' pages out; accounts
    # mode signs every request in, whatever name it came by
    if settings.mode == "local" and not host_allowed(host, settings.allowed_hosts):
        raise Forbidden(f"this server answers to {', '.join(settings.allowed_hosts)} only, not to {host!r}: open it "
                        "by one of those names, or add this one to ECOFAB_ALLOWED_HOSTS", reason="host_not_allowed")
    if request.method not in UNSAFE_METHODS:
        return
    site = request.headers.get("Sec-Fetch-Site")
    if site is not None and site not in ("same-origin", "none"):
        raise Forbidden(f"a {site} request may not change anything here: use the ecofab pages themselves",
                        reason="cross_site_request")
    origin = request.headers.get("Origin")
    if origin is not None and origin.split("://", 1)[-1].rstrip("/").lower() != host.lower():
        raise Forbidden(f"a request from {origin} may not change anything here: use the ecofab pages themselves",
                        reason="cross_site_request")


def _inline_script_hashes(body: bytes) -> list[str]:
    return ["'sha256-" + base64.b64encode(hashlib.sha256(m.group(1)).digest()).decode() + "'"
            for m in _INLINE_SCRIPT.finditer(body)]


def _headers(resp: Response) -> Response:
    resp.headers.setdefault("X-Content-Type-Options", "nosniff")
    resp.headers.setdefault("Referrer-Policy", "same-origin")
    resp.headers.setdefault("X-Frame-Options", "DENY")
    if "Content-Security-Policy" in resp.headers:
        return resp
    if request.path == "/api/docs" and resp.mimetype == "text/html" and not resp.direct_passthrough:
        # flask-smorest's Swagger UI page configures itself in an inline script: allow exactly that script
        hashes = " ".join(_inline_script_hashes(resp.get_data()))
        resp.headers["Content-Security-Policy"] = PAGE_CSP.replace(
            "script-src 'self'", f"script-src 'self' {hashes}").replace("style-src 'self'",
                                                                       "style-src 'self' 'unsafe-inline'")
    elif request.path.startswith("/api/"):
        resp.headers["Content-Security-Policy"] = API_CSP
    else:
        resp.headers["Content-Security-Policy"] = PAGE_CSP
    return resp


def init_app(app: Flask) -> None:
    app.before_request(_guard)
    app.after_request(_headers)
