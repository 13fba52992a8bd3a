"""whitecap bench: time against error for a grid of configurations and the peers, in one run."""

import argparse
import sys
from pathlib import Path

from whitecap.bench.grid import NORMALS, OUTPUT_SETS, REFERENCE, SIZES, WHITECAP, Grid, quick_grid
from whitecap.bench.load import LoadSettings
from whitecap.config import OceanConfig, add_config_options, config_from_args
from whitecap.errors import WhitecapError
from whitecap.runtime import choose_device, usable_devices

LOAD = LoadSettings()


def configure(parser: argparse.ArgumentParser) -> None:
    add_config_options(parser)
    bench = parser.add_argument_group("bench (the grid spans --sizes, --outputs, 1 and 3 cascades and both normals "
                                      "methods; --size, --cascades or --normals pin one value)")
    bench.add_argument("--quick", action="store_true", help="a small grid in under a minute (N 256 and 512)")
    bench.add_argument("--sizes", type=_sizes, metavar="N,...",
                       help=f"grid sizes N, comma separated (default {_join(SIZES)})")
    bench.add_argument("--outputs", type=_outputs, metavar="SETS",
                       help=f"output sets from {_join(OUTPUT_SETS)} (default all of them)")
    bench.add_argument("--device", action="append", dest="devices", metavar="DEVICE",
                       help="OpenCL device to bench (repeatable; default every usable device: fp64, its compiler builds)")
    bench.add_argument("--no-reference", action="store_true", help="do not time the float64 backend")
    bench.add_argument("--no-peers", action="store_true", help="do not run the NumPy/pyFFTW/pyvkfft peers")
    bench.add_argument("--time", type=float, default=100.0, metavar="S",
                       help="t of the compared frame, s (default 100)")
    bench.add_argument("--profile", action="store_true", help="also launches per frame and device time per stage")
    bench.add_argument("--throughput", action=argparse.BooleanOptionalAction, default=True,
                       help="bake and service frames/s (default: on)")
    bench.add_argument("--foam", action=argparse.BooleanOptionalAction, default=True,
                       help="whitecap coverage against the wind beside Monahan's curve, and foam's cost (default: on)")
    bench.add_argument("--out", type=Path, default=Path("bench-results"), metavar="DIR",
                       help="folder for bench.md, bench.json and bench.png (default ./bench-results)")
    load = parser.add_argument_group("load (instead of the grid: a loopback load on `whitecap serve`)")
    load.add_argument("--load", action="store_true",
                      help="WebSocket subscribers plus tile fetches for a fixed time; exit 1 if health got slow")
    load.add_argument("--load-subscribers", type=int, default=LOAD.subscribers, metavar="N",
                      help=f"WebSocket subscribers at once (default {LOAD.subscribers})")
    load.add_argument("--load-seconds", type=float, default=LOAD.seconds, metavar="S",
                      help=f"how long the load is measured (default {LOAD.seconds:g})")


def _join(items: object) -> str:
    return ",".join(str(i) for i in items)  # type: ignore[attr-defined]


def _sizes(text: str) -> tuple[int, ...]:
    try:
        return tuple(int(part) for part in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated integers, got {text!r}") from None


def _outputs(text: str) -> tuple[str, ...]:
    names = tuple(part.strip() for part in text.split(",") if part.strip())
    unknown = [n for n in names if n not in OUTPUT_SETS]
    if unknown or not names:
        raise argparse.ArgumentTypeError(f"output sets are {_join(OUTPUT_SETS)}, got {text!r}")
    return names


def grid_from_args(args: argparse.Namespace, devices: tuple[str, ...]) -> Grid:
    base = quick_grid(devices) if args.quick else Grid(devices=devices)
    sizes = (args.ocean__size,) if args.ocean__size else args.sizes or base.sizes
    for n in sizes:
        if n < 16 or n > 2048 or n & (n - 1):
            raise WhitecapError("sizes",
                                f"each N must be a power of two from 16 to 2048 (2N is the reference), got {n}")
    return Grid(
        sizes=tuple(sizes),
        cascades=(args.ocean__cascades,) if args.ocean__cascades else base.cascades,
        outputs=args.outputs or base.outputs,
        normals=(args.ocean__normals,) if args.ocean__normals else NORMALS,
        devices=devices,
        reference=base.reference and not args.no_reference,
        peers=not args.no_peers,
    )


def run(args: argparse.Namespace) -> int:
    config = config_from_args(args)
    found = usable_devices()
    chosen = [choose_device(spec)[0] for spec in args.devices] if args.devices else found
    if not chosen:
        choose_device(None)  # raises NoDeviceError with its advice
    if args.load:
        return run_load_command(args, config, chosen[0].index)
    from whitecap.bench.output import Extras, write_outputs
    from whitecap.bench.peers import available_peers
    from whitecap.bench.run import Plan, run as run_bench
    from whitecap.bench.timing import FULL, QUICK

    grid = grid_from_args(args, tuple(d.index for d in chosen))
    peers, missing = available_peers(chosen) if grid.peers else ([], [])
    plan = Plan(config, grid, tuple(peers), QUICK if args.quick else FULL, args.time, args.quick)
    results = run_bench(plan, progress=_progress)
    extras = Extras.collect(plan, results, missing, profile=args.profile, throughput=args.throughput,
                            progress=_progress, foam=args.foam)
    text = write_outputs(args.out, plan, results, extras, chosen)
    print(text)
    failed = [r for r in results if r.timing is None and r.case.implementation in (WHITECAP, REFERENCE)]
    if failed:
        print(f"whitecap: bench: {len(failed)} whitecap case(s) failed, e.g. {failed[0].case.label}: {failed[0].note}",
              file=sys.stderr)
    return 1 if failed else 0


def _progress(line: str) -> None:
    print(f"bench: {line}", file=sys.stderr, flush=True)


def run_load_command(args: argparse.Namespace, config: OceanConfig, device: str) -> int:
    if args.load_subscribers < 1 or not 0 < args.load_seconds <= 3600:
        raise WhitecapError("load", "--load-subscribers must be at least 1 and --load-seconds in (0, 3600]")
    from whitecap.bench.load import run_load

    settings = LoadSettings(subscribers=args.load_subscribers, seconds=args.load_seconds)
    report = run_load(config, device, settings)
    table = report.table()
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "bench-load.md").write_text(table.markdown())
    print(table.terminal())
    failed = report.verdicts()
    if failed:
        print(f"whitecap: load: {failed[0]}", file=sys.stderr)
    return 1 if failed else 0
