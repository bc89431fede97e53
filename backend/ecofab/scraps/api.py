"""REST resource of the scraps tool, under ``/api/scraps/``."""

from __future__ import annotations

from ..api.tool_routes import make_tool_blueprint

__all__ = ["bp"]

bp = make_tool_blueprint("scraps", __name__, description="ScrapPack: patchwork from fabric scraps")
