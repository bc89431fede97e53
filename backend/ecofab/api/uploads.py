"""Checking uploaded files before anything stores or parses them: presence, type, signature, size; and a request
body the server cannot read (a broken chunked encoding) answered as the client's error."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import PurePosixPath
from typing import Any

from werkzeug.datastructures import FileStorage
from werkzeug.exceptions import BadRequest, HTTPException

from ..errors import FileRejected, PayloadTooLarge, UnsupportedMediaType, ValidationFailed

__all__ = ["FileType", "KNOWN_TYPES", "ReadableBody", "accepted_upload", "human_size"]


def human_size(n: float) -> str:
    """Bytes in the unit a person reads: "900 bytes", "12 kB", "50 MB"."""
    if n < 1024:
        return f"{int(n)} bytes"
    if n < 1024 ** 2:
        return f"{n / 1024:.3g} kB"
    return f"{n / 1024 ** 2:.3g} MB"


@dataclass(frozen=True)
class FileType:
    media_type: str
    #: the bytes a file of this type starts with; None when the format has no fixed signature
    signature: bytes | None = None
    label: str = ""


KNOWN_TYPES: Mapping[str, FileType] = {
    ".png": FileType("image/png", b"\x89PNG\r\n\x1a\n", "PNG image"),
    ".jpg": FileType("image/jpeg", b"\xff\xd8\xff", "JPEG image"),
    ".jpeg": FileType("image/jpeg", b"\xff\xd8\xff", "JPEG image"),
    ".csv": FileType("text/csv", None, "CSV table"),
    ".json": FileType("application/json", None, "JSON"),
    ".obj": FileType("model/obj", None, "OBJ mesh"),
    ".off": FileType("model/off", None, "OFF mesh"),
    ".stl": FileType("model/stl", None, "STL mesh"),
    ".ply": FileType("model/ply", None, "PLY mesh"),
    ".brd": FileType("application/xml", None, "EAGLE board"),
    ".kicad_pcb": FileType("application/x-kicad-pcb", None, "KiCad board"),
    ".pdf": FileType("application/pdf", b"%PDF", "PDF"),
}


def accepted_upload(files: Mapping[str, FileStorage], field: str = "file",
                    allowed: Mapping[str, FileType] = KNOWN_TYPES) -> tuple[FileStorage, str, str]:
    """Return ``(file, safe filename, media type)`` for the upload in ``field``, or raise.

    Raises
    ------
    ValidationFailed
        no file in ``field`` (422)
    UnsupportedMediaType
        the file's extension is not one of ``allowed`` (415)
    FileRejected
        the content does not start like its extension says (422)
    """
    upload = files.get(field)
    if upload is None or not upload.filename:
        raise ValidationFailed(f"send the file as multipart/form-data in the field {field!r}",
                               errors={field: ["a file is required"]})
    name = PurePosixPath(upload.filename.replace("\\", "/")).name[:255] or "upload"
    ext = _extension(name, allowed)
    if ext is None:
        kinds = ", ".join(sorted(allowed))
        raise UnsupportedMediaType(f"{name}: files of this type are not accepted here; use one of {kinds}",
                                   file=name)
    ftype = allowed[ext]
    from flask import current_app

    limit = current_app.extensions["ecofab"].settings.max_upload_bytes
    upload.stream.seek(0, 2)
    size = upload.stream.tell()
    upload.stream.seek(0)
    if size > limit:  # the request's own limit has room for the multipart framing: the file's is exact
        raise PayloadTooLarge(f"{name} is {human_size(size)}, larger than the {human_size(limit)} this server "
                              "accepts; send a smaller file", file=name)
    if ftype.signature is not None:
        head = upload.stream.read(len(ftype.signature))
        upload.stream.seek(0)
        if head != ftype.signature:
            raise FileRejected(f"{name}: the name says {ftype.label or ext} but the content is not one; "
                               "re-export or re-save the file and upload it again", file=name)
    return upload, name, ftype.media_type


def _extension(name: str, allowed: Mapping[str, FileType]) -> str | None:
    lower = name.lower()
    # longest first, so ".kicad_pcb" wins over a shorter suffix
    for ext in sorted(allowed, key=len, reverse=True):
        if lower.endswith(ext):
            return ext
    return None


class _GuardedInput:
    """``wsgi.input`` whose read errors are the client's: a chunk size that is not hex, a missing terminator, a
    body cut short. Each server raises its own exception for these (gunicorn ``InvalidChunkSize``, Werkzeug's dev
    server ``OSError``), which reached the app as an unexpected error and a 500."""

    def __init__(self, raw: Any) -> None:
        self._raw = raw

    def _guard(self, read: Callable[..., Any], *args: Any) -> Any:
        try:
            return read(*args)
        except HTTPException:
            raise
        except Exception as exc:  # noqa: BLE001 — whatever the server's reader raises, the bytes came from the client
            raise BadRequest(f"the request body could not be read ({exc or type(exc).__name__}): check its "
                             "Content-Length or chunked Transfer-Encoding") from exc

    def read(self, *args: Any) -> bytes:
        return self._guard(self._raw.read, *args)

    def readline(self, *args: Any) -> bytes:
        return self._guard(self._raw.readline, *args)

    def readlines(self, *args: Any) -> list[bytes]:
        return self._guard(self._raw.readlines, *args)

    def __iter__(self) -> Any:
        return iter(lambda: self.readline(), b"")

    def __getattr__(self, name: str) -> Any:
        # what only some servers' inputs have (Werkzeug's readinto, which its LimitedStream prefers) is guarded too
        attr = getattr(self._raw, name)
        if name in ("readinto", "read1", "readinto1") and callable(attr):
            return lambda *args: self._guard(attr, *args)
        return attr


class ReadableBody:
    """WSGI middleware: the request body is read through :class:`_GuardedInput`, so a body the server cannot
    decode is a 400 problem (through the app's HTTP error handler), not a 500."""

    def __init__(self, app: Callable[..., Iterable[bytes]]) -> None:
        self.app = app

    def __call__(self, environ: dict[str, Any], start_response: Callable[..., Any]) -> Iterable[bytes]:
        if "wsgi.input" in environ:
            environ["wsgi.input"] = _GuardedInput(environ["wsgi.input"])
        return self.app(environ, start_response)
