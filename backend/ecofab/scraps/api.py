"""REST resource of ScrapPack, under ``/api/scraps/``: scrap sets, bins, packing sessions, renders, PDF.

Thin: each view validates with a schema, calls ``services`` and shapes the answer.
"""

from __future__ import annotations

import io
import json
from typing import TYPE_CHECKING, Any

from flask import Response, request, send_file
from marshmallow import ValidationError

from ..api.context import caller, request_uow, runtime
from ..api.jobs import job_accepted
from ..api.problems import documents_problems
from ..api.schemas import JobSchema, any_present, json_body_one_of
from ..api.tool_routes import make_tool_blueprint
from ..api.uploads import KNOWN_TYPES, accepted_upload
from ..errors import ValidationFailed
from ..jobs import service as jobs
from ..lazy import lazy_module
from .commands import PhotoCalibration
from .schemas import (
    AddResult,
    AutoBin,
    AutoBody,
    BinsEdit,
    InstructionsView,
    LimitsView,
    OptionsBody,
    OptionView,
    OutlineCreate,
    PhotoScale,
    PhotoUploadForm,
    PlaceBody,
    RailFenceLengthsBody,
    RenderQuery,
    ReviseBody,
    ScrapEdit,
    SessionBinsEdit,
    SessionCreate,
    SessionQuery,
    SessionSchema,
    SessionSummary,
    SetCreate,
    SetSchema,
    SetSummary,
    SwapsBody,
    SwapsView,
    TargetSchema,
    TrimAllowanceSchema,
    UnitsQuery,
    VersionBody,
)

if TYPE_CHECKING:
    from . import services
else:  # loaded by the first request or job that needs it (issue 18: the app builds without the tool cores)
    services = lazy_module(f"{__package__}.services")

__all__ = ["bp"]

bp = make_tool_blueprint("scraps", __name__, description="ScrapPack: patchwork from fabric scraps")

PHOTO_TYPES = {k: KNOWN_TYPES[k] for k in (".jpg", ".jpeg", ".png")}
CSV_TYPES = {".csv": KNOWN_TYPES[".csv"]}
_MULTIPART_FILE = {"required": True, "content": {"multipart/form-data": {"schema": {
    "type": "object", "required": ["file"], "properties": {"file": {"type": "string", "format": "binary"}}}}}}
_MULTIPART_IMAGES = {"required": True, "content": {"multipart/form-data": {"schema": {
    "type": "object", "required": ["file", "pixels_per_inch"],
    "properties": {"file": {"type": "array", "items": {"type": "string", "format": "binary"}},
                   "pixels_per_inch": {"type": "number", "minimum": 1, "maximum": 2000}}}}}}


def _problems(*codes: int):
    return documents_problems(bp, *codes)


# --- scrap sets ---------------------------------------------------------------------------------------

def _json(view: Any) -> Any:
    """A use case's typed view (or list of them) as the JSON its response schema declares."""
    return [v.to_dict() for v in view] if isinstance(view, list) else view.to_dict()


@bp.route("/limits")
@bp.response(200, LimitsView)
def limits():
    """The defaults and limits of a new design (inches), as the ScrapPack core defines them: each field's value
    is the schema's ``dump_default``, read from ``constants`` and ``blocks``."""
    return {}


@bp.route("/sets", methods=["GET"])
@bp.response(200, SetSummary(many=True))
def list_sets():
    """The scrap sets, newest first."""
    return _json(services.list_sets(request_uow()))


@bp.route("/sets", methods=["POST"])
@bp.arguments(SetCreate)
@bp.response(201, SetSchema)
def create_set(body):
    """Create an empty scrap set."""
    return _json(services.create_set(request_uow(), body["name"]))


@bp.route("/sets/<string:set_id>")
@bp.response(200, SetSchema)
@_problems(404)
def get_set(set_id):
    """A scrap set: its scraps (sizes in inches, colours, source outline), bins and meta-bins."""
    return _json(services.get_set(request_uow(), set_id))


@bp.route("/sets/<string:set_id>/photos", methods=["POST"])
@bp.doc(requestBody=_MULTIPART_FILE)
@bp.response(201, AddResult)
@_problems(404, 409, 413, 415, 422)
def add_photo(set_id):
    """Add the scraps found in a photo (1-inch square in the top-left corner); 422 says what to fix.

    Optional form fields: ``square_in`` (the square's side), ``pixels_per_inch`` (the scale, replacing the
    square's), ``corners`` and ``target_in`` (JSON: four corners of a target of that size, instead of the square).
    The answer's ``photo`` has the scale found, each uncertain region as a warning, and whether the photo was
    rectified (then the photo kept, and its outlines, are the rectified one)."""
    form = _photo_form(request.form)
    upload, name, _ = accepted_upload(request.files, allowed=PHOTO_TYPES)
    rt = runtime()
    return _json(services.add_photo(rt.uow(caller()), set_id, upload.read(), name, form))


