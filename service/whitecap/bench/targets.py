"""The performance targets, each judged from numbers of the same run: ratios against the peers and
against Blender's own Ocean bake timed beside whitecap's (where bpy runs; else a published timing)."""

from dataclasses import dataclass

from whitecap.bench.grid import WHITECAP
from whitecap.bench.peers import FFTW_THREADS
from whitecap.bench.run import Result
from whitecap.bench.table import Table, error_cell, ms
from whitecap.bench.throughput import Throughput

FFTW_PEER = f"pyfftw complex64 x{FFTW_THREADS}"
# Blender 4.2's Ocean bake, s per frame at 484² on a 2-vCPU Zen 1: the yardstick when bpy cannot run here
FALLBACK_BLENDER_BAKE_S = 0.121
FLOAT32_HEIGHT_ERROR = 1e-6  # of sigma_h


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
         normals: str | None = "finite-difference") -> Result | None:
    for r in results:
        c = r.case
        if (c.implementation, c.device, c.size, c.cascades, c.outputs, c.normals) == (
                implementation, device, size, 1, outputs, normals) and r.timing:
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


def device_targets(results: list[Result], device: str, bake_fps: float | None,
                   blender_fps: float | None = None) -> list[Target]:
    """blender_fps: Blender's bake measured in this run at 484²; None takes the fallback timing."""
    frame = {n: find(results, WHITECAP, device, n) for n in (256, 512, 1024)}
    errors = [r.errors.height for r in results
              if r.case.implementation == WHITECAP and r.case.device == device and r.errors.height is not None]
    worst = max(errors) if errors else None
    blender_fps = blender_fps or 1.0 / FALLBACK_BLENDER_BAKE_S
    bake = Target("bake 512² vs Blender's 484²",
                  "-" if bake_fps is None else f"{bake_fps:.1f} fps = {bake_fps / blender_fps:.1f}× Blender",
                  f"≥ {10 * blender_fps:.1f} fps", None if bake_fps is None else bake_fps >= 10 * blender_fps)
    return [
        _ratio("full frame 512² vs pyFFTW complex64", frame[512], find(results, FFTW_PEER, "cpu", 512), 0.5),
        _time("full frame 256²", frame[256], 1.5),
        _time("full frame 1024²", frame[1024], 25.0),
        _ratio("height-only 512² vs full frame", find(results, WHITECAP, device, 512, "height", None),
               frame[512], 0.4),
        Target("float32 height error, worst row", error_cell(worst), f"≤ {FLOAT32_HEIGHT_ERROR:.0e} σ_h",
               None if worst is None else worst <= FLOAT32_HEIGHT_ERROR),
        bake,
    ]


def targets_table(results: list[Result], devices: tuple[str, ...], bake_fps: float | None,
                  blender: Throughput | None = None) -> Table:
    """blender: this run's Blender row at 484², measured or saying why not; None where the run had none."""
    blender_fps = blender.fps if blender else None
    several = len(devices) > 1
    rows = tuple((f"{t.name} ({device})" if several else t.name, *t.row()[1:]) for device in devices
                 for t in device_targets(results, device, bake_fps, blender_fps))
    note = (f"Blender: {1e3 / blender_fps:.0f} ms per frame at 484², timed in this run (bpy)." if blender_fps
            else f"Blender: {FALLBACK_BLENDER_BAKE_S * 1e3:.0f} ms per frame at 484², Blender 4.2 timed on a "
                 f"2-vCPU Zen 1 (this run: {blender.detail if blender else 'no throughput rows'}).")
    notes = ("full frame = height, displacement, finite-difference normals, Jacobian; one cascade. bake = all "
             "outputs to half-float EXR (zip), 10× Blender's frames/s.", note)
    title = "Targets" + ("" if several else f" on {devices[0]}" if devices else "")
    return Table(title, ("target", "measured", "limit", "verdict"), rows, notes)
