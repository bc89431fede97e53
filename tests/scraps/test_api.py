"""The ScrapPack REST resource end to end, with jobs run inline (immediate mode)."""

import io

import numpy as np
import pypdf
import pytest
from PIL import Image

from tests.scraps.helpers import FABSCRAP, PHOTO

CSV = "name,width_in,height_in,colour\n" + "".join(
    f"piece {i},{3 + (i % 4) * 0.75},{2.5 + (i % 3) * 0.5},#{(40 * i) % 256:02x}{(90 + 13 * i) % 256:02x}80\n"
    for i in range(24))


def upload(client, path, name, data, **form):
    return client.post(path, data={"file": (io.BytesIO(data), name), **form}, content_type="multipart/form-data")


@pytest.fixture
def scrap_set(client):
    set_id = client.post("/api/scraps/sets", json={"name": "my scraps"}).get_json()["id"]
    resp = upload(client, f"/api/scraps/sets/{set_id}/csv", "sizes.csv", CSV.encode())
    assert resp.status_code == 201, resp.get_json()
    return set_id


def test_photos_images_and_csv_fill_a_set(client, scrap_set):
    photo = upload(client, f"/api/scraps/sets/{scrap_set}/photos", "table.jpg", PHOTO.read_bytes())
    assert photo.status_code == 201, photo.get_json()
    body = photo.get_json()
    assert len(body["added"]) == 4 and body["photo"]["pixels_per_inch"] == pytest.approx(52.2, abs=1.5)
    files = [(io.BytesIO((FABSCRAP / n).read_bytes()), n) for n in ("0.png", "1.png")]
    images = client.post(f"/api/scraps/sets/{scrap_set}/images", data={"file": files, "pixels_per_inch": "100"},
                         content_type="multipart/form-data")
    assert images.status_code == 201
    got = client.get(f"/api/scraps/sets/{scrap_set}").get_json()
    assert got["count"] == 24 + 4 + 2
    photo_scrap = next(s for s in got["scraps"] if s["source"])
    img = client.get(f"/api/scraps/sets/{scrap_set}/scraps/{photo_scrap['id']}/image")
    assert img.mimetype == "image/png" and Image.open(io.BytesIO(img.data)).width > 100


def test_a_photo_without_a_square_is_a_422_that_says_what_to_fix(client, scrap_set):
    img = np.full((300, 400, 3), 30, np.uint8)
    img[50:250, 100:350] = (200, 60, 40)
    buf = io.BytesIO()
    Image.fromarray(img).save(buf, format="PNG")
    resp = upload(client, f"/api/scraps/sets/{scrap_set}/photos", "dark.png", buf.getvalue())
    assert resp.status_code == 422
    problem = resp.get_json()
    assert problem["file"] == "dark.png" and "1-inch" in problem["detail"] and "top-left" in problem["detail"]


def test_a_bad_csv_line_is_named(client, scrap_set):
    resp = upload(client, f"/api/scraps/sets/{scrap_set}/csv", "more.csv", b"name,width_in,height_in\na,1,2\nb,x,2\n")
    assert resp.status_code == 422
    assert resp.get_json()["line"] == 3 and "more.csv line 3" in resp.get_json()["detail"]


def test_correcting_a_photo_outline_recomputes_the_scrap(client, scrap_set):
    body = upload(client, f"/api/scraps/sets/{scrap_set}/photos", "table.jpg", PHOTO.read_bytes()).get_json()
    sid = body["added"][0]
    scrap = next(s for s in body["set"]["scraps"] if s["id"] == sid)
    x, y, w, h = scrap["source"]["rect_px"]
    half = [[x, y], [x + w / 2, y], [x + w / 2, y + h], [x, y + h]]
    edited = client.patch(f"/api/scraps/sets/{scrap_set}/scraps/{sid}", json={"polygon": half, "name": "bees"})
    assert edited.status_code == 200
    new = next(s for s in edited.get_json()["scraps"] if s["id"] == sid)
    assert new["name"] == "bees" and new["width_in"] == pytest.approx(scrap["width_in"] / 2, abs=0.2)
    csv_scrap = next(s for s in edited.get_json()["scraps"] if not s["source"])
    resp = client.patch(f"/api/scraps/sets/{scrap_set}/scraps/{csv_scrap['id']}", json={"polygon": half})
    assert resp.status_code == 409 and "photo" in resp.get_json()["detail"]


