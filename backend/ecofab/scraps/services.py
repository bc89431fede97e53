"""ScrapPack use cases over storage: scrap sets, bins, packing sessions, option and auto-run jobs, renders.

The REST adapter (``api.py``), the job adapter (``tasks.py``) and tests call these. Each use case runs in one unit
of work (``with uow: …; uow.commit()``, see ``ecofab.store.unit_of_work``): a refused request stores nothing. They
raise ``ecofab.errors`` exceptions with actionable messages.
"""

from __future__ import annotations

import io
import threading
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
from PIL import Image

from ..errors import Conflict, FileRejected, NotFound, ValidationFailed
from ..store.database import iso_utc
from ..store.document_repository import StaleDocument
from ..store.unit_of_work import UnitOfWork, retry_on_conflict
from .commands import (
    EditScrap,
    FindSwaps,
    NewSession,
    PhotoCalibration,
    PlaceStrip,
    ReviseStrip,
    SessionBins,
    Target,
    TrimAllowance,
)
from .constants import (
    AUTO_STEP_TIME_CEILING_S,
    DEFAULT_MAX_OPTIONS,
    DEFAULT_TIME_BUDGET_S,
    LENGTH_THRESHOLD_IN,
    SEAM_ALLOWANCE_IN,
)
from .extract import ExtractionError, extract_photo, scrap_from_polygon
from .inventory import ScrapSetError, parse_size_csv, scrap_from_image
from .model import Scrap, StripOption
from .option_edits import OptionEditError, evaluate_strip, reorder_option, swap_candidates, turn_piece
from .ranking import NEEDS_TARGET, rank_options
from .scrap_set import PhotoRecord, PhotoSourceRecord, ScrapSet, ScrapSetEditError
from .session import PackingError, PackingSession, SessionSettings
from .units import fraction_in
from .views import (
    AddedView,
    AdviceView,
    AutoRunView,
    InstructionsView,
    OptionsView,
    OptionView,
    RailFenceLengthsView,
    SessionSummaryView,
    SessionView,
    SetSummaryView,
    SetView,
    SwapCandidate,
    SwapsView,
)

__all__ = ["add_csv", "add_images", "add_photo", "auto_bin", "check_options_request", "create_session", "create_set",
           "delete_scrap", "edit_scrap", "get_session", "get_set", "instructions_pdf", "instructions_view",
           "list_sessions", "list_sets", "list_swaps", "place_option", "render_png", "render_svg", "revise_option",
           "run_auto", "run_options", "run_rail_fence_lengths", "scrap_image", "set_bins", "set_session_bins",
           "set_photo_scale", "set_target", "set_trim_allowance", "undo_redo"]

#: image types a photo or scrap image may be stored as, by the format Pillow reads in its bytes
MEDIA_TYPES = {"JPEG": "image/jpeg", "PNG": "image/png", "WEBP": "image/webp", "TIFF": "image/tiff",
               "BMP": "image/bmp", "MPO": "image/jpeg"}


# --- scrap sets ---------------------------------------------------------------------------------------

#: tries of one scrap edit while other edits of the same set keep saving first: those commute with it (another
#: scrap), so it runs again on the fresher set; 40 concurrent edits of 40 scraps all land
SCRAP_EDIT_ATTEMPTS = 60

def create_set(uow: UnitOfWork, name: str) -> SetView:
    with uow:
        rec = uow.scrap_sets.add(ScrapSet(name=name).to_dict(), name=name, scraps=0)
        view = SetView.of(rec.id, rec.version, ScrapSet.from_dict(rec.data))
        uow.commit()
    return view


def _set(uow: UnitOfWork, set_id: str) -> tuple[ScrapSet, int]:
    rec = uow.scrap_sets.get(set_id)
    if rec is None:
        raise NotFound(f"there is no scrap set with id {set_id!r}")
    return ScrapSet.from_dict(rec.data), rec.version


def get_set(uow: UnitOfWork, set_id: str) -> SetView:
    with uow:
        ss, version = _set(uow, set_id)
    return SetView.of(set_id, version, ss)


def list_sets(uow: UnitOfWork) -> list[SetSummaryView]:
    with uow:
        return [SetSummaryView(id=r.id, name=r.name, scraps=r.scraps, updated_at=iso_utc(r.updated_at))
                for r in uow.scrap_sets.summaries()]


def _save_set(uow: UnitOfWork, set_id: str, version: int, scrap_set: ScrapSet) -> int:
    try:
        return uow.scrap_sets.save(set_id, version, scrap_set.to_dict(), name=scrap_set.name,
                                   scraps=len(scrap_set.scraps))
    except StaleDocument:
        raise Conflict("the scrap set was changed elsewhere meanwhile; reload it and try again") from None


