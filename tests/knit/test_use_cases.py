"""Knit use cases as units of work (in-memory unit of work)."""

from __future__ import annotations

from pathlib import Path

import pytest

from ecofab.errors import FileRejected, NotFound
from ecofab.knit import services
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
