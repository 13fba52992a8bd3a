"""OpenCL drivers: the ones a pip install puts in this environment, handed to the ICD loader, and why a
device's compiler refuses whitecap's kernels, said so that its user knows what to install."""

import os
import site
import sys
import sysconfig
from collections.abc import MutableMapping, Sequence
from pathlib import Path

# Driver libraries that wheels install into the environment's lib folder. The .icd files beside them
# name the path of the machine the wheel was built on, so the loader is given the libraries themselves
# (OCL_ICD_FILENAMES, read by ocl-icd and the Khronos loader alike, ':'-separated).
ENVIRONMENT_DRIVERS = ("libintelocl.so",)  # Intel's OpenCL CPU runtime (intel-opencl-rt)
CPU_FALLBACK = ("intel-opencl-rt", "intel-cmplr-lib-rt")  # whitecap's `intel-cpu` extra
# Intel's CPU runtime offers 256 KiB of local memory by default; the lanes FFT keeps its lines there,
# WC_PLANES x N x 64 bytes (320 KiB at N = 1024, 1.25 MiB at 4096), and would fall back to the groups FFT
# (about 11x slower on a CPU) from N = 1024. Its own setting, read when it starts, raises the limit.
INTEL_LOCAL_MEMORY = ("CL_CONFIG_CPU_FORCE_LOCAL_MEM_SIZE", "2MB")

# PoCL passes the host CPU's LLVM name to its compiler; an LLVM older than the CPU names it 'generic',
# which the compiler then refuses (PoCL 3.0 on LLVM 14 and AMD Zen 5, for one).
UNKNOWN_CPU = "unknown target CPU 'generic'"

PROBE_SOURCE = """
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
__kernel void probe(__global double *x) { x[get_global_id(0)] *= 2.0; }
"""


def install_prefixes() -> list[Path]:
    """Where pip puts a wheel's data files: the environment, the interpreter's data path, the user's base."""
    return list(dict.fromkeys(Path(p) for p in (sys.prefix, sysconfig.get_path("data"), site.USER_BASE) if p))


def environment_drivers(prefixes: list[Path]) -> list[Path]:
    """The driver libraries in those prefixes' lib folders, the first of each name."""
    found: dict[str, Path] = {}
    for prefix in prefixes:
        for name in ENVIRONMENT_DRIVERS:
            if name not in found and (prefix / "lib" / name).is_file():
                found[name] = prefix / "lib" / name
    return list(found.values())


def with_drivers(filenames: str | None, drivers: list[Path], vendors: Sequence[str] = ()) -> str | None:
    """OCL_ICD_FILENAMES with the drivers added after those it names already, leaving out a driver whose
    library it or the loader's vendor files (`vendors`: the libraries they name) name already, by any
    path or version suffix: one library loaded twice would be two platforms, two runtimes in one process."""
    listed = [name for name in (filenames or "").split(":") if name]
    known = {_library(os.path.realpath(name)) for name in listed} | {_library(name) for name in vendors}
    return ":".join(listed + [str(d) for d in drivers if _library(str(d)) not in known]) or None


def _library(path: str) -> str:
    return Path(path).name.split(".so")[0]


def vendor_libraries(folder: Path = Path("/etc/OpenCL/vendors")) -> list[str]:
    """The libraries the loader's .icd files name: a bare name (found on the library path) or a file that is there."""
    try:
        named = [path.read_text(errors="replace").strip() for path in sorted(folder.glob("*.icd"))]
    except OSError:
        return []
    return [name for name in named if name and ("/" not in name or Path(name).is_file())]


def register_environment_drivers(environ: MutableMapping[str, str] = os.environ,
                                 prefixes: list[Path] | None = None, vendors: list[str] | None = None) -> None:
    """Hands the drivers pip installed to the ICD loader, and Intel's CPU runtime its local memory (unless
    the user set it); before the loader's first platform query."""
    environ.setdefault(*INTEL_LOCAL_MEMORY)  # read by an Intel CPU runtime however it is installed
    drivers = environment_drivers(install_prefixes() if prefixes is None else prefixes)
    if not drivers:
        return
    value = with_drivers(environ.get("OCL_ICD_FILENAMES"), drivers, vendor_libraries() if vendors is None else vendors)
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
