class WhitecapError(Exception):
    """A 4xx/5xx answer of the service, or an error message on the stream: names the field at fault, and
    the request (`GET /v1/info`) when it was one."""

    def __init__(self, status: int, field: str | None, message: str, request: str | None = None) -> None:
        super().__init__(message)
        self.status, self.field, self.message, self.request = status, field, message, request

    @classmethod
    def of(cls, body: dict, status: int | None = None, request: str | None = None) -> "WhitecapError":
        return cls(int(body.get("status", status or 0)), body.get("field"), str(body.get("error", body)), request)
