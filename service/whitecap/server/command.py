"""whitecap serve: the compute service on uvicorn (127.0.0.1 unless told otherwise)."""

import argparse
import ipaddress
import os
import socket
import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from whitecap.commands import flags_checked
from whitecap.config import ConfigError, add_config_options, config_from_args
from whitecap.errors import WhitecapError
from whitecap.server.options import Limits, ServiceOptions
from whitecap.server.wallclock import add_clock_options, check_clock, clock_options_from_args
from whitecap.settings import parse_outputs

if TYPE_CHECKING:
    from whitecap.server.service import Service

LIMIT_PREFIX = "limit_"  # one underscore: config_from_args reads "table__field" dests


def configure(parser: argparse.ArgumentParser) -> None:
    add_config_options(parser)
    group = parser.add_argument_group("service")
    group.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1)")
    group.add_argument("--port", type=int, default=8000, help="TCP port (default 8000)")
    group.add_argument("--token", default=os.environ.get("WHITECAP_TOKEN") or None,
                       help="bearer token that every PUT needs (default: $WHITECAP_TOKEN; prefer it or "
                            "--token-file, since other users see a command line)")
    group.add_argument("--token-file", type=Path, metavar="PATH", help="read the token from this file")
    group.add_argument("--device", help="OpenCL device (see `whitecap info`)")
    group.add_argument("--backend", choices=("opencl", "reference"), default="opencl",
                       help="engine: OpenCL kernels, or the float64 NumPy reference (default opencl)")
    group.add_argument("--fps", type=float, default=30.0, help="frames per second of the shm ring (default 30)")
    group.add_argument("--shm", metavar="NAME", help="publish every frame into the POSIX shared-memory ring NAME")
    group.add_argument("--shm-slots", type=int, default=4, help="slots of the ring (default 4)")
    group.add_argument("--shm-channels", default="height,displacement,normal,foam",
                       help="channels in the ring, comma separated (default height,displacement,normal,foam)")
    group.add_argument("--cors-origin", action="append", default=[], metavar="ORIGIN",
                       help="allow this browser origin, for HTTP and WebSocket (repeatable; default none)")
    group.add_argument("--allow-host", action="append", default=[], metavar="NAME",
                       help="serve requests whose Host is NAME (repeatable; addresses and localhost always; "
                            "'*': any)")
    group.add_argument("--viewer", type=Path, help="folder served at /viewer (default clients/web)")
    group.add_argument("--log-level", default="info", choices=("critical", "error", "warning", "info", "debug"),
                       help="how much the service logs (default info)")
    add_clock_options(parser)
    limits = parser.add_argument_group("limits")
    for name, info in Limits.model_fields.items():
        limits.add_argument("--" + name.replace("_", "-"), dest=LIMIT_PREFIX + name, type=info.annotation,
                            default=None, help=f"{info.description} (default {info.default})")


def options_from_args(args: argparse.Namespace) -> ServiceOptions:
    limits = {key.removeprefix(LIMIT_PREFIX): value for key, value in vars(args).items()
              if key.startswith(LIMIT_PREFIX) and value is not None}
    try:
        channels = tuple(parse_outputs([part.strip() for part in args.shm_channels.split(",") if part.strip()]))
    except WhitecapError as error:
        raise ConfigError(f"shm_channels: {error.message}") from None
    with flags_checked():
        return ServiceOptions(
            host=args.host, port=args.port, token=_token(args), device=args.device, backend=args.backend,
            fps=args.fps, shm=args.shm, shm_slots=args.shm_slots, shm_channels=channels,
            cors_origins=tuple(args.cors_origin), allowed_hosts=tuple(args.allow_host), viewer=args.viewer,
            limits=Limits(**limits), clock=clock_options_from_args(args), follow=args.follow,
        )


def _token(args: argparse.Namespace) -> str | None:
    if args.token_file is None:
        return args.token
    try:
        return args.token_file.read_text().strip() or None
    except OSError as error:
        raise ConfigError(f"token_file: cannot read {args.token_file}: {error.strerror}") from None


def listen(host: str, port: int) -> socket.socket:
    """The service's socket, bound here so that a port in use is one line rather than uvicorn's exit."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    try:
        return socket.create_server((host, port), family=family)
    except OSError as error:
        raise ConfigError(f"port: cannot listen on {host}:{port}: {error.strerror or error}; choose another "
                          "--port or stop what holds it") from None


def _url(host: str, port: int) -> str:
    shown = "127.0.0.1" if host in ("0.0.0.0", "::", "") else host
    return f"http://[{shown}]:{port}" if ":" in shown else f"http://{shown}:{port}"


def announce(url: str) -> "Callable[[Service], None]":
    def ready(service: "Service") -> None:
        ring = service.ring
        lines = [f"whitecap serve: {service.device_label()} ({service.options.backend})",
                 f"  viewer  {url}/viewer/", f"  API     {url}/docs",
                 f"  shm     {'/dev/shm/' + ring.name if ring is not None else 'off (--shm NAME)'}"]
        print("\n".join(lines), flush=True)

    return ready


def _is_loopback(host: str) -> bool:
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return host == "localhost"


def run(args: argparse.Namespace) -> int:
    import uvicorn

    from whitecap.server.app import create_app
    from whitecap.server.follower import follower_config
    from whitecap.server.protocol import StreamProtocol, service_protocol

    options = options_from_args(args)
    check_clock(options.clock, options.limits.max_clock_rate)
    config = follower_config(args, options.follow) if options.follow else config_from_args(args)
    if config.ocean.size > options.limits.max_size:
        raise ConfigError(f"ocean.size: {config.ocean.size} is above the service's --max-size "
                          f"{options.limits.max_size}; raise --max-size or lower --size")
    if options.backend == "opencl":  # the OpenCL engine is imported only when chosen
        from whitecap.runtime import choose_device

        choose_device(options.device)
    name = options.shm_name
    if name is not None and Path("/dev/shm", name).exists():
        raise ConfigError(f"shm: /dev/shm/{name} already exists: another service publishes there, or a killed one "
                          f"left it; choose another --shm or remove the file")
    if not _is_loopback(options.host) and options.token is None and options.follow is None:
        print(f"whitecap: warning: listening on {options.host} without --token: anyone who can reach it may "
              "change the sea and the clock", file=sys.stderr)
    sock = listen(options.host, options.port)
    app = create_app(config, options, on_ready=announce(_url(options.host, sock.getsockname()[1])))
    # permessage-deflate off: float frames barely compress, and zlib on the event loop would stall it.
    server = uvicorn.Server(uvicorn.Config(
        app, http=service_protocol(options.limits.head_timeout), ws=StreamProtocol, ws_per_message_deflate=False,
        log_level=args.log_level,
        lifespan="on", timeout_graceful_shutdown=5, limit_concurrency=options.limits.max_connections,
        timeout_keep_alive=options.limits.keep_alive))
    server.run(sockets=[sock])
    return 0 if server.started else 1  # a lifespan that failed has logged its traceback
