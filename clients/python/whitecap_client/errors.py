class WhitecapError(Exception):
    """A 4xx/5xx answer of the service, or an error message on the stream: names the field at fault."""

    def __init__(self, status: int, field: str | None, message: str) -> None:
        super().__init__(message)
        self.status, self.field, self.message = status, field, message

    @classmethod
    def of(cls, body: dict, status: int | None = None) -> "WhitecapError":
        return cls(int(body.get("status", status or 0)), body.get("field"), str(body.get("error", body)))
