"""The knittability model (knit/labelling.py) against an independent checker written here: roles of each shared
side from the patch grids, then the start rows as a system of difference constraints solved by Bellman–Ford
(networkx) — a labelling is knittable exactly when that system has a solution."""

from __future__ import annotations

import itertools

import networkx as nx
import pytest

from ecofab.knit.layout.labelling import (
    LabelError,
    check_labelling,
    complete_labelling,
    side_role,
)
from ecofab.knit.layout.patch_grid import ORIENTATIONS, patch_layout
from ecofab.knit.mesh.fixtures import FIXTURES, fixture
from ecofab.knit.mesh.surface import surface_from_arrays
from ecofab.knit.pipeline import labelling_of
from ecofab.knit.services import build_grid_map
from ecofab.knit.views import LabelResultView


def _layout(name):
    V, F, rules = fixture(name)
    out = build_grid_map(surface_from_arrays(V, F, name), rules).to_dict()
    return patch_layout(out["quad_mesh"], out["coarse_mesh"])


@pytest.fixture(scope="module")
def layouts():
    return {name: _layout(name) for name in FIXTURES}


def _constraints(layout, orientation, seamed):
    """The start-row constraints t[b] - t[a] >= w of a complete labelling, or None when a shared side that is not
    a seam joins two patches in a way no yarn path can (two first rows, a row end against a row, …)."""
    out = []
    for a, b in layout.interior_pairs():
        if a.id in seamed:
            continue
        ga, gb = layout.grids[a.patch], layout.grids[b.patch]
        oa, ob = orientation[a.patch], orientation[b.patch]
        ra, rb = side_role(a.label, oa), side_role(b.label, ob)
        if (ra, rb) == ("top", "bottom"):
            out.append((a.patch, b.patch, ga.height(oa)))
        elif (ra, rb) == ("bottom", "top"):
            out.append((b.patch, a.patch, gb.height(ob)))
        elif ra == rb == "wale":
            # rows lined up: the same quad row on both sides of every shared edge, progressing the same way
            rows_a, rows_b = ga.rows(oa), gb.rows(ob)
            ka = {int(q): k for k, q in enumerate(ga.quads)}
            kb = {int(q): k for k, q in enumerate(gb.quads)}
            offsets = {int(rows_a[ka[q]]) - int(rows_b[kb[q2]]) for q, _, q2, _ in a.edges}
            # the next edge along the side: rows must grow the same way on both
            steps = {(int(rows_a[ka[e1[0]]]) - int(rows_a[ka[e0[0]]]), int(rows_b[kb[e1[2]]]) - int(rows_b[kb[e0[2]]]))
                     for e0, e1 in zip(a.edges, a.edges[1:], strict=False)}
            if len(offsets) != 1 or any(x != y for x, y in steps):
                return None
            d = offsets.pop()  # t[a] + row_a = t[b] + row_b  →  t[b] - t[a] = d
            out += [(a.patch, b.patch, d), (b.patch, a.patch, -d)]
        else:
            return None
    return out


def _knittable(layout, orientation, seamed):
    for g in layout.grids:
        if g.wraps_along_wale(orientation[g.id]):
            return False
    cons = _constraints(layout, orientation, seamed)
    if cons is None:
        return False
    g = nx.DiGraph()
    g.add_nodes_from(range(len(layout.grids)))
    for a, b, w in cons:  # longest paths must stay finite: shortest paths on -w without a negative cycle
        if g.has_edge(a, b):
            g[a][b]["weight"] = min(g[a][b]["weight"], -w)
        else:
            g.add_edge(a, b, weight=-w)
        if a == b and w > 0:
            return False
    return not nx.negative_edge_cycle(g)


def said_orientation(result):
    """The first patch's orientation as the answer says it (S, E, N or W), as its index."""
    return ORIENTATIONS.index(LabelResultView.of(result).to_dict()["labels"]["patches"][0]["orientation"])


def _complete(result):
    said = LabelResultView.of(result).to_dict()["labels"]["patches"]
    orientation = {p["patch"]: ORIENTATIONS.index(p["orientation"]) for p in said}
    return orientation, set(result.seams)


