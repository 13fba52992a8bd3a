"""The full grid as one table (bench.md): every case's time, launches and errors, with notes for the rows it has."""

from whitecap.bench.grid import normals_label
from whitecap.bench.run import Result
from whitecap.bench.table import Table, error_cell, ms

RESULT_HEADERS = (
    "implementation", "device", "N", "casc", "outputs", "normals", "ms/frame", "±95%", "min–max", "n", "launches",
    "dh/σ @N", "normal° @N", "max|dJ| @N", "dh/σ @2N", "normal° @2N", "max|dJ| @2N",
)


def result_row(r: Result) -> tuple[str, ...]:
    c, t = r.case, r.timing
    timing = (ms(t.median_ms), f"{t.spread:.0%}", f"{ms(t.min_ms)}–{ms(t.max_ms)}", str(t.repeats)) if t else (
        r.note, "", "", "")
    launches = "-" if r.launches is None else f"{r.launches:.1f}"
    return (
        c.implementation, c.device, str(c.size), str(c.cascades), c.outputs,
        normals_label(c.normals),
        *timing, launches, *(error_cell(v) for v in r.errors.values()), *(error_cell(v) for v in r.resolution.values()),
    )


TIMING_NOTE = ("ms/frame: median wall time of Ocean.frame (arrays on the host), warm-up excluded; n timed frames,"
               " t stepping by 1/60 s; ±95%: half the median's distribution-free 95% interval, relative.")
SAME_N_NOTE = "@N: against the float64 reference at the same N and normals method (worst cascade)."
RESOLUTION_NOTE = ("@2N: resolution error, against the float64 spectral reference at 2N at the N grid's points (same"
                   " seed: the 2N grid holds the N grid's modes plus finer ones).")
CASCADES_NOTE = "Several cascades have no @2N error: their band split moves with N."
FRAME_NOTE = "frame = height, displacement, normal, jacobian; peers compute it the plain way with fd normals."
ALL_NOTE = "all = frame + foam."


def result_notes(results: list[Result]) -> tuple[str, ...]:
    """The notes that speak of rows the table has."""
    outputs = {r.case.outputs for r in results}
    return (TIMING_NOTE, SAME_N_NOTE, RESOLUTION_NOTE,
            *((CASCADES_NOTE,) if any(r.case.cascades > 1 for r in results) else ()),
            *((FRAME_NOTE,) if "frame" in outputs else ()),
            *((ALL_NOTE,) if "all" in outputs else ()))


def results_table(results: list[Result]) -> Table:
    return Table("Every configuration: run time against error", RESULT_HEADERS,
                 tuple(result_row(r) for r in results), result_notes(results))
