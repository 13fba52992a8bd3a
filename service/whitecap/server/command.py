"""whitecap serve: the compute service on uvicorn (127.0.0.1 unless told otherwise)."""

import argparse
import ipaddress
import os
import sys
from pathlib import Path

from pydantic import ValidationError

from whitecap.config import ConfigError, add_config_options, config_from_args, describe_validation_error
from whitecap.runtime import choose_device
from whitecap.server.options import Limits, ServiceOptions
from whitecap.settings import parse_outputs

LIMIT_PREFIX = "limit_"  # one underscore: config_from_args reads "table__field" dests


def configure(parser: argparse.ArgumentParser) -> None:
    add_config_options(parser)
    group = parser.add_argument_group("service")
    group.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    group.add_argument("--port", type=int, default=8000, help="TCP port (default 8000)")
    group.add_argument("--token", default=os.environ.get("WHITECAP_TOKEN") or None,
                       help="bearer token that PUT /v1/sea and PUT /v1/clock need (default: $WHITECAP_TOKEN)")
    group.add_argument("--device", help="OpenCL device (see `whitecap info`)")
    group.add_argument("--backend", choices=("opencl", "reference"), default="opencl")
    group.add_argument("--fps", type=float, default=30.0, help="frames per second of the shm ring (default 30)")
    group.add_argument("--shm", metavar="NAME", help="publish every frame into the POSIX shared-memory ring NAME")
    group.add_argument("--shm-slots", type=int, default=4, help="slots of the ring (default 4)")
    group.add_argument("--shm-channels", default="height,displacement,normal,foam",
                       help="channels in the ring, comma separated (default height,displacement,normal,foam)")
    group.add_argument("--cors-origin", action="append", default=[], metavar="ORIGIN",
                       help="allow this browser origin (repeatable; default none)")
    group.add_argument("--viewer", type=Path, help="folder served at /viewer (default clients/web)")
    group.add_argument("--log-level", default="info", choices=("critical", "error", "warning", "info", "debug"))
    limits = parser.add_argument_group("limits")
    for name, info in Limits.model_fields.items():
        limits.add_argument("--" + name.replace("_", "-"), dest=LIMIT_PREFIX + name, type=info.annotation,
                            default=None, help=f"{info.description} (default {info.default})")


def options_from_args(args: argparse.Namespace) -> ServiceOptions:
    limits = {key.removeprefix(LIMIT_PREFIX): value for key, value in vars(args).items()
              if key.startswith(LIMIT_PREFIX) and value is not None}
    try:
        channels = tuple(parse_outputs([part.strip() for part in args.shm_channels.split(",") if part.strip()]))
    except ValueError as error:
        raise ConfigError(f"shm_channels: {error}") from None
    try:
        return ServiceOptions(
            host=args.host, port=args.port, token=args.token, device=args.device, backend=args.backend, fps=args.fps,
            shm=args.shm, shm_slots=args.shm_slots, shm_channels=channels, cors_origins=tuple(args.cors_origin),
            viewer=args.viewer, limits=Limits(**limits),
        )
    except ValidationError as error:  # one line naming the flag's field, as config errors do
        raise ConfigError(describe_validation_error(error)) from None


def _is_loopback(host: str) -> bool:
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return host == "localhost"


def run(args: argparse.Namespace) -> int:
    import uvicorn

    from whitecap.server.app import create_app

    config = config_from_args(args)
    options = options_from_args(args)
    if config.ocean.size > options.limits.max_size:
        raise ConfigError(f"ocean.size: {config.ocean.size} is above the service's --max-size "
                          f"{options.limits.max_size}; raise --max-size or lower --size")
    if options.backend == "opencl":
        choose_device(options.device)
    name = options.shm_name
    if name is not None and Path("/dev/shm", name).exists():
        raise ConfigError(f"shm: /dev/shm/{name} already exists: another service publishes there, or a killed one "
                          f"left it; choose another --shm or remove the file")
    if not _is_loopback(options.host) and options.token is None:
        print(f"whitecap: warning: listening on {options.host} without --token: anyone who can reach it may "
              "change the sea and the clock", file=sys.stderr)
    # permessage-deflate off: float frames barely compress, and zlib on the event loop would stall it.
    uvicorn.run(create_app(config, options), host=options.host, port=options.port, ws="websockets-sansio",
                ws_per_message_deflate=False, log_level=args.log_level, lifespan="on", timeout_graceful_shutdown=5)
    return 0
