"""ScrapPack use cases over storage: scrap sets, bins, packing sessions, option and auto-run jobs.

The REST adapter (``api.py``), the job adapter (``tasks.py``) and tests call these; they take the
database and blob store as arguments and raise ``ecofab.errors`` exceptions with actionable messages.
"""

from __future__ import annotations

import io
from dataclasses import asdict, replace
from typing import Any

import numpy as np
from PIL import Image

from ..errors import Conflict, FileRejected, NotFound, ValidationFailed
from ..store.blobs import BlobStore
from ..store.database import Database, iso_utc
from ..store.document_repository import StaleDocument, packing_sessions, scrap_sets
from ..store.models import BlobRecord
from .extract import ExtractionError, extract_photo, scrap_from_polygon
from .inventory import ScrapSetError, parse_size_csv, scrap_from_image
from .model import Piece, Scrap, StripOption
from .ranking import rank_options
from .scrap_set import ScrapSet, ScrapSetEditError
from .session import PackingError, PackingSession, SessionSettings

__all__ = ["add_csv", "add_images", "add_photo", "auto_bin", "create_session", "create_set", "delete_scrap",
           "edit_scrap", "get_set", "load_session", "place_option", "run_auto", "run_options", "session_view",
           "set_bins", "set_view", "undo_redo"]


# --- scrap sets ---------------------------------------------------------------------------------------

def create_set(db: Database, name: str) -> dict[str, Any]:
    with db.session() as s:
        rec = scrap_sets(s).add(ScrapSet(name=name).to_dict(), name=name)
        return set_view(rec.id, rec.version, ScrapSet.from_dict(rec.data))


def get_set(db: Database, set_id: str) -> tuple[ScrapSet, int]:
    with db.session() as s:
        rec = scrap_sets(s).get(set_id)
    if rec is None:
        raise NotFound(f"there is no scrap set with id {set_id!r}")
    return ScrapSet.from_dict(rec.data), rec.version


def list_sets(db: Database) -> list[dict[str, Any]]:
    with db.session() as s:
        recs = scrap_sets(s).list()
    return [{"id": r.id, "name": r.name, "scraps": len(r.data["scraps"]), "updated_at": iso_utc(r.updated_at)}
            for r in recs]


def _save_set(db: Database, set_id: str, version: int, scrap_set: ScrapSet) -> int:
    try:
        with db.session() as s:
            return scrap_sets(s).save(set_id, version, scrap_set.to_dict(), name=scrap_set.name)
    except StaleDocument:
        raise Conflict("the scrap set was changed elsewhere meanwhile; reload it and try again") from None


def set_view(set_id: str, version: int, ss: ScrapSet) -> dict[str, Any]:
    return {"id": set_id, "version": version, "name": ss.name,
            "scraps": [{**asdict(s), "source": ss.sources.get(s.id)} for s in ss.scraps],
            "bins": ss.bins, "meta_bins": ss.meta_bins, "count": len(ss.scraps),
            "total_area_in2": round(sum(s.area_in2 for s in ss.scraps), 3)}


def _store_png(db: Database, blobs: BlobStore, data: bytes, name: str) -> str:
    with db.session() as s:
        return blobs.put(s, data, filename=name, media_type="image/png").id


def add_photo(db: Database, blobs: BlobStore, set_id: str, data: bytes, filename: str) -> dict[str, Any]:
    """Extract the scraps of a photo into the set; the photo is kept so outlines can be corrected later."""
    ss, version = get_set(db, set_id)
    try:
        result = extract_photo(data)
    except ExtractionError as exc:
        raise FileRejected(f"{filename}: {exc}", file=filename) from None
    with db.session() as s:
        photo_id = blobs.put(s, data, filename=filename, media_type="image/jpeg").id
    scraps, sources = [], []
    for k, e in enumerate(result.scraps):
        crop = _store_png(db, blobs, e.crop_png, f"{filename}-{k}.png")
        scraps.append(Scrap(id="", name=f"{filename} #{k + 1}", width_in=e.width_in, height_in=e.height_in,
                            avg_rgb=e.avg_rgb, dominant_rgb=e.dominant_rgb, image=crop))
        sources.append({"photo": photo_id, "ppi": result.calibration.pixels_per_inch,
                        "polygon": [list(p) for p in e.polygon], "rect_px": list(e.rect_px)})
    added = ss.add(scraps, sources)
    version = _save_set(db, set_id, version, ss)
    return {"set": set_view(set_id, version, ss), "photo": {"id": photo_id, "width_px": result.width_px,
            "height_px": result.height_px, "pixels_per_inch": result.calibration.pixels_per_inch,
            "square": [list(c) for c in result.calibration.corners]}, "added": [s.id for s in added]}


