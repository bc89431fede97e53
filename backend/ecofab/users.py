"""Accounts as use cases: users with hashed passwords, personal API tokens, browser sessions and the sign-in
limiter. The web layer (``api.accounts``) and ``ecofab users …`` both run these; neither hashes, stores or counts
anything itself.

Passwords are hashed with Werkzeug's scrypt (salted); only a SHA-256 of each API token and of each session id is
stored. A session lives on the server — its row is looked up on every request — so signing out ends it for every
copy of its cookie. A password change ends the user's other sessions and revokes all their tokens. Failed sign-ins
are counted in the database, so the limit holds across web processes.

Each use case is one unit of work (``uow``: accounts are nobody's rows, so the caller builds it as
``store.owner.SYSTEM``), committed once at its end; a refusal stores nothing.
"""

from __future__ import annotations

import hashlib
import re
import secrets
import time
from datetime import timedelta
from typing import TYPE_CHECKING, Any

from werkzeug.security import check_password_hash, generate_password_hash

from .errors import Conflict, Forbidden, NotFound, ValidationFailed
from .store.database import iso_utc
from .store.models import DEFAULT_OWNER
from .store.users import ApiToken, User

if TYPE_CHECKING:
    from .store.unit_of_work import UnitOfWork

__all__ = ["LOGIN_ADDRESS_FAILURES_MAX", "LOGIN_FAILURES_MAX", "LOGIN_WINDOW_S", "PASSWORD_MAX", "PASSWORD_MIN",
           "SESSION_IDLE_S", "TOKEN_ID_LENGTH", "LoginLimiter", "add_user", "authenticate", "change_password",
           "create_token", "create_token_view", "end_session", "get_user", "list_tokens", "list_users",
           "remove_user", "reset_password", "revoke_access", "revoke_tokens", "start_session", "token_digest",
           "user_of_session", "user_of_token"]

#: the shortest password accepted (NIST SP 800-63B asks at least 8; we ask 10)
PASSWORD_MIN = 10
PASSWORD_MAX = 256
#: failed sign-ins allowed per (name, address) in the window; then 429 for that name from that address until the
#: oldest leaves it. Not per name alone: anyone could then lock a user out by failing on purpose
LOGIN_FAILURES_MAX = 5
#: failed sign-ins allowed per address, whatever the names: far above one person's, so an address many people
#: share (an office's NAT, a proxy not declared with ECOFAB_TRUSTED_PROXIES) stays open while one of them
#: mistypes, yet one guesser trying many names is still stopped
LOGIN_ADDRESS_FAILURES_MAX = 100
LOGIN_WINDOW_S = 300.0
#: a session unused this long is over (the cookie's own lifetime too)
SESSION_IDLE_S = 14 * 24 * 3600.0
#: the hex digits of a token's SHA-256 that name it in lists and revocations (not secret: the token is not
#: recoverable from its digest)
TOKEN_ID_LENGTH = 16
_NAME = re.compile(r"^[a-z0-9][a-z0-9_.-]{0,63}$")
# a hash to check against when the name is unknown, so a wrong name takes as long as a wrong password
_DUMMY_HASH = generate_password_hash("not a password of anyone", method="scrypt")


def token_digest(token: str) -> str:
    """What is stored of an API token or a session id (and looked up by)."""
    return hashlib.sha256(token.encode()).hexdigest()


def user_of_token(uow: UnitOfWork, token: str) -> User | None:
    with uow:
        user = uow.users.user_of_token(token_digest(token))
        uow.commit()  # its "last used", at most every few minutes
    return user


def get_user(uow: UnitOfWork, name: str) -> User | None:
    with uow:
        return uow.users.get(name)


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


def _view(user: User) -> dict[str, Any]:
    return {"name": user.name, "admin": bool(user.is_admin)}


def _rows(counts: dict[str, int]) -> str:
    return ", ".join(f"{n} {table}" for table, n in sorted(counts.items()))


def add_user(uow: UnitOfWork, name: str, password: str, admin: bool = False) -> dict[str, Any]:
    name = _check_name(name)
    with uow:
        repo = uow.users
        if repo.get(name) is not None:
            raise Conflict(f"there is already a user {name!r}")
        left = uow.owned_rows.count(name)
        if left:
            # rows an earlier user of this name left (removed before removal took their data): a new person of
            # the same name must not be handed them
            raise Conflict(f"things stored under {name!r} remain from an earlier user of that name ({_rows(left)}): "
                           f"delete them (ecofab users remove {name} --delete-data) or hand them on (--reassign-to "
                           "NAME) first")
        view = _view(repo.add(name, _hash(password), admin))
        uow.commit()
    return view


