"""The job registry, composed at the top: each tool contributes its kinds (its ``tasks.register``); the platform's
job system (``ecofab.jobs``) knows no tool."""

from __future__ import annotations

from . import TOOLS
from .hacks import tasks as hacks_tasks
from .jobs import demo
from .jobs.registry import JobRegistry
from .knit import tasks as knit_tasks
from .lca import tasks as lca_tasks
from .scraps import tasks as scraps_tasks

__all__ = ["build_registry"]


def build_registry(debug: bool = False) -> JobRegistry:
    """Every tool's job kinds; the demo kind (prime counting, for checking the queue end to end) only in
    developer mode."""
    registry = JobRegistry()
    if debug:
        for tool in TOOLS:
            demo.register(registry, tool)
    scraps_tasks.register(registry)
    lca_tasks.register(registry)
    hacks_tasks.register(registry)
    knit_tasks.register(registry)
    return registry
