"""The one error type for a user's mistake: it names the field and the allowed range, and becomes an
HTTP 4xx JSON body or a one-line CLI error with exit code 2. Anything else is a bug: HTTP 500 with the
traceback logged, CLI exit 1 with the traceback. The OpenCL engine's own two (no usable device, a
kernel that does not build) live here too, so that catching them imports no OpenCL."""


class WhitecapError(ValueError):
    """A mistake in what the user asked for; `field` is a dotted path such as 'sea.wind_speed'.

    A ValueError, so that pydantic validators may raise it and report it as a validation error."""

    def __init__(self, field: str | None, message: str, status: int = 422) -> None:
        self.field, self.message, self.status = field, message, status
        super().__init__(f"{field}: {message}" if field else message)


class NoDeviceError(RuntimeError):
    """No OpenCL device whitecap can use, or none that matches the user's choice: says what to install
    or choose (CLI: one line, exit 2)."""


class KernelBuildError(RuntimeError):
    """A kernel that did not build: its files, options and build log (CLI: shown whole, exit 1)."""

    def __init__(self, files: tuple[str, ...], options: list[str], log: str) -> None:
        super().__init__(f"building {', '.join(files)} with {' '.join(options)} failed:\n{log}")
        self.files, self.options, self.log = files, options, log
