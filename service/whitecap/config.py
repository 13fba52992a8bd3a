"""One configuration schema for every entry point: a TOML file with [sea] (SeaState fields) and
[ocean] (OceanSettings fields, with [ocean.foam] for FoamSettings), overridden by command-line flags
named after the same fields (`--wind-speed`, `--size`, `--foam-decay`)."""

import argparse
import re
import tomllib
import types
import typing
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ValidationError
from pydantic.fields import FieldInfo

from whitecap.errors import WhitecapError
from whitecap.sea import SeaState
from whitecap.settings import OceanSettings

TABLES: dict[str, type[BaseModel]] = {"sea": SeaState, "ocean": OceanSettings}
DEFAULT_SPECTRUM: str = SeaState.model_fields["spectrum"].default

# The inputs each spectrum takes when a configuration does not give them: a fresh breeze (Beaufort 5),
# over 100 km of fetch for the fetch-limited spectra.
SEA_DEFAULTS: dict[str, dict[str, Any]] = {
    "jonswap": {"wind_speed": 10.0, "fetch": 100e3},
    "tma": {"wind_speed": 10.0, "fetch": 100e3},
    "pierson-moskowitz": {"wind_speed": 10.0},
    "phillips": {"wind_speed": 10.0},
    "table": {},
}
# A field that is given displaces the defaults that say the same thing another way: Beaufort is the
# wind, and a peak period shapes the spectrum in place of wind and fetch.
DISPLACES: dict[str, tuple[str, ...]] = {"beaufort": ("wind_speed",), "tp": ("wind_speed", "fetch")}
# What an optional field left unset means, as --help says it.
UNSET = {"depth": "deep water", "hs": "the wind's", "tp": "the wind's", "douglas": "none", "beaufort": "none",
         "loop_period": "no loop", "cascade_patches": "from --patch and --cascades"}
# Descriptions say '<quantity>, <unit>'; the unit becomes the flag's placeholder.
_UNIT = re.compile(r", (m/s|m|s|degrees)(?![\w/])")
_PLACEHOLDERS = {"m/s": "M/S", "m": "M", "s": "S", "degrees": "DEG", int: "N", float: "X", str: "TEXT"}


class ConfigError(WhitecapError):
    """A configuration problem as one whole line, which starts with the field when there is one."""

    def __init__(self, message: str, field: str | None = None) -> None:
        super().__init__(None, message)
        self.field = field


@dataclass(frozen=True)
class OceanConfig:
    sea: SeaState
    ocean: OceanSettings

    def as_dict(self) -> dict[str, Any]:
        return {"sea": self.sea.model_dump(mode="json"), "ocean": self.ocean.model_dump(mode="json")}


def default_sea(given: Mapping[str, Any]) -> dict[str, Any]:
    """The given sea fields, completed with the inputs their spectrum takes by default."""
    spectrum = given.get("spectrum", DEFAULT_SPECTRUM)
    defaults = dict(SEA_DEFAULTS.get(spectrum, {}))
    for name, value in given.items():
        for displaced in DISPLACES.get(name, ()) if value is not None else ():
            defaults.pop(displaced, None)
    return {**defaults, **given}


def _scalar_type(annotation: Any) -> tuple[Any, tuple | None]:
    """(python type, choices) of a field that fits one flag, or (None, None)."""
    args = [a for a in typing.get_args(annotation) if a is not type(None)]
    origin = typing.get_origin(annotation)
    if origin in (typing.Union, types.UnionType) and len(args) == 1:
        return _scalar_type(args[0])
    if origin is Literal:
        return str, tuple(typing.get_args(annotation))
    if annotation in (int, float, str, bool):
        return annotation, None
    if origin is tuple and args and all(a in (float, Ellipsis) for a in args):
        return "floats", None
    return None, None


def _is_model(annotation: Any) -> bool:
    return isinstance(annotation, type) and issubclass(annotation, BaseModel)


def _fields(model: type[BaseModel], path: tuple[str, ...] = ()) -> Iterator[tuple[tuple[str, ...], FieldInfo]]:
    """(path, field) of every field that fits one flag, nested models' fields included."""
    for field_name, info in model.model_fields.items():
        name = info.alias or field_name  # SeaState.hs_input is `hs` in TOML, JSON and flags alike
        if _is_model(info.annotation):
            yield from _fields(info.annotation, (*path, name))
        elif _scalar_type(info.annotation)[0] is not None:
            yield (*path, name), info


def _default_text(table: str, path: tuple[str, ...], info: FieldInfo) -> str:
    value = SEA_DEFAULTS[DEFAULT_SPECTRUM].get(path[-1], info.default) if table == "sea" else info.default
    if value is None:
        return UNSET.get(path[-1], "none")
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, tuple):
        return ",".join(f"{v:g}" for v in value)
    return f"{value:g}" if isinstance(value, float) else str(value)


def _placeholder(kind: Any, description: str) -> str:
    unit = _UNIT.search(description)
    one = _PLACEHOLDERS[unit.group(1)] if unit else _PLACEHOLDERS[float if kind == "floats" else kind]
    return f"{one},..." if kind == "floats" else one


