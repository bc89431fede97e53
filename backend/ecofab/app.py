"""The Flask application factory."""

from __future__ import annotations

import logging
import os
import secrets
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from flask import Flask
from werkzeug.middleware.proxy_fix import ProxyFix

from . import __version__
from .api import accounts, files, frontend, health, jobs
from .api.json_limits import check_request
from .api.openapi import OPENAPI_CONFIG, docs_assets
from .api.problems import init_app as init_problems
from .api.security import init_app as init_security
from .api.uploads import ReadableBody
from .config import load_settings
from .hacks.api import bp as hacks_bp
from .hacks.schemas import SearchResult, SolveResult
from .knit.api import bp as knit_bp
from .knit.schemas import FieldResult, LayoutJobResult, PatternResult, TemplateResult
from .lca.api import bp as lca_bp
from .runtime import Runtime, build_runtime
from .scraps.api import bp as scraps_bp
from .scraps.schemas import AutoRunResult, OptionsResult, RailFenceLengthsResult

__all__ = ["create_app"]

# multipart framing around an upload of exactly the cap must still fit under MAX_CONTENT_LENGTH
_MULTIPART_OVERHEAD = 64 * 1024


#: job kinds' result schemas, by component name
JOB_RESULT_SCHEMAS = {"OptionsResult": OptionsResult, "SolveResult": SolveResult, "SearchResult": SearchResult,
                      "FieldResult": FieldResult, "LayoutJobResult": LayoutJobResult, "TemplateResult": TemplateResult,
                      "PatternResult": PatternResult, "AutoRunResult": AutoRunResult,
                      "RailFenceLengthsResult": RailFenceLengthsResult}


def _secret_key(data_dir: Path) -> bytes:
    """The key that signs session cookies: made once per data directory (owner-only), so every web process of an
    instance, and a restart, accept the same cookies."""
    path = data_dir / "secret_key"
    if not path.exists():
        # written whole under another name, then linked into place: two processes starting together both end up
        # reading the one key that won, never a half-written file
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".secret_key.{os.getpid()}.{secrets.token_hex(4)}")
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        with os.fdopen(fd, "wb") as f:
            f.write(secrets.token_bytes(32))
        try:
            os.link(tmp, path)
        except FileExistsError:
            pass
        finally:
            tmp.unlink()
    return path.read_bytes()


def create_app(config: Mapping[str, Any] | None = None, runtime: Runtime | None = None) -> Flask:
    """Build the ecofab web app.

    Parameters
    ----------
    config
        Overrides of :class:`ecofab.config.Settings` fields (tests pass ``data_dir``,
        ``database_url``, ``queue_url="memory://"`` …); everything else comes from the environment.
    runtime
        An already built runtime to share (tests); by default one is built from the settings.
    """
    settings = runtime.settings if runtime is not None else load_settings(config)
    app = Flask(__name__, static_folder=None)
    app.config.from_mapping(OPENAPI_CONFIG, API_VERSION=__version__, TESTING=settings.testing,
                            MAX_CONTENT_LENGTH=settings.max_upload_bytes + _MULTIPART_OVERHEAD)
    app.extensions["ecofab"] = runtime or build_runtime(settings)
    if not app.debug and not logging.getLogger().handlers:
        logging.basicConfig(level=logging.INFO, format="%(asctime)s %(levelname)s %(name)s: %(message)s")

    api = init_problems(app)
    init_security(app)  # first: a refused Host or cross-site write is answered before anything is read
    accounts.init_app(app, _secret_key(settings.data_dir), settings.secure_cookies)  # then: who is asking
    app.before_request(check_request)
    for bp in (health.bp, accounts.bp, jobs.bp, files.bp, lca_bp, knit_bp, hacks_bp, scraps_bp):
        api.register_blueprint(bp)
    # job results are read through the generic /api/jobs/<id>/result: their schemas enter the document here, so
    # the pages' generated types have them too
    for name, schema in JOB_RESULT_SCHEMAS.items():
        api.spec.components.schema(name, schema=schema)
    app.register_blueprint(docs_assets)
    app.register_blueprint(frontend.bp)  # last: its catch-all route must not shadow the API
    app.wsgi_app = ReadableBody(app.wsgi_app)  # type: ignore[method-assign]
    if settings.trusted_proxies:
        # only when declared: with no proxy in front, a client's own X-Forwarded-For would be believed and it could
        # pose as any address to the sign-in limiter; n proxies: the n-th address from the right is the client's. Not
        # X-Forwarded-Port: some proxies send 443, and a Host of name:443 would fail the Origin check of a write
        n = settings.trusted_proxies
        app.wsgi_app = ProxyFix(app.wsgi_app, x_for=n, x_proto=n, x_host=n)  # type: ignore[method-assign]
    return app
