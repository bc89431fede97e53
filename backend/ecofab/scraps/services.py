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
from .option_edits import OptionEditError, evaluate_strip, reorder_option, swap_candidates, turn_piece
from .ranking import rank_options
from .scrap_set import ScrapSet, ScrapSetEditError
from .session import PackingError, PackingSession, SessionSettings

__all__ = ["add_csv", "add_images", "add_photo", "auto_bin", "create_session", "create_set", "delete_scrap",
           "edit_scrap", "get_set", "instructions_view", "list_sessions", "list_swaps", "load_session", "place_option",
           "revise_option", "run_auto", "run_options", "session_view", "set_bins", "set_target", "set_view",
           "undo_redo"]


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


def _append(db: Database, set_id: str, scraps: list[Scrap],
            sources: list[dict[str, Any] | None] | None = None) -> tuple[ScrapSet, int, list[Scrap]]:
    """Add scraps to the stored set. Appends commute, so when another upload saved first (several photos
    dropped at once) this reloads and appends again instead of refusing: no upload is lost."""
    for _ in range(20):
        ss, version = get_set(db, set_id)
        added = ss.add(scraps, sources)
        try:
            with db.session() as s:
                version = scrap_sets(s).save(set_id, version, ss.to_dict(), name=ss.name)
            return ss, version, added
        except StaleDocument:
            continue
    raise Conflict("the scrap set is being changed by many uploads at once; try this file again")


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
    get_set(db, set_id)  # 404 before the work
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
    ss, version, added = _append(db, set_id, scraps, sources)
    return {"set": set_view(set_id, version, ss), "photo": {"id": photo_id, "width_px": result.width_px,
            "height_px": result.height_px, "pixels_per_inch": result.calibration.pixels_per_inch,
            "square": [list(c) for c in result.calibration.corners]}, "added": [s.id for s in added]}


def add_images(db: Database, blobs: BlobStore, set_id: str, files: list[tuple[str, bytes]], ppi: float) -> dict:
    get_set(db, set_id)
    scraps = []
    for name, data in files:
        try:
            scrap = scrap_from_image(data, ppi, scrap_id="", name=name)
        except ScrapSetError as exc:
            raise FileRejected(str(exc), file=name) from None
        scraps.append(replace(scrap, image=_store_png(db, blobs, _as_png(data), name)))
    ss, version, added = _append(db, set_id, scraps)
    return {"set": set_view(set_id, version, ss), "added": [s.id for s in added]}


def _as_png(data: bytes) -> bytes:
    img = Image.open(io.BytesIO(data))
    if img.format == "PNG":
        return data
    buf = io.BytesIO()
    img.convert("RGB").save(buf, format="PNG")
    return buf.getvalue()


def add_csv(db: Database, set_id: str, text: str, filename: str) -> dict:
    get_set(db, set_id)
    try:
        scraps = parse_size_csv(text, where=filename)
    except ScrapSetError as exc:
        raise FileRejected(str(exc), file=filename, line=exc.line) from None
    ss, version, added = _append(db, set_id, scraps)
    return {"set": set_view(set_id, version, ss), "added": [s.id for s in added]}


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


def list_sessions(db: Database, set_id: str) -> list[dict[str, Any]]:
    """A set's packing sessions, most recently changed first (so another browser finds the design)."""
    get_set(db, set_id)
    with db.session() as s:
        recs = packing_sessions(s).list(scrap_set_id=set_id)
    out = []
    for r in recs:
        st = r.data["states"][r.data["cursor"]]
        out.append({"id": r.id, "strategy": r.data["settings"]["strategy"], "step": st["step"],
                    "updated_at": iso_utc(r.updated_at), "version": r.version})
    return out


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


