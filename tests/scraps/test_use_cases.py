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
    set_id = services.create_set(uow, "table")["id"]
    before = uow.committed
    out = services.add_photo(uow, set_id, _png(PHOTO.read_bytes()), "table.png")
    assert uow.committed == before + 1  # one commit for the photo, every crop and the set
    blobs = uow.tables["blobs"]
    assert blobs[out["photo"]["id"]].media_type == "image/png"  # a PNG photo is not stored as JPEG
    crops = [s["image"] for s in out["set"]["scraps"]]
    assert len(crops) == 4 and all(blobs[c].media_type == "image/png" for c in crops)
    jpeg = services.add_photo(uow, set_id, PHOTO.read_bytes(), "table.jpg")
    assert uow.tables["blobs"][jpeg["photo"]["id"]].media_type == "image/jpeg"


def test_an_upload_that_cannot_be_added_leaves_no_photo_and_no_crops(uow):
    set_id = services.create_set(uow, "table")["id"]
    uow.scrap_sets.stale_saves = 10 ** 6  # every save of the set loses its race
    with pytest.raises(Conflict):
        services.add_photo(uow, set_id, PHOTO.read_bytes(), "table.jpg")
    uow.scrap_sets.stale_saves = 0
    assert uow.tables["blobs"] == {} and services.get_set(uow, set_id)["count"] == 0


def test_concurrent_uploads_are_appended_not_refused(uow):
    set_id = services.create_set(uow, "table")["id"]
    uow.scrap_sets.stale_saves = 3  # three other uploads saved first
    out = services.add_csv(uow, set_id, "name,width_in,height_in\na,3,4\nb,5,6\n", "sizes.csv")
    assert len(out["added"]) == 2 and services.get_set(uow, set_id)["count"] == 2
