"""The performance targets, each judged from numbers of the same run: ratios against the peers and
against Blender's own Ocean bake timed beside whitecap's (where bpy runs), and the bake against its bounds."""

from dataclasses import dataclass

from whitecap.bench.grid import WHITECAP
from whitecap.bench.latency import Latency
from whitecap.bench.peers import FFTW_THREADS
from whitecap.bench.run import Result
from whitecap.bench.table import Table, error_cell, ms
from whitecap.bench.throughput import Throughput

FFTW_PEER = f"pyfftw complex64 x{FFTW_THREADS}"
FLOAT32_HEIGHT_ERROR = 1e-6  # of sigma_h
FRAME_LIMITS_MS = {512: 2.0, 1024: 9.0, 2048: 45.0}  # the full frame at one cascade
THREE_CASCADES_RATIO = 2.6  # the full frame of three cascades at 512², against one
DISPLAYS = 8  # stream subscriber processes the fan-out targets are judged at
DISPLAY_FPS = 30.0  # each, or the loopback socket's bound beside it where that is lower
LATENCY_TICKS = 2.0  # frame latency p50
SEA_CHANGE_MS = 1000.0  # p50, a sea change until every follower serves it
POINT_QUERY_MS = 5.0  # p50, 1 000 points per request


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


def _following(displays: tuple[Latency, ...], device: str, prefix: str) -> list[Latency]:
    return [d for d in displays if d.device == device and d.what.startswith(prefix) and d.seconds]


def _p50_target(name: str, rows: list[Latency], limit_ms: float) -> Target:
    """The slowest p50 of its rows, with a follower's answer against the leader's."""
    limit = f"≤ {ms(limit_ms)} ms" if limit_ms < 1000 else f"≤ {limit_ms / 1000:g} s"
    if not rows:
        return Target(name, "-", limit, None)
    slowest = max(r.p50_ms or 0.0 for r in rows)
    agree = [r.agrees for r in rows if r.agrees is not None]
    same = "" if not agree else ", same bytes" if all(agree) else ", OTHER bytes"
    return Target(name, f"{ms(slowest)} ms{same}", limit, slowest <= limit_ms and all(agree))


def display_targets(throughput: tuple[Throughput, ...], displays: tuple[Latency, ...], device: str) -> list[Target]:
    """The several displays': the stream to 8 subscriber processes against the loopback socket's bound
    measured after it, its frame latency, a sea change through the followers, point queries."""
    from whitecap.bench.displays import POINTS, SIZE

    at = next((i for i, r in enumerate(throughput) if r.device == device
               and r.what.startswith(f"stream {SIZE}², {DISPLAYS} subscriber processes")), None)
    stream = None if at is None else throughput[at]
    bound = next((r.fps for r in throughput[(at or 0) + 1:]
                  if r.what.startswith(f"loopback socket, {DISPLAYS} reader processes")), None)
    name, limit = f"stream {SIZE}² to {DISPLAYS} subscribers, frames/s", f"≥ {DISPLAY_FPS:g} or bound"
    if stream is None or stream.fps is None:
        rate = Target(name, "-", limit, None)
    else:
        floor = DISPLAY_FPS if bound is None else min(DISPLAY_FPS, bound)
        rate = Target(name, f"{stream.fps:.1f}" + ("" if bound is None else f" (bound {bound:.1f})"), limit,
                      stream.fps >= floor)
    ticks = None if stream is None else stream.latency_ticks
    latency = Target(f"frame latency p50, {DISPLAYS} subscribers", "-" if ticks is None else f"{ticks:.1f} ticks",
                     f"≤ {LATENCY_TICKS:g} ticks", None if ticks is None else ticks <= LATENCY_TICKS)
    queries = {who: _following(displays, device, f"point query, {POINTS} points, {who}, a repeated t")
               for who in ("leader", "follower")}
    return [rate, latency,
            _p50_target("sea change at every follower, p50", _following(displays, device, "sea change"),
                        SEA_CHANGE_MS),
            *(_p50_target(f"{POINTS}-point query, {who}, p50", rows, POINT_QUERY_MS) for who, rows in queries.items())]


def targets_table(results: list[Result], devices: tuple[str, ...], throughput: tuple[Throughput, ...] = (),
                  displays: tuple[Latency, ...] = ()) -> Table:
    """throughput: this run's throughput rows, which the bake and stream targets compare (bench.bake);
    displays: its leader's and followers' latencies."""
    from whitecap.bench.bake import bake_targets, blender_note, ceiling_note

    several = len(devices) > 1
    rows = tuple((f"{t.name} ({device})" if several else t.name, *t.row()[1:]) for device in devices
                 for t in [*device_targets(results, device), *bake_targets(throughput, device),
                           *display_targets(throughput, displays, device)])
    notes = ("full frame = height, displacement, finite-difference normals, Jacobian; one cascade unless named, "
             "its float32 height error beside its time. bake = `whitecap bake`, all outputs to half-float EXR.",
             blender_note(throughput),
             *filter(None, (ceiling_note(throughput, device) for device in devices)),
             "stream: its slowest subscriber process; bound: the loopback socket's for as many readers, measured "
             "beside it. sea change: until every follower serves it. point query: at a repeated t, its frame "
             "cached, a follower's answer compared with the leader's (now, which may wait for the next tick's "
             "frame, is in the latency table).")
    title = "Targets" + ("" if several else f" on {devices[0]}" if devices else "")
    return Table(title, ("target", "measured", "limit", "verdict"), rows, notes)