def _check_version(what: str, version: int, expected: int | None) -> None:
    """An edit made for an older version is refused (409), so a stale tab never overwrites a newer change."""
    if expected is not None and expected != version:
        raise Conflict(f"{what} is at version {version}, not {expected}: it was changed in another tab or window "
                       "meanwhile; reload it and make the change again", current_version=version)


def _edit_set(uow: UnitOfWork, set_id: str, change: Callable[[UnitOfWork, ScrapSet], None],
              expected_version: int | None = None) -> SetView:
    """One edit of a scrap set in one unit of work: ``change(uow, set)`` alters the set in place. With
    ``expected_version``, a set changed since (another tab) is a 409 rather than overwritten."""
    with uow:
        ss, version = _set(uow, set_id)
        _check_version("the scrap set", version, expected_version)
        change(uow, ss)
        view = SetView.of(set_id, _save_set(uow, set_id, version, ss), ss)
        uow.commit()
    return view


def _append(uow: UnitOfWork, set_id: str,
            make: Callable[[UnitOfWork, ScrapSet], tuple[list[Scrap], list[Any] | None]],
            photo: PhotoRecord | None = None) -> AddedView:
    """Store new scraps (``make(uow, set)`` puts their images and returns them with their sources) and add them to
    the set, in one unit of work. Appends commute, so when another upload saved first (several photos dropped at
    once) the whole use case runs again on the fresher set instead of refusing: no upload is lost."""

    def use_case() -> AddedView:
        with uow:
            ss, version = _set(uow, set_id)
            scraps, sources = make(uow, ss)
            photo_view = photo if photo is not None or not sources else _photo_of(ss, sources[0])
            if photo is not None and not any(p["id"] == photo["id"] for p in ss.photos):
                ss.photos.append(photo)
            try:
                added = ss.add(scraps, sources)
            except ScrapSetEditError as exc:  # the set is full
                raise ValidationFailed(str(exc), errors={"scraps": [str(exc)]}) from None
            version = uow.scrap_sets.save(set_id, version, ss.to_dict(), name=ss.name, scraps=len(ss.scraps))
            view = AddedView(set=SetView.of(set_id, version, ss), added=[s.id for s in added], photo=photo_view)
            uow.commit()
        return view

    return retry_on_conflict(use_case, "the scrap set (many uploads at once)", attempts=20)


def _photo_of(ss: ScrapSet, source: PhotoSourceRecord | None) -> PhotoRecord | None:
    if not source or "photo" not in source:
        return None
    try:
        return ss.photo(source["photo"])
    except ScrapSetEditError:
        return None



def _media_type(data: bytes, filename: str) -> str:
    try:
        fmt = Image.open(io.BytesIO(data)).format or ""
    except Exception:  # noqa: BLE001 — extraction already read it; an unreadable one is refused there
        raise FileRejected(f"{filename}: not an image this tool reads", file=filename) from None
    return MEDIA_TYPES.get(fmt, "application/octet-stream")


def add_photo(uow: UnitOfWork, set_id: str, data: bytes, filename: str,
              calibration: PhotoCalibration | None = None) -> AddedView:
    """Extract the scraps of a photo into the set; the photo is kept (as the type its bytes are, or as a JPEG of
    the rectified photo when it was taken at a tilt: the outlines refer to what is kept) so outlines can be
    corrected later. One transaction: the photo, every crop and the set change land together or not at all."""
    cal = calibration or PhotoCalibration()
    with uow:
        _set(uow, set_id)  # 404 before the work
    try:
        result = extract_photo(data, square_in=cal.square_in, corners=cal.corners, target_in=cal.target_in,
                               pixels_per_inch=cal.pixels_per_inch)
    except ExtractionError as exc:
        raise FileRejected(f"{filename}: {exc}", file=filename) from None
    media_type = _media_type(data, filename)
    kept = data
    if result.rectified is not None:
        buf = io.BytesIO()
        Image.fromarray(result.rectified).save(buf, format="JPEG", quality=92)
        kept, media_type = buf.getvalue(), "image/jpeg"
    c = result.calibration
    photo: PhotoRecord = {"id": "", "name": filename, "width_px": result.width_px, "height_px": result.height_px,
                          "pixels_per_inch": c.pixels_per_inch, "found_pixels_per_inch": c.pixels_per_inch,
                          "calibration": c.method, "target_in": list(c.target_in),
                          "found_calibration": "corners" if cal.corners else "square",
                          "square": [list(p) for p in c.corners], "rectified": c.homography is not None,
                          "uncertain": [list(r) for r in result.uncertain], "warnings": result.warnings}
    if c.method == "given":  # what the target alone gives, for the page to show beside the user's figure
        found = extract_photo(data, square_in=cal.square_in, corners=cal.corners, target_in=cal.target_in)
        photo["found_pixels_per_inch"] = found.calibration.pixels_per_inch

    def make(uow: UnitOfWork, _: ScrapSet) -> tuple[list[Scrap], list[Any]]:
        photo["id"] = uow.blobs.put(kept, filename=filename, media_type=media_type).id
        scraps, sources = [], []
        for k, e in enumerate(result.scraps):
            crop = uow.blobs.put(e.crop_png, filename=f"{filename}-{k}.png", media_type="image/png").id
            scraps.append(Scrap(id="", name=f"{filename} #{k + 1}", width_in=e.width_in, height_in=e.height_in,
                                avg_rgb=e.avg_rgb, dominant_rgb=e.dominant_rgb, image=crop))
            sources.append({"photo": photo["id"], "ppi": c.pixels_per_inch, "confidence": e.confidence,
                            "polygon": [list(p) for p in e.polygon], "rect_px": list(e.rect_px)})
        return scraps, sources

    return _append(uow, set_id, make, photo)


