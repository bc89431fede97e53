"""Serving the built single-page apps (``frontend/dist``): the hub at ``/``, each tool at ``/<tool>/``."""

from __future__ import annotations

from pathlib import Path

from flask import Blueprint, Response, redirect, send_from_directory

from .. import TOOLS
from ..errors import NotFound
from .context import runtime

__all__ = ["bp"]

bp = Blueprint("frontend", __name__)

_NOT_BUILT = """<!doctype html><meta charset="utf-8"><title>ecofab</title>
<h1>ecofab</h1><p>The web app has not been built yet: run <code>make build</code> (or <code>make run</code>),
then reload. The API is up: <a href="/api/docs">/api/docs</a>.</p>"""


def _dist() -> Path:
    return runtime().settings.frontend_dir


def _page(rel: str) -> Response:
    dist = _dist()
    if not (dist / rel).is_file():
        return Response(_NOT_BUILT, status=503, mimetype="text/html")
    resp = send_from_directory(dist, rel)
    resp.headers["Cache-Control"] = "no-cache"  # the HTML names hashed assets; always fetch it fresh
    return resp


@bp.route("/")
def hub() -> Response:
    return _page("index.html")


@bp.route("/<string:tool>")
def tool_no_slash(tool: str) -> Response:
    if tool in TOOLS:
        return redirect(f"/{tool}/", code=308)  # type: ignore[return-value]
    return asset(tool)


@bp.route("/<string:tool>/")
def tool_page(tool: str) -> Response:
    if tool not in TOOLS:
        raise NotFound(f"there is no page /{tool}/; the tools are " + ", ".join(f"/{t}/" for t in TOOLS))
    return _page(f"{tool}/index.html")


@bp.route("/assets/<path:name>")
def bundled(name: str) -> Response:
    return asset(f"assets/{name}")


def asset(path: str) -> Response:
    if path == "api":
        raise NotFound("there is nothing at /api itself; see /api/docs")
    dist = _dist()
    if not (dist / path).is_file():
        raise NotFound(f"there is no file /{path}")
    resp = send_from_directory(dist, path)
    if path.startswith("assets/"):
        resp.headers["Cache-Control"] = "public, max-age=31536000, immutable"
    return resp