def _option_view(o: StripOption, session: PackingSession | None = None) -> dict[str, Any]:
    """An option as the API shows it; with ``session``, also where its pieces would go (``preview``:
    finished rectangles in patchwork inches) and the leftovers it would return to the library."""
    view = {"key": o.key, "pieces": [asdict(p) for p in o.pieces], "thickness_in": o.thickness_in,
            "length_in": o.length_in, "target_in": o.target_in, "wasted_in2": o.wasted_in2,
            "fabric_count": o.fabric_count, "objective": o.objective, "scores": o.scores}
    if session is not None:
        try:
            after = session.preview(o)
        except PackingError:
            return view
        step, before = session.state.step, {s.id for s in session.state.inventory}
        view["preview"] = {"placed": [asdict(p) for p in after.placed if p.step == step], "bbox": list(after.bbox),
                           "leftovers": [asdict(s) for s in after.inventory if s.id not in before]}
    return view


def session_view(session_id: str, version: int, session: PackingSession) -> dict[str, Any]:
    st = session.state
    side = session.next_side()
    return {"id": session_id, "version": version, "settings": asdict(session.settings), "step": st.step,
            "next_side": asdict(side) if side else None, "finished": st.finished or side is None,
            "metrics": session.metrics(), "bbox": list(st.bbox),
            "placed": [asdict(p) for p in st.placed], "inventory": [asdict(s) for s in st.inventory],
            "strips": [asdict(x) for x in st.strips], "bins": session.bins, "note": st.note,
            "next_edge": list(session.next_edge() or []) or None, "bins_left": session.pieces_left_by_bin(),
            "target": session.target,
            "originals": [asdict(s) for s in session.scraps],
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


def undo_redo(db: Database, session_id: str, action: str, expected_version: int | None = None) -> dict:
    session, version, _ = load_session(db, session_id)
    if expected_version is not None and expected_version != version:
        raise Conflict(f"the session is at version {version}, not {expected_version}: it changed meanwhile "
                       "(another tab, or this request was already applied); reload it")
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
    known = {s.id: s for s in session.state.inventory}
    rank = {"by": params.get("rank_by", "waste"), "descending": params.get("descending", False),
            "colour_mode": params.get("colour_mode", "dominant")}
    wanted = params.get("max_options", 50)
    views: dict[str, dict[str, Any]] = {}  # each option is scored and previewed once, when found
    so_far: list[StripOption] = []

    def view_of(o: StripOption) -> dict[str, Any]:
        if o.key not in views:
            views[o.key] = _option_view(rank_options([o], known, **rank)[0], session)
        return views[o.key]

    def found(option: StripOption) -> None:
        # the list shown meanwhile is ranked as the final one will be
        so_far.append(option)
        view_of(option)
        ranked = rank_options(list(so_far), known, **rank, rescore=False)
        progress(0.05 + 0.85 * len(so_far) / wanted, f"{len(so_far)} option(s) found",
                 partial={"options": [views[o.key] for o in ranked]})

    try:
        result = session.options(on_option=found, bins=bins, thickness_min_in=params.get("thickness_min_in"),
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
    ranked = rank_options(result.options, known, **rank, rescore=False)
    side = session.next_side()
    return {"session_id": params["session_id"], "session_version": version, "step": session.state.step,
            "side": asdict(side) if side else None, "options": [view_of(o) for o in ranked],
            "found": result.found, "budget_exhausted": result.budget_exhausted,
            "seconds": round(result.seconds, 3), "solver": result.solver, "notes": result.notes}


def run_auto(db: Database, params: dict[str, Any], progress) -> dict[str, Any]:  # noqa: ANN001
    """The ``auto`` job: least-waste option at every step from the current state, then save."""
    session, version, _ = load_session(db, params["session_id"])
    progress(0.01, "starting the automatic run")
    session.auto_complete(progress, time_budget_s=params.get("time_budget_s", 2.0))
    _save_session(db, params["session_id"], version, session)
    return {"session_id": params["session_id"], "metrics": session.metrics()}


# --- hand edits of an option, target, instructions ---------------------------------------------------

def _strip(option: dict[str, Any]) -> StripOption:
    pieces = tuple(_piece(p) for p in option.get("pieces", []))
    if not pieces:
        raise ValidationFailed("the option has no pieces", errors={"option": ["pieces is empty"]})
    return StripOption(pieces=pieces, thickness_in=0.0, length_in=0.0,
                       target_in=float(option.get("target_in", 0.0)), wasted_in2=0.0)


def _check_current(session: PackingSession, version: int, expected: int | None, strip: StripOption) -> None:
    if expected is not None and expected != version:
        raise Conflict("the session changed since these options were made; request new options")
    inv = {s.id for s in session.state.inventory}
    gone = [p.scrap_id for p in strip.pieces if p.scrap_id not in inv]
    if gone:
        raise Conflict(f"scrap(s) {', '.join(gone)} are no longer in the inventory; request new options")


def revise_option(db: Database, session_id: str, option: dict[str, Any], *, order: list[str] | None = None,
                  turn: str | None = None, swap: dict[str, Any] | None = None,
                  expected_version: int | None = None) -> dict[str, Any]:
    """An option after a hand edit — a new sewing ``order``, one piece turned 90° (``turn``: its scrap
    id), or one fabric swapped (``swap``: ``{"out": id, "in": id}``) — re-evaluated with its preview."""
    session, version, _ = load_session(db, session_id)
    strip = _strip(option)
    _check_current(session, version, expected_version, strip)
    try:
        rules = session.strip_rules()
        if order is not None:
            strip = reorder_option(strip, order, rules)
        if turn is not None:
            strip = turn_piece(strip, turn, rules)
        if swap is not None:
            choices = swap_candidates(strip, swap["out"], session.state.inventory, rules, limit=10_000)
            match = [o for s, o in choices if s.id == swap["in"]]
            if not match:
                raise OptionEditError(f"scrap {swap['in']} cannot replace {swap['out']} in this strip "
                                      "(too short, too thin, or already in it)")
            strip = match[0]
        if order is None and turn is None and swap is None:
            strip = evaluate_strip(strip.pieces, rules)
    except (OptionEditError, PackingError) as exc:
        raise ValidationFailed(f"this strip cannot be sewn: {exc}", errors={"option": [str(exc)]}) from None
    known = {s.id: s for s in session.state.inventory}
    return _option_view(rank_options([strip], known)[0], session)


def list_swaps(db: Database, session_id: str, option: dict[str, Any], scrap_id: str,
               bins: list[str] | None = None, expected_version: int | None = None) -> dict[str, Any]:
    """Scraps that can replace ``scrap_id`` in the option (optionally only from ``bins``), least waste first."""
    session, version, _ = load_session(db, session_id)
    strip = _strip(option)
    _check_current(session, version, expected_version, strip)
    try:
        rules = session.strip_rules()
        pool = session.available(bins or None)
        choices = swap_candidates(strip, scrap_id, pool, rules)
    except (OptionEditError, PackingError) as exc:
        raise ValidationFailed(str(exc), errors={"scrap_id": [str(exc)]}) from None
    known = {s.id: s for s in session.state.inventory}
    return {"scrap_id": scrap_id, "candidates": [
        {"scrap": asdict(s), "option": _option_view(rank_options([o], known)[0], session)} for s, o in choices]}


def set_target(db: Database, session_id: str, target: dict[str, Any] | None) -> dict[str, Any]:
    """Set (or clear, with None) the size the patchwork is meant to reach, e.g. a cushion front."""
    session, version, _ = load_session(db, session_id)
    session.target = None if target is None else {
        "label": str(target.get("label") or "target")[:80], "width_in": float(target["width_in"]),
        "height_in": float(target["height_in"])}
    return session_view(session_id, _save_session(db, session_id, version, session), session)


def instructions_view(db: Database, session_id: str) -> dict[str, Any]:
    """The sewing instructions as data, for the in-app preview (the PDF has the same steps)."""
    from .instructions import instruction_steps

    session, version, _ = load_session(db, session_id)
    return {"session_id": session_id, "version": version, **instruction_steps(session)}