def set_photo_scale(uow: UnitOfWork, set_id: str, photo_id: str, pixels_per_inch: float | None,
                    expected_version: int | None = None) -> SetView:
    """Correct a photo's scale (the quilter measured the square, or knows the photo's scale): every scrap cut from
    it is measured again at that scale — its rectangle in pixels is the same cut, only the inches change. ``None``
    goes back to the scale the target gave. The set's version guards it (409 if the set changed since)."""

    def use_case() -> SetView:
        with uow:
            ss, version = _set(uow, set_id)
            _check_version(f"set {set_id}", version, expected_version)
            try:
                photo = ss.photo(photo_id)
            except ScrapSetEditError as exc:
                raise NotFound(str(exc)) from None
            ppi = float(pixels_per_inch if pixels_per_inch is not None
                        else photo.get("found_pixels_per_inch", photo["pixels_per_inch"]))
            photo["pixels_per_inch"] = round(ppi, 3)
            photo["calibration"] = ("given" if pixels_per_inch is not None
                                    else photo.get("found_calibration", "square"))
            for scrap in list(ss.scraps):
                src = ss.sources.get(scrap.id)
                if not src or src.get("photo") != photo_id:
                    continue
                _, _, w, h = src["rect_px"]
                ss.sources[scrap.id] = {**src, "ppi": ppi}
                ss.replace_scrap(replace(scrap, width_in=round(w / ppi, 3), height_in=round(h / ppi, 3)))
            saved = uow.scrap_sets.save(set_id, version, ss.to_dict(), name=ss.name, scraps=len(ss.scraps))
            uow.commit()
        return SetView.of(set_id, saved, ss)

    return retry_on_conflict(use_case, "the scrap set", attempts=SCRAP_EDIT_ATTEMPTS)


def add_images(uow: UnitOfWork, set_id: str, files: list[tuple[str, bytes]], ppi: float) -> AddedView:
    with uow:
        _set(uow, set_id)
    scraps = []
    for name, data in files:
        try:
            scraps.append((scrap_from_image(data, ppi, scrap_id="", name=name), name, _as_png(data)))
        except ScrapSetError as exc:
            raise FileRejected(str(exc), file=name) from None

    def make(uow: UnitOfWork, _: ScrapSet) -> tuple[list[Scrap], None]:
        return [replace(scrap, image=uow.blobs.put(png, filename=name, media_type="image/png").id)
                for scrap, name, png in scraps], None

    return _append(uow, set_id, make)


def _as_png(data: bytes) -> bytes:
    img = Image.open(io.BytesIO(data))
    if img.format == "PNG":
        return data
    buf = io.BytesIO()
    img.convert("RGB").save(buf, format="PNG")
    return buf.getvalue()


def add_csv(uow: UnitOfWork, set_id: str, text: str, filename: str) -> AddedView:
    with uow:
        _set(uow, set_id)
    try:
        scraps = parse_size_csv(text, where=filename)
    except ScrapSetError as exc:
        raise FileRejected(str(exc), file=filename, line=exc.line) from None
    return _append(uow, set_id, lambda uow, _: (scraps, None))


