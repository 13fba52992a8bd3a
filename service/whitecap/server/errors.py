"""Every failure a client can cause becomes a 4xx JSON body naming the field: {"error", "field", "status"}.
Only WhitecapError and the validation of a request are the client's (a pydantic error elsewhere, like any
other, is a bug): anything else is a 500 whose traceback is logged."""

import logging
from collections.abc import Iterable
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import ValidationError
from starlette.exceptions import HTTPException as StarletteHTTPException

from whitecap.config import describe_validation_error
from whitecap.errors import WhitecapError

log = logging.getLogger("whitecap.server")
MAX_ERROR_CHARS = 300  # a message quotes what the client sent, which may be megabytes
MAX_FIELD_CHARS = 100


def shorten(text: str, limit: int) -> str:
    return text if len(text) <= limit else text[: limit - 1] + "…"


def error_body(error: WhitecapError) -> dict:
    field = None if error.field is None else shorten(error.field, MAX_FIELD_CHARS)
    return {"error": shorten(str(error), MAX_ERROR_CHARS), "field": field, "status": error.status}


def error_response(error: WhitecapError, headers: dict[str, str] | None = None) -> JSONResponse:
    if error.status == 401:
        headers = {**(headers or {}), "WWW-Authenticate": "Bearer"}
    return JSONResponse(error_body(error), status_code=error.status, headers=headers)


def from_validation(error: RequestValidationError | ValidationError, prefix: str = "") -> WhitecapError:
    first = error.errors()[0] if error.errors() else {"loc": (), "msg": "invalid request"}
    field = ".".join(str(part) for part in (prefix, *first["loc"]) if part != "") or None
    described = describe_validation_error(error, prefix)  # type: ignore[arg-type]
    return WhitecapError(field, described.removeprefix(f"{field}: ") if field else described)


def with_prefix(error: WhitecapError, prefix: str) -> WhitecapError:
    """An engine's error about 'wind_speed' as the request's 'body.wind_speed'."""
    field = prefix if error.field is None else f"{prefix}.{error.field}"
    return WhitecapError(field, error.message, error.status)


def _methods(routes: Iterable[Any], path: str) -> set[str]:
    methods: set[str] = set()
    for route in routes:
        if hasattr(route, "original_router"):  # an included router
            methods |= _methods(route.original_router.routes, path)
        elif getattr(route, "methods", None) and route.path_regex.match(path):
            methods |= route.methods
    return methods


def allowed_methods(request: Request) -> str:
    """Every method some route takes at this path (Starlette's 405 names only the first route's)."""
    return ", ".join(sorted(_methods(request.app.router.routes, request.url.path)))


def install(app: FastAPI) -> None:
    async def client_error(_: Request, error: Exception) -> JSONResponse:
        assert isinstance(error, WhitecapError)
        return error_response(error)

    async def validation(_: Request, error: Exception) -> JSONResponse:
        assert isinstance(error, RequestValidationError)
        return error_response(from_validation(error))

    async def http_error(request: Request, error: Exception) -> JSONResponse:
        assert isinstance(error, StarletteHTTPException)
        field = "path" if error.status_code == 404 else "method" if error.status_code == 405 else None
        headers = {**(error.headers or {}), **({"Allow": allowed_methods(request)} if error.status_code == 405 else {})}
        return error_response(WhitecapError(field, str(error.detail), error.status_code), headers)

    async def internal(request: Request, error: Exception) -> JSONResponse:
        # Starlette re-raises the error after this answer, so the server logs its traceback once, and
        # uvicorn then closes the connection: the answer says so, so that no client sends on it again.
        log.error("internal error on %s %s: %r", request.method, request.url.path, error)
        return JSONResponse({"error": f"internal error ({type(error).__name__})", "field": None, "status": 500},
                            status_code=500, headers={"Connection": "close"})

    app.add_exception_handler(WhitecapError, client_error)
    app.add_exception_handler(RequestValidationError, validation)
    app.add_exception_handler(StarletteHTTPException, http_error)
    app.add_exception_handler(Exception, internal)
