"""The performance targets, each judged from numbers of the same run: ratios against the peers and
against Blender's own Ocean bake timed beside whitecap's (where bpy runs), and the bake against its bounds."""

from dataclasses import dataclass

from whitecap.bench.grid import WHITECAP
from whitecap.bench.peers import FFTW_THREADS
from whitecap.bench.run import Result
from whitecap.bench.table import Table, error_cell, ms
from whitecap.bench.throughput import Throughput

FFTW_PEER = f"pyfftw complex64 x{FFTW_THREADS}"
FLOAT32_HEIGHT_ERROR = 1e-6  # of sigma_h
FRAME_LIMITS_MS = {512: 2.0, 1024: 9.0, 2048: 45.0}  # the full frame at one cascade
THREE_CASCADES_RATIO = 2.6  # the full frame of three cascades at 512², against one


@dataclass(frozen=True)
class Target:
    name: str
    measured: str
    limit: str
    met: bool | None  # None: this run did not measure it

    def row(self) -> tuple[str, ...]:
        verdict = {True: "met", False: "missed", None: "not measured"}[self.met]
        return self.name, self.measured, self.limit, verdict


def find(results: list[Result], implementation: str, device: str, size: int, outputs: str = "frame",
         normals: str | None = "finite-difference", cascades: int = 1) -> Result | None:
    for r in results:
        c = r.case
        if (c.implementation, c.device, c.size, c.cascades, c.outputs, c.normals) == (
                implementation, device, size, cascades, outputs, normals) and r.timing:
            return r
    return None


def _ratio(name: str, numerator: Result | None, denominator: Result | None, limit: float) -> Target:
    if not (numerator and denominator and numerator.timing and denominator.timing):
        return Target(name, "-", f"≤ {limit}×", None)
    ratio = numerator.timing.median_ms / denominator.timing.median_ms
    measured = f"{ratio:.2f}× ({ms(numerator.timing.median_ms)} / {ms(denominator.timing.median_ms)} ms)"
    return Target(name, measured, f"≤ {limit}×", ratio <= limit)


def _time(name: str, result: Result | None, limit_ms: float) -> Target:
    if not (result and result.timing):
        return Target(name, "-", f"≤ {limit_ms} ms", None)
    return Target(name, f"{ms(result.timing.median_ms)} ms", f"≤ {limit_ms} ms", result.timing.median_ms <= limit_ms)


def _frame_time(name: str, result: Result | None, limit_ms: float) -> Target:
    """A frame's time with its float32 height error beside: both are the target."""
    target = _time(name, result, limit_ms)
    error = result.errors.height if result else None
    if error is None:
        return target
    met = None if target.met is None else target.met and error <= FLOAT32_HEIGHT_ERROR
    return Target(name, f"{target.measured}, error {error_cell(error)} σ_h", target.limit, met)


def device_targets(results: list[Result], device: str) -> list[Target]:
    frame = {n: find(results, WHITECAP, device, n) for n in FRAME_LIMITS_MS}
    errors = [r.errors.height for r in results
              if r.case.implementation == WHITECAP and r.case.device == device and r.errors.height is not None]
    worst = max(errors) if errors else None
    return [
        _ratio("full frame 512² vs pyFFTW complex64", frame[512], find(results, FFTW_PEER, "cpu", 512), 0.5),
        *(_frame_time(f"full frame {n}²", frame[n], limit) for n, limit in FRAME_LIMITS_MS.items()),
        _ratio("full frame 512², three cascades vs one", find(results, WHITECAP, device, 512, cascades=3),
               frame[512], THREE_CASCADES_RATIO),
        _ratio("height-only 512² vs full frame", find(results, WHITECAP, device, 512, "height", None),
               frame[512], 0.4),
        Target("float32 height error, worst row", error_cell(worst), f"≤ {FLOAT32_HEIGHT_ERROR:.0e} σ_h",
               None if worst is None else worst <= FLOAT32_HEIGHT_ERROR),
    ]


def targets_table(results: list[Result], devices: tuple[str, ...], throughput: tuple[Throughput, ...] = ()) -> Table:
    """throughput: this run's throughput rows, which the bake targets compare (bench.bake)."""
    from whitecap.bench.bake import bake_targets, blender_note

    several = len(devices) > 1
    rows = tuple((f"{t.name} ({device})" if several else t.name, *t.row()[1:]) for device in devices
                 for t in [*device_targets(results, device), *bake_targets(throughput, device)])
    notes = ("full frame = height, displacement, finite-difference normals, Jacobian; one cascade unless named, "
             "its float32 height error beside its time. bake = `whitecap bake`, all outputs to half-float EXR.",
             blender_note(throughput))
    title = "Targets" + ("" if several else f" on {devices[0]}" if devices else "")
    return Table(title, ("target", "measured", "limit", "verdict"), rows, notes)