def edit_scrap(uow: UnitOfWork, set_id: str, scrap_id: str, changes: EditScrap) -> SetView:
    """Rename, mark directional, or give a corrected outline (recomputes rectangle, size, crop, colours).

    The edit names the *scrap's* version (``changes.expected_version``): a stale edit of this scrap is a 409, but
    an edit of another scrap saved meanwhile is not a conflict — edits of different scraps commute, so the edit
    runs again on the fresher set (as uploads do) instead of refusing."""

    def change(uow: UnitOfWork, ss: ScrapSet) -> None:
        try:
            scrap = ss.get(scrap_id)
        except ScrapSetEditError as exc:
            raise NotFound(str(exc)) from None
        _check_version(f"scrap {scrap_id}", ss.scrap_version(scrap_id), changes.expected_version)
        if changes.polygon is not None:
            src = ss.sources.get(scrap_id)
            if not src:
                raise Conflict(f"scrap {scrap_id} did not come from a photo; only photo scraps have an outline")
            img = _photo_pixels(uow, src["photo"])
            try:
                e = scrap_from_polygon(img, np.asarray(changes.polygon, dtype=float), src["ppi"])
            except ExtractionError as exc:
                raise ValidationFailed(f"the outline is not usable: {exc}", errors={"polygon": [str(exc)]}) from None
            crop = uow.blobs.put(e.crop_png, filename=f"{scrap.name}.png", media_type="image/png").id
            scrap = replace(scrap, width_in=e.width_in, height_in=e.height_in, avg_rgb=e.avg_rgb,
                            dominant_rgb=e.dominant_rgb, image=crop)
            ss.sources[scrap_id] = {**src, "polygon": [list(p) for p in e.polygon], "rect_px": list(e.rect_px)}
        if changes.name is not None:
            scrap = replace(scrap, name=changes.name[:200])
        if changes.directional is not None:
            scrap = replace(scrap, directional=changes.directional)
        ss.replace_scrap(scrap)

    def use_case() -> SetView:
        with uow:
            ss, version = _set(uow, set_id)
            change(uow, ss)
            saved = uow.scrap_sets.save(set_id, version, ss.to_dict(), name=ss.name, scraps=len(ss.scraps))
            uow.commit()
        return SetView.of(set_id, saved, ss)

    return retry_on_conflict(use_case, "the scrap set", attempts=SCRAP_EDIT_ATTEMPTS)


def _photo_pixels(uow: UnitOfWork, photo_id: str) -> np.ndarray:
    photo = uow.blobs.get(photo_id)
    if photo is None:
        raise NotFound(f"photo {photo_id} is no longer stored")
    return np.asarray(Image.open(io.BytesIO(uow.blobs.read(photo))).convert("RGB"))


def add_outline(uow: UnitOfWork, set_id: str, photo_id: str, polygon: list[list[float]],
                name: str | None = None) -> AddedView:
    """A scrap the extraction missed, from its outline clicked on the photo (corners in photo pixels): its
    inscribed rectangle, size, crop and colours, as for a found one. One unit of work."""

    def make(uow: UnitOfWork, ss: ScrapSet) -> tuple[list[Scrap], list[Any]]:
        try:
            photo = ss.photo(photo_id)
        except ScrapSetEditError as exc:
            raise NotFound(str(exc)) from None
        try:
            e = scrap_from_polygon(_photo_pixels(uow, photo_id), np.asarray(polygon, dtype=float),
                                   photo["pixels_per_inch"])
        except ExtractionError as exc:
            raise ValidationFailed(f"the outline is not usable: {exc}", errors={"polygon": [str(exc)]}) from None
        if min(e.width_in, e.height_in) <= 2 * SEAM_ALLOWANCE_IN:
            msg = (f"the outline holds a rectangle of only {fraction_in(e.width_in)} × {fraction_in(e.height_in)}; "
                   f"a scrap needs more than {fraction_in(2 * SEAM_ALLOWANCE_IN)} each way for its seams")
            raise ValidationFailed(msg, errors={"polygon": [msg]})
        k = 1 + sum(1 for src in ss.sources.values() if src.get("photo") == photo_id)
        label = (name or f"{photo['name']} #{k}")[:200]
        crop = uow.blobs.put(e.crop_png, filename=f"{label}.png", media_type="image/png").id
        scrap = Scrap(id="", name=label, width_in=e.width_in, height_in=e.height_in, avg_rgb=e.avg_rgb,
                      dominant_rgb=e.dominant_rgb, image=crop)
        return [scrap], [{"photo": photo_id, "ppi": photo["pixels_per_inch"],
                          "polygon": [list(p) for p in e.polygon], "rect_px": list(e.rect_px)}]

    return _append(uow, set_id, make)


def photo_file(uow: UnitOfWork, set_id: str, photo_id: str) -> tuple[bytes, str]:
    """A photo of the set as uploaded: its bytes and media type (an image type: extraction read it)."""
    with uow:
        ss, _ = _set(uow, set_id)
        try:
            ss.photo(photo_id)
        except ScrapSetEditError as exc:
            raise NotFound(str(exc)) from None
        blob = uow.blobs.get(photo_id)
        if blob is None:
            raise NotFound(f"photo {photo_id} is no longer stored")
        return uow.blobs.read(blob), blob.media_type


