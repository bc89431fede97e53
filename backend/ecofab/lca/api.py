"""REST resource of the lca tool, under ``/api/lca/``."""

from __future__ import annotations

from ..api.tool_routes import make_tool_blueprint

__all__ = ["bp"]

bp = make_tool_blueprint("lca", __name__, description="DeltaLCA: compare the carbon footprint of two PCB designs")
