"""``/api/files``: upload a file into the blob store, read its metadata, download it."""

from __future__ import annotations

from flask import request, send_file
from flask_smorest import Blueprint

from ..errors import PayloadTooLarge
from ..store.blobs import BlobTooLarge, StoredFile
from ..store.database import iso_utc
from .context import caller, runtime
from .problems import PROBLEM_JSON
from .schemas import FileSchema, ProblemSchema
from .security import INLINE_MEDIA_TYPES
from .uploads import accepted_upload, human_size

__all__ = ["bp"]

bp = Blueprint("files", __name__, url_prefix="/api/files", description="Uploaded files (content-addressed)")


def _view(blob: StoredFile) -> dict:
    return {"id": blob.id, "filename": blob.filename, "media_type": blob.media_type, "size": blob.size,
            "sha256": blob.sha256, "owner": blob.owner, "created_at": iso_utc(blob.created_at)}


@bp.route("", methods=["POST"])
@bp.doc(requestBody={"required": True, "content": {"multipart/form-data": {
    "schema": {"type": "object", "required": ["file"],
               "properties": {"file": {"type": "string", "format": "binary"}}}}}})
@bp.response(201, FileSchema)
@bp.alt_response(413, schema=ProblemSchema, content_type=PROBLEM_JSON)
@bp.alt_response(415, schema=ProblemSchema, content_type=PROBLEM_JSON)
@bp.alt_response(422, schema=ProblemSchema, content_type=PROBLEM_JSON)
def upload_file():
    """Store an uploaded file (multipart field ``file``) and return its id."""
    rt, owner = runtime(), caller()
    upload, name, media_type = accepted_upload(request.files)
    try:
        with rt.uow(owner) as uow:
            blob = StoredFile.of(uow.blobs.put(upload.stream, filename=name, media_type=media_type,
                                               limit=rt.settings.max_upload_bytes))
            uow.commit()
    except BlobTooLarge as exc:
        raise PayloadTooLarge(f"{name} is larger than the {human_size(exc.limit)} this server accepts",
                              file=name) from None
    return _view(blob), 201, {"Location": f"/api/files/{blob.id}"}


def _get(file_id: str) -> StoredFile:
    with runtime().uow(caller()) as uow:  # another user's file is not found
        return uow.blobs.load(file_id)


@bp.route("/<string:file_id>")
@bp.response(200, FileSchema)
@bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
def file_info(file_id: str) -> dict:
    """A stored file's metadata."""
    return _view(_get(file_id))


@bp.route("/<string:file_id>/content")
@bp.response(200, content_type="application/octet-stream")
@bp.alt_response(404, schema=ProblemSchema, content_type=PROBLEM_JSON)
def file_content(file_id: str):
    """A stored file's bytes: raster images inline, anything else as an attachment (never rendered here)."""
    blob = _get(file_id)
    return send_file(runtime().blobs.path_for(blob.sha256), mimetype=blob.media_type,
                     download_name=blob.filename, as_attachment=blob.media_type not in INLINE_MEDIA_TYPES)