def delete_scrap(uow: UnitOfWork, set_id: str, scrap_id: str) -> SetView:
    def change(uow: UnitOfWork, ss: ScrapSet) -> None:
        try:
            ss.remove(scrap_id)
        except ScrapSetEditError as exc:
            raise NotFound(str(exc)) from None

    return _edit_set(uow, set_id, change)


def auto_bin(uow: UnitOfWork, set_id: str, criterion: str, colour_mode: str, n_bins: int | None) -> SetView:
    def change(uow: UnitOfWork, ss: ScrapSet) -> None:
        if not ss.scraps:
            raise Conflict("the set has no scraps to bin; add photos, images or a CSV first")
        ss.auto_bin(criterion, colour_mode, n_bins)  # type: ignore[arg-type]

    return _edit_set(uow, set_id, change)


def set_bins(uow: UnitOfWork, set_id: str, bins: dict[str, list[str]],
             meta_bins: dict[str, list[str]] | None, expected_version: int | None = None) -> SetView:
    """Replace the bins; with ``expected_version`` (the set's version the page showed), a set changed since is a
    409 — a stale tab used to overwrite another tab's bins silently."""

    def change(uow: UnitOfWork, ss: ScrapSet) -> None:
        try:
            ss.set_bins(bins, meta_bins)
        except ScrapSetEditError as exc:
            raise ValidationFailed(str(exc), errors={"bins": [str(exc)]}) from None

    return _edit_set(uow, set_id, change, expected_version)


def scrap_image(uow: UnitOfWork, set_id: str, scrap_id: str) -> bytes:
    """The scrap's cropped image (PNG bytes)."""
    with uow:
        ss, _ = _set(uow, set_id)
        scrap = next((s for s in ss.scraps if s.id == scrap_id), None)
        blob = uow.blobs.get(scrap.image) if scrap is not None and scrap.image else None
        if blob is None:
            raise NotFound(f"scrap {scrap_id!r} has no image in set {set_id!r}")
        return uow.blobs.read(blob)


# --- sessions -----------------------------------------------------------------------------------------

def create_session(uow: UnitOfWork, command: NewSession) -> SessionView:
    set_id = command.set_id
    with uow:
        ss, _ = _set(uow, set_id)
        try:
            session = PackingSession(ss.scraps, command.settings, bins=ss.session_bins())
        except PackingError as exc:
            raise ValidationFailed(str(exc)) from None
        rec = uow.packing_sessions.add(session.to_dict(), scrap_set_id=set_id, cursor=session.cursor,
                                       step=session.state.step, strategy=session.settings.strategy)
        view = SessionView.of(rec.id, rec.version, session)
        uow.commit()
    return view


def list_sessions(uow: UnitOfWork, set_id: str) -> list[SessionSummaryView]:
    """A set's packing sessions, most recently changed first (so another browser finds the design)."""
    with uow:
        _set(uow, set_id)
        out = []
        for r in uow.packing_sessions.summaries(scrap_set_id=set_id):
            out.append(SessionSummaryView(id=r.id, strategy=r.strategy, step=r.step,
                                          updated_at=iso_utc(r.updated_at), version=r.version))
        return out


def _session(uow: UnitOfWork, session_id: str) -> tuple[PackingSession, int]:
    rec = uow.packing_sessions.get(session_id)
    if rec is None:
        raise NotFound(f"there is no packing session with id {session_id!r}")
    return PackingSession.from_dict(rec.data), rec.version


def load_session(uow: UnitOfWork, session_id: str) -> tuple[PackingSession, int]:
    """A session and its version, read in a unit of work of its own (a job's first step; a 404 check)."""
    with uow:
        return _session(uow, session_id)


def check_options_request(uow: UnitOfWork, session_id: str, params: dict[str, Any]) -> None:
    """Before an options job is queued: the session exists (404), and a ranking by the target size has a target
    to be close to (422, rather than a job that fails later)."""
    session, _ = load_session(uow, session_id)
    if params.get("rank_by") == "target" and not session.target:
        raise ValidationFailed(NEEDS_TARGET, errors={"rank_by": [NEEDS_TARGET]})


def get_session(uow: UnitOfWork, session_id: str) -> SessionView:
    session, version = load_session(uow, session_id)
    return SessionView.of(session_id, version, session)


def _save_session(uow: UnitOfWork, session_id: str, version: int, session: PackingSession) -> int:
    try:
        return uow.packing_sessions.save(session_id, version, session.to_dict(), cursor=session.cursor,
                                         step=session.state.step)
    except StaleDocument:
        raise Conflict("the session was changed elsewhere meanwhile (another tab, or an automatic run); "
                       "reload it and try again") from None


