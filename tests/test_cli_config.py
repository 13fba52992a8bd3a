"""Flags and --config: one sea flag keeps the rest of the default sea; foam settings are flags too."""

import json

import pytest
from helpers import whitecap

from whitecap import cli
from whitecap.config import SEA_DEFAULTS, config_from_args
from whitecap.errors import WhitecapError

BAKE = ["bake", "out", "--frames", "2", "--fps", "24"]
WIND, FETCH = SEA_DEFAULTS["jonswap"]["wind_speed"], SEA_DEFAULTS["jonswap"]["fetch"]

# flags alone -> (spectrum, wind_speed, fetch, beaufort, hs, tp) of the resulting sea
ALONE = [
    ([], ("jonswap", WIND, FETCH, None, None, None)),
    (["--wind-speed", "14"], ("jonswap", 14.0, FETCH, None, None, None)),
    (["--fetch", "5e4"], ("jonswap", WIND, 5e4, None, None, None)),
    (["--hs", "2"], ("jonswap", WIND, FETCH, None, 2.0, None)),  # the wind's shape, scaled to Hs
    (["--hs", "2", "--tp", "8"], ("jonswap", None, None, None, 2.0, 8.0)),  # a peak period replaces the wind
    (["--beaufort", "6"], ("jonswap", None, FETCH, 6.0, None, None)),  # Beaufort is the wind
    (["--spectrum", "pierson-moskowitz"], ("pierson-moskowitz", WIND, None, None, None, None)),  # no fetch
    (["--spectrum", "phillips"], ("phillips", WIND, None, None, None, None)),
]


def sea_of(flags: list[str], command: list[str] = BAKE) -> tuple:
    sea = config_from_args(cli.build_parser(command[0]).parse_args([*command, *flags])).sea
    return sea.spectrum, sea.wind_speed, sea.fetch, sea.beaufort, sea.hs_input, sea.tp_input


@pytest.mark.parametrize("flags, expected", ALONE, ids=[" ".join(f) or "none" for f, _ in ALONE])
def test_one_sea_flag_keeps_the_rest_of_the_default_sea(flags, expected):
    assert sea_of(flags) == expected


@pytest.mark.parametrize("flags, expected", ALONE[1:], ids=[" ".join(f) for f, _ in ALONE[1:]])
def test_a_partial_sea_table_keeps_the_rest_of_the_default_sea(flags, expected, tmp_path):
    pairs = dict(zip(flags[::2], flags[1::2]))
    lines = [f"{flag[2:].replace('-', '_')} = {json.dumps(value) if flag == '--spectrum' else value}"
             for flag, value in pairs.items()]
    config = tmp_path / "sea.toml"
    config.write_text("[sea]\n" + "\n".join(lines) + "\n")
    assert sea_of(["--config", str(config)]) == expected


def test_a_flag_overrides_one_field_of_the_config_and_keeps_the_others(tmp_path):
    config = tmp_path / "sea.toml"
    config.write_text('[sea]\nspectrum = "pierson-moskowitz"\nwind_speed = 8.0\n')
    assert sea_of(["--config", str(config), "--wind-speed", "12"])[:3] == ("pierson-moskowitz", 12.0, None)


@pytest.mark.parametrize("flags, message", [
    (["--tp", "8"], "sea: tp needs a target height: give hs or douglas"),
    (["--spectrum", "pierson-moskowitz", "--fetch", "1e4"], "fetch is only read by spectrum='jonswap' or 'tma'"),
    (["--spectrum", "tma"], "spectrum='tma' needs depth (m)"),
])
def test_a_sea_that_does_not_hold_together_names_what_it_lacks(flags, message):
    with pytest.raises(WhitecapError, match=message.replace("(", r"\(").replace(")", r"\)")):
        sea_of(flags)


@pytest.mark.parametrize("command", [BAKE, ["serve"], ["render", "--out", "x.png"], ["bench"], ["demo"]])
def test_foam_flags_and_the_foam_table_merge_and_the_flag_wins(command, tmp_path):
    config = tmp_path / "ocean.toml"
    config.write_text("[ocean]\nsize = 32\n[ocean.foam]\ndecay = 3.0\nstep = 0.5\n")
    args = cli.build_parser(command[0]).parse_args([*command, "--config", str(config), "--foam-decay", "2"])
    ocean = config_from_args(args).ocean
    assert (ocean.size, ocean.foam.decay, ocean.foam.step) == (32, 2.0, 0.5)


def test_a_foam_flag_out_of_range_names_the_nested_field():
    with pytest.raises(WhitecapError, match=r"^ocean\.foam\.decay: "):
        config_from_args(cli.build_parser("bake").parse_args([*BAKE, "--foam-decay", "-1"]))


def test_a_bake_from_one_wind_flag_runs_and_records_the_default_fetch(tmp_path, device):
    out = tmp_path / "out"
    done = whitecap("bake", str(out), "--frames", "2", "--fps", "24", "--wind-speed", "10", "--size", "16",
                    "--foam-decay", "2", "--device", device, "--quiet")
    assert done.returncode == 0, done.stderr[-3000:]
    parameters = json.loads((out / "manifest.json").read_text())["parameters"]
    assert (parameters["sea"]["wind_speed"], parameters["sea"]["fetch"]) == (10.0, FETCH)
    assert parameters["ocean"]["foam"]["decay"] == 2.0


@pytest.mark.parametrize("text, message", [
    ("sea = 3\n", "config: sea in .* must be a table"),
    ("[ocean.foam]\ndecai = 2.0\n", r"ocean\.foam\.decai: Extra inputs are not permitted"),
    ("[waves]\nhs = 2.0\n", r"config: unknown table \[waves\]"),
])
def test_a_config_file_mistake_names_the_key(text, message, tmp_path):
    config = tmp_path / "ocean.toml"
    config.write_text(text)
    with pytest.raises(WhitecapError, match=message):
        sea_of(["--config", str(config)])
