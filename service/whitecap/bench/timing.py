"""Wall-clock timing that survives a noisy, shared machine: warm-up excluded, median with its
distribution-free confidence interval, repeats until the median is stable or the budget is spent."""

import math
import os
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

CPU_TICK_S = 1.0 / os.sysconf("SC_CLK_TCK")  # the step of a process's CPU time as /proc (and psutil) read it
MIN_CPU_TICKS = 10  # a CPU window of fewer ticks is off by over 10 %


@dataclass(frozen=True)
class Budget:
    warmup: int = 2  # calls before timing (builds, uploads, foam history); fewer if they outlast max_seconds
    min_repeats: int = 5
    floor_repeats: int = 3  # a frame so slow that max_seconds passes first still gets this many
    max_repeats: int = 500
    seconds: float = 1.0  # time at least this long ...
    max_seconds: float = 4.0  # ... and keep going up to this while the median is unstable
    tolerance: float = 0.05  # stable: the 95 % interval of the median within ±5 % of it


QUICK = Budget(warmup=1, min_repeats=5, seconds=0.25, max_seconds=0.8)
FULL = Budget()


@dataclass(frozen=True)
class Timing:
    samples: tuple[float, ...]  # seconds per call, in order

    @property
    def repeats(self) -> int:
        return len(self.samples)

    @property
    def median_ms(self) -> float:
        return statistics.median(self.samples) * 1e3

    @property
    def min_ms(self) -> float:
        return min(self.samples) * 1e3

    @property
    def max_ms(self) -> float:
        return max(self.samples) * 1e3

    @property
    def spread(self) -> float:
        """Half the median's 95 % interval, relative to the median."""
        lo, hi = median_interval(self.samples)
        return (hi - lo) / 2.0 / statistics.median(self.samples)

    @property
    def stable(self) -> bool:
        return self.spread <= FULL.tolerance


def median_interval(samples: tuple[float, ...] | list[float]) -> tuple[float, float]:
    """~95 % confidence interval of the median from order statistics (ranks n/2 ± 0.98 √n)."""
    ordered = sorted(samples)
    n = len(ordered)
    half = 0.98 * math.sqrt(n)
    lo = max(0, math.floor(n / 2 - half))
    hi = min(n - 1, math.ceil(n / 2 + half) - 1)
    return ordered[lo], ordered[hi]


def is_stable(samples: tuple[float, ...] | list[float], tolerance: float) -> bool:
    return Timing(tuple(samples)).spread <= tolerance


def measure(call: Callable[[int], object], budget: Budget, started: Callable[[], object] | None = None) -> Timing:
    """Times call(i) for i = 0, 1, ... (each call a fresh frame index) within the budget;
    started() runs once between the warm-up and the timed calls."""
    start = time.perf_counter()
    i = 0
    while i < budget.warmup and (i == 0 or time.perf_counter() - start < budget.max_seconds):
        call(i)
        i += 1
    if started is not None:
        started()
    samples: list[float] = []
    start = time.perf_counter()
    while len(samples) < budget.max_repeats:
        t0 = time.perf_counter()
        call(i)
        samples.append(time.perf_counter() - t0)
        i += 1
        if _done(samples, time.perf_counter() - start, budget):
            break
    return Timing(tuple(samples))


def _done(samples: list[float], spent: float, budget: Budget) -> bool:
    if len(samples) >= budget.floor_repeats and spent >= budget.max_seconds:
        return True
    return len(samples) >= budget.min_repeats and spent >= budget.seconds and is_stable(samples, budget.tolerance)


def files_rate(stamps_ns: Sequence[int]) -> float | None:
    """Frames/s from the write times of a run's files, in order; None from fewer than three or no time between."""
    if len(stamps_ns) < 3 or stamps_ns[-1] <= stamps_ns[0]:
        return None
    return (len(stamps_ns) - 1) / ((stamps_ns[-1] - stamps_ns[0]) * 1e-9)


def cpu_per_frame_ms(seen: Sequence[Sequence[float]], resolution_s: float = CPU_TICK_S) -> float | None:
    """From (frames finished, process CPU s) at each poll that saw a new frame, the CPU between the first
    poll and the last per frame finished between them; None without two polls that far apart, or where
    the CPU between them is under MIN_CPU_TICKS of the clock's resolution (the kernel counts a process's
    CPU in clock ticks, so a short window reads 0 or one tick whatever it cost)."""
    if len(seen) < 2 or seen[-1][0] <= seen[0][0]:
        return None
    cpu_s = seen[-1][1] - seen[0][1]
    if cpu_s < MIN_CPU_TICKS * resolution_s:
        return None
    return 1e3 * cpu_s / (seen[-1][0] - seen[0][0])
