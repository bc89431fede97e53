"""Accounts mode: who is asking, sign-in, sign-out, password change, personal API tokens, and the admin role.

A request is made by its **owner** (``store.owner``): in local mode always ``"local"``; in accounts mode the user
of its session cookie (Flask's signed cookie: HttpOnly, SameSite=Lax, Secure behind TLS, carrying a random session
id whose row is looked up on every request, so sign-out ends the session for every copy of the cookie) or of its
``Authorization: Bearer <token>`` (listed and revoked at ``/api/auth/tokens``). Repositories then show each user
only their own things, so another user's id is a 404. A request authenticated by its cookie that changes something
must also carry the session's CSRF token (``X-CSRF-Token``, which the pages read from the readable ``ecofab_csrf``
cookie) — on top of the cross-site checks of ``security``; a token request needs none (no browser sends it by
itself).

The use cases (users, passwords, tokens, the sign-in limiter) are ``ecofab.users``, which ``ecofab users …`` runs
too; this module only reads the request, calls them and answers.
"""

from __future__ import annotations

import hmac
import re
import secrets
from typing import Any

from flask import Flask, Response, g, jsonify, request, session
from flask_smorest import Blueprint
from marshmallow import Schema, fields, validate

from .. import users
from ..errors import ApiError, Forbidden, NotFound
from ..store.models import DEFAULT_OWNER
from ..store.owner import SYSTEM, reset_owner, set_owner
from ..store.unit_of_work import UnitOfWork
from ..store.users import User
from .problems import PROBLEM_JSON, problem_response
from .schemas import ProblemSchema
from .security import UNSAFE_METHODS

__all__ = ["Unauthorized", "bp", "init_app", "require_admin"]

CSRF_COOKIE = "ecofab_csrf"
CSRF_HEADER = "X-CSRF-Token"
#: what anyone may reach in accounts mode: health, sign-in, the API description, the pages and their assets
_OPEN = re.compile(r"^/api/(health|[a-z]+/health|auth/(login|logout|me)|openapi\.json|docs|docs-assets/.*)$")


class Unauthorized(ApiError):
    status, code, title = 401, "unauthorized", "Sign-in required"


class TooManyAttempts(ApiError):
    status, code, title = 429, "too_many_attempts", "Too many attempts"


# --- the web layer ---------------------------------------------------------------------------------------------

def _runtime() -> Any:
    from .context import runtime

    return runtime()


def _accounts() -> UnitOfWork:
    """The unit of work an accounts use case runs in: users, tokens and sessions are nobody's rows (SYSTEM)."""
    return _runtime().uow(SYSTEM)


def _user_of_request() -> tuple[User | None, bool]:
    """(user, by_cookie) of this request, or (None, False)."""
    auth = request.headers.get("Authorization", "")
    if auth.lower().startswith("bearer "):
        user = users.user_of_token(_accounts(), auth[7:].strip())
        if user is None:
            raise Unauthorized("this API token is not valid (revoked, or mistyped): create one with `ecofab users "
                               "token <name>` or POST /api/auth/tokens")
        return user, False
    sid = session.get("sid")
    if not sid:
        if session:
            session.clear()  # a cookie from before sessions lived on the server: signed out once
        return None, False
    # the session's row, on every request: signed out, ended by a password change or its user removed, it is
    # gone, and a copy of the cookie is worth nothing
    user = users.user_of_session(_accounts(), sid)
    if user is None:
        session.clear()
        return None, False
    return user, True


