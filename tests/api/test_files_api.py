import io

import pytest

from ecofab.app import create_app
from ecofab.runtime import build_runtime
from ecofab.store.migrate import upgrade
from tests.conftest import FIXTURES, make_settings

PNG = (FIXTURES / "tiny.png").read_bytes()


def upload(client, name, data):
    return client.post("/api/files", data={"file": (io.BytesIO(data), name)}, content_type="multipart/form-data")


def test_upload_is_stored_and_downloadable(client):
    resp = upload(client, "scraps.png", PNG)
    assert resp.status_code == 201
    info = resp.get_json()
    assert (info["filename"], info["media_type"], info["size"]) == ("scraps.png", "image/png", len(PNG))
    assert client.get(f"/api/files/{info['id']}").get_json()["sha256"] == info["sha256"]
    assert client.get(f"/api/files/{info['id']}/content").data == PNG


def test_a_path_in_the_filename_is_dropped(client):
    info = upload(client, "../../etc/board.brd", b"<?xml version='1.0'?><eagle/>").get_json()
    assert info["filename"] == "board.brd"


def test_unsupported_type_is_415_naming_the_file_and_the_accepted_types(client):
    resp = upload(client, "setup.exe", b"MZ....")
    assert resp.status_code == 415
    problem = resp.get_json()
    assert "setup.exe" in problem["detail"] and ".kicad_pcb" in problem["detail"]


def test_content_that_contradicts_its_name_is_422(client):
    resp = upload(client, "photo.png", b"this is not a png")
    assert resp.status_code == 422
    assert "photo.png" in resp.get_json()["detail"]


def test_missing_file_field_is_422(client):
    resp = client.post("/api/files", data={"other": "x"}, content_type="multipart/form-data")
    assert resp.status_code == 422
    assert "file" in resp.get_json()["errors"]


@pytest.fixture
def small_cap_client(tmp_path):
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://", max_upload_bytes=1000))
    upgrade(rt.db)
    yield create_app(runtime=rt).test_client()
    rt.close()


def test_too_large_upload_is_413_with_the_limit(small_cap_client):
    resp = upload(small_cap_client, "mesh.stl", b"x" * 200_000)
    assert resp.status_code == 413
    assert resp.mimetype == "application/problem+json"
    assert "1000 bytes" in resp.get_json()["detail"]  # the cap in a unit a person reads (it once said "0 MB")


def test_just_over_the_cap_is_refused_by_the_store(small_cap_client):
    resp = upload(small_cap_client, "mesh.stl", b"x" * 1001)
    assert resp.status_code == 413
    assert "mesh.stl" in resp.get_json()["detail"]


def test_the_cap_is_exact_on_the_tool_endpoints_too(small_cap_client):
    # the request limit leaves room for the multipart framing; a tool's upload once got 64 % past the cap
    import io

    for path, name in (("/api/knit/meshes", "mesh.obj"), ("/api/lca/designs", "bom.csv")):
        over = small_cap_client.post(path, data={"file": (io.BytesIO(b"x" * 1001), name)},
                                     content_type="multipart/form-data")
        assert over.status_code == 413 and "1000 bytes" in over.get_json()["detail"], path
    at = small_cap_client.post("/api/lca/designs", data={"file": (io.BytesIO(
        b"reference,footprint\n" + b"R1,0603\n" * 100), "bom.csv")}, content_type="multipart/form-data")
    assert at.status_code == 201  # 820 bytes: under the cap
