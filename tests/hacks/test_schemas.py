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


# --- the user's own parts: a nested schema, not a free-form object ------------------------------------------

MY_HOOK = {"name": "MyHook", "attach_length": 40.0,
           "prims": [{"var": "hook", "type": "Hook", "params": {"arc_radius": 15, "arc_angle": 200, "thickness": 2},
                      "pos": [0, 0, 0], "rot": [0, 0, 0], "is_open": True}]}


def test_every_shipped_part_is_a_valid_user_part_in_the_librarys_own_file_shape():
    """The user-parts check takes "a JSON file of parts in the library's shape": data/parts.json is one (its
    shape parameters as JSON text, keys the schema leaves out such as bbox_extent); its two parametric
    turnbuckles are named by their parameters, which a program cannot call by name."""
    import json

    from ecofab.hacks.library import DATA

    shipped = [p for p in json.loads(DATA.read_text()) if not p["name"].startswith("ParamTurnbuckle(")]
    assert len(shipped) == 54
    loaded = schemas.UserPartSchema(many=True).load(shipped)
    # JSON text becomes the object it spells; extra keys are left out
    first = shipped[0]
    assert loaded[0]["prims"][0]["params"] == json.loads(first["prims"][0]["params"])
    assert "bbox_extent" in first and "bbox_extent" not in loaded[0]


def test_a_malformed_user_part_is_refused_by_the_schema_naming_the_field(client):
    cases = {
        "name": {**MY_HOOK, "name": "my hook"},  # not a name a program can call
        "prims": {**MY_HOOK, "prims": []},  # no primitive
        "pos": {**MY_HOOK, "prims": [{**MY_HOOK["prims"][0], "pos": [0, 0]}]},  # not (x, y, z)
        "params": {**MY_HOOK, "prims": [{**MY_HOOK["prims"][0], "params": {"arc_radius": "big"}}]},
        "faces": {**MY_HOOK, "mesh": {"vertices": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "faces": [[0, 1]]}},
    }
    for field, part in cases.items():
        for path in ("/api/hacks/user-parts", "/api/hacks/programs"):
            r = client.post(path, json={"parts": [part], "program": "x = 1"})
            assert r.status_code == 422, (field, path)
            assert field in json_text(r.get_json()["errors"]), (field, path, r.get_json())
    # the well-formed part passes the schema and the library's own checks
    r = client.post("/api/hacks/user-parts", json={"parts": [MY_HOOK]})
    assert r.status_code == 200 and r.get_json()[0]["name"] == "MyHook"


def json_text(value: object) -> str:
    import json

    return json.dumps(value)