def _identify() -> None:
    rt = _runtime()
    if rt.settings.mode != "accounts":
        g.user = None
        g.owner_token = set_owner(DEFAULT_OWNER)
        return
    user, by_cookie = _user_of_request()
    g.user = user
    if user is None:
        if _OPEN.match(request.path) or not request.path.startswith("/api/"):
            return
        raise Unauthorized("sign in first (POST /api/auth/login), or send an API token as 'Authorization: Bearer "
                           "<token>'")
    if by_cookie and request.method in UNSAFE_METHODS and request.path != "/api/auth/login":
        sent = request.headers.get(CSRF_HEADER, "")
        if not sent or not hmac.compare_digest(sent, session.get("csrf", "")):
            raise Forbidden(f"this change needs the session's {CSRF_HEADER} header (the pages send it); reload "
                            "the page", reason="csrf_token_missing")
    g.owner_token = set_owner(user.name)


def _forget_owner(_exc: BaseException | None) -> None:
    token = g.pop("owner_token", None)
    if token is not None:
        reset_owner(token)


def require_admin() -> None:
    """In accounts mode only an admin may change shared data (the LCA factor database); local mode's user may."""
    if _runtime().settings.mode == "accounts" and not (g.get("user") and g.user.is_admin):
        raise Forbidden("only an admin may change the shared factor database; ask one, or use your own overrides "
                        "in the CLI (--factors)", reason="admin_only")


def _csrf_cookie(resp: Response, token: str) -> None:
    resp.set_cookie(CSRF_COOKIE, token, httponly=False, samesite="Lax",
                    secure=_runtime().settings.secure_cookies, path="/")


bp = Blueprint("auth", __name__, url_prefix="/api/auth", description="Accounts: sign-in, sign-out, password, tokens")


class LoginSchema(Schema):
    name = fields.String(required=True, validate=validate.Length(min=1, max=64))
    password = fields.String(required=True, validate=validate.Length(min=1, max=users.PASSWORD_MAX))


class PasswordChangeSchema(Schema):
    current = fields.String(required=True, validate=validate.Length(max=users.PASSWORD_MAX))
    new = fields.String(required=True, validate=validate.Length(max=users.PASSWORD_MAX))


class TokenRequestSchema(Schema):
    label = fields.String(load_default="", validate=validate.Length(max=100))


class MeSchema(Schema):
    mode = fields.String(required=True, metadata={"description": "local or accounts"})
    user = fields.String(required=True, allow_none=True, metadata={"description": "signed-in user (null: none)"})
    admin = fields.Boolean(required=True)
    csrf = fields.String(required=True, allow_none=True,
                         metadata={"description": f"the value to send as {CSRF_HEADER} with changes"})


class TokenInfoSchema(Schema):
    id = fields.String(required=True, metadata={"description": "names the token in lists and revocations (the "
                                                               "first hex digits of its SHA-256; not the token)"})
    label = fields.String(required=True)
    created_at = fields.String(required=True, allow_none=True)
    last_used_at = fields.String(required=True, allow_none=True,
                                 metadata={"description": "the last request it signed (to a few minutes)"})


class TokenSchema(TokenInfoSchema):
    token = fields.String(required=True, metadata={"description": "shown once: keep it"})


def _limiter() -> users.LoginLimiter:
    return users.LoginLimiter(_accounts())


def _me() -> dict[str, Any]:
    user = g.get("user")
    mode = _runtime().settings.mode
    return {"mode": mode, "user": user.name if user else (DEFAULT_OWNER if mode == "local" else None),
            "admin": bool(user.is_admin) if user else mode == "local", "csrf": session.get("csrf")}


def _accounts_only() -> None:
    if _runtime().settings.mode != "accounts":
        raise NotFound("this server runs in local mode: there is no sign-in (ECOFAB_MODE=accounts has one)")


@bp.route("/me")
@bp.response(200, MeSchema)
def me() -> dict[str, Any]:
    """Who is signed in (local mode: the one local user)."""
    return _me()


