"""REST resource of the knit tool, under ``/api/knit/``."""

from __future__ import annotations

from ..api.tool_routes import make_tool_blueprint

__all__ = ["bp"]

bp = make_tool_blueprint("knit", __name__, description="Knit templates: mesh to knittable pattern")
