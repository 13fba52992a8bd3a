"""The `whitecap` command: subcommands live in their own modules, each with configure() and run().

A user's mistake (WhitecapError, raised where input is checked; no OpenCL device; a bad flag) is one line
on stderr and exit code 2; anything else is a bug and keeps its traceback (exit 1)."""

import argparse
import difflib
import importlib
import os
import select
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

from whitecap.errors import KernelBuildError, NoDeviceError, WhitecapError

COMMANDS = {
    "info": ("whitecap.commands.info", "OpenCL platforms and devices, the one used and why, the kernel cache"),
    "demo": ("whitecap.commands.demo", "compute a few frames and print the sea report and timings"),
    "serve": ("whitecap.server.command", "the compute service: tiles, point queries, WebSocket stream, shared memory"),
    "bake": ("whitecap.commands.bake", "write an OpenEXR sequence with a manifest, resumable, serial or on Dask"),
    "bench": ("whitecap.commands.bench", "run time against error for a grid of configurations and the peers"),
    "render": ("whitecap.commands.render", "one still of the sea: projected grid and the paper's lighting, in NumPy"),
}
# Placeholders by type for options whose own name would show an internal destination (SEA__X, LIMIT_X).
PLACEHOLDERS = {int: "N", float: "X", Path: "PATH"}


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors, and an unknown option named with the closest known one."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message}\n")

    def parse_known_args(self, args: Sequence[str] | None = None, namespace: argparse.Namespace | None = None):
        if args is not None and self._subparsers is None:  # the command's own parser sees its own options
            unknown = self._unknown_option(args)
            if unknown:
                close = difflib.get_close_matches(unknown, [o for o in self._option_string_actions if o[:2] == "--"], 1)
                self.error(f"unknown option {unknown}" + (f" (did you mean {close[0]}?)" if close else ""))
        return super().parse_known_args(args, namespace)

    def _unknown_option(self, args: Sequence[str]) -> str | None:
        for token in args:
            if token == "--":
                return None
            flag = token.split("=", 1)[0]
            # a unique or ambiguous prefix is argparse's to read (it accepts abbreviations)
            if flag.startswith("--") and not any(o.startswith(flag) for o in self._option_string_actions):
                return flag
        return None


def build_parser(only: str | None = None) -> Parser:
    """Every subcommand's parser, or with `only`, that one's options alone: the others are listed but
    their modules (the service's web stack, Dask) are not imported."""
    parser = Parser(prog="whitecap", description="Spectral FFT ocean waves on OpenCL.")
    parser.add_argument("--version", action="version", version=f"whitecap {_version()}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (module, help_text) in COMMANDS.items():
        command = sub.add_parser(name, help=help_text, description=help_text)
        if only in (None, name):
            importlib.import_module(module).configure(command)
            _name_placeholders(command)
        command.set_defaults(module=module)
    return parser


def _name_placeholders(parser: argparse.ArgumentParser) -> None:
    for action in parser._actions:
        own_name = action.option_strings[-1].lstrip("-").replace("-", "_") if action.option_strings else None
        takes_value = action.nargs is None and not action.choices
        if own_name and takes_value and action.metavar is None and action.dest != own_name:
            action.metavar = PLACEHOLDERS.get(action.type, "VALUE")  # type: ignore[arg-type]


def _version() -> str:
    from whitecap import __version__

    return __version__


def main(argv: list[str] | None = None) -> int:
    """The command's exit code; its output flushed here, so that a reader who left early (`whitecap info |
    head -1`) ends it quietly with 141, as a shell tool, on every path."""
    try:
        code = _command(sys.argv[1:] if argv is None else argv)
        sys.stdout.flush()
        return code
    except BrokenPipeError:
        if not _stdout_closed():
            raise  # another pipe or socket: a bug keeps its traceback
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # so that exit's flush finds no pipe
        return 141


def _stdout_closed() -> bool:
    """Whether standard output's reader has gone (a pipe's writer polls POLLERR once no reader is left)."""
    poller = select.poll()
    poller.register(sys.stdout.fileno(), select.POLLOUT)
    return any(events & (select.POLLERR | select.POLLHUP) for _, events in poller.poll(0))


def _command(argv: list[str]) -> int:
    if not argv:
        build_parser().print_help()
        return 2
    if not argv[0].startswith("-") and argv[0] not in COMMANDS:
        close = difflib.get_close_matches(argv[0], list(COMMANDS), 1)
        return fail(f"unknown command {argv[0]!r}" + (f" (did you mean {close[0]}?)" if close else "")
                    + f"; commands: {', '.join(COMMANDS)}")
    args = build_parser(argv[0] if argv[0] in COMMANDS else None).parse_args(argv)
    try:
        return int(importlib.import_module(args.module).run(args) or 0)
    except (WhitecapError, NoDeviceError) as error:
        return fail(str(error).splitlines()[0])
    except KernelBuildError as error:  # the build log, not a traceback, says what went wrong
        print(f"whitecap: error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


def fail(message: str) -> int:
    print(f"whitecap: error: {message}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
