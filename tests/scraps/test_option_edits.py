"""Hand edits of a strip option: reorder, turn, swap — each re-evaluated by the generator's rules."""

import pytest

from ecofab.scraps.inventory import load_image_folder
from ecofab.scraps.model import Piece, Scrap
from ecofab.scraps.option_edits import (
    OptionEditError,
    StripRules,
    evaluate_strip,
    reorder_option,
    swap_candidates,
    turn_piece,
)
from ecofab.scraps.session import PackingSession, SessionSettings
from ecofab.scraps.strip_options import OptionRequest, option_waste
from tests.scraps.helpers import FABSCRAP, WORK, validate_option

RULES = StripRules(target_in=10.0, seam_allowance_in=0.25, threshold_in=1.0)


def _piece(sid, along, across, rotated=False):
    return Piece(sid, along, across, rotated)


def test_a_strip_is_evaluated_with_the_generators_waste_rule():
    pieces = [_piece("a", 4.5, 3.0), _piece("b", 7.0, 2.5)]  # finished 4 + 6.5 = 10.5 in, 0.5 over
    o = evaluate_strip(pieces, RULES)
    assert o.thickness_in == pytest.approx(2.0) and o.length_in == pytest.approx(10.5)
    assert o.wasted_in2 == pytest.approx(option_waste(pieces, 10.0, 0.25)[0])
    # the 0.5 in trim off a's side is too narrow to keep, and so is the 0.5 in overhang
    assert o.wasted_in2 == pytest.approx(0.5 * 4.5 + 0.5 * 2.5)


@pytest.mark.parametrize("pieces,why", [
    # finished 4 + 4.5 = 8.5 in: in the 1/8 inch fractions the page uses
    ([_piece("a", 4.5, 3.0), _piece("b", 5.0, 2.5)], 'reach 8 1/2", short of the 10" side'),
    ([_piece("a", 12.5, 3.0), _piece("b", 1.0, 2.5)], "last piece is too short"),
    ([_piece("a", 12.0, 0.4)], "narrower than its two seam allowances"),
    ([_piece("a", 6.0, 3.0), _piece("a", 6.0, 3.0)], "only once"),
])
def test_an_unsewable_strip_says_why(pieces, why):
    with pytest.raises(OptionEditError, match=why):
        evaluate_strip(pieces, RULES)


def test_reordering_moves_the_overhang_and_can_turn_waste_into_a_leftover():
    long_, short = _piece("a", 9.0, 2.5), _piece("b", 3.5, 2.5)  # 8.5 + 3 = 11.5 finished: 1.5 in over
    with_long_last = reorder_option(evaluate_strip([short, long_], RULES), ["b", "a"], RULES)
    assert with_long_last.wasted_in2 == pytest.approx(0.0)  # the 1.5 × 2.5 overhang is kept as a leftover
    assert option_waste(with_long_last.pieces, 10.0, 0.25)[1] == [("a", pytest.approx(1.5), 2.5)]
    with pytest.raises(OptionEditError, match="order must name each fabric"):
        reorder_option(with_long_last, ["a"], RULES)


def test_turning_a_piece_swaps_its_sides_and_may_make_the_strip_unsewable():
    o = evaluate_strip([_piece("a", 7.0, 4.0), _piece("b", 5.0, 6.0)], RULES)  # 6.5 + 4.5 finished
    turned = turn_piece(o, "b", RULES)
    assert turned.pieces[1] == Piece("b", 6.0, 5.0, True)
    assert turned.length_in == pytest.approx(12.0) and turned.thickness_in == pytest.approx(3.5)
    with pytest.raises(OptionEditError, match="short of"):
        turn_piece(o, "a", RULES)  # a turned is 3.5 + 4.5 = 8 in finished: short of the side


@pytest.fixture(scope="module")
def fabscrap():
    return load_image_folder(FABSCRAP)


def test_swap_candidates_are_every_sewable_replacement_least_waste_first(fabscrap):
    session = PackingSession(fabscrap, SessionSettings(strategy="log-cabin"))
    side = session.next_side()
    option = min(session.options(max_options=5, **WORK).options, key=lambda o: o.wasted_in2)
    out = option.pieces[0].scrap_id
    rules = session.strip_rules()
    inv = list(session.state.inventory)
    found = swap_candidates(option, out, inv, rules, limit=1000)
    assert found, "a FABSCRAP strip has at least one replacement fabric"
    wastes = [o.wasted_in2 for _, o in found]
    assert wastes == sorted(wastes)
    req = OptionRequest(target_in=side.target_in, threshold_in=rules.threshold_in)
    others = {p.scrap_id for p in option.pieces} - {out}
    for scrap, o in found:
        ids = {p.scrap_id for p in o.pieces}
        assert scrap.id in ids and out not in ids and others <= ids and len(ids) == len(option.pieces)
        validate_option(o, inv, req)
    # exhaustive check: every scrap not offered really cannot replace it, in either orientation
    offered = {s.id for s, _ in found}
    k = [p.scrap_id for p in option.pieces].index(out)
    for s in inv:
        if s.id in offered or s.id in others or s.id == out:
            continue
        for rotated in (False, True):
            along, across = (s.height_in, s.width_in) if rotated else (s.width_in, s.height_in)
            pieces = list(option.pieces)
            pieces[k] = Piece(s.id, along, across, rotated)
            for order in (pieces, sorted(pieces, key=lambda p: p.along_in)):
                try:
                    o = evaluate_strip(order, rules)
                except OptionEditError:
                    continue
                assert o.length_in > side.target_in + rules.threshold_in, f"{s.id} could have replaced {out}"


def test_a_directional_print_is_swapped_in_upright_only_but_may_be_turned_by_hand():
    inv = [Scrap("a", "a", 6.0, 3.0), Scrap("b", "b", 5.5, 3.0),
           Scrap("stripes", "stripes", 3.0, 6.0, directional=True)]
    rules = StripRules(target_in=10.0, seam_allowance_in=0.25, threshold_in=1.0)
    o = evaluate_strip([Piece("a", 6.0, 3.0, False), Piece("b", 5.5, 3.0, False)], rules)
    assert swap_candidates(o, "b", inv, rules) == []  # upright, stripes is only 3 in long
    turned = turn_piece(evaluate_strip([Piece("a", 6.0, 3.0, False), Piece("stripes", 3.0, 6.0, False)],
                                       StripRules(target_in=8.0, seam_allowance_in=0.25, threshold_in=1.0)),
                        "stripes", StripRules(target_in=10.0, seam_allowance_in=0.25, threshold_in=1.0))
    assert turned.pieces[1].rotated and turned.thickness_in == pytest.approx(2.5)


def test_lengths_in_messages_are_sewists_fractions_that_never_read_the_same_as_the_side():
    from ecofab.scraps.units import fine_in, fraction_in

    assert fraction_in(9.125) == '9 1/8"' and fraction_in(0.25) == '1/4"' and fraction_in(12.0) == '12"'
    # 9.07 rounds to 9 1/8 at eighths — as the 9 1/8 side does — so it is said to the sixteenth
    assert fine_in(9.07, 9.125) == '9 1/16"'
    assert fine_in(8.5, 9.125) == '8 1/2"'
