"""The knit schemas (knit/schemas.py) are the one definition of each resource — the OpenAPI document and the
pages' generated types come from them. What the use cases return, before serialisation (which would drop an
undeclared field silently), must satisfy them exactly."""

from __future__ import annotations

import trimesh

from ecofab.knit import schemas, services
from ecofab.knit.mesh.fixtures import fixture
from tests.fake_uow import FakeUnitOfWork


def test_mesh_check_field_layout_and_template_match_their_schemas():
    uow = FakeUnitOfWork()
    V, F, rules = fixture("hat")
    ids = []
    for s in (0.9, 1.0):
        data = trimesh.Trimesh(V * [s, s, 1.0], F, process=False).export(file_type="obj").encode()
        made = services.create_mesh(uow, data, f"hat-{s}.obj").to_dict()
        assert schemas.MeshSummary().validate(made) == {}
        ids.append(made["id"])
    surface = services.mesh_surface(uow, ids[1])
    assert schemas.RulesCheck().validate(services.check_rules(surface, rules).to_dict()) == {}
    assert schemas.FieldResult().validate(services.build_field(surface, rules).to_dict()) == {}
    layout = services.build_grid_map(surface, rules, 2.0).to_dict()
    assert layout["coarse_mesh"]["patches"] and schemas.GridResult().validate(layout) == {}
    template = services.template_layout_view(uow, ids, rules, 2.0).to_dict()
    assert schemas.TemplateResult().validate(template) == {}


def test_a_design_and_a_pattern_match_their_schemas():
    from ecofab.knit.mesh.fixtures import fixture
    from ecofab.knit.mesh.surface import surface_from_arrays
    from ecofab.knit.pattern_services import design_view, pattern_view

    V, F, rules = fixture("capsule")
    layout = services.build_grid_map(surface_from_arrays(V, F, "capsule"), rules).to_dict()
    design = design_view(layout, {"patches": [{"patch": 0, "texture": "moss"}]}).to_dict()
    assert design["result"]["knittable"] and schemas.DesignResult().validate(design) == {}
    unsat = design_view(layout, {"seams": [{"side": s["id"], "seam": False} for s in design["sides"]
                                            if s["twin"] is not None]}).to_dict()
    assert not unsat["result"]["knittable"] and schemas.DesignResult().validate(unsat) == {}
    pattern = pattern_view(layout, {}, "8x10", validate=False).to_dict()
    assert not pattern["validated"] and schemas.PatternResult().validate(pattern) == {}


def test_the_schemas_name_the_cores_rules_and_label_kinds():
    # the schemas spell the codes out (importing the cores would bring scipy into the web process at start)
    from ecofab.knit.layout.labelling import LEANS, SHAPINGS, Lean, Orientation, Shaping
    from ecofab.knit.mesh.rules import RULES

    assert schemas.RULE_CODES == tuple(RULES)
    assert schemas.ORIENTATION_NAMES == tuple(o.name for o in Orientation)
    assert schemas.SHAPING_NAMES == SHAPINGS == tuple(s.label for s in Shaping)
    assert schemas.LEAN_NAMES == LEANS == tuple(x.label for x in Lean)


def test_a_rules_document_is_read_into_typed_annotations_with_the_defaults():
    from ecofab.knit.mesh.annotations import StrokeDirection

    doc = {"grid_cm": 2,
           "rules": [{"rule": "C3", "at": [0, 0, 10]}, {"rule": "E1", "at": [1, 2, 3], "axis": [0, 1, 0]}],
           "strokes": [{"points": [[0, 0, 0], [1, 0, 0]], "direction": "wale"}],
           "features": [{"points": [[0, 0, 0], [0, 1, 0]], "seam": True}], "title": "kept out"}
    a = schemas.read_annotations(doc)
    assert a.grid_cm == 2 and [r.rule for r in a.rules] == ["C3", "E1"]
    assert a.rules[0].spread_cm == 0.0 and a.rules[0].axis is None and a.rules[1].axis == (0.0, 1.0, 0.0)
    assert a.strokes[0].direction is StrokeDirection.WALE and a.strokes[0].hard is False
    assert a.features[0].seam and not a.features[0].closed and a.seams == () and a.symmetry is None


def test_a_document_of_the_wrong_shape_is_refused_naming_each_entry():
    import pytest

    with pytest.raises(schemas.DocumentRejected) as bad:
        schemas.read_annotations({"rules": [{"rule": "C3", "at": [0, 0]}, {"rule": "Z1", "at": [0, 0, 0]}]})
    assert bad.value.input == "rules" and bad.value.where == ("rules", 0, "at")
    assert [p.split(":")[0] for p in bad.value.problems] == ["rules[0].at", "rules[1].rule"]
    with pytest.raises(schemas.DocumentRejected) as labels:
        schemas.read_labels({"patches": [{"patch": 0, "orientation": "up"}], "seams": [{"side": "3", "seam": True}]})
    assert labels.value.where == ("labels", "patches", 0, "orientation")
    assert {p.split(":")[0] for p in labels.value.problems} == {"labels.patches[0].orientation", "labels.seams[0].side"}


def test_labels_are_read_into_the_cores_enums():
    from ecofab.knit.layout.labelling import Lean, Orientation, Shaping

    req = schemas.read_labels({"patches": [{"patch": 2, "orientation": "N", "shaping": "short-rows", "lean": "left"},
                                           {"patch": 0}], "equal_counts": [[1, 4]], "textures": {"mine": ["kp"]}})
    first, second = req.patches
    assert (first.orientation, first.shaping, first.lean) == (Orientation.N, Shaping.SHORT_ROWS, Lean.LEFT)
    assert first.orientation == 2 and second.orientation is None and second.texture is None  # N is the third side
    assert req.equal_counts == ((1, 4),) and req.textures == {"mine": ("kp",)}


def test_a_label_of_an_unknown_kind_is_the_schemas_422_field_by_field(client):
    # refused before the handler runs (the layout is not even looked up): the document never reaches the core
    bad = client.post("/api/knit/designs", json={"layout_id": "x", "labels": {"patches": [{"patch": 0,
                                                                                        "shaping": "twisted"}]}})
    assert bad.status_code == 422 and "shaping" in bad.get_json()["errors"]["labels"]["patches"]["0"]