def add_images(db: Database, blobs: BlobStore, set_id: str, files: list[tuple[str, bytes]], ppi: float) -> dict:
    ss, version = get_set(db, set_id)
    scraps = []
    for name, data in files:
        try:
            scrap = scrap_from_image(data, ppi, scrap_id="", name=name)
        except ScrapSetError as exc:
            raise FileRejected(str(exc), file=name) from None
        scraps.append(replace(scrap, image=_store_png(db, blobs, _as_png(data), name)))
    added = ss.add(scraps)
    return {"set": set_view(set_id, _save_set(db, set_id, version, ss), ss), "added": [s.id for s in added]}


def _as_png(data: bytes) -> bytes:
    img = Image.open(io.BytesIO(data))
    if img.format == "PNG":
        return data
    buf = io.BytesIO()
    img.convert("RGB").save(buf, format="PNG")
    return buf.getvalue()


def add_csv(db: Database, set_id: str, text: str, filename: str) -> dict:
    ss, version = get_set(db, set_id)
    try:
        scraps = parse_size_csv(text, where=filename)
    except ScrapSetError as exc:
        raise FileRejected(str(exc), file=filename, line=exc.line) from None
    added = ss.add(scraps)
    return {"set": set_view(set_id, _save_set(db, set_id, version, ss), ss), "added": [s.id for s in added]}


def edit_scrap(db: Database, blobs: BlobStore, set_id: str, scrap_id: str, changes: dict[str, Any]) -> dict:
    """Rename, mark directional, or give a corrected outline (recomputes rectangle, size, crop, colours)."""
    ss, version = get_set(db, set_id)
    try:
        scrap = ss.get(scrap_id)
    except ScrapSetEditError as exc:
        raise NotFound(str(exc)) from None
    if "polygon" in changes:
        src = ss.sources.get(scrap_id)
        if not src:
            raise Conflict(f"scrap {scrap_id} did not come from a photo; only photo scraps have an outline")
        with db.session() as s:
            photo = s.get(BlobRecord, src["photo"])
        img = np.asarray(Image.open(blobs.path_for(photo.sha256)).convert("RGB"))
        try:
            e = scrap_from_polygon(img, np.asarray(changes["polygon"], dtype=float), src["ppi"])
        except ExtractionError as exc:
            raise ValidationFailed(f"the outline is not usable: {exc}", errors={"polygon": [str(exc)]}) from None
        scrap = replace(scrap, width_in=e.width_in, height_in=e.height_in, avg_rgb=e.avg_rgb,
                        dominant_rgb=e.dominant_rgb, image=_store_png(db, blobs, e.crop_png, f"{scrap.name}.png"))
        ss.sources[scrap_id] = {**src, "polygon": [list(p) for p in e.polygon], "rect_px": list(e.rect_px)}
    if "name" in changes:
        scrap = replace(scrap, name=str(changes["name"])[:200])
    if "directional" in changes:
        scrap = replace(scrap, directional=bool(changes["directional"]))
    ss.replace_scrap(scrap)
    return set_view(set_id, _save_set(db, set_id, version, ss), ss)


def delete_scrap(db: Database, set_id: str, scrap_id: str) -> dict:
    ss, version = get_set(db, set_id)
    try:
        ss.remove(scrap_id)
    except ScrapSetEditError as exc:
        raise NotFound(str(exc)) from None
    return set_view(set_id, _save_set(db, set_id, version, ss), ss)


def auto_bin(db: Database, set_id: str, criterion: str, colour_mode: str, n_bins: int | None) -> dict:
    ss, version = get_set(db, set_id)
    if not ss.scraps:
        raise Conflict("the set has no scraps to bin; add photos, images or a CSV first")
    ss.auto_bin(criterion, colour_mode, n_bins)
    return set_view(set_id, _save_set(db, set_id, version, ss), ss)


def set_bins(db: Database, set_id: str, bins: dict[str, list[str]], meta_bins: dict[str, list[str]] | None) -> dict:
    ss, version = get_set(db, set_id)
    try:
        ss.set_bins(bins, meta_bins)
    except ScrapSetEditError as exc:
        raise ValidationFailed(str(exc), errors={"bins": [str(exc)]}) from None
    return set_view(set_id, _save_set(db, set_id, version, ss), ss)


# --- sessions -----------------------------------------------------------------------------------------

def create_session(db: Database, set_id: str, settings: dict[str, Any]) -> dict:
    ss, _ = get_set(db, set_id)
    try:
        session = PackingSession(ss.scraps, SessionSettings(**settings), bins=ss.session_bins())
    except PackingError as exc:
        raise ValidationFailed(str(exc)) from None
    with db.session() as s:
        rec = packing_sessions(s).add(session.to_dict(), scrap_set_id=set_id)
    return session_view(rec.id, rec.version, session)


def load_session(db: Database, session_id: str) -> tuple[PackingSession, int, str]:
    with db.session() as s:
        rec = packing_sessions(s).get(session_id)
    if rec is None:
        raise NotFound(f"there is no packing session with id {session_id!r}")
    return PackingSession.from_dict(rec.data), rec.version, rec.scrap_set_id


