"""Saved knit designs (issue 20): the mesh, its composition (a rules document), the layout made from it, the
labels and the pattern settings — what the knit page needs to reopen a design after a reload or in another
browser. One use case per function, each one unit of work."""

from __future__ import annotations

from typing import Any, cast

from ..errors import NotFound, ValidationFailed
from ..store.database import iso_utc
from ..store.models import utcnow
from ..store.saved_documents import existing, summaries, versioned_save
from ..store.unit_of_work import UnitOfWork
from .views import KnitDesignSummaryView, KnitDesignView, LabelsDocument, RulesDocument

__all__ = ["create_design", "delete_design", "get_design", "list_designs", "save_design"]

_FIELDS = ("mesh_id", "annotations", "layout_id", "labels", "gauge", "metres_per_100g")


def _checked(uow: UnitOfWork, data: dict[str, Any]) -> None:
    """The mesh and the layout a design names must be stored (its annotations and labels are checked where they
    are used: the rules check, the layout job and the labelling check, which say what is wrong in the tool's
    terms)."""
    mesh_id = data.get("mesh_id")
    if mesh_id is not None and uow.knit_meshes.get(mesh_id) is None:
        raise ValidationFailed(f"mesh_id: there is no mesh {mesh_id!r}; upload it first (POST /api/knit/meshes)",
                               errors={"mesh_id": ["unknown mesh"]})
    layout_id = data.get("layout_id")
    if layout_id is not None and uow.knit_layouts.get(layout_id) is None:
        raise ValidationFailed(f"layout_id: there is no layout {layout_id!r}; make one first (POST /api/knit/layouts)",
                               errors={"layout_id": ["unknown layout"]})


def _view(rec: Any, data: dict[str, Any] | None = None, version: int | None = None, name: str | None = None,
          updated_at: str | None = None) -> KnitDesignView:
    d = rec.data if data is None else data
    return KnitDesignView(id=rec.id, version=rec.version if version is None else version,
                          name=rec.name if name is None else name, mesh_id=d.get("mesh_id"),
                          annotations=cast(RulesDocument, dict(d.get("annotations") or {})),
                          layout_id=d.get("layout_id"), labels=cast(LabelsDocument, dict(d.get("labels") or {})),
                          gauge=d["gauge"],
                          metres_per_100g=float(d["metres_per_100g"]), created_at=iso_utc(rec.created_at),
                          updated_at=updated_at or iso_utc(rec.updated_at))


def create_design(uow: UnitOfWork, name: str, fields: dict[str, Any]) -> KnitDesignView:
    data = {k: fields.get(k) for k in _FIELDS}
    with uow:
        _checked(uow, data)
        rec = uow.knit_designs.add(data, name=name[:200])
        view = _view(rec)
        uow.commit()
    return view


def list_designs(uow: UnitOfWork) -> list[KnitDesignSummaryView]:
    with uow:
        return [KnitDesignSummaryView(**d) for d in summaries(uow.knit_designs)]


def get_design(uow: UnitOfWork, design_id: str) -> KnitDesignView:
    with uow:
        return _view(existing(uow.knit_designs, design_id, "knit design"))


def save_design(uow: UnitOfWork, design_id: str, version: int, name: str, fields: dict[str, Any]) -> KnitDesignView:
    """Store a new version if the design is still at ``version`` (another tab saved meanwhile: 409, reload)."""
    data = {k: fields.get(k) for k in _FIELDS}
    with uow:
        rec = existing(uow.knit_designs, design_id, "knit design")
        _checked(uow, data)
        new_version = versioned_save(uow.knit_designs, rec, version, data, name[:200])
        view = _view(rec, data, new_version, name[:200], iso_utc(utcnow()))
        uow.commit()
    return view


def delete_design(uow: UnitOfWork, design_id: str) -> None:
    with uow:
        if not uow.knit_designs.delete(design_id):
            raise NotFound(f"there is no knit design with id {design_id!r}")
        uow.commit()