def _photo_form(form) -> Any:  # noqa: ANN001, ANN401
    raw: dict[str, Any] = {}
    for key in ("square_in", "pixels_per_inch", "corners", "target_in"):
        text = form.get(key)
        if text in (None, ""):
            continue
        try:
            raw[key] = json.loads(text)
        except ValueError:
            raise ValidationFailed(f"{key}: not a number or JSON list", errors={key: ["not valid JSON"]}) from None
    try:
        body = PhotoUploadForm().load(raw)
    except ValidationError as exc:
        raise ValidationFailed("the photo's calibration fields are not valid",
                               errors=exc.normalized_messages()) from None
    if (body["corners"] is None) != (body["target_in"] is None):
        msg = "give corners and target_in together: four corners of a target of that width and height"
        raise ValidationFailed(msg, errors={"corners": [msg]})
    return PhotoCalibration(square_in=body["square_in"], pixels_per_inch=body["pixels_per_inch"],
                            corners=[tuple(p) for p in body["corners"]] if body["corners"] else None,
                            target_in=tuple(body["target_in"]) if body["target_in"] else None)


@bp.route("/sets/<string:set_id>/photos/<string:photo_id>/calibration", methods=["PUT"])
@bp.arguments(PhotoScale)
@bp.response(200, SetSchema)
@_problems(404, 409, 422)
def set_photo_scale(body, set_id, photo_id):
    """Correct a photo's scale (pixels per inch; null: back to the one its target gave): every scrap cut from it
    is measured again at it."""
    return _json(services.set_photo_scale(request_uow(), set_id, photo_id, body["pixels_per_inch"],
                                          body["version"]))


@bp.route("/sets/<string:set_id>/photos/<string:photo_id>")
@bp.response(200, content_type="image/jpeg")
@_problems(404)
def photo_file(set_id, photo_id):
    """A photo of the set as it was uploaded (JPEG or PNG), for drawing its outlines over it again."""
    data, media_type = services.photo_file(request_uow(), set_id, photo_id)
    return send_file(io.BytesIO(data), mimetype=media_type)


@bp.route("/sets/<string:set_id>/photos/<string:photo_id>/scraps", methods=["POST"])
@bp.arguments(OutlineCreate)
@bp.response(201, AddResult)
@_problems(404, 409, 422)
def add_outline(body, set_id, photo_id):
    """Add a scrap the extraction missed by its outline on the photo (its corners, in photo pixels)."""
    return _json(services.add_outline(request_uow(), set_id, photo_id, body["polygon"], body.get("name")))


@bp.route("/sets/<string:set_id>/images", methods=["POST"])
@bp.doc(requestBody=_MULTIPART_IMAGES)
@bp.response(201, AddResult)
@_problems(404, 409, 413, 415, 422)
def add_images(set_id):
    """Add already-cropped scrap images (one or more ``file`` parts) at ``pixels_per_inch``."""
    try:
        ppi = float(request.form.get("pixels_per_inch", ""))
        if not 1 <= ppi <= 2000:
            raise ValueError
    except ValueError:
        raise ValidationFailed("say the images' scale: pixels_per_inch between 1 and 2000",
                               errors={"pixels_per_inch": ["a number between 1 and 2000 is required"]}) from None
    files = []
    for part in request.files.getlist("file"):
        upload, name, _ = accepted_upload({"file": part}, allowed=PHOTO_TYPES)
        files.append((name, upload.read()))
    if not files:
        raise ValidationFailed("send the images as multipart parts named file", errors={"file": ["required"]})
    rt = runtime()
    return _json(services.add_images(rt.uow(caller()), set_id, files, ppi))


@bp.route("/sets/<string:set_id>/csv", methods=["POST"])
@bp.doc(requestBody=_MULTIPART_FILE)
@bp.response(201, AddResult)
@_problems(404, 409, 413, 415, 422)
def add_csv(set_id):
    """Add scraps measured by hand: a CSV with name, width_in, height_in and optional colour (#rrggbb)."""
    upload, name, _ = accepted_upload(request.files, allowed=CSV_TYPES)
    try:
        text = upload.read().decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ValidationFailed(f"{name} is not UTF-8 text; save it as CSV UTF-8 and upload again") from None
    return _json(services.add_csv(request_uow(), set_id, text, name))


@bp.route("/sets/<string:set_id>/scraps/<string:scrap_id>", methods=["PATCH"])
@bp.arguments(ScrapEdit)
@bp.doc(requestBody=json_body_one_of(ScrapEdit, any_present(*ScrapEdit.CHANGES)))
@bp.response(200, SetSchema)
@_problems(404, 409, 422)
def edit_scrap(body, set_id, scrap_id):
    """Rename a scrap, mark it directional, or correct its outline (its rectangle is recomputed)."""
    rt = runtime()
    return _json(services.edit_scrap(rt.uow(caller()), set_id, scrap_id, body))