@pytest.mark.parametrize("name", sorted(FIXTURES))
def test_completing_an_empty_labelling_gives_a_knittable_design(layouts, name):
    layout = layouts[name]
    result = complete_labelling(layout, labelling_of({}, layout))
    assert result.sat
    orientation, seamed = _complete(result)
    assert _knittable(layout, orientation, seamed)
    # the starts it reports satisfy every constraint it was built from
    for a, b, w in _constraints(layout, orientation, seamed):
        assert result.start_rows[b] - result.start_rows[a] >= w


def test_the_completion_has_the_fewest_seams(layouts):
    # every orientation of every patch and every choice of seams on the pants, by brute force
    layout = layouts["pants"]
    pairs = [a for a, _ in layout.interior_pairs()]
    best = None
    for orient in itertools.product(range(4), repeat=len(layout.grids)):
        for mask in range(1 << len(pairs)):
            seamed = {pairs[i].id for i in range(len(pairs)) if mask >> i & 1}
            if _knittable(layout, dict(enumerate(orient)), seamed):
                cost = sum(len(s.edges) for s in pairs if s.id in seamed)
                best = cost if best is None else min(best, cost)
    result = complete_labelling(layout, labelling_of({}, layout))
    assert sum(len(layout.sides[s].edges) for s in result.seams) == best


def test_the_hat_completion_needs_no_more_seam_than_any_orientation_forces(layouts):
    # a lower bound: for each orientation the sides whose roles cannot meet must be seamed
    layout = layouts["hat"]
    pairs = layout.interior_pairs()
    feasible_costs, forced = [], []
    for orient in itertools.product(range(4), repeat=len(layout.grids)):
        o = dict(enumerate(orient))
        bad = {a.id for a, _ in pairs if _constraints(layout, o, {p.id for p, _ in pairs} - {a.id}) is None}
        cost = sum(len(layout.sides[s].edges) for s in bad)
        forced.append(cost)
        if _knittable(layout, o, bad):
            feasible_costs.append(cost)
    result = complete_labelling(layout, labelling_of({}, layout))
    got = sum(len(layout.sides[s].edges) for s in result.seams)
    assert min(forced) <= got <= min(feasible_costs)


def test_validation_agrees_with_the_independent_checker_on_complete_labellings(layouts):
    layout = layouts["hat"]
    pairs = [a for a, _ in layout.interior_pairs()]
    checked = 0
    for n, orient in enumerate(itertools.product(range(4), repeat=len(layout.grids))):
        if n % 37:  # a spread of the 1024 orientations (deterministic)
            continue
        for seamed in (set(), {pairs[0].id, pairs[3].id}, {p.id for p in pairs}):
            doc = {"patches": [{"patch": p, "orientation": ORIENTATIONS[o]} for p, o in enumerate(orient)],
                   "seams": [{"side": p.id, "seam": p.id in seamed} for p in pairs]}
            result = check_labelling(layout, labelling_of(doc, layout))
            assert result.sat == _knittable(layout, dict(enumerate(orient)), seamed), (orient, seamed)
            checked += 1
    assert checked > 60


def test_a_cycle_of_patches_each_continuing_the_next_is_unsat_and_the_core_names_it(layouts):
    layout = layouts["hat"]
    pairs = layout.interior_pairs()
    everything = {a.id for a, _ in pairs}
    # an orientation where the ring of patches round the hat feeds back into itself (found by brute force): every
    # ring side joins one patch's last row to the next's first, and the dependency graph has a cycle
    for orient in itertools.product(range(4), repeat=len(layout.grids)):
        o = dict(enumerate(orient))
        cons = []
        for a, b in pairs:
            ra, rb = side_role(a.label, o[a.patch]), side_role(b.label, o[b.patch])
            if (ra, rb) == ("top", "bottom"):
                cons.append((a.patch, b.patch, a.id))
            elif (ra, rb) == ("bottom", "top"):
                cons.append((b.patch, a.patch, a.id))
        g = nx.DiGraph([(x, y, {"side": s}) for x, y, s in cons])
        cycles = list(nx.simple_cycles(g))
        if cycles:
            cycle = cycles[0]
            break
    else:
        pytest.fail("no orientation of the hat has a dependency cycle")
    cycle_sides = {g[x][y]["side"] for x, y in zip(cycle, cycle[1:] + cycle[:1], strict=True)}
    doc = {"patches": [{"patch": p, "orientation": ORIENTATIONS[v]} for p, v in o.items()],
           "seams": [{"side": s, "seam": False} for s in sorted(cycle_sides)]
                    + [{"side": s, "seam": True} for s in sorted(everything - cycle_sides)]}
    result = check_labelling(layout, labelling_of(doc, layout))
    assert not result.sat
    assert set(cycle) <= set(result.patches_named)
    said = " ".join(result.explanation)
    assert "meet along side" in said and "forbade a seam" in said
    # freeing those seams again makes it knittable, and the completion cuts the cycle with a seam
    freed = {**doc, "seams": [{"side": s, "seam": True} for s in sorted(everything - cycle_sides)]}
    completed = complete_labelling(layout, labelling_of(freed, layout))
    assert completed.sat and set(completed.seams) & cycle_sides