def test_bins_are_made_edited_and_checked(client, scrap_set):
    binned = client.post(f"/api/scraps/sets/{scrap_set}/bins/auto", json={"criterion": "tone", "n_bins": 3})
    bins = binned.get_json()["bins"]
    assert len(bins) == 3 and sum(len(v) for v in bins.values()) == 24
    names = list(bins)
    moved = {"warm": bins[names[0]] + bins[names[1]][:1], "cool": bins[names[1]][1:], names[2]: bins[names[2]]}
    edited = client.put(f"/api/scraps/sets/{scrap_set}/bins", json={"bins": moved, "meta_bins": {"all": list(moved)}})
    assert edited.status_code == 200 and edited.get_json()["meta_bins"] == {"all": list(moved)}
    dup = {"a": bins[names[0]], "b": bins[names[0]][:1]}
    bad = client.put(f"/api/scraps/sets/{scrap_set}/bins", json={"bins": dup})
    assert bad.status_code == 422 and "in both" in bad.get_json()["detail"]


def _options(client, session_id, **body):
    job = client.post(f"/api/scraps/sessions/{session_id}/options", json=body)
    assert job.status_code == 202, job.get_json()
    result = client.get(job.headers["Location"] + "/result")
    assert result.status_code == 200, client.get(job.headers["Location"]).get_json()
    return result.get_json()["result"]


def test_a_session_from_options_to_pdf(client, scrap_set):
    session = client.post("/api/scraps/sessions", json={"set_id": scrap_set, "strategy": "courthouse-steps"})
    assert session.status_code == 201
    sid = session.get_json()["id"]
    assert session.get_json()["next_side"]["side"] == "top"

    res = _options(client, sid, rank_by="colour", descending=True, max_options=10)
    assert res["options"] and res["found"] >= len(res["options"])
    contrast = [o["scores"]["colour"] for o in res["options"]]
    assert contrast == sorted(contrast, reverse=True)

    first = res["options"][0]
    order = [p["scrap_id"] for p in first["pieces"]]
    placed = client.post(f"/api/scraps/sessions/{sid}/place",
                         json={"option": first, "order": order, "version": res["session_version"]})
    assert placed.status_code == 200, placed.get_json()
    state = placed.get_json()
    assert state["step"] == 1 and state["can_undo"] and state["next_side"]["side"] == "bottom"
    stale = client.post(f"/api/scraps/sessions/{sid}/place", json={"option": first, "version": res["session_version"]})
    assert stale.status_code == 409

    undone = client.post(f"/api/scraps/sessions/{sid}/undo").get_json()
    assert undone["step"] == 0 and undone["can_redo"]
    assert client.post(f"/api/scraps/sessions/{sid}/redo").get_json()["metrics"] == state["metrics"]

    auto = client.post(f"/api/scraps/sessions/{sid}/auto", json={"time_budget_s": 0.5})
    assert auto.status_code == 202
    final = client.get(f"/api/scraps/sessions/{sid}").get_json()
    m = final["metrics"]
    assert m["strips"] >= 3
    assert m["reused_in2"] + m["wasted_in2"] + m["unused_in2"] == pytest.approx(m["total_in2"], abs=1e-3)

    pdf = client.get(f"/api/scraps/sessions/{sid}/instructions.pdf")
    assert pdf.mimetype == "application/pdf"
    text = "\n".join(page.extract_text() for page in pypdf.PdfReader(io.BytesIO(pdf.data)).pages)
    for k in range(1, m["strips"] + 1):
        assert f"Step {k}:" in text
    assert f"Step {m['strips'] + 1}:" not in text
    assert "Supplies" in text and "Finished" in text and '"' in text  # sizes in inches with fractions

    svg = client.get(f"/api/scraps/sessions/{sid}/render.svg")
    assert svg.mimetype == "image/svg+xml" and svg.data.count(b"<rect") == len(final["placed"])
    png = client.get(f"/api/scraps/sessions/{sid}/render.png")
    assert Image.open(io.BytesIO(png.data)).size[0] > 10


@pytest.mark.parametrize("path,method", [("/api/scraps/sets/nope", "get"), ("/api/scraps/sessions/nope", "get"),
                                         ("/api/scraps/sessions/nope/undo", "post"),
                                         ("/api/scraps/sessions/nope/instructions.pdf", "get")])
def test_unknown_sets_and_sessions_are_404(client, path, method):
    resp = getattr(client, method)(path)
    assert resp.status_code == 404 and resp.mimetype == "application/problem+json"


def test_a_session_needs_a_known_strategy(client, scrap_set):
    resp = client.post("/api/scraps/sessions", json={"set_id": scrap_set, "strategy": "crazy"})
    assert resp.status_code == 422 and "strategy" in resp.get_json()["errors"]
