"""The `whitecap` command: subcommands live in their own modules, each with configure() and run()."""

import argparse
import importlib
import sys

from pydantic import ValidationError

from whitecap.config import ConfigError, describe_validation_error
from whitecap.runtime import KernelBuildError, NoDeviceError

COMMANDS = {
    "info": ("whitecap.commands.info", "OpenCL platforms and devices, the one used and why, the kernel cache"),
    "demo": ("whitecap.commands.demo", "compute a few frames and print the sea report and timings"),
    "serve": ("whitecap.server.command", "the compute service: tiles, point queries, WebSocket stream, shared memory"),
    "bake": ("whitecap.commands.bake", "write an OpenEXR sequence with a manifest, resumable, serial or on Dask"),
    "bench": ("whitecap.commands.bench", "run time against error for a grid of configurations and the peers"),
    "render": ("whitecap.commands.render", "one still of the sea: projected grid and the paper's lighting, in NumPy"),
}


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """Every subcommand's parser, or with `only`, that one's options alone: the others are listed but
    their modules (the service's web stack, Dask) are not imported."""
    parser = argparse.ArgumentParser(prog="whitecap", description="Spectral FFT ocean waves on OpenCL.")
    parser.add_argument("--version", action="version", version=f"whitecap {_version()}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for name, (module, help_text) in COMMANDS.items():
        command = sub.add_parser(name, help=help_text, description=help_text)
        if only in (None, name):
            importlib.import_module(module).configure(command)
        command.set_defaults(module=module)
    return parser


def _version() -> str:
    from whitecap import __version__

    return __version__


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    args = build_parser(argv[0] if argv and argv[0] in COMMANDS else None).parse_args(argv)
    try:
        return int(importlib.import_module(args.module).run(args) or 0)
    except ValidationError as error:  # before ValueError, its base class
        return fail(describe_validation_error(error))
    except (ConfigError, NoDeviceError, ValueError) as error:
        return fail(str(error).splitlines()[0])
    except KernelBuildError as error:
        print(f"whitecap: error: {error}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 130


def fail(message: str) -> int:
    print(f"whitecap: error: {message}", file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main())
