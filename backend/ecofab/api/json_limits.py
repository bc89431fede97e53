"""Limits of a JSON request body, checked before any view reads it: size, nesting depth, numbers, strings.

Python's JSON reader takes what no person sends — 20 000 nested arrays (a RecursionError deep in the request
parser), a number of 5 000 digits (a ValueError), a lone UTF-16 surrogate (a string the database and the
response cannot encode) — and each of those was a 500. Here each is a 413 or 422 that says what to change.
"""

from __future__ import annotations

import json
from typing import Any

from flask import request

from ..errors import PayloadTooLarge, ValidationFailed

__all__ = ["MAX_JSON_BYTES", "MAX_JSON_DEPTH", "check_json_body", "check_request"]

#: the largest JSON body (a knit rules file with strokes, a comparison with its rules: well under a megabyte)
MAX_JSON_BYTES = 4 * 2**20
#: the deepest nesting of arrays and objects (the deepest resource — a layout's points — is four)
MAX_JSON_DEPTH = 64


def _walk(doc: Any) -> None:
    """Depth and strings of a parsed body, without recursion."""
    stack = [(doc, 1)]
    while stack:
        value, depth = stack.pop()
        if isinstance(value, (dict, list)):
            if depth > MAX_JSON_DEPTH:
                raise ValidationFailed(f"the JSON body is nested more than {MAX_JSON_DEPTH} deep",
                                       errors={"body": ["too deep"]})
            items = list(value.items()) if isinstance(value, dict) else [(None, v) for v in value]
            for key, v in items:
                if key is not None:
                    stack.append((key, depth))
                stack.append((v, depth + 1))
        elif isinstance(value, str):
            if "\x00" in value:
                raise ValidationFailed("a string in the JSON body holds a NUL character (\\u0000): remove it",
                                       errors={"body": ["NUL character"]})
            try:
                value.encode("utf-8")
            except UnicodeEncodeError:
                raise ValidationFailed("a string in the JSON body holds a lone surrogate (half of a UTF-16 pair, "
                                       "\\ud800–\\udfff alone): send valid Unicode", errors={"body": ["surrogate"]}) \
                    from None


def check_request() -> None:
    """A ``before_request`` hook: NUL characters in the path (an id such as ``%00``), the query or a form field —
    PostgreSQL refuses them deep in a query, which was a 500 — and a JSON body over the limits (see
    :func:`check_json_body`)."""
    from ..errors import NotFound

    if "\x00" in request.path:
        raise NotFound("no resource has a NUL character (%00) in its address")
    for where, values in (("query", request.args), ("form", request.form if request.mimetype ==
                                                      "multipart/form-data" else {})):
        for key, value in values.items():
            # a malformed multipart header (a name ending in an escaped quote) parses to a None name
            if "\x00" in (key or "") or "\x00" in (value or ""):
                raise ValidationFailed(f"the {where} field {key!r} holds a NUL character: remove it",
                                       errors={key: ["NUL character"]})
    for f in request.files.values() if request.mimetype == "multipart/form-data" else ():
        if f.filename and "\x00" in f.filename:
            raise ValidationFailed("the uploaded file's name holds a NUL character: rename the file",
                                   errors={"file": ["NUL character in the name"]})
    check_json_body()


def check_json_body() -> None:
    """Refuse a JSON body over the limits with a problem saying which."""
    if request.method not in ("POST", "PUT", "PATCH") or not request.is_json:
        return
    if request.content_length is not None and request.content_length > MAX_JSON_BYTES:
        raise PayloadTooLarge(f"the JSON body is {request.content_length / 2**20:.1f} MB; at most "
                              f"{MAX_JSON_BYTES // 2**20} MB")
    raw = request.get_data(cache=True)
    if len(raw) > MAX_JSON_BYTES:
        raise PayloadTooLarge(f"the JSON body is {len(raw) / 2**20:.1f} MB; at most {MAX_JSON_BYTES // 2**20} MB")
    if not raw.strip():
        return
    try:
        doc = json.loads(raw)
    except RecursionError:
        raise ValidationFailed(f"the JSON body is nested more than {MAX_JSON_DEPTH} deep",
                               errors={"body": ["too deep"]}) from None
    except UnicodeDecodeError:
        raise ValidationFailed("the JSON body is not UTF-8 text", errors={"body": ["not UTF-8"]}) from None
    except ValueError as exc:
        if "digits" in str(exc):  # Python's limit on integer digits
            raise ValidationFailed("a number in the JSON body has thousands of digits; send numbers a float can "
                                   "hold", errors={"body": ["number too long"]}) from None
        raise ValidationFailed(f"the body is not valid JSON: {exc}", errors={"body": [str(exc)]}) from None
    _walk(doc)
