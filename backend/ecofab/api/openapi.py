"""OpenAPI settings and the API docs page at ``/api/docs``, served locally (no CDN: ecofab runs offline).

The page is Swagger UI 5 (npm's ``swagger-ui-dist``; the 4.x of the ``swagger-ui-bundle`` Python package cannot
render an OpenAPI 3.1 document). ``npm run build`` copies its bundle, with ecofab's start-up script and styles, into
``frontend/dist/api-docs/``; this module serves that folder at ``/api/docs-assets/`` and writes the page itself, so
it runs no inline script.
"""

from __future__ import annotations

from pathlib import Path

from flask import Blueprint, Response, send_from_directory

from ..errors import NotFound
from .context import runtime

__all__ = ["OPENAPI_CONFIG", "docs_assets"]

OPENAPI_CONFIG = {
    "API_TITLE": "ecofab",
    "OPENAPI_VERSION": "3.1.0",
    "OPENAPI_URL_PREFIX": "/api",
    "OPENAPI_JSON_PATH": "openapi.json",
    # no OPENAPI_SWAGGER_UI_PATH: flask-smorest's own page would load a Swagger UI from its settings; ours is below
    "API_SPEC_OPTIONS": {
        "info": {"description": "Design tools that help people make things with less waste. "
                                "Errors are application/problem+json."},
    },
}

#: what the page needs from dist/api-docs; the page is a 503 saying how to build it while one is missing
_NEEDED = ("swagger-ui-bundle.js", "swagger-ui.css", "docs.js", "docs.css")

_PAGE = """<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>ecofab API reference</title>
<link rel="icon" href="data:,">
<link rel="stylesheet" href="/api/docs-assets/swagger-ui.css">
<link rel="stylesheet" href="/api/docs-assets/docs.css">
</head>
<body>
<header class="ecofab-docs-header">
<a class="brand" href="/">ecofab</a>
<span>HTTP API reference</span>
<a href="/api/openapi.json">openapi.json</a>
</header>
<div id="swagger-ui"></div>
<script src="/api/docs-assets/swagger-ui-bundle.js"></script>
<script src="/api/docs-assets/docs.js"></script>
</body>
</html>
"""

_NOT_BUILT = """<!doctype html>
<html lang="en"><meta charset="utf-8"><title>ecofab API reference</title>
<h1>ecofab API reference</h1>
<p>The API docs page has not been built yet: run <code>make build</code> (or <code>make run</code>), then reload.
The OpenAPI document itself is at <a href="/api/openapi.json">/api/openapi.json</a>;
<a href="/">the ecofab tools</a>.</p>
</html>
"""

docs_assets = Blueprint("docs_assets", __name__)


def _assets() -> Path:
    return runtime().settings.frontend_dir / "api-docs"


@docs_assets.route("/api/docs")
def page() -> Response:
    if not all((_assets() / name).is_file() for name in _NEEDED):
        return Response(_NOT_BUILT, status=503, mimetype="text/html")
    resp = Response(_PAGE, mimetype="text/html")
    resp.headers["Cache-Control"] = "no-cache"
    return resp


@docs_assets.route("/api/docs-assets/<path:filename>")
def asset(filename: str) -> Response:
    if not (_assets() / filename).is_file():
        raise NotFound(f"there is no file /api/docs-assets/{filename}; run make build if the API docs are missing")
    resp = send_from_directory(_assets(), filename)
    resp.headers["Cache-Control"] = "no-cache"  # not hashed names: revalidate (ETag) after a rebuild
    return resp
