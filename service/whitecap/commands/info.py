"""whitecap info: what OpenCL offers here and what whitecap would use."""

import argparse

from whitecap.opencl import fft_strategy
from whitecap.runtime import NoDeviceError, cache_dir, choose_device, kernel_dir, list_devices

FFT_SIZE_SHOWN = 512


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--device", help="P:D index, gpu, cpu or part of a name (default: WHITECAP_DEVICE)")


def run(args: argparse.Namespace) -> int:
    found = list_devices()
    print("OpenCL devices:")
    for d in found:
        print(f"  {d.label}")
    if not found:
        print("  (none)")
    try:
        chosen, reason = choose_device(args.device)
        print(f"using: {chosen.index} {chosen.name} ({reason})")
    except NoDeviceError as error:
        print(f"using: none ({error})")
        raise
    print(f"FFT strategy at N={FFT_SIZE_SHOWN}: {fft_strategy(chosen, FFT_SIZE_SHOWN)} (WHITECAP_FFT=lanes|groups overrides)")
    print(f"kernels: {kernel_dir()}")
    print(f"kernel cache: {cache_dir()}")
    return 0
