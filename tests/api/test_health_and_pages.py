import pytest

from ecofab import TOOLS, __version__
from ecofab.app import create_app
from ecofab.runtime import build_runtime
from ecofab.store.migrate import upgrade
from tests.conftest import make_settings


def test_health_reports_version_database_queue_and_workers(client):
    body = client.get("/api/health").get_json()
    assert body["status"] == "ok"
    assert body["version"] == __version__
    assert body["database"]["ok"] and body["database"]["backend"] == "sqlite"
    assert body["queue"]["ok"]
    assert body["workers"] == 0


def test_health_says_which_service_is_down(tmp_path):
    rt = build_runtime(make_settings(tmp_path, queue_url="redis://127.0.0.1:1/0"))
    upgrade(rt.db)
    body = create_app(runtime=rt).test_client().get("/api/health").get_json()
    assert body["status"] == "degraded"
    assert body["database"]["ok"] is True
    assert body["queue"]["ok"] is False and "Connection" in body["queue"]["error"]


def test_submitting_while_the_queue_is_down_is_503_and_leaves_no_queued_job(tmp_path):
    rt = build_runtime(make_settings(tmp_path, queue_url="redis://127.0.0.1:1/0"))
    upgrade(rt.db)
    client = create_app(runtime=rt).test_client()
    resp = client.post("/api/lca/jobs", json={"kind": "demo"})
    assert resp.status_code == 503
    assert "cannot be reached" in resp.get_json()["detail"]
    assert [j["status"] for j in client.get("/api/lca/jobs").get_json()] == ["failed"]


def test_a_comparison_made_while_the_queue_is_down_is_kept_with_its_job_failed_and_runs_once_it_is_back(tmp_path):
    import io

    from tests.lca.helpers import IOT, PRO_MICRO, board_bytes

    rt = build_runtime(make_settings(tmp_path, queue_url="redis://127.0.0.1:1/0"))
    upgrade(rt.db)
    client = create_app(runtime=rt).test_client()
    a, b = (client.post("/api/lca/designs", data={"file": (io.BytesIO(board_bytes(n)), n)},
                        content_type="multipart/form-data").get_json()["id"] for n in (IOT, PRO_MICRO))
    resp = client.post("/api/lca/comparisons", json={"design_a": a, "design_b": b})
    assert resp.status_code == 503 and "cannot be reached" in resp.get_json()["detail"]
    cid = resp.get_json()["comparison_id"]
    # the comparison and its job were one commit: both are there, the job failed as not queued, nothing deleted
    assert client.get(f"/api/lca/comparisons/{cid}").status_code == 200
    assert [(j["kind"], j["status"], j["params"], j["error"]["code"]) for j in client.get("/api/lca/jobs").get_json()] \
        == [("compare", "failed", {"comparison_id": cid}, "queue_unavailable")]
    rt.close()
    # the queue back (the in-process one here): the comparison runs as it is, without being made again
    back = build_runtime(make_settings(tmp_path, queue_url="memory://"))
    rerun = create_app(runtime=back).test_client().post(f"/api/lca/comparisons/{cid}/run")
    assert rerun.status_code == 202 and rerun.get_json()["status"] == "succeeded"
    back.close()


@pytest.mark.parametrize("tool", TOOLS)
def test_each_tool_has_a_health_endpoint(client, tool):
    body = client.get(f"/api/{tool}/health").get_json()
    assert body["tool"] == tool and body["status"] == "ok" and "demo" in body["job_kinds"]


def test_openapi_document_and_docs_are_served(client):
    spec = client.get("/api/openapi.json").get_json()
    assert spec["openapi"].startswith("3.")
    for path in ("/api/health", "/api/jobs/{job_id}", "/api/jobs/{job_id}/events", "/api/lca/jobs", "/api/files"):
        assert path in spec["paths"]
    docs = client.get("/api/docs")
    assert docs.status_code == 200 and b"swagger-ui" in docs.data
    assert client.get("/api/docs-assets/swagger-ui-bundle.js").status_code == 200


@pytest.fixture
def site(tmp_path):
    dist = tmp_path / "dist"
    (dist / "assets").mkdir(parents=True)
    (dist / "index.html").write_text("<h1>hub</h1>")
    (dist / "assets" / "app-123.js").write_text("console.log(1)")
    for tool in TOOLS:
        (dist / tool).mkdir()
        (dist / tool / "index.html").write_text(f"<h1>{tool}</h1>")
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://", frontend_dir=dist))
    yield create_app(runtime=rt).test_client()
    rt.close()


def test_the_hub_and_each_tool_page_are_served(site):
    assert site.get("/").data == b"<h1>hub</h1>"
    for tool in TOOLS:
        assert site.get(f"/{tool}/").data == f"<h1>{tool}</h1>".encode()
        assert site.get(f"/{tool}").status_code == 308
    asset = site.get("/assets/app-123.js")
    assert asset.status_code == 200 and "immutable" in asset.headers["Cache-Control"]


def test_unknown_pages_are_404_and_api_typos_say_so(site):
    assert site.get("/nothing-here/").status_code == 404
    resp = site.get("/api/jbos")
    assert resp.status_code == 404 and "/api/docs" in resp.get_json()["detail"]


def test_an_unbuilt_frontend_says_how_to_build_it(tmp_path):
    rt = build_runtime(make_settings(tmp_path, queue_url="memory://", frontend_dir=tmp_path / "missing"))
    resp = create_app(runtime=rt).test_client().get("/")
    assert resp.status_code == 503 and b"make build" in resp.data
