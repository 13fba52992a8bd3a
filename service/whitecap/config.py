"""One configuration schema for every entry point: a TOML file with [sea] (SeaState fields) and
[ocean] (OceanSettings fields), overridden by command-line flags named after the same fields."""

import argparse
import tomllib
import types
import typing
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ValidationError

from whitecap.sea import SeaState
from whitecap.settings import OceanSettings


# The sea used when a configuration says nothing at all about it: a fresh breeze (Beaufort 5)
# over 100 km of fetch.
DEFAULT_SEA = {"spectrum": "jonswap", "wind_speed": 10.0, "fetch": 100e3}


class ConfigError(ValueError):
    """A configuration problem, said in one line that names the field."""


@dataclass(frozen=True)
class OceanConfig:
    sea: SeaState
    ocean: OceanSettings

    def as_dict(self) -> dict[str, Any]:
        return {"sea": self.sea.model_dump(mode="json"), "ocean": self.ocean.model_dump(mode="json")}


def _scalar_type(annotation: Any) -> tuple[Any, tuple | None]:
    """(python type, choices) of a field that fits one flag, or (None, None)."""
    args = [a for a in typing.get_args(annotation) if a is not type(None)]
    origin = typing.get_origin(annotation)
    if origin in (typing.Union, types.UnionType) and len(args) == 1:
        return _scalar_type(args[0])
    if origin is Literal:
        return str, tuple(typing.get_args(annotation))
    if annotation in (int, float, str):
        return annotation, None
    if annotation is bool:
        return bool, None
    if origin is tuple and args and all(a in (float, Ellipsis) for a in args):
        return "floats", None
    return None, None


def _flag(name: str) -> str:
    return "--" + name.replace("_", "-")


def add_config_options(parser: argparse.ArgumentParser) -> None:
    """--config FILE plus one flag per scalar field of SeaState and OceanSettings."""
    parser.add_argument("--config", type=Path, help="TOML file with [sea] and [ocean] tables")
    for table, model in (("sea", SeaState), ("ocean", OceanSettings)):
        group = parser.add_argument_group(f"{table} ({model.__name__} fields; override --config)")
        for field_name, info in model.model_fields.items():
            name = info.alias or field_name  # SeaState.hs_input is `hs` in TOML, JSON and flags alike
            kind, choices = _scalar_type(info.annotation)
            if kind is None:
                continue
            dest = f"{table}__{name}"
            help_text = info.description or name.replace("_", " ")
            if kind is bool:
                group.add_argument(_flag(name), dest=dest, action=argparse.BooleanOptionalAction, default=None,
                                   help=help_text)
            elif kind == "floats":
                group.add_argument(_flag(name), dest=dest, type=_float_list, default=None,
                                   help=f"{help_text} (comma separated)")
            else:
                group.add_argument(_flag(name), dest=dest, type=kind, choices=choices, default=None, help=help_text)


def _float_list(text: str) -> tuple[float, ...]:
    try:
        return tuple(float(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None


def load_config(path: Path | None, overrides: dict[str, dict[str, Any]] | None = None) -> OceanConfig:
    tables: dict[str, dict[str, Any]] = {"sea": {}, "ocean": {}}
    if path is not None:
        try:
            data = tomllib.loads(Path(path).read_text())
        except OSError as error:
            raise ConfigError(f"config: cannot read {path}: {error.strerror}") from None
        except tomllib.TOMLDecodeError as error:
            raise ConfigError(f"config: {path} is not valid TOML: {error}") from None
        unknown = sorted(set(data) - set(tables))
        if unknown:
            raise ConfigError(f"config: unknown table [{unknown[0]}] in {path}; allowed: [sea], [ocean]")
        for table in tables:
            tables[table].update(data.get(table, {}))
    for table, values in (overrides or {}).items():
        tables[table].update(values)
    sea = tables["sea"] or dict(DEFAULT_SEA)
    return OceanConfig(_validate(SeaState, sea, "sea"), _validate(OceanSettings, tables["ocean"], "ocean"))


def config_from_args(args: argparse.Namespace) -> OceanConfig:
    overrides: dict[str, dict[str, Any]] = {"sea": {}, "ocean": {}}
    for dest, value in vars(args).items():
        if "__" in dest and value is not None:
            table, name = dest.split("__", 1)
            overrides[table][name] = value
    return load_config(args.config, overrides)


def _validate(model: type[BaseModel], values: dict[str, Any], table: str) -> Any:
    try:
        return model(**values)
    except ValidationError as error:
        raise ConfigError(describe_validation_error(error, table)) from None


def describe_validation_error(error: ValidationError, prefix: str = "") -> str:
    """The first problem of a pydantic error as one line: 'sea.wind_speed: ... (got 80)'."""
    first = error.errors()[0]
    where = ".".join(str(part) for part in (prefix, *first["loc"]) if part != "")
    message = first["msg"].removeprefix("Value error, ")
    got = first.get("input")
    suffix = f" (got {got!r})" if got is not None and not isinstance(got, dict) else ""
    return f"{where or prefix}: {message}{suffix}"
