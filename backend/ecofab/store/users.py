"""Accounts as stored: users (name, password hash, admin), their personal API tokens and their browser sessions
(only a SHA-256 of each token and session id), the failed sign-ins, and the rows a user owns across every table
(counted, deleted or handed to another user when the user is removed)."""

from __future__ import annotations

import builtins
from dataclasses import dataclass, field
from datetime import UTC, datetime, timedelta

from sqlalchemy import Table, delete, func, select, update
from sqlalchemy.orm import Session

from .found import existing
from .models import ApiTokenRecord, Base, JobRecord, LoginFailureRecord, UserRecord, UserSessionRecord, utcnow

__all__ = ["SHARED_TABLES", "ApiToken", "LoginFailureRepository", "OwnedRows", "User", "UserRepository"]

#: tables with an owner column whose rows every user reads (the LCA factor database, which an admin changes): they
#: belong to nobody, so removing the admin who last changed them neither deletes nor moves them
SHARED_TABLES = frozenset({"lca_factor_overrides"})
#: a token's or session's "last used" is written at most this often: a request reads its row, it does not write
#: it every time
TOUCH_EVERY = timedelta(minutes=5)


def _aware(when: datetime | None) -> datetime | None:
    # SQLite gives back naive datetimes: they were stored in UTC
    return when.replace(tzinfo=UTC) if when is not None and when.tzinfo is None else when


@dataclass(frozen=True)
class User:
    """A user as the use cases see one (detached from any session: safe to keep after the transaction)."""

    name: str
    is_admin: bool
    password_hash: str = field(repr=False)

    @classmethod
    def of(cls, record: UserRecord) -> User:
        return cls(name=record.name, is_admin=bool(record.is_admin), password_hash=record.password_hash)


@dataclass(frozen=True)
class ApiToken:
    """A personal API token as stored: its SHA-256 (never the token), whose it is, its label and use."""

    token_sha256: str
    user: str
    label: str
    created_at: datetime | None
    last_used_at: datetime | None

    @classmethod
    def of(cls, record: ApiTokenRecord) -> ApiToken:
        return cls(token_sha256=record.token_sha256, user=record.user, label=record.label or "",
                   created_at=_aware(record.created_at), last_used_at=_aware(record.last_used_at))


