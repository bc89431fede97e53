"""``/api/health``: is the service usable, and how many workers are there."""

from __future__ import annotations

from flask_smorest import Blueprint

from ..jobs import service
from .context import runtime, viewer
from .schemas import HealthSchema

__all__ = ["bp"]

bp = Blueprint("health", __name__, url_prefix="/api", description="Service health")


@bp.route("/health")
@bp.response(200, HealthSchema)
def health() -> dict:
    """Version, database and queue reachability, live workers, and job counts: the caller's own (every user's for
    an admin; none before sign-in)."""
    return service.health(runtime(), viewer())
