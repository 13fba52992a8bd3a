"""whitecap demo: a short run of the engine with its sea report, errors against the reference and timings."""

import argparse
import time

import numpy as np

from whitecap.config import add_config_options, config_from_args
from whitecap.errors import WhitecapError
from whitecap.ocean import Ocean
from whitecap.settings import OUTPUTS


def configure(parser: argparse.ArgumentParser) -> None:
    add_config_options(parser)
    parser.add_argument("--device", help="OpenCL device (see `whitecap info`)")
    parser.add_argument("--frames", type=int, default=20, metavar="N", help="frames to time (default 20)")


def run(args: argparse.Namespace) -> int:
    if args.frames < 1:
        raise WhitecapError("frames", f"must be at least 1, got {args.frames}")
    config = config_from_args(args)
    with Ocean.from_settings(config.sea, config.ocean, device=args.device) as ocean:
        report = ocean.report()
        print(f"device: {ocean.backend.identity()} ({ocean.backend.device_reason})")
        for key, value in report.as_dict().items():
            print(f"  {key}: {value}")
        reference = Ocean.from_settings(config.sea, config.ocean, backend="reference")
        t = 10.0
        a, b = (o.frame(t, OUTPUTS, cascades=(0,)) for o in (reference, ocean))
        sigma = a.height.std() or 1.0
        print(f"float32 vs float64 at t={t}: height RMS/sigma {np.sqrt(np.mean((a.height - b.height) ** 2)) / sigma:.2e}, "
              f"max |dJ| {np.abs(a.jacobian - b.jacobian).max():.2e}")
        for outputs in (("height",), OUTPUTS):
            ocean.frame(0.0, outputs)
            start = time.perf_counter()
            for i in range(args.frames):
                ocean.frame(i / 60.0, outputs)
            ms = (time.perf_counter() - start) / args.frames * 1e3
            print(f"{'+'.join(outputs)}: {ms:.2f} ms/frame at N={config.ocean.size}")
    return 0