@bp.route("/sets/<string:set_id>/scraps/<string:scrap_id>", methods=["DELETE"])
@bp.response(200, SetSchema)
@_problems(404, 409)
def delete_scrap(set_id, scrap_id):
    """Remove a scrap (a false detection, a piece given away)."""
    return _json(services.delete_scrap(request_uow(), set_id, scrap_id))


@bp.route("/sets/<string:set_id>/scraps/<string:scrap_id>/image")
@bp.response(200, content_type="image/png")
@_problems(404)
def scrap_image(set_id, scrap_id):
    """The scrap's cropped image (its inscribed rectangle)."""
    png = services.scrap_image(request_uow(), set_id, scrap_id)
    return send_file(io.BytesIO(png), mimetype="image/png")


@bp.route("/sets/<string:set_id>/bins/auto", methods=["POST"])
@bp.arguments(AutoBin)
@bp.response(200, SetSchema)
@_problems(404, 409)
def auto_bin(body, set_id):
    """Sort the scraps into colour bins by hierarchical clustering (CIE94 textile ΔE for colour)."""
    return _json(services.auto_bin(request_uow(), set_id, body["criterion"], body["colour_mode"], body["n_bins"]))


@bp.route("/sets/<string:set_id>/bins", methods=["PUT"])
@bp.arguments(BinsEdit)
@bp.response(200, SetSchema)
@_problems(404, 409, 422)
def put_bins(body, set_id):
    """Replace the bins and meta-bins (move scraps, rename, add, remove)."""
    return _json(services.set_bins(request_uow(), set_id, body["bins"], body["meta_bins"], body.get("version")))


# --- sessions -----------------------------------------------------------------------------------------

@bp.route("/sessions", methods=["GET"])
@bp.arguments(SessionQuery, location="query")
@bp.response(200, SessionSummary(many=True))
@_problems(404, 422)
def list_sessions(query):
    """A scrap set's packing sessions, most recent first."""
    return _json(services.list_sessions(request_uow(), query["set_id"]))


@bp.route("/sessions", methods=["POST"])
@bp.arguments(SessionCreate)
@bp.response(201, SessionSchema)
@_problems(404, 422)
def create_session(body):
    """Start a packing session on a scrap set with a block strategy."""
    return _json(services.create_session(request_uow(), body))


@bp.route("/sessions/<string:session_id>")
@bp.response(200, SessionSchema)
@_problems(404)
def get_session(session_id):
    """The session: patchwork pieces, inventory with leftovers, strips, metrics and the next side."""
    return _json(services.get_session(request_uow(), session_id))


@bp.route("/sessions/<string:session_id>/target", methods=["PUT"])
@bp.arguments(TargetSchema)
@bp.response(200, SessionSchema)
@_problems(404, 409, 422)
def put_target(body, session_id):
    """Set the size the patchwork should reach (a tote bag panel, a cushion), drawn over the design."""
    return _json(services.set_target(request_uow(), session_id, body))


@bp.route("/sessions/<string:session_id>/bins", methods=["PUT"])
@bp.arguments(SessionBinsEdit)
@bp.response(200, SessionSchema)
@_problems(404, 409, 422)
def put_session_bins(body, session_id):
    """Re-bin an open design: the set's bins as they are now (``from_set``), or bins and meta-bins for it."""
    return _json(services.set_session_bins(request_uow(), session_id, body))


@bp.route("/sessions/<string:session_id>/trim-allowance", methods=["PUT"])
@bp.arguments(TrimAllowanceSchema)
@bp.response(200, SessionSchema)
@_problems(404, 409, 422)
def put_trim_allowance(body, session_id):
    """How much longer than its side the next strips may be before they are trimmed (the fix offered when no
    strip fits a side)."""
    return _json(services.set_trim_allowance(request_uow(), session_id, body))


@bp.route("/sessions/<string:session_id>/target", methods=["DELETE"])
@bp.response(200, SessionSchema)
@_problems(404, 409)
def delete_target(session_id):
    """Clear the target size."""
    return _json(services.set_target(request_uow(), session_id, None))


def _submit(kind: str, params: dict):
    job = jobs.submit_job(runtime(), "scraps", kind, params, owner=caller())
    return job_accepted(job)


@bp.route("/sessions/<string:session_id>/options", methods=["POST"])
@bp.arguments(OptionsBody, required=False)
@bp.response(202, JobSchema)
@_problems(404, 422)
def request_options(body, session_id):
    """Generate strip options for the next side as a job (its result lists the ranked options)."""
    services.check_options_request(request_uow(), session_id, body)
    return _submit("options", {**body, "session_id": session_id})


