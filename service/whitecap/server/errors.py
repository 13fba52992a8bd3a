"""Every failure a client can cause becomes a 4xx JSON body naming the field: {"error", "field", "status"}."""

import logging

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from pydantic import ValidationError
from starlette.exceptions import HTTPException as StarletteHTTPException

from whitecap.config import describe_validation_error

log = logging.getLogger("whitecap.server")


class ApiError(Exception):
    def __init__(self, status: int, field: str | None, message: str) -> None:
        super().__init__(message)
        self.status, self.field, self.message = status, field, message

    def body(self) -> dict:
        return {"error": self.message, "field": self.field, "status": self.status}


def field_error(field: str, message: str, status: int = 422) -> ApiError:
    """An error whose message starts with the field, as config errors do: 'query.lod: ...'."""
    return ApiError(status, field, f"{field}: {message}")


def from_validation(error: RequestValidationError | ValidationError, prefix: str = "") -> ApiError:
    first = error.errors()[0] if error.errors() else {"loc": (), "msg": "invalid request"}
    field = ".".join(str(part) for part in (prefix, *first["loc"]) if part != "") or None
    return ApiError(422, field, describe_validation_error(error, prefix))  # type: ignore[arg-type]


def from_value_error(error: ValueError, prefix: str) -> ApiError:
    """Core errors say 'name: problem'; name the field when they do."""
    message = str(error).splitlines()[0] if str(error) else type(error).__name__
    head = message.split(":", 1)[0]
    field = f"{prefix}.{head}" if head.isidentifier() else prefix
    return ApiError(422, field, f"{prefix}.{message}" if head.isidentifier() else f"{prefix}: {message}")


def install(app: FastAPI) -> None:
    async def api_error(_: Request, error: Exception) -> JSONResponse:
        assert isinstance(error, ApiError)
        headers = {"WWW-Authenticate": "Bearer"} if error.status == 401 else None
        return JSONResponse(error.body(), status_code=error.status, headers=headers)

    async def validation(request: Request, error: Exception) -> JSONResponse:
        assert isinstance(error, RequestValidationError | ValidationError)
        return await api_error(request, from_validation(error))

    async def value_error(request: Request, error: Exception) -> JSONResponse:
        assert isinstance(error, ValueError)
        log.warning("ValueError on %s %s answered 422", request.method, request.url.path, exc_info=error)
        return await api_error(request, from_value_error(error, "request"))

    async def http_error(request: Request, error: Exception) -> JSONResponse:
        assert isinstance(error, StarletteHTTPException)
        field = "path" if error.status_code == 404 else "method" if error.status_code == 405 else None
        return await api_error(request, ApiError(error.status_code, field, str(error.detail)))

    async def internal(request: Request, error: Exception) -> JSONResponse:
        log.exception("unexpected error on %s %s", request.method, request.url.path)
        return JSONResponse({"error": f"internal error ({type(error).__name__})", "field": None, "status": 500},
                            status_code=500)

    app.add_exception_handler(ApiError, api_error)
    app.add_exception_handler(RequestValidationError, validation)
    app.add_exception_handler(ValidationError, validation)
    app.add_exception_handler(ValueError, value_error)
    app.add_exception_handler(StarletteHTTPException, http_error)
    app.add_exception_handler(Exception, internal)