def _save_session(db: Database, session_id: str, version: int, session: PackingSession) -> int:
    try:
        with db.session() as s:
            return packing_sessions(s).save(session_id, version, session.to_dict())
    except StaleDocument:
        raise Conflict("the session was changed elsewhere meanwhile (another tab, or an automatic run); "
                       "reload it and try again") from None


def _option_view(o: StripOption) -> dict[str, Any]:
    return {"key": o.key, "pieces": [asdict(p) for p in o.pieces], "thickness_in": o.thickness_in,
            "length_in": o.length_in, "target_in": o.target_in, "wasted_in2": o.wasted_in2,
            "fabric_count": o.fabric_count, "objective": o.objective, "scores": o.scores}


def session_view(session_id: str, version: int, session: PackingSession) -> dict[str, Any]:
    st = session.state
    side = session.next_side()
    return {"id": session_id, "version": version, "settings": asdict(session.settings), "step": st.step,
            "next_side": asdict(side) if side else None, "finished": st.finished or side is None,
            "metrics": session.metrics(), "bbox": list(st.bbox),
            "placed": [asdict(p) for p in st.placed], "inventory": [asdict(s) for s in st.inventory],
            "strips": [asdict(x) for x in st.strips], "bins": session.bins, "note": st.note,
            "can_undo": session.cursor > 0, "can_redo": session.cursor < len(session.states) - 1}


def _piece(d: dict[str, Any]) -> Piece:
    try:
        return Piece(scrap_id=str(d["scrap_id"]), along_in=float(d["along_in"]), across_in=float(d["across_in"]),
                     rotated=bool(d["rotated"]))
    except (KeyError, TypeError, ValueError):
        raise ValidationFailed("each piece needs scrap_id, along_in, across_in and rotated",
                               errors={"option": ["malformed piece"]}) from None


def place_option(db: Database, session_id: str, option: dict[str, Any], order: list[str] | None,
                 expected_version: int | None = None) -> dict:
    session, version, _ = load_session(db, session_id)
    if expected_version is not None and expected_version != version:
        raise Conflict("the session changed since these options were made; request new options")
    pieces = tuple(_piece(p) for p in option.get("pieces", []))
    if not pieces:
        raise ValidationFailed("the option has no pieces", errors={"option": ["pieces is empty"]})
    strip = StripOption(pieces=pieces, thickness_in=0.0, length_in=0.0,
                        target_in=float(option.get("target_in", 0.0)), wasted_in2=0.0)
    try:
        session.place(strip, order)
    except PackingError as exc:
        raise Conflict(str(exc)) from None
    return session_view(session_id, _save_session(db, session_id, version, session), session)


def undo_redo(db: Database, session_id: str, action: str) -> dict:
    session, version, _ = load_session(db, session_id)
    try:
        session.undo() if action == "undo" else session.redo()
    except PackingError as exc:
        raise Conflict(str(exc)) from None
    return session_view(session_id, _save_session(db, session_id, version, session), session)


def run_options(db: Database, params: dict[str, Any], progress) -> dict[str, Any]:  # noqa: ANN001
    """The ``options`` job: strip options for a session's next side, filtered and ranked."""
    session, version, _ = load_session(db, params["session_id"])
    progress(0.05, "building the strip model")
    bins = params.get("bins") or None
    try:
        result = session.options(bins=bins, thickness_min_in=params.get("thickness_min_in"),
                                 thickness_max_in=params.get("thickness_max_in"),
                                 fabric_count_min=params.get("fabric_count_min"),
                                 fabric_count_max=params.get("fabric_count_max"),
                                 required_scrap_ids=params.get("required_scrap_ids") or (),
                                 max_options=params.get("max_options", 50),
                                 time_budget_s=params.get("time_budget_s", 2.0))
    except PackingError as exc:
        from ..jobs.errors import JobInputError

        raise JobInputError(str(exc)) from None
    progress(0.9, f"ranking {len(result.options)} options")
    known = {s.id: s for s in session.state.inventory}
    ranked = rank_options(result.options, known, by=params.get("rank_by", "waste"),
                          descending=params.get("descending", False), colour_mode=params.get("colour_mode", "dominant"))
    side = session.next_side()
    return {"session_id": params["session_id"], "session_version": version, "step": session.state.step,
            "side": asdict(side) if side else None, "options": [_option_view(o) for o in ranked],
            "found": result.found, "budget_exhausted": result.budget_exhausted,
            "seconds": round(result.seconds, 3), "solver": result.solver, "notes": result.notes}


def run_auto(db: Database, params: dict[str, Any], progress) -> dict[str, Any]:  # noqa: ANN001
    """The ``auto`` job: least-waste option at every step from the current state, then save."""
    session, version, _ = load_session(db, params["session_id"])
    progress(0.01, "starting the automatic run")
    session.auto_complete(progress, time_budget_s=params.get("time_budget_s", 2.0))
    _save_session(db, params["session_id"], version, session)
    return {"session_id": params["session_id"], "metrics": session.metrics()}