def list_users(uow: UnitOfWork) -> list[dict[str, Any]]:
    with uow:
        return [_view(u) for u in uow.users.list()]


def remove_user(uow: UnitOfWork, name: str, delete_data: bool = False, reassign_to: str | None = None
                ) -> dict[str, Any]:
    """Remove a user, their tokens and sessions, and what they stored: deleted (``delete_data``) or given to the
    user ``reassign_to``. A user who stored something is removed only with one of the two, so nothing is left under
    the name for a later user of it; it also clears what an earlier user of a name left (the user gone already).

    Returns ``{"removed": name, "deleted": {table: rows}, "reassigned": {table: rows}, "to": reassign_to}``.
    """
    name = name.strip().lower()
    if name == DEFAULT_OWNER:
        # never a user: its rows are local mode's, and `remove local --delete-data` would be all of them
        raise ValidationFailed(f"{DEFAULT_OWNER!r} is the owner of local mode's data, not a user; nothing was removed",
                               errors={"name": ["reserved"]})
    if delete_data and reassign_to:
        raise ValidationFailed("either delete what the user stored or hand it to another user, not both")
    with uow:
        repo, owned = uow.users, uow.owned_rows
        user, rows = repo.get(name), owned.count(name)
        if user is None and not rows:
            raise NotFound(f"there is no user {name!r}")
        out: dict[str, Any] = {"removed": name, "deleted": {}, "reassigned": {}, "to": None}
        if rows:
            if not (delete_data or reassign_to):
                raise Conflict(f"{name} has stored {_rows(rows)}: remove with --delete-data to delete it or "
                               "--reassign-to NAME to give it to another user; nothing was removed")
            unfinished = owned.unfinished_jobs(name)
            if unfinished:
                # a running job would write its results under the name after the rows are gone
                raise Conflict(f"{name} has {unfinished} job(s) queued or running: cancel them (ecofab jobs cancel "
                               "ID) or let them finish, then remove the user; nothing was removed")
            if reassign_to:
                to = reassign_to.strip().lower()
                if to == name or repo.get(to) is None:
                    raise NotFound(f"there is no other user {reassign_to!r} to give {name}'s things to")
                out.update(reassigned=owned.reassign(name, to), to=to)
            else:
                out["deleted"] = owned.delete(name)
        if user is not None:
            repo.remove(name)
        uow.commit()
    return out


def reset_password(uow: UnitOfWork, name: str, password: str) -> dict[str, int]:
    """Set a user's password (an admin's reset): every session of theirs ends and every token is revoked."""
    name = name.strip().lower()
    with uow:
        repo = uow.users
        repo.load(name)
        repo.set_password(name, _hash(password))
        out = {"sessions": repo.end_sessions(name), "tokens": repo.revoke_tokens(name)}
        uow.commit()
    return out


def change_password(uow: UnitOfWork, name: str, current: str, new: str, keep_session: str | None = None
                    ) -> dict[str, int]:
    """A user's own change: every other session ends (``keep_session``, the id of the one asking, stays) and every
    API token is revoked — whoever learnt the old password may have made one. Returns how many of each."""
    with uow:
        repo = uow.users
        user = repo.get(name)
        if user is None or not check_password_hash(user.password_hash, current):
            raise Forbidden("the current password is not right", errors={"current": ["not right"]})
        repo.set_password(name, _hash(new))
        keep = token_digest(keep_session) if keep_session else None
        out = {"sessions": repo.end_sessions(name, keep=keep), "tokens": repo.revoke_tokens(name)}
        uow.commit()
    return out


# --- API tokens -------------------------------------------------------------------------------------------------

def _token_view(token: ApiToken) -> dict[str, Any]:
    return {"id": token.token_sha256[:TOKEN_ID_LENGTH], "label": token.label or "",
            "created_at": iso_utc(token.created_at), "last_used_at": iso_utc(token.last_used_at)}


def create_token(uow: UnitOfWork, name: str, label: str = "") -> str:
    """A new personal API token for ``name``, shown once: only its SHA-256 is kept."""
    return create_token_view(uow, name, label)["token"]


def create_token_view(uow: UnitOfWork, name: str, label: str = "") -> dict[str, Any]:
    """A new token and how its list shows it (``id``, ``label``, ``created_at``…), with ``token`` shown once."""
    token = "ecf_" + secrets.token_urlsafe(32)
    with uow:
        uow.users.load(name)
        view = _token_view(uow.users.add_token(token_digest(token), name, label))
        uow.commit()
    return {**view, "token": token}


