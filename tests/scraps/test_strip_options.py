from dataclasses import replace

import pulp
import pytest

from ecofab.scraps.inventory import load_image_folder, parse_size_csv
from ecofab.scraps.model import Piece
from ecofab.scraps.strip_options import OptionRequest, build_model, edges_of, option_waste, strip_options
from tests.scraps.helpers import FABSCRAP, validate_option


@pytest.fixture(scope="module")
def fabscrap():
    return load_image_folder(FABSCRAP)


@pytest.mark.parametrize("req", [
    OptionRequest(target_in=4.0),
    OptionRequest(target_in=6.5, thickness_min_in=1.2),
    OptionRequest(target_in=5.0, thickness_max_in=1.3, fabric_count_min=3),
    OptionRequest(target_in=3.0, fabric_count_max=2, seam_allowance_in=0.0),
    OptionRequest(target_in=4.0, required_scrap_ids=("s5",)),
], ids=["plain", "thickness-min", "thickness-max+count-min", "count-max+no-seams", "required"])
def test_every_option_satisfies_every_constraint(fabscrap, req):
    result = strip_options(fabscrap, req)
    assert result.options, result.notes
    for option in result.options:
        validate_option(option, fabscrap, req)
    keys = [o.key for o in result.options]
    assert len(keys) == len(set(keys)), "options repeat"
    assert result.found >= len(result.options)


def test_options_come_best_first_and_the_first_is_the_mip_optimum(fabscrap):
    req = OptionRequest(target_in=4.0, max_options=10, time_budget_s=10)
    result = strip_options(fabscrap, req)
    objectives = [o.objective for o in result.options]
    assert objectives == sorted(objectives)
    # the full model of section 5.4.3, solved in one piece, agrees on the optimum
    prob, _, _ = build_model(edges_of(fabscrap, req.seam_allowance_in), req)
    assert pulp.LpStatus[prob.solve(pulp.PULP_CBC_CMD(msg=False))] == "Optimal"
    assert objectives[0] == pytest.approx(pulp.value(prob.objective), abs=1e-4)


def _off_grid(scraps):
    """The same scraps 1/300 in larger: sizes off the knapsack's 1/100-inch grid (as a photo's are), which the
    search solves as MIPs."""
    return [replace(s, width_in=s.width_in + 1 / 300, height_in=s.height_in + 1 / 300) for s in scraps]


def test_the_budget_and_the_count_are_reported(fabscrap):
    few = strip_options(fabscrap, OptionRequest(target_in=6.0, max_options=3))
    assert len(few.options) == 3 and not few.budget_exhausted
    # a work budget of 5 MIP solves cannot give 500 options: it says so (a time budget would depend on the machine)
    rushed = strip_options(_off_grid(fabscrap), OptionRequest(target_in=6.0, max_options=500, time_budget_s=600,
                                                               max_solves=5))
    assert rushed.budget_exhausted and 0 < len(rushed.options) <= 5


@pytest.mark.parametrize("target_in", [3.0, 6.0, 9.5])
def test_the_knapsack_finds_the_same_best_options_as_the_mip(fabscrap, target_in):
    # on grid sizes each part of the search is solved by the compiled knapsack; a fabric-count limit that binds
    # nothing makes the search solve every part as a HiGHS MIP instead: the best values must agree
    by_knapsack = strip_options(fabscrap, OptionRequest(target_in=target_in, max_options=15, time_budget_s=600))
    by_mip = strip_options(fabscrap, OptionRequest(target_in=target_in, max_options=15, time_budget_s=600,
                                                   fabric_count_max=len(fabscrap)))
    assert len(by_knapsack.options) == len(by_mip.options) == 15
    assert [o.objective for o in by_knapsack.options] == pytest.approx([o.objective for o in by_mip.options],
                                                                        abs=1e-6)
    for option in by_knapsack.options:
        validate_option(option, fabscrap, OptionRequest(target_in=target_in))


