"""The automatic run gives the same block on a busy machine as on an idle one: each step stops after a count of
MIP solves (``AUTO_MAX_SOLVES``), not after seconds. It used a 2-second budget per step, so under load a step saw
fewer options and the block changed (a browser test found a different design on a loaded CI machine)."""

import types

import pulp

from ecofab.scraps import strip_options
from ecofab.scraps.inventory import parse_size_csv
from ecofab.scraps.session import PackingSession, SessionSettings
from tests.conftest import FIXTURES

SCRAPS = parse_size_csv((FIXTURES / "scraps" / "etsy_bag_sizes.csv").read_text())[:40]


def _block(strategy: str) -> list[tuple[str, ...]]:
    session = PackingSession(SCRAPS, SessionSettings(strategy=strategy))
    session.auto_complete(max_steps=5)  # the product's defaults: what the page's "Auto-complete" runs
    return [tuple(p.scrap_id for p in strip.pieces) for strip in session.state.strips]


def _slow_block(strategy: str, monkeypatch, seconds_per_solve: float) -> tuple[list[tuple[str, ...]], float]:
    """The block on a machine where every MIP solve and every knapsack (the exact solve of a part on grid data)
    takes ``seconds_per_solve`` (a fake clock), and that time."""
    clock = [0.0]
    solve, cover = pulp.LpProblem.solve, strip_options.least_cost_cover

    def slow(f):
        def run(*args, **kwargs):
            clock[0] += seconds_per_solve
            return f(*args, **kwargs)
        return run

    with monkeypatch.context() as m:
        m.setattr(strip_options, "time", types.SimpleNamespace(monotonic=lambda: clock[0]))
        m.setattr(pulp.LpProblem, "solve", slow(solve))
        m.setattr(strip_options, "least_cost_cover", slow(cover))
        return _block(strategy), clock[0]


def test_a_slow_machine_gets_the_same_block(monkeypatch):
    for strategy in ("log-cabin", "rail-fence"):
        idle = _block(strategy)
        assert len(idle) == 5
        # every solve 20 ms: a step of ~250 knapsacks takes 5 s, more than the old 2-second budget, but within the
        # per-step ceiling
        busy, seconds = _slow_block(strategy, monkeypatch, 0.02)
        assert seconds > 5 * 2.0  # the slow clock did run past the old per-step budget over the five steps
        assert busy == idle, strategy