def _edit_session(uow: UnitOfWork, session_id: str,
                  change: Callable[[PackingSession, int], None]) -> SessionView:
    """One edit of a packing session in one unit of work: ``change(session, version)`` alters it in place."""
    with uow:
        session, version = _session(uow, session_id)
        change(session, version)
        view = SessionView.of(session_id, _save_session(uow, session_id, version, session), session)
        uow.commit()
    return view





def place_option(uow: UnitOfWork, session_id: str, command: PlaceStrip) -> SessionView:
    strip = command.option.strip()

    def change(session: PackingSession, version: int) -> None:
        if command.expected_version is not None and command.expected_version != version:
            raise Conflict("the session changed since these options were made; request new options")
        try:
            session.place(strip, command.order)
        except PackingError as exc:
            raise Conflict(str(exc)) from None

    return _edit_session(uow, session_id, change)


def undo_redo(uow: UnitOfWork, session_id: str, action: str, expected_version: int | None = None) -> SessionView:
    def change(session: PackingSession, version: int) -> None:
        if expected_version is not None and expected_version != version:
            raise Conflict(f"the session is at version {version}, not {expected_version}: it changed meanwhile "
                           "(another tab, or this request was already applied); reload it")
        try:
            session.undo() if action == "undo" else session.redo()
        except PackingError as exc:
            raise Conflict(str(exc)) from None

    return _edit_session(uow, session_id, change)


def run_options(uow: UnitOfWork, params: dict[str, Any], progress) -> OptionsView:  # noqa: ANN001
    """The ``options`` job: strip options for a session's next side, filtered and ranked (reads only)."""
    session, version = load_session(uow, params["session_id"])
    progress(0.05, "building the strip model")
    bins = params.get("bins") or None
    known = {s.id: s for s in session.state.inventory}
    rank = {"by": params.get("rank_by", "waste"), "descending": params.get("descending", False),
            "colour_mode": params.get("colour_mode", "dominant"),
            "target_gap": session.target_gap_in if session.target else None}
    if rank["by"] == "target" and not session.target:  # a job submitted past the API's check (ecofab jobs submit)
        from ..jobs.errors import JobInputError

        raise JobInputError(NEEDS_TARGET)
    wanted = params.get("max_options", DEFAULT_MAX_OPTIONS)
    views: dict[str, OptionView] = {}  # each option is scored and previewed once, when found
    so_far: list[StripOption] = []

    def view_of(o: StripOption) -> OptionView:
        if o.key not in views:
            views[o.key] = OptionView.of(rank_options([o], known, **rank)[0], session)
        return views[o.key]

    def found(option: StripOption) -> None:
        # the list shown meanwhile is ranked as the final one will be
        so_far.append(option)
        view_of(option)
        ranked = rank_options(list(so_far), known, **rank, rescore=False)
        progress(0.05 + 0.85 * len(so_far) / wanted, f"{len(so_far)} option(s) found",
                 partial={"options": [views[o.key].to_dict() for o in ranked]})

    try:
        result = session.options(on_option=found, bins=bins, thickness_min_in=params.get("thickness_min_in"),
                                 thickness_max_in=params.get("thickness_max_in"),
                                 fabric_count_min=params.get("fabric_count_min"),
                                 fabric_count_max=params.get("fabric_count_max"),
                                 required_scrap_ids=params.get("required_scrap_ids") or (),
                                 max_options=params.get("max_options", DEFAULT_MAX_OPTIONS),
                                 time_budget_s=params.get("time_budget_s", DEFAULT_TIME_BUDGET_S))
    except PackingError as exc:
        from ..jobs.errors import JobInputError

        raise JobInputError(str(exc)) from None
    progress(0.9, f"ranking {len(result.options)} options")
    ranked = rank_options(result.options, known, **rank, rescore=False)
    side = session.next_side()
    return OptionsView(session_id=params["session_id"], session_version=version, step=session.state.step,
                       side=side, options=[view_of(o) for o in ranked],
                       found=result.found, budget_exhausted=result.budget_exhausted,
                       seconds=round(result.seconds, 3), solver=result.solver, notes=list(result.notes),
                       advice=None if result.advice is None else AdviceView.of(result.advice, known))


def run_auto(uow: UnitOfWork, params: dict[str, Any], progress) -> AutoRunView:  # noqa: ANN001
    """The ``auto`` job: least-waste option at every step from the current state, then save onto the version it
    started from (an edit meanwhile is a Conflict: the job fails and says so, the user's edit is kept)."""
    session, version = load_session(uow, params["session_id"])
    progress(0.01, "starting the automatic run")
    session.auto_complete(progress, time_budget_s=params.get("time_budget_s", AUTO_STEP_TIME_CEILING_S))
    with uow:
        _save_session(uow, params["session_id"], version, session)
        uow.commit()
    return AutoRunView(session_id=params["session_id"], metrics=session.metrics(),
                       stopped_because=session.stopped_because)


