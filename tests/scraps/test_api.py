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
    # an edit that changes nothing — an empty body, a version alone, or no body at all — is refused and says what
    for nothing in ({"json": {}}, {"json": {"version": 1}}, {}):
        resp = client.patch(f"/api/scraps/sets/{scrap_set}/scraps/{sid}", **nothing)
        assert resp.status_code == 422 and "polygon" in resp.get_json()["detail"] + str(resp.get_json()), nothing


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


def test_the_limits_the_page_reads_are_the_ones_the_server_enforces(client, scrap_set):
    # the form's bounds come from GET /limits: each bound must be exactly where the server starts refusing
    limits = client.get("/api/scraps/limits").get_json()
    new = {"set_id": scrap_set, "strategy": "rail-fence"}
    created = client.post("/api/scraps/sessions", json=new).get_json()
    assert created["settings"]["start_length_in"] == limits["default_start_length_in"]
    assert created["settings"]["seam_allowance_in"] == limits["default_seam_allowance_in"]
    assert created["settings"]["threshold_in"] == limits["default_threshold_in"]
    for field, lo, hi in (("start_length_in", limits["min_start_length_in"], limits["max_start_length_in"]),
                          ("seam_allowance_in", 0, limits["max_seam_allowance_in"]),
                          ("threshold_in", 0, limits["max_threshold_in"])):
        for value in (lo, hi):
            assert client.post("/api/scraps/sessions", json={**new, field: value}).status_code == 201, field
        for value in (lo - 0.01, hi + 0.01):
            assert client.post("/api/scraps/sessions", json={**new, field: value}).status_code == 422, field
    sid = created["id"]
    for side, status in ((limits["max_target_in"], 200), (limits["max_target_in"] + 0.5, 422)):
        resp = client.put(f"/api/scraps/sessions/{sid}/target", json={"width_in": side, "height_in": 10})
        assert resp.status_code == status, resp.get_json()
    too_many = client.post(f"/api/scraps/sets/{scrap_set}/bins/auto", json={"n_bins": limits["max_bins"] + 1})
    assert too_many.status_code == 422
    # a whole Rail Fence block has the strips the page counts against
    from ecofab.scraps.blocks import next_side
    sides, step = [], 0
    while (side := next_side("rail-fence", step, 0, 0, start_length_in=8.0, rail_sizes=(1.0,) * step)) is not None:
        sides.append(side)
        step += 1
    assert len(sides) == limits["rail_fence_strips"]


def _session_with_options(client, set_id, strategy="log-cabin", **body):
    sid = client.post("/api/scraps/sessions", json={"set_id": set_id, "strategy": strategy}).get_json()["id"]
    return sid, _options(client, sid, **body)


def test_options_stream_while_the_job_runs_and_each_carries_its_preview(client, scrap_set):
    sid = client.post("/api/scraps/sessions", json={"set_id": scrap_set}).get_json()["id"]
    job = client.post(f"/api/scraps/sessions/{sid}/options", json={"max_options": 8})
    view = client.get(job.headers["Location"]).get_json()
    result = client.get(job.headers["Location"] + "/result").get_json()["result"]
    # the last partial list written while the job ran is the list it ended with, ranked the same way
    assert [o["key"] for o in view["partial"]["options"]] == [o["key"] for o in result["options"]]
    session = client.get(f"/api/scraps/sessions/{sid}").get_json()
    side = session["next_side"]
    for o in result["options"]:
        placed = o["preview"]["placed"]
        assert [p["scrap_id"] for p in placed] == [p["scrap_id"] for p in o["pieces"]]
        assert sum(p["height_in"] for p in placed) == pytest.approx(side["target_in"])  # log cabin: left side
        assert all(p["x_in"] + p["width_in"] == pytest.approx(session["bbox"][0]) for p in placed)


def test_revise_reorders_turns_and_swaps_and_refuses_what_cannot_be_sewn(client, scrap_set):
    sid, res = _session_with_options(client, scrap_set, max_options=10, fabric_count_min=2)
    option = res["options"][0]
    ids = [p["scrap_id"] for p in option["pieces"]]
    url = f"/api/scraps/sessions/{sid}"
    reordered = client.post(f"{url}/revise", json={"option": option, "order": ids[::-1]})
    if reordered.status_code == 200:
        assert [p["scrap_id"] for p in reordered.get_json()["pieces"]] == ids[::-1]
    else:  # the new last piece cannot take the overhang: the reason is given
        assert reordered.status_code == 422 and "last piece" in reordered.get_json()["detail"]

    swaps = client.post(f"{url}/swaps", json={"option": option, "scrap_id": ids[0]}).get_json()
    assert swaps["candidates"], "the CSV set has replacements"
    first = swaps["candidates"][0]
    wastes = [c["option"]["wasted_in2"] for c in swaps["candidates"]]
    assert wastes == sorted(wastes)
    swapped = client.post(f"{url}/revise", json={"option": option, "swap": {"out": ids[0], "in": first["scrap"]["id"]},
                                                  "version": res["session_version"]}).get_json()
    assert first["scrap"]["id"] in [p["scrap_id"] for p in swapped["pieces"]] and ids[0] not in swapped["key"]
    assert swapped["wasted_in2"] == pytest.approx(first["option"]["wasted_in2"])
    placed = client.post(f"{url}/place", json={"option": swapped, "version": res["session_version"]})
    assert placed.status_code == 200, placed.get_json()
    assert first["scrap"]["id"] in [p["scrap_id"] for p in placed.get_json()["placed"]]

    bad = client.post(f"{url}/revise", json={"option": option, "swap": {"out": ids[0], "in": "nope"}})
    assert bad.status_code == 409  # the option was made for the session before the place


