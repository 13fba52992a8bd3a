"""The subcommands of `whitecap`, each a module with configure(parser) and run(args)."""

from collections.abc import Iterator
from contextlib import contextmanager

from pydantic import ValidationError

from whitecap.config import ConfigError, describe_validation_error, validation_error_field


@contextmanager
def flags_checked() -> Iterator[None]:
    """Flags that a pydantic model checks: its refusal as the one line that names the field. A
    ValidationError anywhere else is a bug, and keeps its traceback."""
    try:
        yield
    except ValidationError as error:
        raise ConfigError(describe_validation_error(error), validation_error_field(error)) from None
