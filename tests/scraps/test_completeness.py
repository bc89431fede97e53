"""A block that stops early says so (issue 21, item 6): `complete` and `incomplete_reason` in every metrics object —
Rail Fence stopped at 11 of 12 strips and its JSON looked finished."""

from ecofab.scraps.blocks import RAIL_FENCE_STRIPS
from ecofab.scraps.inventory import parse_size_csv
from ecofab.scraps.model import Scrap
from ecofab.scraps.session import PackingSession, SessionSettings
from tests.conftest import FIXTURES

SCRAPS = parse_size_csv((FIXTURES / "scraps" / "etsy_bag_sizes.csv").read_text())


def _grown(strategy, steps):
    session = PackingSession(SCRAPS, SessionSettings(strategy=strategy))
    session.auto_complete(max_steps=steps, time_budget_s=3600, max_options=5, max_solves=30)
    return session


def test_complete_follows_the_blocks_own_rule_at_every_step():
    # the rule stated independently: Rail Fence whole at its 12 strips, Log Cabin after each round of 4 sides,
    # Courthouse Steps after each pair of opposite sides; never with no strip
    for strategy, whole in (("log-cabin", lambda n: n > 0 and n % 4 == 0),
                            ("courthouse-steps", lambda n: n > 0 and n % 2 == 0),
                            ("rail-fence", lambda n: n == RAIL_FENCE_STRIPS)):
        session = _grown(strategy, 6)
        assert len(session.state.strips) == 6
        for n in range(6, -1, -1):  # every earlier state, by undo
            m = session.metrics()
            assert m["strips"] == n and m["complete"] is whole(n), (strategy, n)
            assert (m["incomplete_reason"] is None) is whole(n)
            if n:
                session.undo()


def test_a_rail_fence_that_cannot_go_on_says_how_far_it_got():
    # three scraps of 3 × 3 in: the first strip of 8 in cannot be made, so the block never starts
    tiny = [Scrap(f"t{i}", f"tiny {i}", 3.0, 3.0, (0.5, 0.5, 0.5), (0.5, 0.5, 0.5)) for i in range(3)]
    session = PackingSession(tiny, SessionSettings(strategy="rail-fence"))
    session.auto_complete(time_budget_s=3600, max_solves=30)
    m = session.metrics()
    assert m["strips"] == 0 and m["complete"] is False
    assert m["incomplete_reason"] == "the Rail Fence has 0 of its 12 strips; the top side is next"