def run_rail_fence_lengths(uow: UnitOfWork, params: dict[str, Any], progress) -> RailFenceLengthsView:  # noqa: ANN001
    """The ``rail_fence_lengths`` job: the automatic Rail Fence of the set's scraps from each candidate start length
    (reads only), so the design form can start from one that completes the block."""
    from .session import rail_fence_survey

    with uow:
        ss, _ = _set(uow, params["set_id"])
    settings = SessionSettings(strategy="rail-fence",
                               seam_allowance_in=params.get("seam_allowance_in", SEAM_ALLOWANCE_IN),
                               threshold_in=params.get("threshold_in", LENGTH_THRESHOLD_IN))
    try:
        tries, best = rail_fence_survey(ss.scraps, settings, lengths=params.get("lengths"),
                                        progress=lambda f, m: progress(0.02 + 0.96 * f, m))
    except PackingError as exc:
        from ..jobs.errors import JobInputError

        raise JobInputError(str(exc)) from None
    return RailFenceLengthsView(tries=list(tries), best_in=best.settings.start_length_in)


# --- hand edits of an option, target, instructions ---------------------------------------------------


def _check_current(session: PackingSession, version: int, expected: int | None, strip: StripOption) -> None:
    if expected is not None and expected != version:
        raise Conflict("the session changed since these options were made; request new options")
    inv = {s.id for s in session.state.inventory}
    gone = [p.scrap_id for p in strip.pieces if p.scrap_id not in inv]
    if gone:
        raise Conflict(f"scrap(s) {', '.join(gone)} are no longer in the inventory; request new options")


def revise_option(uow: UnitOfWork, session_id: str, command: ReviseStrip) -> OptionView:
    """An option after a hand edit — a new sewing ``order``, one piece turned 90° (``turn``: its scrap
    id), or one fabric swapped (``swap``: (out, in) scrap ids) — re-evaluated with its preview."""
    session, version = load_session(uow, session_id)
    strip = command.option.strip()
    order, turn, swap = command.order, command.turn, command.swap
    _check_current(session, version, command.expected_version, strip)
    try:
        rules = session.strip_rules()
        if order is not None:
            strip = reorder_option(strip, order, rules)
        if turn is not None:
            strip = turn_piece(strip, turn, rules)
        if swap is not None:
            out, in_ = swap
            choices = swap_candidates(strip, out, session.state.inventory, rules, limit=10_000)
            match = [o for s, o in choices if s.id == in_]
            if not match:
                raise OptionEditError(f"scrap {in_} cannot replace {out} in this strip "
                                      "(too short, too thin, or already in it)")
            strip = match[0]
        if order is None and turn is None and swap is None:
            strip = evaluate_strip(strip.pieces, rules)
    except (OptionEditError, PackingError) as exc:
        raise ValidationFailed(f"this strip cannot be sewn: {exc}", errors={"option": [str(exc)]}) from None
    known = {s.id: s for s in session.state.inventory}
    return OptionView.of(rank_options([strip], known)[0], session)


def list_swaps(uow: UnitOfWork, session_id: str, command: FindSwaps) -> SwapsView:
    """Scraps that can replace ``scrap_id`` in the option (optionally only from ``bins``), least waste first."""
    session, version = load_session(uow, session_id)
    strip = command.option.strip()
    scrap_id, bins = command.scrap_id, command.bins
    _check_current(session, version, command.expected_version, strip)
    try:
        rules = session.strip_rules()
        pool = session.available(bins or None)
        choices = swap_candidates(strip, scrap_id, pool, rules)
    except (OptionEditError, PackingError) as exc:
        raise ValidationFailed(str(exc), errors={"scrap_id": [str(exc)]}) from None
    known = {s.id: s for s in session.state.inventory}
    return SwapsView(scrap_id=scrap_id, candidates=[
        SwapCandidate(s, OptionView.of(rank_options([o], known)[0], session)) for s, o in choices])


def set_target(uow: UnitOfWork, session_id: str, target: Target | None) -> SessionView:
    """Set (or clear, with None) the size the patchwork is meant to reach, e.g. a cushion front."""

    def change(session: PackingSession, version: int) -> None:
        _check_version("the design", version, None if target is None else target.expected_version)
        session.target = None if target is None else {
            "label": target.label[:80], "width_in": target.width_in, "height_in": target.height_in}

    return _edit_session(uow, session_id, change)


