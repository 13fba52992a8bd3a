"""Bakes as users run them: the real CLI in a subprocess, real files read back with OpenEXR."""

import subprocess
import sys
from pathlib import Path

SEA_FLAGS = ("--spectrum", "jonswap", "--wind-speed", "14", "--fetch", "8e4")


def bake_command(out: Path, *args: str) -> list[str]:
    return [sys.executable, "-m", "whitecap.cli", "bake", str(out), *args]


def run_bake(out: Path, *args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run(bake_command(out, *args), capture_output=True, text=True, timeout=timeout)


def bake_beside(out: Path, *args: str) -> subprocess.Popen:
    """The same bake started in the background, to run beside the one a test watches (both mostly start
    up); finish it with assert_baked."""
    return subprocess.Popen(bake_command(out, *args), stderr=subprocess.PIPE, text=True)


def assert_baked(beside: subprocess.Popen, timeout: float = 300) -> None:
    _, errors = beside.communicate(timeout=timeout)
    assert beside.returncode == 0, errors


def bake_args(device: str | None, *extra: str, size: int = 32, frames: int = 6, fps: float = 4.0) -> list[str]:
    """A small, choppy, foamy sea; fps 4 puts each frame on its own foam lattice step."""
    args = [*SEA_FLAGS, "--size", str(size), "--patch", "200", "--chop", "1.5",
            "--frames", str(frames), "--fps", str(fps), "--quiet", *extra]
    return args + (["--device", device] if device else [])


def tree(folder: Path) -> dict[str, bytes]:
    """Every visible file under folder (relative name -> bytes): what a bake hands to its users."""
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*"))
            if p.is_file() and not any(part.startswith(".") for part in p.relative_to(folder).parts)}

