"""The Python that runs Blender for these tests: $WHITECAP_BLENDER_PYTHON, else the repository's
.venv-blender (bpy pins numpy below 2, so it lives apart from .venv), else this one where bpy is
installed; every test here skips, saying why, where none imports bpy."""

import subprocess
from pathlib import Path

import pytest

from whitecap.bench.blender import BLENDER_PYTHON, blender_python

LOCAL = Path(__file__).resolve().parents[2] / ".venv-blender" / "bin" / "python"


@pytest.fixture(scope="session")
def bpy_python() -> str:
    python = blender_python() or (str(LOCAL) if LOCAL.exists() else None)
    if python is None:
        pytest.skip(f"no Python with bpy: set {BLENDER_PYTHON}, or `python3.11 -m venv .venv-blender && "
                    ".venv-blender/bin/pip install bpy`")
    try:
        probe = subprocess.run([python, "-c", "import bpy"], capture_output=True, text=True, timeout=120)
    except OSError as error:
        pytest.skip(f"cannot run {python}: {error}")
    if probe.returncode != 0:
        last = (probe.stderr.strip().splitlines() or ["no message"])[-1]
        pytest.skip(f"{python} cannot import bpy: {last}")
    return python
