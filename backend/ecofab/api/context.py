"""Access to the process's :class:`~ecofab.runtime.Runtime` and to the caller of a request.

A route names whose data it works on: :func:`caller` (the signed-in user, or the machine's one user in local mode)
goes to every unit of work and job use case it calls. Nobody signed in is no owner at all — 401 — never "everyone"
(``store.owner``).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from flask import current_app, g

from ..store.owner import SYSTEM, Owner, request_owner

if TYPE_CHECKING:
    from ..runtime import Runtime
    from ..store.unit_of_work import SqlUnitOfWork

__all__ = ["caller", "caller_or_none", "request_uow", "runtime", "viewer"]


def runtime() -> Runtime:
    return current_app.extensions["ecofab"]


def caller_or_none() -> str | None:
    """Who this request acts for, or None when nobody is signed in (an open route, anonymously)."""
    return request_owner()


def caller() -> str:
    """Who this request acts for; 401 when nobody is signed in (an open path such as ``/api/jobs/health`` reaches
    a route that needs an owner: it finds nobody's data, not everybody's)."""
    owner = request_owner()
    if owner is None:
        from .accounts import Unauthorized

        raise Unauthorized("sign in first (POST /api/auth/login), or send an API token as 'Authorization: Bearer "
                           "<token>'")
    return owner


def viewer() -> Owner | None:
    """Whose counts a summary (``/api/health``) shows: every user's for an admin, the caller's own, or none."""
    user = g.get("user")
    if user is not None and getattr(user, "is_admin", False):
        return SYSTEM
    return request_owner()


def request_uow() -> SqlUnitOfWork:
    """A unit of work as this request's caller (:func:`caller`): what a route's use case reads and changes."""
    return runtime().uow(caller())
