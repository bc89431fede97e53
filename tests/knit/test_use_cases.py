"""Knit use cases as units of work (in-memory unit of work)."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import pytest

from ecofab.errors import FileRejected, NotFound
from ecofab.knit import schemas, services
from tests.fake_uow import FakeUnitOfWork

TUBE = Path(__file__).resolve().parents[1] / "fixtures" / "meshes" / "tube.obj"


def test_a_mesh_is_stored_once_and_read_back_as_the_same_surface():
    uow = FakeUnitOfWork()
    made = services.create_mesh(uow, TUBE.read_bytes(), "tube.obj").to_dict()
    assert uow.committed == 1 and services.get_mesh(uow, made["id"]).to_dict()["faces"] == made["faces"]
    surface = services.mesh_surface(uow, made["id"])
    assert len(surface.F) == made["faces"]
    # the arrays live in the blob store, not in the row
    row = next(iter(uow.tables["knit_meshes"].values())).data
    assert "V" not in row and uow.tables["blobs"][row["arrays"]].media_type == "application/x-npz"


def test_a_refused_mesh_stores_nothing():
    uow = FakeUnitOfWork()
    with pytest.raises(FileRejected, match="broken.obj"):
        services.create_mesh(uow, b"v 0 0 0\nv 1 0 0\nf 1 2 9\n", "broken.obj")
    assert uow.committed == 0 and uow.tables["knit_meshes"] == {}


def test_a_template_of_meshes_one_of_which_is_missing_is_a_404_before_any_work():
    uow = FakeUnitOfWork()
    made = services.create_mesh(uow, TUBE.read_bytes(), "tube.obj").to_dict()
    with pytest.raises(NotFound, match="nope"):
        services.template_layout_view(uow, [made["id"], "nope"], {}, 2.0)


def test_a_mesh_stored_before_the_arrays_moved_to_blobs_still_reads():
    uow = FakeUnitOfWork()
    V = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    F = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]]  # a tetrahedron, outward
    with uow:
        rec = uow.knit_meshes.add({"name": "old.obj", "scale": 1.0, "V": V, "F": F, "summary": {}}, name="old.obj")
        uow.commit()
    surface = services.mesh_surface(uow, rec.id)
    assert surface.F.tolist() == F and surface.euler_characteristic == 2


def _tube_layout(uow):
    from ecofab.knit.schemas import LayoutParams

    made = services.create_fixture_mesh(uow, "tube").to_dict()
    return LayoutParams().load({"mesh_id": made["mesh"]["id"], "grid_cm": 2.0, **made["annotations"]})


def _no_progress(fraction, message="", partial=None):
    return None


def test_a_layout_is_stored_as_a_file_and_read_back_as_the_same_layout():
    uow = FakeUnitOfWork()
    params = _tube_layout(uow)
    surface = services.mesh_surface(uow, params["mesh_id"])
    made = services.make_layout(surface, {"rules": params["rules"]}, 2.0)
    stored = services.store_layout(uow, params["mesh_id"], {"rules": params["rules"]}, made)
    assert stored.quads == 160 and stored.patches == 1
    # the row keeps the mesh, the summary and the blob's id; the arrays are in the .npz blob, not the row
    row = uow.tables["knit_layouts"][stored.layout_id].data
    assert row["mesh_id"] == params["mesh_id"] and "quad_mesh" not in row and "document" not in row
    assert uow.tables["blobs"][row["arrays"]].media_type == "application/x-npz"
    again = services.get_layout(uow, stored.layout_id).to_dict()
    assert again == {"id": stored.layout_id, "mesh_id": params["mesh_id"], **services.grid_map_view(made).to_dict()}
    # what the job leaves and what GET /layouts/<id> serves are exactly their schemas (the pages' types)
    assert schemas.LayoutJobResult().validate(stored.to_dict()) == {}
    assert schemas.KnitLayout().validate(again) == {}
    with pytest.raises(NotFound, match="no layout"):
        services.load_layout(uow, "nope")


def test_a_layout_job_run_again_after_its_worker_was_lost_stores_one_layout(monkeypatch):
    """A worker lost after the layout was stored but before the job was marked done: the attempt that follows
    finds the layout under the job's id and answers with it (it neither meshes again nor stores a second); a
    worker lost before storing leaves nothing, and the next attempt meshes and stores it."""
    from ecofab.knit import pipeline, tasks

    uow = FakeUnitOfWork()
    params = _tube_layout(uow)
    ctx = SimpleNamespace(job_id="job-1", uow=lambda: uow, db=None, blobs=None)
    meshed = []
    real = pipeline.layout
    monkeypatch.setattr(pipeline, "layout", lambda *a, **k: meshed.append(1) or real(*a, **k))

    def lost(*args, **kwargs):
        raise KeyboardInterrupt  # the worker is killed while it stores
    monkeypatch.setattr(services, "store_layout", lost)
    with pytest.raises(KeyboardInterrupt):
        tasks._layout(params, _no_progress, ctx)
    assert uow.tables["knit_layouts"] == {}
    monkeypatch.undo()
    monkeypatch.setattr(pipeline, "layout", lambda *a, **k: meshed.append(1) or real(*a, **k))
    first = tasks._layout(params, _no_progress, ctx)
    second = tasks._layout(params, _no_progress, ctx)
    assert first == second and first["layout_id"] == "job-1" and first["quads"] == 160
    assert len(meshed) == 2 and list(uow.tables["knit_layouts"]) == ["job-1"] and len(uow.tables["blobs"]) == 2
