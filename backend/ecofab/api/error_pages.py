"""The one error a person meets in the address bar: an unknown page, answered as an HTML page with a way home.

Everything else (an API client, any ``/api/`` address, a browser's own fetches, which ask for JSON) keeps the
problem+json answer of :mod:`ecofab.api.problems`.
"""

from __future__ import annotations

import base64
import hashlib
import html

from flask import Response, request

from .security import PAGE_CSP

__all__ = ["not_found_page", "wants_page"]

_STYLE = """body{margin:0;font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;color:#1d2b24;
background:#f6f8f5}main{max-width:36rem;margin:4rem auto;padding:0 1.25rem}h1{font-size:1.6rem}
a{color:#1f5130;font-weight:600}a:focus-visible{outline:3px solid #b35900;outline-offset:2px}
.detail{color:#3d4a43}"""
# the page's own inline style, allowed by its hash alone (the pages' policy has style-src 'self')
_CSP = PAGE_CSP.replace("style-src 'self'", "style-src 'self' 'sha256-"
                        + base64.b64encode(hashlib.sha256(_STYLE.encode()).digest()).decode() + "'")

_PAGE = """<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>Page not found · ecofab</title>
<link rel="icon" href="data:,">
<style>{style}</style>
</head>
<body>
<main>
<h1>There is no page here</h1>
<p class="detail">Nothing is at <code>{path}</code>. The address may be mistyped, or the page may have moved.</p>
<p><a href="/">Go to the ecofab home page</a>, where the four tools start.</p>
</main>
</body>
</html>
"""


def wants_page(status: int) -> bool:
    """Whether this error is best answered as an HTML page: a 404 for a page address (not ``/api/``), asked for by
    something that prefers HTML to JSON (a browser's navigation does; ``fetch`` and API clients do not)."""
    if status != 404 or request.method not in ("GET", "HEAD") or request.path.startswith("/api/"):
        return False
    best = request.accept_mimetypes.best_match(["application/json", "application/problem+json", "text/html"])
    return best == "text/html"


def not_found_page() -> Response:
    """The HTML 404 page for the request's address."""
    resp = Response(_PAGE.format(style=_STYLE, path=html.escape(request.path)), status=404, mimetype="text/html")
    resp.headers["Content-Security-Policy"] = _CSP
    resp.headers["Cache-Control"] = "no-cache"
    return resp
