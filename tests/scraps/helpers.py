"""Validators for ScrapPack results: they check what any correct answer must satisfy, not one layout."""

from __future__ import annotations

import itertools

import pytest

from ecofab.scraps.model import Scrap, StripOption
from ecofab.scraps.strip_options import OptionRequest, option_waste
from tests.conftest import FIXTURES

FABSCRAP = FIXTURES / "scraps" / "fabscrap"
PHOTO = FIXTURES / "scraps" / "fabric_scraps_half.jpg"
POLYGONS = FIXTURES / "scraps" / "polygons"
EPS = 1e-6


def validate_option(option: StripOption, scraps: list[Scrap], req: OptionRequest) -> None:
    by_id = {s.id: s for s in scraps}
    sa = req.seam_allowance_in
    ids = [p.scrap_id for p in option.pieces]
    assert len(ids) == len(set(ids)), "a scrap is used twice"
    for p in option.pieces:
        s = by_id[p.scrap_id]
        expect = (s.height_in, s.width_in) if p.rotated else (s.width_in, s.height_in)
        assert (p.along_in, p.across_in) == pytest.approx(expect), "piece sizes do not match its scrap"
        assert not (p.rotated and s.directional), "a directional scrap was rotated"
    length = sum(p.along_in - 2 * sa for p in option.pieces)
    assert req.target_in - EPS <= length <= req.target_in + req.threshold_in + EPS, "length window violated"
    assert length == pytest.approx(option.length_in, abs=1e-5)
    thickness = min(p.across_in for p in option.pieces) - 2 * sa
    assert option.thickness_in == pytest.approx(thickness, abs=1e-5), "thickness is not the thinnest piece"
    if req.thickness_min_in is not None:
        assert thickness >= req.thickness_min_in - EPS
    if req.thickness_max_in is not None:
        assert thickness <= req.thickness_max_in + EPS
    if req.fabric_count_min is not None:
        assert len(ids) >= req.fabric_count_min
    if req.fabric_count_max is not None:
        assert len(ids) <= req.fabric_count_max
    assert set(req.required_scrap_ids) <= set(ids)
    waste, _ = option_waste(option.pieces, req.target_in, sa)
    assert option.wasted_in2 == pytest.approx(waste, abs=1e-5)


def validate_hole_free(state) -> None:
    """Finished pieces tile the bounding box exactly: no overlaps, no holes."""
    pieces = state.placed
    area = sum(p.width_in * p.height_in for p in pieces)
    assert area == pytest.approx(state.width_in * state.height_in, rel=1e-6), "holes in the patchwork"
    for a, b in itertools.combinations(pieces, 2):
        ox = min(a.x_in + a.width_in, b.x_in + b.width_in) - max(a.x_in, b.x_in)
        oy = min(a.y_in + a.height_in, b.y_in + b.height_in) - max(a.y_in, b.y_in)
        assert ox <= 1e-6 or oy <= 1e-6, f"pieces {a.scrap_id} and {b.scrap_id} overlap"


#: a work budget instead of a time budget: a count of MIP solves per options search, with time to spare, so what a
#: test finds does not depend on how fast or busy the machine is
WORK = {"time_budget_s": 600.0, "max_solves": 60}
