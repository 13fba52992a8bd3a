"""whitecap info: what OpenCL offers here and what whitecap would use."""

import argparse
from pathlib import Path

from whitecap.config import load_config
from whitecap.runtime import NoDeviceError, cache_dir, choose_device, device_line, kernel_dir, list_devices
from whitecap.strategies import choose_strategy


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--device",
                        help="P:D index, gpu, cpu or part of a name (default: $WHITECAP_DEVICE, else the first GPU "
                             "with fp64, else the CPU)")
    parser.add_argument("--config", type=Path, metavar="FILE", help="TOML configuration whose grid size N is shown")
    parser.add_argument("--size", type=int, metavar="N",
                        help="grid size N the FFT strategy is chosen for (default: the configuration's)")


def run(args: argparse.Namespace) -> int:
    overrides = {} if args.size is None else {"ocean": {"size": args.size}}
    size = load_config(args.config, overrides).ocean.size
    found = list_devices()
    print("OpenCL devices:")
    for d in found:
        print(f"  {device_line(d)}")
    if not found:
        print("  (none)")
    try:
        chosen, reason = choose_device(args.device)
        print(f"using: {chosen.index} {chosen.name} ({reason})")
    except NoDeviceError as error:
        print(f"using: none ({error})")
        raise
    print(f"FFT strategy at N={size}: {choose_strategy(chosen, size).name} (WHITECAP_FFT=lanes|groups overrides)")
    print(f"kernels: {kernel_dir()}")
    print(f"kernel cache: {cache_dir()}")
    return 0
