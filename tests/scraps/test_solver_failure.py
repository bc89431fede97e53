"""A solver that gives no answer is said as such, never as "no strip fits": when HiGHS refused every solve (two
thread counts in one process), the page told the quilter by how much her scraps missed the side, with numbers, and
offered a larger trim allowance — all untrue."""

from dataclasses import replace

import pulp

from ecofab.scraps.inventory import parse_size_csv
from ecofab.scraps.session import PackingSession, SessionSettings
from tests.conftest import FIXTURES

# 1/300 in larger than the CSV: off the knapsack's 1/100-inch grid, so every part of the search is a HiGHS MIP
SCRAPS = [replace(s, width_in=s.width_in + 1 / 300, height_in=s.height_in + 1 / 300)
          for s in parse_size_csv((FIXTURES / "scraps" / "etsy_bag_sizes.csv").read_text())]


def test_unanswered_solves_are_reported_and_give_no_false_advice(monkeypatch):
    session = PackingSession(SCRAPS, SessionSettings())
    assert session.options(max_options=3, max_solves=20, time_budget_s=600).options  # strips exist
    monkeypatch.setattr(pulp.LpProblem, "solve", lambda self, *a, **k: pulp.LpStatusNotSolved)
    result = session.options(max_options=3, max_solves=20, time_budget_s=600)
    assert result.options == [] and result.advice is None
    assert any("the solver gave no answer" in n for n in result.notes), result.notes
    session.auto_complete(max_steps=2)
    assert session.state.strips == () and "the solver gave no answer" in session.stopped_because