@bp.route("/login", methods=["POST"])
@bp.arguments(LoginSchema)
@bp.response(200, MeSchema)
@bp.alt_response(401, schema=ProblemSchema, content_type=PROBLEM_JSON)
@bp.alt_response(429, schema=ProblemSchema, content_type=PROBLEM_JSON)
def login(body: dict[str, Any]) -> Any:
    """Sign in: sets the session cookie (and the readable CSRF cookie)."""
    _accounts_only()
    name = body["name"].strip().lower()
    # the client's address: the peer's, or behind declared proxies (ECOFAB_TRUSTED_PROXIES) what they forward (cut
    # to an address's length: with too many proxies declared, a client's own header text would be taken)
    address = (request.remote_addr or "unknown")[:64]
    wait = _limiter().wait_s(name, address)
    if wait > 0:
        seconds = int(wait) + 1
        return problem_response(TooManyAttempts(f"too many failed sign-ins; try again in {seconds} s",
                                                retry_after=seconds).to_problem(), {"Retry-After": str(seconds)})
    user = users.authenticate(_accounts(), name, body["password"])
    if user is None:
        _limiter().fail(name, address)
        raise Unauthorized("that name and password do not match")
    _limiter().succeeded(name, address)
    old = session.get("sid")
    if old:
        users.end_session(_accounts(), old)  # signing in again replaces the session this browser had
    session.clear()
    session.permanent = True
    session.update(sid=users.start_session(_accounts(), user.name), csrf=secrets.token_urlsafe(24))
    g.user = user
    resp = jsonify(MeSchema().dump(_me()))
    _csrf_cookie(resp, session["csrf"])
    return resp


@bp.route("/logout", methods=["POST"])
@bp.response(204)
def logout() -> Any:
    """Sign out: the session ends on the server (a copy of its cookie no longer works) and the cookie is cleared."""
    sid = session.get("sid")
    if sid and _runtime().settings.mode == "accounts":
        users.end_session(_accounts(), sid)
    session.clear()
    resp = Response(status=204)
    resp.delete_cookie(CSRF_COOKIE, path="/")
    return resp


@bp.route("/password", methods=["POST"])
@bp.arguments(PasswordChangeSchema)
@bp.response(204)
@bp.alt_response(403, schema=ProblemSchema, content_type=PROBLEM_JSON)
@bp.alt_response(422, schema=ProblemSchema, content_type=PROBLEM_JSON)
def password(body: dict[str, Any]) -> Any:
    """Change your password: your other sessions end and every API token of yours is revoked; this session stays."""
    _accounts_only()
    user = g.user
    users.change_password(_accounts(), user.name, body["current"], body["new"], keep_session=session.get("sid"))
    return Response(status=204)


@bp.route("/tokens", methods=["GET"])
@bp.response(200, TokenInfoSchema(many=True))
def tokens() -> list[dict[str, Any]]:
    """Your personal API tokens (never the tokens themselves): id, label, when made and last used."""
    _accounts_only()
    return users.list_tokens(_accounts(), g.user.name)


@bp.route("/tokens", methods=["POST"])
@bp.arguments(TokenRequestSchema)
@bp.response(201, TokenSchema)
def new_token(body: dict[str, Any]) -> dict[str, Any]:
    """A personal API token for scripts and the CLI (shown once)."""
    _accounts_only()
    return users.create_token_view(_accounts(), g.user.name, body["label"])


@bp.route("/tokens/<string:token_id>", methods=["DELETE"])
@bp.response(204)
@bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
def revoke_token(token_id: str) -> Any:
    """Revoke one of your tokens: a request signed with it is a 401 from now on."""
    _accounts_only()
    users.revoke_tokens(_accounts(), g.user.name, [token_id])
    return Response(status=204)


def init_app(app: Flask, secret_key: bytes, secure_cookies: bool) -> None:
    app.secret_key = secret_key
    app.config.update(SESSION_COOKIE_HTTPONLY=True, SESSION_COOKIE_SAMESITE="Lax",
                      SESSION_COOKIE_SECURE=secure_cookies, SESSION_COOKIE_NAME="ecofab_session",
                      PERMANENT_SESSION_LIFETIME=int(users.SESSION_IDLE_S))
    app.before_request(_identify)
    app.teardown_request(_forget_owner)