def list_tokens(uow: UnitOfWork, name: str) -> list[dict[str, Any]]:
    """``name``'s tokens, oldest first: id, label, when made and last used (never the token)."""
    with uow:
        uow.users.load(name)
        return [_token_view(t) for t in uow.users.tokens(name)]


def revoke_tokens(uow: UnitOfWork, name: str, ids: list[str]) -> int:
    """Revoke ``name``'s tokens by id (as listed); an id that names none of theirs is a 404 and nothing changes."""
    ids = [i.strip().lower() for i in ids]
    with uow:
        repo = uow.users
        repo.load(name)
        have = {t.token_sha256[:TOKEN_ID_LENGTH] for t in repo.tokens(name)}
        unknown = [i for i in ids if i not in have]
        if unknown or not ids:
            raise NotFound(f"{name} has no token {', '.join(unknown) or '(none named)'}; list them with `ecofab "
                           f"users tokens {name}`", errors={"id": ["no such token"]})
        revoked = repo.revoke_tokens(name, ids)
        uow.commit()
    return revoked


def revoke_access(uow: UnitOfWork, name: str) -> dict[str, int]:
    """Cut a user off without removing them: every token revoked and every session ended."""
    name = name.strip().lower()
    with uow:
        repo = uow.users
        repo.load(name)
        out = {"sessions": repo.end_sessions(name), "tokens": repo.revoke_tokens(name)}
        uow.commit()
    return out


# --- browser sessions -------------------------------------------------------------------------------------------

def start_session(uow: UnitOfWork, name: str) -> str:
    """A new session of ``name``: its id (for the cookie; only the SHA-256 is stored)."""
    sid = secrets.token_urlsafe(32)
    idle = timedelta(seconds=SESSION_IDLE_S)
    with uow:
        uow.users.forget_idle_sessions(idle)  # one window's worth of rows, as the failures table
        uow.users.add_session(token_digest(sid), name)
        uow.commit()
    return sid


def user_of_session(uow: UnitOfWork, sid: str) -> User | None:
    """The user of a live session; an idle one is ended (and its "last seen" moves at most every few minutes)."""
    with uow:
        user = uow.users.user_of_session(token_digest(sid), timedelta(seconds=SESSION_IDLE_S))
        uow.commit()
    return user


def end_session(uow: UnitOfWork, sid: str) -> bool:
    with uow:
        ended = uow.users.end_session(token_digest(sid))
        uow.commit()
    return ended


def authenticate(uow: UnitOfWork, name: str, password: str) -> User | None:
    with uow:
        user = uow.users.get(name.strip().lower())
    # the same work whether or not the name exists
    ok = check_password_hash(user.password_hash if user else _DUMMY_HASH, password)
    return user if user is not None and ok else None


class LoginLimiter:
    """Failed sign-ins per (name, address) and per address within a sliding window, counted in the database so
    that every web process (and every instance on one database) applies one limit rather than each its own.

    The address is the client's as the web server sees it: behind a proxy, only when the proxy is declared
    (``ECOFAB_TRUSTED_PROXIES``), else every client shares the proxy's — which the per-(name, address) count
    keeps from locking anyone out for someone else's mistakes."""

    def __init__(self, uow: UnitOfWork, per_user: int = LOGIN_FAILURES_MAX,
                 per_address: int = LOGIN_ADDRESS_FAILURES_MAX, window_s: float = LOGIN_WINDOW_S) -> None:
        self.uow, self.per_user, self.per_address, self.window_s = uow, per_user, per_address, window_s

    def _limits(self, name: str, address: str) -> dict[str, int]:
        return {f"user:{name}@{address}": self.per_user, f"addr:{address}": self.per_address}

    def wait_s(self, name: str, address: str, now: float | None = None) -> float:
        """Seconds until ``name`` may try again from ``address`` (0: now)."""
        now = time.time() if now is None else now
        with self.uow:
            oldest = self.uow.login_failures.oldest_counted(self._limits(name, address), now - self.window_s)
        return max((t + self.window_s - now for t in oldest), default=0.0)

    def fail(self, name: str, address: str, now: float | None = None) -> None:
        now = time.time() if now is None else now
        with self.uow:
            self.uow.login_failures.add(list(self._limits(name, address)), now, forget_before=now - self.window_s)
            self.uow.commit()

    def succeeded(self, name: str, address: str) -> None:
        """A good sign-in forgets that name's failures from that address (the address's count stays)."""
        with self.uow:
            self.uow.login_failures.clear(f"user:{name}@{address}")
            self.uow.commit()