def set_session_bins(uow: UnitOfWork, session_id: str, command: SessionBins) -> SessionView:
    """Re-bin an open design (a design copies its set's bins when it starts): the set's bins as they are now, or
    bins given for the design; leftovers follow their original scrap, and the next options read the new bins."""

    def change(session: PackingSession, version: int) -> None:
        if command.from_set:
            rec = uow.packing_sessions.get(session_id)
            ss, _ = _set(uow, rec.scrap_set_id)
            session.bins = ss.session_bins()
            return
        check = ScrapSet(name="design", scraps=list(session.scraps))
        try:
            check.set_bins(command.bins or {}, command.meta_bins or {})
        except ScrapSetEditError as exc:
            raise ValidationFailed(str(exc), errors={"bins": [str(exc)]}) from None
        session.bins = check.session_bins()

    return _edit_session(uow, session_id, change)


def set_trim_allowance(uow: UnitOfWork, session_id: str, command: TrimAllowance) -> SessionView:
    """Change how much longer than its side the next strips may be (the strips already sewn keep theirs)."""

    def change(session: PackingSession, version: int) -> None:
        session.settings = replace(session.settings, threshold_in=command.threshold_in)

    return _edit_session(uow, session_id, change)


def instructions_view(uow: UnitOfWork, session_id: str, units: str | None = None) -> InstructionsView:
    """The sewing instructions as data, for the in-app preview (the PDF has the same steps), in ``units`` (the
    design's own by default)."""
    from .instructions import instruction_steps

    session, version = load_session(uow, session_id)
    return InstructionsView(session_id=session_id, version=version, **instruction_steps(session, units))


# --- renders and the PDF -------------------------------------------------------------------------------

def _image_loader(uow: UnitOfWork) -> Callable[[Scrap], Image.Image | None]:
    """Scrap → its photo crop, read through ``uow`` (which must be open)."""

    def image_for(scrap: Scrap) -> Image.Image | None:
        blob = uow.blobs.get(scrap.image) if scrap.image else None
        return Image.open(io.BytesIO(uow.blobs.read(blob))) if blob else None

    return image_for


def _known(session: PackingSession) -> dict[str, Scrap]:
    known = {s.id: s for s in session.scraps}
    for st in session.states:
        known.update({s.id: s for s in st.inventory})
    return known


#: PDFs built lately, per (session id, version): a design's PDF is asked for again (a second click, another
#: device, the page after a reload) far more often than the design changes, and a new version is a new key
_PDF_CACHE: OrderedDict[tuple[str, int, str | None], bytes] = OrderedDict()
_PDF_CACHE_ENTRIES = 8
_PDF_CACHE_LOCK = threading.Lock()


def instructions_pdf(uow: UnitOfWork, session_id: str, units: str | None = None) -> tuple[bytes, int]:
    """Sewing instructions as PDF bytes (supplies, one section per strip, final size) and the session version they
    are of, in ``units`` (the design's own by default); kept per version and unit in this process, so only the
    first request after a change builds them."""
    from .instructions import instructions_pdf as build

    with uow:
        session, version = _session(uow, session_id)
        key = (session_id, version, units)
        with _PDF_CACHE_LOCK:
            if key in _PDF_CACHE:
                _PDF_CACHE.move_to_end(key)
                return _PDF_CACHE[key], version
        pdf = build(session, image_for=_image_loader(uow), units=units)
    with _PDF_CACHE_LOCK:
        _PDF_CACHE[key] = pdf
        while len(_PDF_CACHE) > _PDF_CACHE_ENTRIES:
            _PDF_CACHE.popitem(last=False)
    return pdf, version


def render_svg(uow: UnitOfWork, session_id: str) -> str:
    """The patchwork so far as SVG text (one rectangle per piece, in its fabric's colour)."""
    from .render import patchwork_svg

    session, _ = load_session(uow, session_id)
    return patchwork_svg(session.state, _known(session))


def render_png(uow: UnitOfWork, session_id: str, step: int | None = None) -> bytes:
    """The patchwork so far as PNG bytes, with the fabrics' photos where the set has them (``step``: as it was
    after that step, the strip highlighted)."""
    from .render import patchwork_png

    with uow:
        session, _ = _session(uow, session_id)
        state, highlight = session.state, None
        if step is not None:
            done = [s for s in session.states[: session.cursor + 1] if s.step == step + 1]
            if not done:
                raise NotFound(f"the design has no step {step} yet; it has {session.state.step} strips")
            state, highlight = done[0], step
        img = patchwork_png(state, _known(session), px_per_in=24, image_for=_image_loader(uow),
                            highlight_step=highlight)
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()
