"""One error path: every error leaves the API as ``application/problem+json`` (RFC 9457)."""

from __future__ import annotations

import http
import logging
import traceback
from collections.abc import Callable
from typing import Any

from flask import Flask, Response, current_app, json, request
from flask_smorest import Api
from werkzeug.exceptions import HTTPException, InternalServerError

from ..errors import ApiError
from .error_pages import not_found_page, wants_page
from .schemas import ProblemSchema

__all__ = ["PROBLEM_JSON", "EcofabApi", "documents_problems", "problem_response"]

log = logging.getLogger(__name__)

PROBLEM_JSON = "application/problem+json"

_HINTS = {
    404: "Check the address; ids come from the answers that created them.",
    405: "See /api/docs for the methods each address accepts.",
    413: "The upload is larger than this server accepts (ECOFAB_MAX_UPLOAD_BYTES).",
}


def problem_response(body: dict[str, Any], headers: dict[str, str] | None = None) -> Response:
    resp = Response(json.dumps(body), status=body["status"], mimetype=PROBLEM_JSON)
    for key, value in (headers or {}).items():
        resp.headers[key] = value
    return resp


def _field_errors(messages: Any) -> dict[str, Any]:
    # webargs nests messages by location ({"json": {"kind": [...]}}); a person wants the fields
    if isinstance(messages, dict) and set(messages) <= {"json", "query", "form", "files", "headers", "path"}:
        flat: dict[str, Any] = {}
        for where, errs in messages.items():
            if isinstance(errs, dict):
                flat.update(errs)
            else:
                flat[where] = errs
        return flat
    return messages if isinstance(messages, dict) else {"_": messages}


class EcofabApi(Api):
    """flask-smorest's Api, rendering its (and werkzeug's) HTTP errors as problem+json."""

    ERROR_SCHEMA = ProblemSchema

    def _register_responses(self) -> None:
        # the shared error responses are documented as what they are: problem+json
        for status in http.HTTPStatus:
            response: dict[str, Any] = {"description": status.phrase}
            if status >= 400:
                response["content"] = {PROBLEM_JSON: {"schema": self.ERROR_SCHEMA}}
            self.spec.components.response(status.name, response, lazy=True)
        self.spec.components.response("DEFAULT_ERROR", {
            "description": "Default error response",
            "content": {PROBLEM_JSON: {"schema": self.ERROR_SCHEMA}}}, lazy=True)

    def _register_error_handlers(self) -> None:
        super()._register_error_handlers()
        self._app.register_error_handler(ApiError, _handle_api_error)
        self._app.register_error_handler(Exception, _handle_unexpected)

    def handle_http_exception(self, error: HTTPException) -> Response:
        status = error.code or 500
        if wants_page(status):
            return not_found_page()
        body: dict[str, Any] = {"type": "about:blank", "title": error.name, "status": status,
                                "detail": error.description or _HINTS.get(status, ""),
                                "code": error.name.lower().replace(" ", "_")}
        data = getattr(error, "data", None) or {}
        if "messages" in data:
            body["errors"] = _field_errors(data["messages"])
            body["detail"] = "The request is not valid; see errors for each field."
            body["code"] = "validation_failed"
        elif data.get("message"):
            body["detail"] = data["message"]
        if status == 404 and not data and request.path.startswith("/api/"):
            body["detail"] = f"there is no API endpoint {request.path}; see /api/docs for the endpoints"
        if status == 413:
            body["code"], body["detail"] = _too_large(error)
        headers = {}
        # werkzeug puts Allow on 405; keep it, as HTTP requires
        for key, value in error.get_headers():
            if key.lower() == "allow":
                headers["Allow"] = value
        return problem_response(body, headers)


def _too_large(error: HTTPException) -> tuple[str, str]:
    """(code, detail) of a 413 that Werkzeug raised bare for one of three limits: the request's size, the number
    of multipart parts, or the size of one form field kept in memory — each says what to change."""
    from .uploads import human_size

    # where it was raised tells which (the innermost frame): the part count is checked in the multipart decoder's
    # next_event, a field's size where its data is buffered (the decoder's receive_data, the parser's parse); the
    # request's size elsewhere (wsgi, the request)
    frames = traceback.extract_tb(error.__traceback__)
    where = frames[-1] if frames else None
    source = where.filename.replace("\\", "/") if where else ""
    if where is not None and where.name == "next_event" and source.endswith("sansio/multipart.py"):
        parts = request.max_form_parts
        return "too_many_parts", (f"The form has more than {parts} parts (fields and files); send at most "
                                  f"{parts}, or the files in several requests.")
    if source.endswith(("sansio/multipart.py", "/formparser.py")):
        size = request.max_form_memory_size or 0
        return "form_field_too_large", (f"A form field (not a file) is larger than {human_size(size)}; send large "
                                        "content as a file part (with a filename).")
    limit = current_app.extensions["ecofab"].settings.max_upload_bytes
    return "request_entity_too_large", (f"The upload is larger than the {human_size(limit)} this server accepts. "
                                        "Send a smaller file, or raise ECOFAB_MAX_UPLOAD_BYTES.")


def _handle_api_error(error: ApiError) -> Response:
    if wants_page(error.status):
        return not_found_page()
    retry = error.extra.get("retry_after")
    return problem_response(error.to_problem(), {"Retry-After": str(retry)} if retry is not None else None)


def _handle_unexpected(error: Exception) -> Response:
    if isinstance(error, HTTPException):
        return current_app.extensions["ecofab_api"].handle_http_exception(error)
    log.exception("unhandled error")
    wrapped = InternalServerError()
    return problem_response({"type": "about:blank", "title": wrapped.name, "status": 500, "code": "internal_error",
                             "detail": "Something went wrong on the server. It has been logged; try again, "
                                       "and report it if it keeps happening."})


def init_app(app: Flask) -> EcofabApi:
    api = EcofabApi(app)
    app.extensions["ecofab_api"] = api
    return api


def documents_problems(bp: Any, *codes: int) -> Callable[[Callable], Callable]:
    """Decorator: declare that a view of blueprint ``bp`` answers these problem+json statuses (OpenAPI)."""

    def deco(f: Callable) -> Callable:
        for code in codes:
            f = bp.alt_response(code, schema=ProblemSchema, content_type=PROBLEM_JSON)(f)
        return f
    return deco
