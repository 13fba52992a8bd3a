"""whitecap bake: an ocean as an OpenEXR sequence on disk, resumable and optionally on Dask."""

import argparse
import sys
from pathlib import Path

from whitecap.bake import BakeError, BakeOptions, bake
from whitecap.bake.exr import COMPRESSION
from whitecap.bake.options import BLENDER_OUTPUTS, DEFAULT_COMPRESSION
from whitecap.commands import flags_checked
from whitecap.config import add_config_options, config_from_args
from whitecap.errors import WhitecapError
from whitecap.settings import OUTPUTS


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("out_dir", metavar="OUT_DIR", type=Path, help="folder of the sequence (created if missing)")
    timing = parser.add_argument_group("frames")
    timing.add_argument("--frames", type=int, required=True, metavar="N", help="number of frames to write")
    timing.add_argument("--fps", type=float, required=True, metavar="HZ", help="frames per second of sim time")
    timing.add_argument("--start", type=float, default=0.0, metavar="S", help="time of the first frame, s (default 0)")
    files = parser.add_argument_group("files")
    files.add_argument("--outputs", type=_names, default=None, metavar="NAMES",
                       help=f"comma separated, from {','.join(OUTPUTS)} (default: all; blender layout: "
                            f"{','.join(BLENDER_OUTPUTS)})")
    files.add_argument("--layout", choices=("whitecap", "blender"), default="whitecap",
                       help="whitecap: one multichannel EXR per frame; blender: Blender's Ocean-modifier cache")
    files.add_argument("--half", action=argparse.BooleanOptionalAction, default=None,
                       help="16-bit half floats (default: float32; the blender layout defaults to half)")
    files.add_argument("--compression", choices=tuple(COMPRESSION), default=DEFAULT_COMPRESSION,
                       help=f"EXR compression (default {DEFAULT_COMPRESSION})")
    files.add_argument("--height-channel", action="store_true",
                       help="whitecap layout: a height channel beside displacement.Z, which holds the same values "
                            "(default: height only where displacement is not baked)")
    run = parser.add_argument_group("run")
    run.add_argument("--resume", action=argparse.BooleanOptionalAction, default=None,
                     help="bake only the frames the manifest lacks (default: on when OUT_DIR has a manifest)")
    run.add_argument("--overwrite", action="store_true", help="replace a bake with other parameters")
    run.add_argument("--workers", type=int, default=0, metavar="K",
                     help="run a local Dask cluster of K worker processes (default 0: serial)")
    run.add_argument("--scheduler", metavar="ADDRESS", help="use an existing Dask cluster (tcp://host:8786)")
    run.add_argument("--backend", choices=("opencl", "reference"), default="opencl",
                     help="opencl (default) or the float64 NumPy reference")
    run.add_argument("--device", help="OpenCL device (see `whitecap info`); on Dask, for every worker")
    run.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    add_config_options(parser)


def _names(text: str) -> tuple[str, ...]:
    return tuple(part.strip() for part in text.split(",") if part.strip())


def options_from_args(args: argparse.Namespace) -> BakeOptions:
    blender = args.layout == "blender"
    half = args.half if args.half is not None else blender
    values = {"frames": args.frames, "fps": args.fps, "start": args.start, "layout": args.layout,
              "precision": "half" if half else "float", "compression": args.compression, "backend": args.backend,
              "height_channel": args.height_channel}
    if args.outputs is not None:
        values["outputs"] = args.outputs
    elif blender:
        values["outputs"] = BLENDER_OUTPUTS
    with flags_checked():
        return BakeOptions(**values)


def run(args: argparse.Namespace) -> int:
    if args.workers < 0:
        raise WhitecapError("workers", f"must be 0 (serial) or more, got {args.workers}")
    if args.workers and args.scheduler:
        raise WhitecapError("workers", "give --workers (a local cluster) or --scheduler (an existing one), not both")
    options = options_from_args(args)
    config = config_from_args(args)
    try:
        summary = bake(config, options, args.out_dir, device=args.device, resume=args.resume,
                       overwrite=args.overwrite, workers=args.workers, scheduler=args.scheduler,
                       progress=not args.quiet)
    except BakeError as error:
        print(f"whitecap: error: {str(error).splitlines()[0]}", file=sys.stderr)
        return 2
    if not args.quiet:
        print(summary.line())
    return 0
