"""FabHacks' schemas (hacks/schemas.py) are the one definition of each resource — the OpenAPI document and the
pages' generated types come from them. What the use cases return, before serialisation (which would drop an
undeclared field silently), must satisfy them exactly."""

from __future__ import annotations

from pathlib import Path

from ecofab.hacks import schemas, services

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "hacks"


def test_the_library_and_a_part_match_their_schemas():
    library = [p.to_dict() for p in services.library_view()]
    assert len(library) >= 50 and schemas.PartSchema(many=True).validate(library) == {}
    assert schemas.PartDetailSchema().validate(services.part_view(library[0]["name"]).to_dict()) == {}


def test_a_check_with_and_without_findings_matches_its_schema():
    ok = services.check_program((EXAMPLES / "bird_feeder.fabhal").read_text(), closure=False).to_dict()
    assert ok["ok"] and schemas.ProgramCheck().validate(ok) == {}
    from tests.hacks.programs import BRIDGE  # a loop the quick reject refuses, with its line

    bad = services.check_program(BRIDGE, closure=False).to_dict()
    assert not bad["ok"] and bad["diagnostics"] and schemas.ProgramCheck().validate(bad) == {}


def test_solve_and_search_results_match_their_schemas():
    reached = services.solve_program((EXAMPLES / "demo.fabhal").read_text(), 8, True, None).to_dict()
    assert reached["verdict"] == "reached" and schemas.SolveResult().validate(reached) == {}
    search = services.search_programs((EXAMPLES / "search" / "clip_lights.fabhal").read_text(),
                                      {"N": [3], "EXT": [25.135], "RING": ["RingXS"]}, 4,
                                      lambda *a, **k: None).to_dict()
    assert search["count"] == 1 and schemas.SearchResult().validate(search) == {}