@bp.route("/sessions/<string:session_id>/auto", methods=["POST"])
@bp.arguments(AutoBody, required=False)
@bp.response(202, JobSchema)
@_problems(404, 422)
def request_auto(body, session_id):
    """Finish the block automatically (least waste at every step) as a job with progress."""
    services.load_session(request_uow(), session_id)
    return _submit("auto", {**body, "session_id": session_id})


@bp.route("/sets/<string:set_id>/rail-fence-lengths", methods=["POST"])
@bp.arguments(RailFenceLengthsBody, required=False)
@bp.response(202, JobSchema)
@_problems(404, 422)
def request_rail_fence_lengths(body, set_id):
    """Try the automatic Rail Fence from several start lengths as a job (its result says which complete the block
    and how much each reuses; the design form starts from the best)."""
    services.get_set(request_uow(), set_id)
    return _submit("rail_fence_lengths", {**body, "set_id": set_id})


@bp.route("/sessions/<string:session_id>/place", methods=["POST"])
@bp.arguments(PlaceBody)
@bp.response(200, SessionSchema)
@_problems(404, 409, 422)
def place(body, session_id):
    """Sew an option (optionally reordered) to the next side."""
    return _json(services.place_option(request_uow(), session_id, body))


@bp.route("/sessions/<string:session_id>/undo", methods=["POST"])
@bp.arguments(VersionBody, required=False)
@bp.response(200, SessionSchema)
@_problems(404, 409, 422)
def undo(body, session_id):
    """Take back the last step (with ``version``, only if the session is still at it: safe to retry)."""
    return _json(services.undo_redo(request_uow(), session_id, "undo", (body or {}).get("version")))


@bp.route("/sessions/<string:session_id>/redo", methods=["POST"])
@bp.arguments(VersionBody, required=False)
@bp.response(200, SessionSchema)
@_problems(404, 409, 422)
def redo(body, session_id):
    """Put back the step last taken back (``version`` as for undo)."""
    return _json(services.undo_redo(request_uow(), session_id, "redo", (body or {}).get("version")))


@bp.route("/sessions/<string:session_id>/revise", methods=["POST"])
@bp.arguments(ReviseBody)
@bp.response(200, OptionView)
@_problems(404, 409, 422)
def revise(body, session_id):
    """An option after a hand edit (new order, a piece turned, a fabric swapped), re-evaluated."""
    return _json(services.revise_option(request_uow(), session_id, body))


@bp.route("/sessions/<string:session_id>/swaps", methods=["POST"])
@bp.arguments(SwapsBody)
@bp.response(200, SwapsView)
@_problems(404, 409, 422)
def swaps(body, session_id):
    """Scraps that could replace one fabric of an option, least waste first."""
    return _json(services.list_swaps(request_uow(), session_id, body))


@bp.route("/sessions/<string:session_id>/instructions")
@bp.arguments(UnitsQuery, location="query")
@bp.response(200, InstructionsView)
@_problems(404, 422)
def instructions_json(query, session_id):
    """The sewing instructions as data (the in-app preview; the PDF has the same steps); ``?units=cm``."""
    return _json(services.instructions_view(request_uow(), session_id, query["units"]))


@bp.route("/sessions/<string:session_id>/instructions.pdf")
@bp.arguments(UnitsQuery, location="query")
@bp.response(200, content_type="application/pdf")
@_problems(404, 422)
def instructions(query, session_id):
    """Sewing instructions: supplies, one section per strip, final size; ``?units=cm`` for centimetres."""
    units = query["units"]
    pdf, version = services.instructions_pdf(request_uow(), session_id, units)
    # one ETag per design version and unit: a browser asking again for an unchanged design gets a 304
    return send_file(io.BytesIO(pdf), mimetype="application/pdf", download_name="patchwork-instructions.pdf",
                     etag=f"{session_id}-v{version}-{units or 'own'}", conditional=True, max_age=0)


@bp.route("/sessions/<string:session_id>/render.svg")
@bp.response(200, content_type="image/svg+xml")
@_problems(404)
def render_svg(session_id):
    """The patchwork so far as SVG (one rectangle per piece, in its fabric's colour)."""
    return Response(services.render_svg(request_uow(), session_id), mimetype="image/svg+xml")


@bp.route("/sessions/<string:session_id>/render.png")
@bp.response(200, content_type="image/png")
@bp.arguments(RenderQuery, location="query")
@_problems(404, 422)
def render_png(query, session_id):
    """The patchwork so far as PNG, with the fabrics' photos where the set has them (``step``: as it was
    after that step, the strip highlighted)."""
    png = services.render_png(request_uow(), session_id, query["step"])
    return send_file(io.BytesIO(png), mimetype="image/png")
