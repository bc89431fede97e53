"""Accounts as use cases: users with hashed passwords, personal API tokens and the sign-in limiter. The web layer
(``api.accounts``) and ``ecofab users …`` both run these; neither hashes, stores or counts anything itself.

Passwords are hashed with Werkzeug's scrypt (salted); only a SHA-256 of each API token is stored. Failed sign-ins
are counted in the database, so the limit holds across web processes.
"""

from __future__ import annotations

import hashlib
import re
import secrets
import time
from typing import Any

from werkzeug.security import check_password_hash, generate_password_hash

from .errors import Conflict, Forbidden, NotFound, ValidationFailed
from .store.database import Database
from .store.models import DEFAULT_OWNER, UserRecord
from .store.users import LoginFailureRepository, UserRepository

__all__ = ["LOGIN_FAILURES_MAX", "LOGIN_WINDOW_S", "PASSWORD_MAX", "PASSWORD_MIN", "LoginLimiter", "add_user",
           "authenticate", "change_password", "create_token", "list_users", "remove_user", "reset_password",
           "get_user", "token_digest", "user_of_token"]

#: the shortest password accepted (NIST SP 800-63B asks at least 8; we ask 10)
PASSWORD_MIN = 10
PASSWORD_MAX = 256
#: failed sign-ins allowed per name, and per address, in the window; then 429 until the oldest leaves it
LOGIN_FAILURES_MAX = 5
LOGIN_WINDOW_S = 300.0
_NAME = re.compile(r"^[a-z0-9][a-z0-9_.-]{0,63}$")
# a hash to check against when the name is unknown, so a wrong name takes as long as a wrong password
_DUMMY_HASH = generate_password_hash("not a password of anyone", method="scrypt")


def token_digest(token: str) -> str:
    """What is stored of an API token (and looked up by)."""
    return hashlib.sha256(token.encode()).hexdigest()


def user_of_token(db: Database, token: str) -> UserRecord | None:
    with db.session() as s:
        return UserRepository(s).user_of_token(token_digest(token))


def get_user(db: Database, name: str) -> UserRecord | None:
    with db.session() as s:
        return UserRepository(s).get(name)


def _check_name(name: str) -> str:
    name = name.strip().lower()
    if not _NAME.match(name):
        raise ValidationFailed("a user name is 1–64 lower-case letters, digits, '.', '_' or '-', starting with a "
                               "letter or digit", errors={"name": ["not a valid user name"]})
    if name == DEFAULT_OWNER:
        raise ValidationFailed(f"{DEFAULT_OWNER!r} is the owner of local mode's data; choose another name",
                               errors={"name": ["reserved"]})
    return name


def _check_password(password: str) -> str:
    if not PASSWORD_MIN <= len(password) <= PASSWORD_MAX:
        raise ValidationFailed(f"a password has {PASSWORD_MIN}–{PASSWORD_MAX} characters",
                               errors={"password": [f"at least {PASSWORD_MIN} characters"]})
    return password


def _hash(password: str) -> str:
    return generate_password_hash(_check_password(password), method="scrypt")


def _view(user: UserRecord) -> dict[str, Any]:
    return {"name": user.name, "admin": bool(user.is_admin)}


def add_user(db: Database, name: str, password: str, admin: bool = False) -> dict[str, Any]:
    name = _check_name(name)
    with db.session() as s:
        repo = UserRepository(s)
        if repo.get(name) is not None:
            raise Conflict(f"there is already a user {name!r}")
        view = _view(repo.add(name, _hash(password), admin))
    return view


def list_users(db: Database) -> list[dict[str, Any]]:
    with db.session() as s:
        return [_view(u) for u in UserRepository(s).list()]


def remove_user(db: Database, name: str) -> None:
    """Remove a user and their tokens (what they stored stays, owned by the name, until an admin deletes it)."""
    with db.session() as s:
        if not UserRepository(s).remove(name.strip().lower()):
            raise NotFound(f"there is no user {name!r}")


def reset_password(db: Database, name: str, password: str) -> None:
    """Set a user's password (an admin's reset): every session made before it is signed out."""
    with db.session() as s:
        repo = UserRepository(s)
        if repo.get(name.strip().lower()) is None:
            raise NotFound(f"there is no user {name!r}")
        repo.set_password(name.strip().lower(), _hash(password))


def change_password(db: Database, name: str, current: str, new: str) -> None:
    with db.session() as s:
        repo = UserRepository(s)
        user = repo.get(name)
        if user is None or not check_password_hash(user.password_hash, current):
            raise Forbidden("the current password is not right", errors={"current": ["not right"]})
        repo.set_password(name, _hash(new))


def create_token(db: Database, name: str, label: str = "") -> str:
    """A new personal API token for ``name``, shown once: only its SHA-256 is kept."""
    token = "ecf_" + secrets.token_urlsafe(32)
    with db.session() as s:
        repo = UserRepository(s)
        if repo.get(name) is None:
            raise NotFound(f"there is no user {name!r}")
        repo.add_token(token_digest(token), name, label)
    return token


def authenticate(db: Database, name: str, password: str) -> UserRecord | None:
    with db.session() as s:
        user = UserRepository(s).get(name.strip().lower())
    # the same work whether or not the name exists
    ok = check_password_hash(user.password_hash if user else _DUMMY_HASH, password)
    return user if user is not None and ok else None


class LoginLimiter:
    """Failed attempts per key within a sliding window, counted in the database so that every web process (and
    every instance on one database) applies one limit rather than each its own."""

    def __init__(self, db: Database, limit: int, window_s: float) -> None:
        self.db, self.limit, self.window_s = db, limit, window_s

    def wait_s(self, keys: list[str], now: float | None = None) -> float:
        """Seconds until another attempt is allowed for every key (0: now)."""
        now = time.time() if now is None else now
        with self.db.session() as s:
            oldest = LoginFailureRepository(s).oldest_counted(keys, now - self.window_s, self.limit)
        return max((t + self.window_s - now for t in oldest), default=0.0)

    def fail(self, keys: list[str], now: float | None = None) -> None:
        now = time.time() if now is None else now
        with self.db.session() as s:
            LoginFailureRepository(s).add(keys, now, forget_before=now - self.window_s)

    def clear(self, key: str) -> None:
        with self.db.session() as s:
            LoginFailureRepository(s).clear(key)
