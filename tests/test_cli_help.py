"""What `whitecap ... --help` and a mistyped command line say."""

import argparse
import re

import pytest
from helpers import whitecap

from whitecap import cli
from whitecap.settings import FoamSettings

CONFIGURED = ("serve", "bake", "render", "bench", "demo")  # the commands with the sea and ocean flags


def options(command: str) -> list[argparse.Action]:
    parser = cli.build_parser(command)
    (commands,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return [a for a in commands.choices[command]._actions if a.option_strings and a.dest != "help"]


@pytest.mark.parametrize("command", [*cli.COMMANDS, None])
def test_every_help_exits_0(command):
    done = whitecap(*([command] if command else []), "--help")
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.startswith("usage: whitecap")


def test_version_and_a_bare_whitecap():
    assert whitecap("--version").stdout.startswith("whitecap ")
    bare = whitecap()
    assert bare.returncode == 2 and all(name in bare.stdout for name in cli.COMMANDS)


@pytest.mark.parametrize("command", cli.COMMANDS)
def test_placeholders_show_no_internal_names(command):
    shown = cli.build_parser(command)._subparsers._group_actions[0].choices[command].format_help()
    assert not re.search(r"\b(SEA|OCEAN|LIMIT)_", shown), shown


@pytest.mark.parametrize("command", cli.COMMANDS)
def test_every_option_has_a_help_text_that_is_more_than_its_name(command):
    for action in options(command):
        name = action.option_strings[-1].lstrip("-").replace("-", " ")
        said = re.sub(r"\s*\(default.*", "", action.help or "").strip().lower()
        assert said and said not in (name, name.removeprefix("no ")), f"{command} {action.option_strings[-1]}"


def test_the_sea_flags_show_their_defaults_in_words():
    bake = {a.option_strings[-1]: a.help for a in options("bake")}
    assert bake["--depth"] == "water depth, m (default: deep water)"
    assert "(default: 10)" in bake["--wind-speed"] and "(default: 100000)" in bake["--fetch"]
    assert "(default: jonswap)" in bake["--spectrum"]


@pytest.mark.parametrize("command", CONFIGURED)
def test_every_foam_setting_is_a_flag(command):
    flags = {a.option_strings[-1] for a in options(command)}
    assert {"--foam-" + name.replace("_", "-") for name in FoamSettings.model_fields} <= flags


def test_a_mistyped_flag_is_named_in_one_line_with_the_close_one():
    done = whitecap("bake", "out", "--frames", "2", "--fsp", "24")
    assert done.returncode == 2
    assert done.stderr == "whitecap bake: error: unknown option --fsp (did you mean --fps?)\n"


def test_an_abbreviated_flag_still_reads_and_a_missing_one_is_one_line(tmp_path):
    done = whitecap("bake", str(tmp_path / "out"), "--frame", "2")  # --frame: argparse's prefix of --frames
    assert done.returncode == 2
    assert done.stderr == "whitecap bake: error: the following arguments are required: --fps\n"


def test_a_mistyped_command_is_named_with_the_close_one():
    done = whitecap("bak", "out")
    assert done.returncode == 2 and done.stderr.count("\n") == 1
    assert "unknown command 'bak' (did you mean bake?)" in done.stderr


def test_a_value_error_message_says_got_once():
    done = whitecap("bake", "out", "--frames", "2", "--fps", "24", "--size", "1000")
    assert done.returncode == 2
    assert done.stderr.count("got 1000") == 1 and "ocean.size" in done.stderr, done.stderr
