"""Accounts as stored: users (name, password hash, admin) and their personal API tokens (only a SHA-256 of each)."""

from __future__ import annotations

import builtins
from datetime import datetime

from sqlalchemy import delete, select
from sqlalchemy.orm import Session

from .models import ApiTokenRecord, LoginFailureRecord, UserRecord, utcnow

__all__ = ["LoginFailureRepository", "UserRepository"]


class UserRepository:
    def __init__(self, session: Session) -> None:
        self.session = session

    def get(self, name: str) -> UserRecord | None:
        return self.session.get(UserRecord, name)

    def list(self) -> builtins.list[UserRecord]:
        return list(self.session.scalars(select(UserRecord).order_by(UserRecord.name)))

    def add(self, name: str, password_hash: str, is_admin: bool = False) -> UserRecord:
        now = utcnow()
        user = UserRecord(name=name, password_hash=password_hash, is_admin=is_admin, created_at=now,
                          password_changed_at=now)
        self.session.add(user)
        self.session.flush()
        return user

    def remove(self, name: str) -> bool:
        self.session.execute(delete(ApiTokenRecord).where(ApiTokenRecord.user == name))
        return self.session.execute(delete(UserRecord).where(UserRecord.name == name)).rowcount == 1  # type: ignore[attr-defined]

    def set_password(self, name: str, password_hash: str, at: datetime | None = None) -> None:
        user = self.get(name)
        if user is not None:
            user.password_hash = password_hash
            user.password_changed_at = at or utcnow()

    def add_token(self, token_sha256: str, user: str, label: str = "") -> ApiTokenRecord:
        record = ApiTokenRecord(token_sha256=token_sha256, user=user, label=label[:100], created_at=utcnow())
        self.session.add(record)
        self.session.flush()
        return record

    def user_of_token(self, token_sha256: str) -> UserRecord | None:
        token = self.session.get(ApiTokenRecord, token_sha256)
        return None if token is None else self.get(token.user)


class LoginFailureRepository:
    """Failed sign-ins per key within a sliding window, shared by every process on the database."""

    def __init__(self, session: Session) -> None:
        self.session = session

    def oldest_counted(self, keys: builtins.list[str], since: float, limit: int) -> builtins.list[float]:
        """For each key with at least ``limit`` failures after ``since``: the time of the oldest of its last
        ``limit`` (the attempt that frees a place when it leaves the window)."""
        out = []
        for key in keys:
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