def add_config_options(parser: argparse.ArgumentParser) -> None:
    """--config FILE plus one flag per field of SeaState, OceanSettings and the models nested in them."""
    parser.add_argument("--config", type=Path, metavar="FILE",
                        help="TOML file with [sea] and [ocean] tables ([ocean.foam] for foam); flags override it")
    groups: dict[tuple[str, ...], argparse._ArgumentGroup] = {}
    for table, model in TABLES.items():
        for path, info in _fields(model):
            where = (table, *path[:-1])
            if where not in groups:
                groups[where] = parser.add_argument_group(f"[{'.'.join(where)}]")
            _add_field(groups[where], table, path, info)


def _add_field(group: argparse._ArgumentGroup, table: str, path: tuple[str, ...], info: FieldInfo) -> None:
    kind, choices = _scalar_type(info.annotation)
    flag, dest = "--" + "-".join(path).replace("_", "-"), "__".join((table, *path))
    description = (info.description or path[-1].replace("_", " ")) + (", comma separated" if kind == "floats" else "")
    said = "(default" in description
    help_text = description if said else f"{description} (default: {_default_text(table, path, info)})"
    if kind is bool:
        group.add_argument(flag, dest=dest, action=argparse.BooleanOptionalAction, default=None, help=help_text)
    elif kind == "floats":
        group.add_argument(flag, dest=dest, type=_float_list, default=None, metavar=_placeholder(kind, description),
                           help=help_text)
    else:
        metavar = None if choices else _placeholder(kind, description)
        group.add_argument(flag, dest=dest, type=kind, choices=choices, default=None, metavar=metavar, help=help_text)


def _float_list(text: str) -> tuple[float, ...]:
    try:
        return tuple(float(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated numbers, got {text!r}") from None


def _merge(base: dict[str, Any], extra: Mapping[str, Any]) -> dict[str, Any]:
    """base with extra's values, tables merged key by key (extra wins)."""
    merged = dict(base)
    for key, value in extra.items():
        both_tables = isinstance(value, Mapping) and isinstance(merged.get(key), Mapping)
        merged[key] = _merge(merged[key], value) if both_tables else value
    return merged


def _read_toml(path: Path) -> dict[str, Any]:
    try:
        data = tomllib.loads(Path(path).read_text())
    except OSError as error:
        raise WhitecapError("config", f"cannot read {path}: {error.strerror}") from None
    except tomllib.TOMLDecodeError as error:
        raise WhitecapError("config", f"{path} is not valid TOML: {error}") from None
    unknown = sorted(set(data) - set(TABLES))
    if unknown:
        raise WhitecapError("config", f"unknown table [{unknown[0]}] in {path}; allowed: [sea], [ocean]")
    loose = [name for name, value in data.items() if not isinstance(value, dict)]
    if loose:
        raise WhitecapError("config", f"{loose[0]} in {path} must be a table: [{loose[0]}] with one key per field")
    return data


def load_config(path: Path | None, overrides: Mapping[str, Mapping[str, Any]] | None = None) -> OceanConfig:
    tables: dict[str, Any] = {table: {} for table in TABLES}
    if path is not None:
        tables = _merge(tables, _read_toml(path))
    tables = _merge(tables, overrides or {})
    return OceanConfig(_validate(SeaState, default_sea(tables["sea"]), "sea"),
                       _validate(OceanSettings, tables["ocean"], "ocean"))


def config_from_args(args: argparse.Namespace) -> OceanConfig:
    overrides: dict[str, Any] = {}
    for dest, value in vars(args).items():
        table, *path = dest.split("__")
        if path and table in TABLES and value is not None:
            *outer, name = path
            _merge_into(overrides, (table, *outer))[name] = value
    return load_config(args.config, overrides)


def _merge_into(tables: dict[str, Any], path: tuple[str, ...]) -> dict[str, Any]:
    for key in path:
        tables = tables.setdefault(key, {})
    return tables


def _validate(model: type[BaseModel], values: dict[str, Any], table: str) -> Any:
    try:
        return model(**values)
    except ValidationError as error:
        raise ConfigError(describe_validation_error(error, table), validation_error_field(error, table)) from None


def validation_error_field(error: ValidationError, prefix: str = "") -> str | None:
    """The dotted field of a pydantic error's first problem: 'sea.wind_speed'."""
    first = error.errors()[0]
    return ".".join(str(part) for part in (prefix, *first["loc"]) if part != "") or None


def describe_validation_error(error: ValidationError, prefix: str = "") -> str:
    """The first problem of a pydantic error as one line: 'sea.wind_speed: ... (got 80)'."""
    first = error.errors()[0]
    message = first["msg"].removeprefix("Value error, ")
    got = first.get("input")
    said = got is None or isinstance(got, dict) or f"got {got!r}" in message or f"got {got}" in message
    suffix = "" if said else f" (got {got!r})"
    return f"{validation_error_field(error, prefix) or prefix}: {message}{suffix}"
