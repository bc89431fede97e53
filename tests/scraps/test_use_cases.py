"""ScrapPack use cases as units of work (in-memory unit of work; the SQL path is covered by test_api)."""

from __future__ import annotations

import io

import pytest
from PIL import Image

from ecofab.errors import Conflict
from ecofab.scraps import services
from tests.fake_uow import FakeUnitOfWork
from tests.scraps.helpers import PHOTO


@pytest.fixture
def uow():
    return FakeUnitOfWork()


def _png(jpeg: bytes) -> bytes:
    buf = io.BytesIO()
    Image.open(io.BytesIO(jpeg)).save(buf, format="PNG")
    return buf.getvalue()


def test_a_photo_and_its_crops_land_in_one_transaction_with_their_real_types(uow):
    set_id = services.create_set(uow, "table").id
    before = uow.committed
    out = services.add_photo(uow, set_id, _png(PHOTO.read_bytes()), "table.png")
    assert uow.committed == before + 1  # one commit for the photo, every crop and the set
    blobs = uow.tables["blobs"]
    assert blobs[out.photo["id"]].media_type == "image/png"  # a PNG photo is not stored as JPEG
    crops = [s.image for s in out.set.scraps]
    assert len(crops) == 4 and all(blobs[c].media_type == "image/png" for c in crops)
    jpeg = services.add_photo(uow, set_id, PHOTO.read_bytes(), "table.jpg")
    assert uow.tables["blobs"][jpeg.photo["id"]].media_type == "image/jpeg"


def test_an_upload_that_cannot_be_added_leaves_no_photo_and_no_crops(uow):
    set_id = services.create_set(uow, "table").id
    uow.scrap_sets.stale_saves = 10 ** 6  # every save of the set loses its race
    with pytest.raises(Conflict):
        services.add_photo(uow, set_id, PHOTO.read_bytes(), "table.jpg")
    uow.scrap_sets.stale_saves = 0
    assert uow.tables["blobs"] == {} and services.get_set(uow, set_id).count == 0


def test_concurrent_uploads_are_appended_not_refused(uow):
    set_id = services.create_set(uow, "table").id
    uow.scrap_sets.stale_saves = 3  # three other uploads saved first
    out = services.add_csv(uow, set_id, "name,width_in,height_in\na,3,4\nb,5,6\n", "sizes.csv")
    assert len(out.added) == 2 and services.get_set(uow, set_id).count == 2


def test_what_the_use_cases_return_is_exactly_what_the_schemas_declare(uow):
    """The schemas (scraps/schemas.py) are the one definition of each resource: the OpenAPI document and the
    page's generated types come from them. Validated before serialisation (which would drop an undeclared field
    silently): every required field present, none undeclared, every type right."""
    from ecofab.scraps import schemas

    set_id = services.create_set(uow, "table").id
    added = services.add_photo(uow, set_id, PHOTO.read_bytes(), "table.jpg")
    assert schemas.AddResult().validate(added.to_dict()) == {}
    csv = "name,width_in,height_in,colour\n" + "".join(f"p{i},{3 + i % 4},{2.5 + i % 3 * 0.5},#aa{i:02x}40\n"
                                                       for i in range(16))
    services.add_csv(uow, set_id, csv, "sizes.csv")
    binned = services.auto_bin(uow, set_id, "colour", "dominant", None)
    assert schemas.SetSchema().validate(binned.to_dict()) == {} and binned.bins
    assert schemas.SetSummary(many=True).validate([v.to_dict() for v in services.list_sets(uow)]) == {}
    # the commands are what the schemas load a request body into
    session = services.create_session(uow, schemas.SessionCreate().load({"set_id": set_id, "strategy": "log-cabin"}))
    assert schemas.SessionSchema().validate(session.to_dict()) == {}
    options = services.run_options(uow, {"session_id": session.id, "max_options": 4, "time_budget_s": 1.0},
                                   lambda *a, **k: None)
    assert options.options and schemas.OptionsResult().validate(options.to_dict()) == {}
    option = options.options[0].to_dict()
    placed = services.place_option(uow, session.id, schemas.PlaceBody().load({"option": option,
                                                                             "version": session.version}))
    assert placed.placed and schemas.SessionSchema().validate(placed.to_dict()) == {}
    targeted = services.set_target(uow, session.id, schemas.TargetSchema().load({"width_in": 20, "height_in": 20}))
    assert schemas.SessionSchema().validate(targeted.to_dict()) == {}
    assert schemas.SessionSummary(many=True).validate([v.to_dict() for v in services.list_sessions(uow, set_id)]) == {}
    assert schemas.InstructionsView().validate(services.instructions_view(uow, session.id).to_dict()) == {}
    fresh = services.run_options(uow, {"session_id": session.id, "max_options": 3, "time_budget_s": 1.0},
                                 lambda *a, **k: None).options[0].to_dict()
    swaps = services.list_swaps(uow, session.id, schemas.SwapsBody().load(
        {"option": fresh, "scrap_id": fresh["pieces"][0]["scrap_id"], "version": targeted.version}))
    assert schemas.SwapsView().validate(swaps.to_dict()) == {}


def test_a_stored_session_keeps_each_step_as_its_change_and_reads_back_exactly():
    import dataclasses
    import json

    from ecofab.scraps.inventory import parse_size_csv
    from ecofab.scraps.session import PackingSession, SessionSettings

    csv = "name,width_in,height_in\n" + "".join(f"p{i},{3 + i % 4},{2.5 + i % 3 * 0.5}\n" for i in range(40))
    session = PackingSession(parse_size_csv(csv, where="sizes.csv"), SessionSettings(strategy="log-cabin"))
    session.auto_complete(time_budget_s=600.0, max_solves=60)
    session.undo()
    assert len(session.states) > 5
    stored = json.loads(json.dumps(session.to_dict()))
    back = PackingSession.from_dict(stored)
    assert back.states == session.states and back.cursor == session.cursor
    # a scrap never sewn in is stored twice (the originals and the first state), not once per step
    unused = next(s.id for s in session.states[-1].inventory if "~" not in s.id)
    assert json.dumps(stored).count(f'"{unused}"') == 2
    # sessions stored before (every state whole) still read
    legacy = {**stored, "states": [dataclasses.asdict(s) for s in session.states]}
    assert PackingSession.from_dict(json.loads(json.dumps(legacy))).states == session.states
