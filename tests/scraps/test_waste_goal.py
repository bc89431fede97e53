"""The automatic run keeps waste within the goal of at most 2 % of the fabric (issue 21, item 7; the paper's real
sets waste 0.75 % on average): greedy least waste wasted 2.15 % of the Etsy bag in a Courthouse Steps block, as the
last, longest sides were left only wasteful strips. It then runs again looking one strip ahead and keeps the block
within the goal."""

from ecofab.scraps.constants import AUTO_MAX_OPTIONS, AUTO_MAX_SOLVES, AUTO_STEP_TIME_CEILING_S, WASTE_SHARE_GOAL
from ecofab.scraps.inventory import parse_size_csv
from ecofab.scraps.session import PackingSession, SessionSettings
from tests.conftest import FIXTURES

SCRAPS = parse_size_csv((FIXTURES / "scraps" / "etsy_bag_sizes.csv").read_text())


def _wasted_share(session: PackingSession) -> float:
    # from the ledger of the scraps themselves, not the session's own percentage
    total = sum(s.width_in * s.height_in for s in SCRAPS)
    return session.state.wasted_in2 / total


def test_the_automatic_courthouse_block_wastes_at_most_two_percent():
    greedy = PackingSession(SCRAPS, SessionSettings(strategy="courthouse-steps"))
    greedy._auto_steps(None, max_steps=200, time_budget_s=AUTO_STEP_TIME_CEILING_S, max_options=AUTO_MAX_OPTIONS,
                       max_solves=AUTO_MAX_SOLVES)
    assert _wasted_share(greedy) > WASTE_SHARE_GOAL  # the case: least waste at every step ends above the goal
    session = PackingSession(SCRAPS, SessionSettings(strategy="courthouse-steps"))
    session.auto_complete()
    assert _wasted_share(session) <= WASTE_SHARE_GOAL
    m = session.metrics()
    # the accounting still closes, and the block is a real one (most of the bag's fabric in it)
    assert abs(m["reused_in2"] + m["wasted_in2"] + m["unused_in2"] - m["total_in2"]) < 1e-6 * m["total_in2"]
    assert m["reused_pct"] > 85
    # a block already within the goal is left as the greedy run made it
    log_cabin = PackingSession(SCRAPS, SessionSettings(strategy="log-cabin"))
    log_cabin.auto_complete()
    assert _wasted_share(log_cabin) <= WASTE_SHARE_GOAL
