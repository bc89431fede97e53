"""OpenAPI settings and the Swagger UI assets, served locally (no CDN: ecofab runs offline)."""

from __future__ import annotations

from flask import Blueprint, send_from_directory
from swagger_ui_bundle import swagger_ui_path

__all__ = ["OPENAPI_CONFIG", "docs_assets"]

OPENAPI_CONFIG = {
    "API_TITLE": "ecofab",
    "OPENAPI_VERSION": "3.1.0",
    "OPENAPI_URL_PREFIX": "/api",
    "OPENAPI_JSON_PATH": "openapi.json",
    "OPENAPI_SWAGGER_UI_PATH": "docs",
    "OPENAPI_SWAGGER_UI_URL": "/api/docs-assets/",
    "API_SPEC_OPTIONS": {
        "info": {"description": "Design tools that help people make things with less waste. "
                                "Errors are application/problem+json."},
    },
}

docs_assets = Blueprint("docs_assets", __name__)


@docs_assets.route("/api/docs-assets/<path:filename>")
def asset(filename: str):
    return send_from_directory(str(swagger_ui_path), filename)
