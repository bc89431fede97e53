"""Access to the process's :class:`~ecofab.runtime.Runtime` from a request."""

from __future__ import annotations

from flask import current_app

from ..runtime import Runtime

__all__ = ["runtime"]


def runtime() -> Runtime:
    return current_app.extensions["ecofab"]
