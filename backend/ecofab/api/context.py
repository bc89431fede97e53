"""Access to the process's :class:`~ecofab.runtime.Runtime` from a request."""

from __future__ import annotations

from typing import TYPE_CHECKING

from flask import current_app

if TYPE_CHECKING:
    from ..runtime import Runtime

__all__ = ["runtime"]


def runtime() -> Runtime:
    return current_app.extensions["ecofab"]
