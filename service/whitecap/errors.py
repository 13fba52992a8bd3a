"""The one error type for a user's mistake: it names the field and the allowed range, and becomes an
HTTP 4xx JSON body or a one-line CLI error with exit code 2. Anything else is a bug: HTTP 500 with the
traceback logged, CLI exit 1 with the traceback."""


class WhitecapError(ValueError):
    """A mistake in what the user asked for; `field` is a dotted path such as 'sea.wind_speed'.

    A ValueError, so that pydantic validators may raise it and report it as a validation error."""

    def __init__(self, field: str | None, message: str, status: int = 422) -> None:
        self.field, self.message, self.status = field, message, status
        super().__init__(f"{field}: {message}" if field else message)
