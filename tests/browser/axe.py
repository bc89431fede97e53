"""axe-core in the browser tests (issue 36): run it on the page as it is now and say what it finds, per screen.

axe-core comes from npm (``frontend/node_modules/axe-core``, a dev dependency installed by ``make setup``) and is
loaded into the page from that file, never from a CDN. Use ``violations = run_axe(page, "hub at 390 px")`` and assert
``violations == []``; every run prints one line for its screen (and one per violation), so the test output holds
the results of each screen (``pytest -s`` or the captured output of a failure).
"""

from __future__ import annotations

from functools import cache
from typing import Any

from tests.conftest import REPO

AXE_JS = REPO / "frontend" / "node_modules" / "axe-core" / "axe.min.js"

#: the rule sets checked: WCAG 2.0, 2.1 and 2.2 A and AA, and axe's best practices (landmarks, one main, …)
TAGS = ["wcag2a", "wcag2aa", "wcag21a", "wcag21aa", "wcag22aa", "best-practice"]


@cache
def _axe_source() -> str:
    return AXE_JS.read_text(encoding="utf-8")


def run_axe(page: Any, screen: str, *, context: str | None = None) -> list[dict[str, Any]]:
    """The violations axe finds on ``page`` (within the CSS selector ``context`` if given), printed under the
    name ``screen``: each as ``{"id", "impact", "help", "nodes": [target selectors]}``."""
    if not AXE_JS.is_file():
        raise RuntimeError(f"axe-core is not installed at {AXE_JS}: run make setup (npm ci in frontend)")
    if not page.evaluate("typeof window.axe !== 'undefined'"):
        # evaluated through DevTools, not page.add_script_tag: that adds an inline <script>, which the pages'
        # Content-Security-Policy (script-src 'self') refuses — and the pages are tested under their real policy
        page.evaluate(_axe_source())
    result = page.evaluate(
        """async ([context, tags]) => {
            const r = await window.axe.run(context || document, { runOnly: { type: 'tag', values: tags } })
            return r.violations.map((v) => ({ id: v.id, impact: v.impact, help: v.help,
                                              nodes: v.nodes.map((n) => n.target.join(' ')) }))
        }""",
        [context, TAGS],
    )
    nodes = sum(len(v["nodes"]) for v in result)
    print(f"axe: {screen}: {len(result)} violation{'s' if len(result) != 1 else ''}, {nodes} node"
          f"{'s' if nodes != 1 else ''}")
    for v in result:
        shown = ", ".join(v["nodes"][:4]) + (" …" if len(v["nodes"]) > 4 else "")
        print(f"  {v['id']} ({v['impact']}): {v['help']} — {len(v['nodes'])} × {shown}")
    return result


def summary(violations: list[dict[str, Any]]) -> list[str]:
    """The violations as short lines for an assertion's message."""
    return [f"{v['id']} ({len(v['nodes'])}): {v['help']}" for v in violations]
