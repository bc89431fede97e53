"""REST resource of the hacks tool, under ``/api/hacks/``."""

from __future__ import annotations

from ..api.tool_routes import make_tool_blueprint

__all__ = ["bp"]

bp = make_tool_blueprint("hacks", __name__, description="FabHacks: fixtures from everyday objects")
