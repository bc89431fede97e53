"""Saved FabHacks designs (issue 19): the program is the design; with it, how many of each part the user owns
(program search does not use more) and the user's own parts. One use case per function, each one unit of work."""

from __future__ import annotations

from typing import Any

from ..errors import NotFound, ValidationFailed
from ..store.database import iso_utc
from ..store.models import utcnow
from ..store.saved_documents import existing, summaries, versioned_save
from ..store.unit_of_work import UnitOfWork
from .documents import UserPartDoc
from .library import LibraryError, load_library
from .limits import MAX_OWNED
from .views import HackDesignSummaryView, HackDesignView

__all__ = ["MAX_OWNED", "create_design", "delete_design", "get_design", "list_designs", "save_design"]

def _checked(owned: dict[str, int], parts: list[UserPartDoc]) -> None:
    """Owned counts name parts of the library or of the design's own parts; own parts are valid library parts."""
    try:
        lib = load_library(parts)
    except LibraryError as exc:
        raise ValidationFailed(str(exc), errors={"parts": [str(exc)]}) from None
    for name, n in owned.items():
        if name not in lib and not name.startswith("ParamTurnbuckle"):
            raise ValidationFailed(f"owned: the library has no part {name!r}", errors={"owned": [name]})
        if not 0 <= n <= MAX_OWNED:
            raise ValidationFailed(f"owned: {name} must be 0 … {MAX_OWNED}", errors={"owned": [name]})


def _view(rec: Any) -> HackDesignView:
    d = rec.data
    return HackDesignView(id=rec.id, version=rec.version, name=rec.name, program=d.get("program", ""),
                          owned=dict(d.get("owned") or {}), parts=list(d.get("parts") or []),
                          created_at=iso_utc(rec.created_at), updated_at=iso_utc(rec.updated_at))


def create_design(uow: UnitOfWork, name: str, program: str, owned: dict[str, int],
                  parts: list[UserPartDoc]) -> HackDesignView:
    _checked(owned, parts)
    with uow:
        rec = uow.hack_designs.add({"program": program, "owned": owned, "parts": parts}, name=name[:200])
        view = _view(rec)
        uow.commit()
    return view


def list_designs(uow: UnitOfWork) -> list[HackDesignSummaryView]:
    with uow:
        return [HackDesignSummaryView(**d) for d in summaries(uow.hack_designs)]


def get_design(uow: UnitOfWork, design_id: str) -> HackDesignView:
    with uow:
        return _view(existing(uow.hack_designs, design_id, "FabHacks design"))


def save_design(uow: UnitOfWork, design_id: str, version: int, name: str, program: str, owned: dict[str, int],
                parts: list[UserPartDoc]) -> HackDesignView:
    """Store a new version if the design is still at ``version`` (another tab saved meanwhile: 409, reload)."""
    _checked(owned, parts)
    data = {"program": program, "owned": owned, "parts": parts}
    with uow:
        rec = existing(uow.hack_designs, design_id, "FabHacks design")
        new_version = versioned_save(uow.hack_designs, rec, version, data, name[:200])
        # the answer is what was just written, in this unit of work (rec still holds the old row; updated_at is
        # this moment, within microseconds of the stored one)
        view = HackDesignView(id=design_id, version=new_version, name=name[:200], program=program, owned=owned,
                              parts=parts, created_at=iso_utc(rec.created_at), updated_at=iso_utc(utcnow()))
        uow.commit()
    return view


def delete_design(uow: UnitOfWork, design_id: str) -> None:
    with uow:
        if not uow.hack_designs.delete(design_id):
            raise NotFound(f"there is no FabHacks design with id {design_id!r}")
        uow.commit()
