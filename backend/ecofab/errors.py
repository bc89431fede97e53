"""Errors that reach a person: each carries an HTTP status, a stable code and an actionable message.

They import nothing from Flask, so services and the CLI raise them too; ``ecofab.api.problems``
renders them as ``application/problem+json``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

__all__ = ["ApiError", "Conflict", "FileRejected", "Forbidden", "NotFound", "PayloadTooLarge", "ServiceUnavailable",
           "UnsupportedMediaType", "ValidationFailed"]


class ApiError(Exception):
    status = 400
    code = "bad_request"
    title = "Bad request"

    def __init__(self, detail: str, *, errors: Mapping[str, Any] | None = None, **extra: Any) -> None:
        super().__init__(detail)
        self.detail = detail
        self.errors = dict(errors) if errors else None
        self.extra = extra

    def to_problem(self) -> dict[str, Any]:
        body: dict[str, Any] = {"type": f"https://ecofab.dev/problems/{self.code}", "title": self.title,
                                "status": self.status, "detail": self.detail, "code": self.code}
        if self.errors:
            body["errors"] = self.errors
        body.update(self.extra)
        return body


class NotFound(ApiError):
    status, code, title = 404, "not_found", "Not found"


class Forbidden(ApiError):
    """A request this server will not serve whoever sends it (a foreign Host, a cross-site write)."""

    status, code, title = 403, "forbidden", "Forbidden"


class Conflict(ApiError):
    status, code, title = 409, "conflict", "Conflict"


class ValidationFailed(ApiError):
    status, code, title = 422, "validation_failed", "Invalid request"


class FileRejected(ApiError):
    """An uploaded file could not be read; ``file`` and, where known, ``line`` say where."""

    status, code, title = 422, "file_rejected", "File could not be read"


class PayloadTooLarge(ApiError):
    status, code, title = 413, "payload_too_large", "Upload too large"


class UnsupportedMediaType(ApiError):
    status, code, title = 415, "unsupported_media_type", "Unsupported file type"


class ServiceUnavailable(ApiError):
    status, code, title = 503, "service_unavailable", "Service unavailable"
