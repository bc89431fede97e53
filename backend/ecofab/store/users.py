"""Accounts as stored: users (name, password hash, admin) and their personal API tokens (only a SHA-256 of each)."""

from __future__ import annotations

import builtins
from datetime import datetime

from sqlalchemy import delete, select
from sqlalchemy.orm import Session

from .models import ApiTokenRecord, UserRecord, utcnow

__all__ = ["UserRepository"]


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