class UserRepository:
    """Users, their tokens and their browser sessions; every answer a :class:`User` or :class:`ApiToken`."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def get(self, name: str) -> User | None:
        record = self.session.get(UserRecord, name)
        return None if record is None else User.of(record)

    def load(self, name: str) -> User:
        """The user ``name``, or :class:`~ecofab.errors.NotFound`."""
        return existing(self, name, "user", f"there is no user {name!r}")

    def list(self) -> builtins.list[User]:
        return [User.of(r) for r in self.session.scalars(select(UserRecord).order_by(UserRecord.name))]

    def add(self, name: str, password_hash: str, is_admin: bool = False) -> User:
        now = utcnow()
        user = UserRecord(name=name, password_hash=password_hash, is_admin=is_admin, created_at=now,
                          password_changed_at=now)
        self.session.add(user)
        self.session.flush()
        return User.of(user)

    def remove(self, name: str) -> bool:
        # explicit, not only ON DELETE CASCADE: a database without foreign keys enforced must not keep a token
        # or session that a later user of the same name would then hold
        self.session.execute(delete(ApiTokenRecord).where(ApiTokenRecord.user == name))
        self.session.execute(delete(UserSessionRecord).where(UserSessionRecord.user == name))
        return self.session.execute(delete(UserRecord).where(UserRecord.name == name)).rowcount == 1  # type: ignore[attr-defined]

    def set_password(self, name: str, password_hash: str, at: datetime | None = None) -> None:
        user = self.session.get(UserRecord, name)
        if user is not None:
            user.password_hash = password_hash
            user.password_changed_at = at or utcnow()

    # --- API tokens ---

    def add_token(self, token_sha256: str, user: str, label: str = "") -> ApiToken:
        record = ApiTokenRecord(token_sha256=token_sha256, user=user, label=label[:100], created_at=utcnow())
        self.session.add(record)
        self.session.flush()
        return ApiToken.of(record)

    def user_of_token(self, token_sha256: str, now: datetime | None = None) -> User | None:
        token = self.session.get(ApiTokenRecord, token_sha256)
        if token is None:
            return None
        now = now or utcnow()
        last = _aware(token.last_used_at)
        if last is None or now - last > TOUCH_EVERY:
            token.last_used_at = now
        return self.get(token.user)

    def tokens(self, user: str) -> builtins.list[ApiToken]:
        return [ApiToken.of(t) for t in self.session.scalars(
            select(ApiTokenRecord).where(ApiTokenRecord.user == user)
            .order_by(ApiTokenRecord.created_at, ApiTokenRecord.token_sha256))]

    def revoke_tokens(self, user: str, digest_prefixes: builtins.list[str] | None = None) -> int:
        """Delete ``user``'s tokens whose SHA-256 starts with one of ``digest_prefixes`` (every token: None);
        returns how many."""
        q = delete(ApiTokenRecord).where(ApiTokenRecord.user == user)
        if digest_prefixes is not None:
            wanted = [t.token_sha256 for t in self.tokens(user)
                      if any(t.token_sha256.startswith(p) for p in digest_prefixes)]
            if not wanted:
                return 0
            q = q.where(ApiTokenRecord.token_sha256.in_(wanted))
        return self.session.execute(q).rowcount  # type: ignore[attr-defined]

    # --- browser sessions ---

    def add_session(self, sid_sha256: str, user: str) -> None:
        now = utcnow()
        self.session.add(UserSessionRecord(sid_sha256=sid_sha256, user=user, created_at=now, last_seen_at=now))
        self.session.flush()

    def user_of_session(self, sid_sha256: str, idle_limit: timedelta, now: datetime | None = None
                        ) -> User | None:
        """The user of a live session (None: signed out, ended, or idle longer than ``idle_limit``)."""
        record = self.session.get(UserSessionRecord, sid_sha256)
        if record is None:
            return None
        now = now or utcnow()
        seen = _aware(record.last_seen_at)
        if seen is None or now - seen > idle_limit:
            self.session.delete(record)
            return None
        if now - seen > TOUCH_EVERY:
            record.last_seen_at = now
        return self.get(record.user)

    def end_session(self, sid_sha256: str) -> bool:
        return self.session.execute(delete(UserSessionRecord).where(
            UserSessionRecord.sid_sha256 == sid_sha256)).rowcount == 1  # type: ignore[attr-defined]

    def end_sessions(self, user: str, keep: str | None = None) -> int:
        """End every session of ``user`` (but ``keep``, the SHA-256 of the one asking); returns how many."""
        q = delete(UserSessionRecord).where(UserSessionRecord.user == user)
        if keep is not None:
            q = q.where(UserSessionRecord.sid_sha256 != keep)
        return self.session.execute(q).rowcount  # type: ignore[attr-defined]

    def forget_idle_sessions(self, idle_limit: timedelta, now: datetime | None = None) -> int:
        cutoff = (now or utcnow()) - idle_limit
        return self.session.execute(delete(UserSessionRecord).where(
            UserSessionRecord.last_seen_at < cutoff)).rowcount  # type: ignore[attr-defined]


class OwnedRows:
    """The rows an owner name holds in every table with an ``owner`` column (but the shared ones), found from the
    tables themselves so that a table added later is covered without being listed here."""

    def __init__(self, session: Session) -> None:
        self.session = session

    @staticmethod
    def tables() -> builtins.list[Table]:
        """Owned tables, dependents first (a packing session before its scrap set, a comparison before its
        designs), the order rows can be deleted in."""
        return [t for t in reversed(Base.metadata.sorted_tables)
                if "owner" in t.c and t.name not in SHARED_TABLES]

    def count(self, owner: str) -> dict[str, int]:
        """Rows per table (only tables where it has some)."""
        out = {}
        for table in self.tables():
            n = self.session.scalar(select(func.count()).select_from(table).where(table.c.owner == owner)) or 0
            if n:
                out[table.name] = int(n)
        return out

    def unfinished_jobs(self, owner: str) -> int:
        return int(self.session.scalar(select(func.count()).select_from(JobRecord).where(
            JobRecord.owner == owner, JobRecord.status.in_(("queued", "running")))) or 0)

    def delete(self, owner: str) -> dict[str, int]:
        """Delete every row ``owner`` holds; the files' bytes are left to the storage sweep (another row may
        name the same content). Returns the rows deleted per table."""
        from .models import BlobRecord, JobFile

        out: dict[str, int] = {}
        # a job's files first: they name blobs, and a file row of the owner's jobs must not keep one
        jobs = select(JobRecord.id).where(JobRecord.owner == owner)
        self.session.execute(delete(JobFile).where(JobFile.job_id.in_(jobs)))
        for table in self.tables():
            where = table.c.owner == owner
            if table.name == BlobRecord.__tablename__:
                # a blob another owner's job file still names (none should) stays rather than break that job
                where = where & table.c.id.not_in(select(JobFile.blob_id))
            n = self.session.execute(delete(table).where(where)).rowcount  # type: ignore[attr-defined]
            if n:
                out[table.name] = int(n)
        return out

    def reassign(self, owner: str, to: str) -> dict[str, int]:
        """Give every row ``owner`` holds to ``to``; returns the rows moved per table."""
        out: dict[str, int] = {}
        for table in self.tables():
            n = self.session.execute(update(table).where(table.c.owner == owner).values(owner=to)).rowcount  # type: ignore[attr-defined]
            if n:
                out[table.name] = int(n)
        return out


class LoginFailureRepository:
    """Failed sign-ins per key within a sliding window, shared by every process on the database."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def oldest_counted(self, limits: dict[str, int], since: float) -> builtins.list[float]:
        """For each key with at least its limit of failures after ``since``: the time of the oldest of its last
        ``limit`` (the attempt that frees a place when it leaves the window)."""
        out = []
        for key, limit in limits.items():
            times = list(self.session.scalars(
                select(LoginFailureRecord.at).where(LoginFailureRecord.key == key, LoginFailureRecord.at > since)
                .order_by(LoginFailureRecord.at.desc()).limit(limit)))
            if len(times) >= limit:
                out.append(times[-1])
        return out

    def add(self, keys: builtins.list[str], at: float, forget_before: float) -> None:
        # old failures are dropped as new ones come: the table holds one window's worth
        self.session.execute(delete(LoginFailureRecord).where(LoginFailureRecord.at <= forget_before))
        self.session.add_all(LoginFailureRecord(key=k, at=at) for k in keys)

    def clear(self, key: str) -> None:
        self.session.execute(delete(LoginFailureRecord).where(LoginFailureRecord.key == key))
