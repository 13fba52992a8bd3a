"""What several test modules share: the error measures of the accuracy tests and the benchmarks'
expectations, `whitecap` run as a child process, and waiting on a condition with a deadline."""

import subprocess
import sys
import time
from collections.abc import Callable
from typing import TypeVar

import numpy as np

T = TypeVar("T")


def whitecap(*args: str, timeout: float = 300) -> subprocess.CompletedProcess:
    """`whitecap ARGS` in a child Python, its output captured as text."""
    return subprocess.run([sys.executable, "-m", "whitecap.cli", *args], capture_output=True, text=True,
                          timeout=timeout)


def wait_until(condition: Callable[[], T], timeout: float, what: str, state: Callable[[], object] | None = None,
               every: float = 0.02) -> T:
    """The first true value of condition() within timeout s (`every` paces the asking only); fails saying
    what it waited for and what state() shows then."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = condition()
        if value:
            return value
        time.sleep(every)
    raise AssertionError(f"{what}: not within {timeout:g} s" + (f": {state()}" if state else ""))


def rms_relative(reference: np.ndarray, value: np.ndarray, scale: float) -> float:
    return float(np.sqrt(np.mean((np.asarray(value, float) - reference) ** 2)) / scale)


def rms_angle_degrees(reference: np.ndarray, value: np.ndarray) -> float:
    """RMS angle between unit vectors, by atan2 so float32 norms do not pollute it."""
    value = np.asarray(value, float)
    sine = np.linalg.norm(np.cross(reference, value), axis=-1)
    cosine = np.sum(reference * value, axis=-1)
    return float(np.degrees(np.sqrt(np.mean(np.arctan2(sine, cosine) ** 2))))
