"""A photo's calibration through the REST resource and the CLI: the scale found and shown, a correction applied to
every scrap of the photo, a tilted photo rectified, a faint region reported with where it is."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from tests.scraps.cli_run import ecofab
from tests.scraps.photos import FOUR, Placed, compose, tilt
from tests.scraps.test_api import upload
from tests.scraps.test_photo_calibration import BESIDE, BG, FAINT

SMALL = [Placed("1.png", 3.0, 1.0, 4.0, 3.0), Placed("0.png", 3.0, 5.0, 3.0, 2.5)]


@pytest.fixture(scope="module")
def small_photo():
    """16 × 10 in at 60 px/in: a 4 × 3 and a 3 × 2 1/2 in scrap beside a 1-inch square."""
    return compose(SMALL, ppi=60.0, size_in=(16.0, 10.0), seed=7)


@pytest.fixture
def empty_set(client):
    return client.post("/api/scraps/sets", json={"name": "photo"}).get_json()["id"]


def test_the_found_scale_is_shown_and_a_correction_remeasures_the_photos_scraps(client, empty_set, small_photo):
    body = upload(client, f"/api/scraps/sets/{empty_set}/photos", "table.jpg", small_photo.data).get_json()
    photo = body["photo"]
    assert photo["pixels_per_inch"] == pytest.approx(60.0, rel=0.005)
    assert photo["found_pixels_per_inch"] == photo["pixels_per_inch"] and photo["calibration"] == "square"
    assert photo["rectified"] is False and photo["warnings"] == []
    sizes = sorted((s["width_in"], s["height_in"]) for s in body["set"]["scraps"])
    # within two pixels (1/30 in at 60 px/in): a pixel per side for the edge's blur and JPEG
    assert sizes[0] == pytest.approx((3.0, 2.5), abs=2 / 60) and sizes[1] == pytest.approx((4.0, 3.0), abs=2 / 60)
    assert all(s["source"]["confidence"] > 0.98 for s in body["set"]["scraps"])
    # the quilter measured the square at 50 px/in instead: every scrap of the photo grows by 60/50
    version = body["set"]["version"]
    resp = client.put(f"/api/scraps/sets/{empty_set}/photos/{photo['id']}/calibration",
                      json={"pixels_per_inch": 50.0, "version": version})
    assert resp.status_code == 200, resp.get_json()
    got = resp.get_json()
    assert got["photos"][0]["pixels_per_inch"] == 50.0 and got["photos"][0]["calibration"] == "given"
    assert got["photos"][0]["found_pixels_per_inch"] == photo["pixels_per_inch"]
    for before, after in zip(body["set"]["scraps"], got["scraps"], strict=True):
        w, h = before["source"]["rect_px"][2:]
        assert (after["width_in"], after["height_in"]) == pytest.approx((w / 50.0, h / 50.0), abs=1e-3)
    # a stale version is a 409; null goes back to the found scale
    stale = client.put(f"/api/scraps/sets/{empty_set}/photos/{photo['id']}/calibration",
                       json={"pixels_per_inch": 55.0, "version": version})
    assert stale.status_code == 409
    back = client.put(f"/api/scraps/sets/{empty_set}/photos/{photo['id']}/calibration",
                      json={"pixels_per_inch": None}).get_json()
    assert back["photos"][0]["pixels_per_inch"] == photo["pixels_per_inch"]
    assert back["photos"][0]["calibration"] == "square"
    assert [s["width_in"] for s in back["scraps"]] == [s["width_in"] for s in body["set"]["scraps"]]


def test_a_scale_given_with_the_upload_and_bad_calibration_fields(client, empty_set, small_photo):
    path = f"/api/scraps/sets/{empty_set}/photos"
    body = upload(client, path, "t.jpg", small_photo.data, pixels_per_inch="40").get_json()
    assert body["photo"]["pixels_per_inch"] == 40.0 and body["photo"]["calibration"] == "given"
    assert body["photo"]["found_pixels_per_inch"] == pytest.approx(60.0, rel=0.005)
    bad = upload(client, path, "t.jpg", small_photo.data, corners="[[0, 0], [1, 0]]", target_in="[5, 5]")
    assert bad.status_code == 422 and bad.headers["Content-Type"].startswith("application/problem+json")
    alone = upload(client, path, "t.jpg", small_photo.data, corners="[[0, 0], [9, 0], [9, 9], [0, 9]]")
    assert alone.status_code == 422 and "together" in alone.get_json()["detail"]


def test_a_tilted_photo_is_kept_rectified(client, empty_set):
    Hm, size = tilt((1440, 1080), pitch_deg=18.0, yaw_deg=6.0)
    photo = compose(BESIDE, ppi=60.0, square_in=5.0, homography=Hm, out_px=size, seed=8)
    body = upload(client, f"/api/scraps/sets/{empty_set}/photos", "tilted.jpg", photo.data,
                  square_in="5").get_json()
    view = body["photo"]
    assert view["rectified"] is True and view["target_in"] == [5.0, 5.0]
    kept = client.get(f"/api/scraps/sets/{empty_set}/photos/{view['id']}")
    import io

    from PIL import Image

    img = Image.open(io.BytesIO(kept.data))
    assert img.size == (view["width_px"], view["height_px"])  # the outlines' photo is the one served
    got = sorted((s["width_in"], s["height_in"]) for s in body["set"]["scraps"])
    # the 2 % (test_photo_calibration holds 1 % on its photos; this one is seen steeper at 60 px/in, where
    # a pixel is 0.3 % of a 6-inch side and the far side is resampled from fewer pixels)
    for g, w in zip(got, sorted((p.width_in, p.height_in) for p in BESIDE), strict=True):
        assert g == pytest.approx(w, rel=0.02)


def test_the_cli_says_the_scale_and_where_a_faint_region_is(tmp_path):
    scraps = list(FOUR)
    scraps[2] = replace(scraps[2], mean_rgb=FAINT)
    photo = compose(scraps, kind="pattern", bg_rgb=BG, seed=2, ppi=60.0)
    path = tmp_path / "grain.jpg"
    path.write_bytes(photo.data)
    run = ecofab("scraps", "extract", str(path), "--out", str(tmp_path / "out"))
    assert run.returncode == 0, run.stderr
    assert "60.0 pixels per inch (the 1-inch square)" in run.stdout
    js = json.loads(ecofab("scraps", "extract", str(path), "--out", str(tmp_path / "out2"), "--json").stdout)
    assert js["calibration"]["method"] == "square" and js["calibration"]["rectified"] is None
    if len(js["scraps"]) < 4:  # the faint scrap not taken: said, with where (see test_photo_calibration)
        assert js["warnings"] and all("may be a scrap: check" in w for w in js["warnings"])
        assert "warning: a region" in run.stdout


def test_the_cli_rectifies_with_a_larger_square(tmp_path):
    Hm, size = tilt((1440, 1080), pitch_deg=15.0, yaw_deg=10.0)
    path = tmp_path / "tilted.jpg"
    path.write_bytes(compose(BESIDE, ppi=60.0, square_in=5.0, homography=Hm, out_px=size, seed=9).data)
    run = ecofab("scraps", "extract", str(path), "--square-in", "5", "--out", str(tmp_path / "out"), "--json")
    assert run.returncode == 0, run.stderr
    out = json.loads(run.stdout)
    assert out["calibration"]["rectified"] and (tmp_path / "out" / "rectified.jpg").is_file()
    assert len(out["scraps"]) == 4



@pytest.mark.parametrize(("args", "says"), [
    (["--corners", "1,2;3,4"], "give four corners as x,y;x,y;x,y;x,y"),
    (["--corners", "1,2;3,4;5,6;7,8"], "give --corners and --target-in together"),
    (["--square-in", "0"], "give the square's side from 0.25 to 40"),
])
def test_bad_calibration_arguments_are_one_line_and_exit_2(tmp_path, capsys, args, says):
    from ecofab.cli import main

    path = tmp_path / "p.jpg"
    path.write_bytes(b"not read")
    try:  # argparse's refusals exit; the command's own return 2
        code = main(["scraps", "extract", str(path), *args])
    except SystemExit as stop:
        code = stop.code
    err = capsys.readouterr().err
    assert code == 2 and says in err.strip().splitlines()[-1] and "Traceback" not in err, err