def test_an_unreachable_side_returns_nothing_and_says_why():
    scraps = parse_size_csv("name,width_in,height_in\na,2,2\nb,2,3\n")
    result = strip_options(scraps, OptionRequest(target_in=30))
    assert result.options == [] and "short of" in result.notes[0]


def test_a_directional_scrap_is_never_rotated():
    scraps = [s.__class__(**{**s.__dict__, "directional": True}) for s in
              parse_size_csv("name,width_in,height_in\na,3,5.5\nb,3,5.5\nc,5.5,3\n")]
    result = strip_options(scraps, OptionRequest(target_in=5.0))
    assert result.options
    assert all(not p.rotated for o in result.options for p in o.pieces)


def test_waste_follows_the_leftover_rule():
    # thinnest piece 3 in across; a 5 in piece leaves a 2 x 4 in cut-off (kept), a 3.5 in one 0.5 x 4 (waste)
    pieces = (Piece("a", 4.0, 3.0, False), Piece("b", 4.0, 5.0, False), Piece("c", 4.0, 3.5, False))
    waste, leftovers = option_waste(pieces, target_in=10.0, sa=0.25)
    assert leftovers == [("b", 4.0, 2.0)]
    # 0.5 x 4 trimmed from c, plus the overhang (10.5 - 10) x 3 at the end
    assert waste == pytest.approx(0.5 * 4 + 0.5 * 3)


def _brute_force_objectives(scraps, req):
    """Every feasible option's MIP objective, by depth-first search over each scrap's three choices."""
    edges = edges_of(scraps, req.seam_allowance_in)
    by_scrap = {}
    for e in edges:
        by_scrap.setdefault(e.scrap_id, []).append(e)
    groups = list(by_scrap.values())
    values = []

    def dfs(k, chosen, length):
        if length > req.target_in + req.threshold_in + 1e-9:
            return
        if k == len(groups):
            if chosen and length >= req.target_in - 1e-9:
                t = min(e.thickness for e in chosen)
                if t - 1e-9 <= (req.thickness_max_in or 1e9) and t + 1e-9 >= (req.thickness_min_in or 0):
                    # superfluous pieces are never handed out (see _option)
                    if length - req.target_in <= max(e.length for e in chosen) + 1e-9:
                        values.append(sum(e.length * e.thickness for e in chosen) - req.target_in * t)
            return
        dfs(k + 1, chosen, length)
        for e in groups[k]:
            dfs(k + 1, chosen + [e], length + e.length)

    dfs(0, [], 0.0)
    return sorted(values)


@pytest.mark.parametrize("target,tmax", [(3.0, None), (5.0, None), (4.0, 1.4)])
def test_the_options_are_exactly_the_top_k_of_the_mip_objective(target, tmax):
    scraps = load_image_folder(FABSCRAP)[:9]
    req = OptionRequest(target_in=target, thickness_max_in=tmax, max_options=15, time_budget_s=20)
    result = strip_options(scraps, req)
    expected = _brute_force_objectives(scraps, req)[: req.max_options]
    assert [o.objective for o in result.options] == pytest.approx(expected, abs=1e-4)
    assert len({o.key for o in result.options}) == len(result.options)


def test_a_search_out_of_time_still_gives_the_best_strips(fabscrap, monkeypatch):
    # a loaded CI machine: the first search of a process spent its 2 s budget before any option (numba's load), and
    # the page got none. Now every branch (one per thinnest edge) is solved whatever the clock says
    import types

    from ecofab.scraps import strip_options as module

    ticks = iter(range(0, 10**6, 10))  # every reading of the clock 10 s after the one before
    monkeypatch.setattr(module, "time", types.SimpleNamespace(monotonic=lambda: float(next(ticks))))
    late = strip_options(fabscrap, OptionRequest(target_in=6.0, max_options=10, time_budget_s=2.0))
    assert late.budget_exhausted and late.options
    best = strip_options(fabscrap, OptionRequest(target_in=6.0, max_options=1, time_budget_s=600)).options[0]
    assert late.options[0].objective == pytest.approx(best.objective)
