"""What several test modules share: the error measures of the accuracy tests and the benchmarks'
expectations, and `whitecap` run as a child process."""

import subprocess
import sys

import numpy as np


def whitecap(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    """`whitecap ARGS` in a child Python, its output captured as text."""
    return subprocess.run([sys.executable, "-m", "whitecap.cli", *args], capture_output=True, text=True, timeout=timeout)


def rms_relative(reference: np.ndarray, value: np.ndarray, scale: float) -> float:
    return float(np.sqrt(np.mean((np.asarray(value, float) - reference) ** 2)) / scale)


def rms_angle_degrees(reference: np.ndarray, value: np.ndarray) -> float:
    """RMS angle between unit vectors, by atan2 so float32 norms do not pollute it."""
    value = np.asarray(value, float)
    sine = np.linalg.norm(np.cross(reference, value), axis=-1)
    cosine = np.sum(reference * value, axis=-1)
    return float(np.degrees(np.sqrt(np.mean(np.arctan2(sine, cosine) ** 2))))
