"""The bench's foam rows: whitecap coverage against the wind beside Monahan and O'Muircheartaigh's curve
(fully developed seas, the run's grid), and what foam costs a frame."""

import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from whitecap.bench.table import Table, ms
from whitecap.ocean import Ocean
from whitecap.sea import SeaState
from whitecap.settings import OceanSettings
from whitecap.whitecaps import monahan_coverage

WINDS = (3.0, 5.0, 8.0, 10.0, 12.5, 15.0, 20.0, 25.0)  # m/s
QUICK_WINDS = (3.0, 10.0, 20.0)
SETTLE = 100.0  # s: the first measured frame, far past the history's reach
FRAMES = 20  # measured frames per wind, SPACING apart
SPACING = 2.0  # s
COST_FRAMES = 10


@dataclass(frozen=True)
class Coverage:
    wind: float  # U10, m/s
    measured: float  # mean foam over the tile and the frames
    monahan: float
    threshold: float  # the calibrated Jacobian threshold


@dataclass(frozen=True)
class FoamCost:
    outputs: str
    median_ms: float


@dataclass(frozen=True)
class FoamRun:
    grid: str  # "256², 3 cascades, 1000 m"
    coverage: tuple[Coverage, ...]
    costs: tuple[FoamCost, ...]


def measure_foam(settings: OceanSettings, device: str, quick: bool,
                 progress: Callable[[str], None] = lambda line: None) -> FoamRun:
    """Coverage of fully developed seas on the run's grid, and a frame's cost with and without foam."""
    rows = []
    for u10 in QUICK_WINDS if quick else WINDS:
        progress(f"foam coverage, U10 {u10:g} m/s")
        with Ocean.from_settings(SeaState(spectrum="pierson-moskowitz", wind_speed=u10), settings,
                                 device=device) as ocean:
            times = SETTLE + SPACING * np.arange(FRAMES // (4 if quick else 1))
            measured = float(np.mean([ocean.frame(float(t), ("foam",)).foam.mean() for t in times]))
            rows.append(Coverage(u10, measured, monahan_coverage(u10), ocean.plan.foam_threshold))
    grid = f"{settings.size}², {settings.cascades} cascade{'s' * (settings.cascades > 1)}, {settings.patch:g} m"
    return FoamRun(grid, tuple(rows), _costs(settings, device))


def _costs(settings: OceanSettings, device: str) -> tuple[FoamCost, ...]:
    """Median ms of a live frame (1/60 s apart, a history step every 15 frames) per output set."""
    found = []
    for outputs in (("height", "displacement", "normal"), ("height", "displacement", "normal", "foam")):
        with Ocean.from_settings(SeaState(spectrum="pierson-moskowitz", wind_speed=15.0), settings,
                                 device=device) as ocean:
            ocean.frame(SETTLE, outputs)  # warm: builds, calibration, the history's replay
            times = []
            for i in range(1, COST_FRAMES * 15 + 1):
                start = time.perf_counter()
                ocean.frame(SETTLE + i / 60.0, outputs)
                times.append(1e3 * (time.perf_counter() - start))
        found.append(FoamCost(" + ".join(outputs), float(np.median(times))))
    return tuple(found)


def foam_table(run: FoamRun) -> Table:
    rows = tuple((f"{c.wind:g}", f"{100 * c.measured:.3f}", f"{100 * c.monahan:.3f}",
                  f"{c.measured / c.monahan:.2f}" if c.monahan > 0 else "-", f"{c.threshold:.3f}")
                 for c in run.coverage)
    costs = "; ".join(f"{c.outputs}: {ms(c.median_ms)} ms" for c in run.costs)
    return Table(f"Foam: whitecap coverage of fully developed seas, {run.grid}",
                 ("U10 m/s", "coverage %", "Monahan %", "ratio", "threshold J*"), rows,
                 (f"target: coverage within 0.5-2x Monahan and O'Muircheartaigh (1980) for U10 8-25 m/s, "
                  f"at most 0.1 % at 3 m/s; mean foam of {FRAMES} frames {SPACING:g} s apart from t = {SETTLE:g} s",
                  f"a live frame at 60 Hz, median ({run.grid}): {costs}"))


def plot_foam(run: FoamRun, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(figsize=(7, 5), constrained_layout=True)
    winds = np.linspace(2.0, 26.0, 200)
    axes.plot(winds, [100 * monahan_coverage(u) for u in winds], color="black", label="Monahan & O'Muircheartaigh 1980")
    axes.fill_between(winds, [50 * monahan_coverage(u) for u in winds], [200 * monahan_coverage(u) for u in winds],
                      color="grey", alpha=0.2, label="0.5-2x Monahan")
    axes.plot([c.wind for c in run.coverage], [100 * max(c.measured, 1e-6) for c in run.coverage], "o",
              color="tab:blue", label=f"whitecap, {run.grid}")
    axes.set(yscale="log", xlabel="U10, m/s", ylabel="whitecap coverage, %",
             title="Foam against nature: fully developed seas")
    axes.grid(True, which="both", alpha=0.3)
    axes.legend()
    figure.savefig(path, dpi=110)
    plt.close(figure)
    return path