def test_a_tube_is_worked_in_rounds_and_a_row_along_it_is_refused(layouts):
    layout = layouts["tube"]
    g = layout.grids[0]
    along = next(o for o in range(4) if g.wraps_along_wale(o))
    result = check_labelling(layout, labelling_of({"patches": [{"patch": 0, "orientation": ORIENTATIONS[along]}]},
                                                     layout))
    assert not result.sat and "is a tube" in " ".join(result.explanation)
    done = complete_labelling(layout, labelling_of({}, layout))
    assert done.sat and g.courses_closed(said_orientation(done))


def test_short_rows_spread_to_patches_worked_side_by_side(layouts):
    layout = layouts["capsule"]
    done = complete_labelling(layout, labelling_of({}, layout))
    orientation, seamed = _complete(done)
    # a pair worked side by side (both row-end sides, not seamed)
    a, b = next((a, b) for a, b in layout.interior_pairs() if a.id not in seamed
                and side_role(a.label, orientation[a.patch]) == side_role(b.label, orientation[b.patch]) == "wale")
    doc = {"patches": [{"patch": a.patch, "orientation": ORIENTATIONS[orientation[a.patch]], "shaping": "short-rows"},
                       {"patch": b.patch, "orientation": ORIENTATIONS[orientation[b.patch]], "shaping": "none"}],
           "seams": [{"side": a.id, "seam": False}]}
    result = check_labelling(layout, labelling_of(doc, layout))
    assert not result.sat and any("short rows in one need short rows" in e for e in result.explanation)


def test_labels_that_do_not_fit_the_layout_are_refused_with_where(layouts):
    layout = layouts["hat"]
    for doc, where in [({"patches": [{"patch": 99}]}, "patches[0]"),
                       ({"patches": [{"patch": 0, "orientation": "up"}]}, "patches[0].orientation"),
                       ({"patches": [{"patch": 0, "texture": "tweed"}]}, "no texture"),
                       ({"seams": [{"side": 3, "seam": True}]}, "seams[0]"),  # side 3 is on the brim
                       ({"textures": {"mine": ["kkx"]}}, "texture mine")]:
        with pytest.raises(LabelError, match=where.replace("[", r"\[").replace("]", r"\]")):
            labelling_of(doc, layout)


def test_checks_answered_side_by_side_by_threads_agree_with_one_at_a_time(layouts):
    # the web server answers labelling checks on several threads; Z3's one global context once made two at once fail
    # ("not a valid ast", a 500) — each answer must be what the same check gives alone
    from concurrent.futures import ThreadPoolExecutor

    layout = layouts["hat"]
    pairs = [a.id for a, _ in layout.interior_pairs()]
    docs = [{"seams": [{"side": s, "seam": bool(k >> i & 1)} for i, s in enumerate(pairs[:3])]} for k in range(8)]
    docs.append({"seams": [{"side": s, "seam": False} for s in pairs]})  # no seam anywhere: not knittable

    def answer(doc):
        labels = labelling_of(doc, layout)
        checked, completed = check_labelling(layout, labels), complete_labelling(layout, labels)
        return checked.sat, completed.sat, completed.seams

    alone = [answer(d) for d in docs]
    assert any(a[0] for a in alone) and not alone[-1][0]
    with ThreadPoolExecutor(max_workers=6) as pool:
        together = list(pool.map(answer, docs * 3))
    assert together == alone * 3
