"""A photo and its outlines reopen from the set after a reload, and a scrap the extraction missed is added by its
outline (issue 21, item 5): the set lists its photos (size, calibration, regions extraction was unsure of), serves
each photo, and takes a new outline clicked on it."""

import io

from PIL import Image

from tests.scraps.helpers import PHOTO


def _set_with_photo(client):
    set_id = client.post("/api/scraps/sets", json={"name": "photo"}).get_json()["id"]
    up = client.post(f"/api/scraps/sets/{set_id}/photos", data={"file": (io.BytesIO(PHOTO.read_bytes()), "table.jpg")},
                     content_type="multipart/form-data")
    assert up.status_code == 201
    return set_id, up.get_json()


def test_the_set_lists_its_photo_and_serves_it(client):
    set_id, added = _set_with_photo(client)
    # what a reloaded page reads: the set alone
    s = client.get(f"/api/scraps/sets/{set_id}").get_json()
    assert [p["id"] for p in s["photos"]] == [added["photo"]["id"]]
    photo = s["photos"][0]
    assert photo["name"] == "table.jpg" and photo["uncertain"] == []
    with Image.open(PHOTO) as original:
        assert (photo["width_px"], photo["height_px"]) == original.size
    # every scrap found on it points back to it with its outline
    assert sum(1 for x in s["scraps"] if x["source"] and x["source"]["photo"] == photo["id"]) == 4
    served = client.get(f"/api/scraps/sets/{set_id}/photos/{photo['id']}")
    assert served.status_code == 200 and served.mimetype == "image/jpeg" and served.data == PHOTO.read_bytes()
    assert client.get(f"/api/scraps/sets/{set_id}/photos/nope").status_code == 404


def test_a_missed_scrap_is_added_by_its_corners(client):
    set_id, added = _set_with_photo(client)
    photo = added["photo"]
    ppi = photo["pixels_per_inch"]
    # a 3 × 2 in rectangle of the table, clicked corner by corner
    x0, y0 = 20 * ppi, 14 * ppi
    corners = [[x0, y0], [x0 + 3 * ppi, y0], [x0 + 3 * ppi, y0 + 2 * ppi], [x0, y0 + 2 * ppi]]
    resp = client.post(f"/api/scraps/sets/{set_id}/photos/{photo['id']}/scraps", json={"polygon": corners})
    assert resp.status_code == 201
    body = resp.get_json()
    (new_id,) = body["added"]
    scrap = next(x for x in body["set"]["scraps"] if x["id"] == new_id)
    # its size is the rectangle's, to within the pixel trimmed off each side
    assert abs(scrap["width_in"] - 3) < 4 / ppi and abs(scrap["height_in"] - 2) < 4 / ppi
    assert scrap["source"]["photo"] == photo["id"] and scrap["name"] == "table.jpg #5"
    assert body["set"]["count"] == 5
    # undo is deleting it
    assert client.delete(f"/api/scraps/sets/{set_id}/scraps/{new_id}").get_json()["count"] == 4
    # bad outlines and unknown photos say what is wrong
    for polygon in ([[0, 0], [1, 1]], [[0, 0], [10, 0], [20, 0]], "abc"):
        bad = client.post(f"/api/scraps/sets/{set_id}/photos/{photo['id']}/scraps", json={"polygon": polygon})
        assert bad.status_code == 422 and bad.content_type == "application/problem+json", polygon
    missing = client.post(f"/api/scraps/sets/{set_id}/photos/nope/scraps", json={"polygon": corners})
    assert missing.status_code == 404 and missing.content_type == "application/problem+json"