def test_turning_a_piece_past_the_side_is_a_422_with_the_reason(client, scrap_set):
    sid, res = _session_with_options(client, scrap_set, max_options=20)
    url = f"/api/scraps/sessions/{sid}/revise"
    outcomes = set()
    for o in res["options"]:
        for p in o["pieces"]:
            r = client.post(url, json={"option": o, "turn": p["scrap_id"]})
            outcomes.add(r.status_code)
            if r.status_code == 200:
                q = next(q for q in r.get_json()["pieces"] if q["scrap_id"] == p["scrap_id"])
                turned = (p["across_in"], p["along_in"], not p["rotated"])
                assert (q["along_in"], q["across_in"], q["rotated"]) == turned
            else:
                assert r.status_code == 422 and r.get_json()["detail"].startswith("this strip cannot be sewn")
    assert outcomes <= {200, 422}


def test_target_instructions_and_step_renders(client, scrap_set):
    sid, res = _session_with_options(client, scrap_set, max_options=3)
    url = f"/api/scraps/sessions/{sid}"
    with_target = client.put(f"{url}/target", json={"label": "cushion", "width_in": 16, "height_in": 16}).get_json()
    assert with_target["target"] == {"label": "cushion", "width_in": 16.0, "height_in": 16.0}
    assert client.get(url).get_json()["target"]["label"] == "cushion"
    assert client.put(f"{url}/target", json={"width_in": 0, "height_in": 5}).status_code == 422
    client.post(f"{url}/place", json={"option": res["options"][0]})
    client.post(f"{url}/auto", json={"time_budget_s": 0.3})
    steps = client.get(f"{url}/instructions").get_json()
    session = client.get(url).get_json()
    assert len(steps["steps"]) == session["metrics"]["strips"] and steps["supplies"][0]["used_in"] == "centre"
    assert steps["steps"][0]["title"].startswith("Step 1: a strip for the left side")
    pdf = client.get(f"{url}/instructions.pdf")
    text = "\n".join(page.extract_text() for page in pypdf.PdfReader(io.BytesIO(pdf.data)).pages)
    for step in steps["steps"]:
        assert step["title"] in text
    png = client.get(f"{url}/render.png?step=0")
    assert png.status_code == 200 and png.mimetype == "image/png"
    assert client.get(f"{url}/render.png?step=999").status_code == 404
    assert client.delete(f"{url}/target").get_json()["target"] is None
    listed = client.get(f"/api/scraps/sessions?set_id={scrap_set}").get_json()
    assert listed[0]["id"] == sid and listed[0]["step"] == session["step"]
    left = session["bins_left"]
    assert sum(left.values()) == session["metrics"]["pieces_left"]


def test_rapid_repeated_requests_apply_once(app, client, scrap_set):
    """Ten undo clicks sent at once for the same version: one is applied, the rest are refused, none is lost."""
    from concurrent.futures import ThreadPoolExecutor

    sid, res = _session_with_options(client, scrap_set, max_options=3)
    url = f"/api/scraps/sessions/{sid}"
    for _ in range(3):
        opts = _options(client, sid, max_options=1)
        assert client.post(f"{url}/place", json={"option": opts["options"][0],
                                                 "version": opts["session_version"]}).status_code == 200
    before = client.get(url).get_json()
    assert before["step"] == 3

    def undo(_):
        return app.test_client().post(f"{url}/undo", json={"version": before["version"]}).status_code

    with ThreadPoolExecutor(max_workers=10) as pool:
        codes = list(pool.map(undo, range(10)))
    assert codes.count(200) == 1 and codes.count(409) == 9, codes
    after = client.get(url).get_json()
    assert after["step"] == 2 and after["version"] == before["version"] + 1 and after["can_redo"]


def test_files_uploaded_at_once_are_all_kept(app, scrap_set):
    """Dropping several images together sends them in parallel; every one must land in the set."""
    from concurrent.futures import ThreadPoolExecutor

    images = sorted(FABSCRAP.glob("*.png"))[:8]

    def send(path):
        return upload(app.test_client(), f"/api/scraps/sets/{scrap_set}/images", path.name, path.read_bytes(),
                      pixels_per_inch="100").status_code

    with ThreadPoolExecutor(max_workers=8) as pool:
        codes = list(pool.map(send, images))
    assert codes == [201] * len(images)
    names = {s["name"] for s in app.test_client().get(f"/api/scraps/sets/{scrap_set}").get_json()["scraps"]}
    assert {p.name for p in images} <= names
