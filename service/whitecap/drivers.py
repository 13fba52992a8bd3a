"""OpenCL drivers: the ones a pip install puts in this environment, handed to the ICD loader, and why a
device's compiler refuses whitecap's kernels, said so that its user knows what to install."""

import os
import sys
from collections.abc import MutableMapping
from pathlib import Path

# Driver libraries that wheels install into the environment's lib folder. The .icd files beside them
# name the path of the machine the wheel was built on, so the loader is given the libraries themselves
# (OCL_ICD_FILENAMES, read by ocl-icd and the Khronos loader alike, ':'-separated).
ENVIRONMENT_DRIVERS = ("libintelocl.so",)  # Intel's OpenCL CPU runtime (intel-opencl-rt)
CPU_FALLBACK = ("intel-opencl-rt", "intel-cmplr-lib-rt")  # whitecap's `intel-cpu` extra

# PoCL passes the host CPU's LLVM name to its compiler; an LLVM older than the CPU names it 'generic',
# which the compiler then refuses (PoCL 3.0 on LLVM 14 and AMD Zen 5, for one).
UNKNOWN_CPU = "unknown target CPU 'generic'"

PROBE_SOURCE = """
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
__kernel void probe(__global double *x) { x[get_global_id(0)] *= 2.0; }
"""


def environment_drivers(prefix: Path) -> list[Path]:
    return [prefix / "lib" / name for name in ENVIRONMENT_DRIVERS if (prefix / "lib" / name).is_file()]


def with_drivers(filenames: str | None, drivers: list[Path]) -> str | None:
    """OCL_ICD_FILENAMES with the drivers added after those it names already."""
    listed = [name for name in (filenames or "").split(":") if name]
    return ":".join(listed + [str(d) for d in drivers if str(d) not in listed]) or None


def register_environment_drivers(environ: MutableMapping[str, str] = os.environ,
                                 prefix: Path = Path(sys.prefix)) -> None:
    """Hands this environment's driver libraries to the ICD loader; before its first platform query."""
    value = with_drivers(environ.get("OCL_ICD_FILENAMES"), environment_drivers(prefix))
    if value is not None:
        environ["OCL_ICD_FILENAMES"] = value


def refusal(log: str, driver: str) -> str:
    """One line: why `driver`'s compiler refused the probe kernel, and what to do about it."""
    if UNKNOWN_CPU in log:
        return (f"{driver}'s compiler does not know this CPU (its LLVM names it 'generic', then refuses that "
                f"name); install a CPU driver that knows it: pip install {' '.join(CPU_FALLBACK)} "
                f"(whitecap's intel-cpu extra)")
    lines = [line.strip() for line in log.splitlines() if line.strip()]
    said = next((line for line in lines if "error" in line.lower()), lines[0] if lines else "no build log")
    return f"{driver}'s compiler refuses a one-line kernel: {said}"
