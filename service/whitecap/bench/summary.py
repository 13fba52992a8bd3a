"""The terminal's answer at a glance: each implementation's full frame at each N (how fast), its height
error against the float64 reference (how accurate), beside the peers (against whom). The full grid is
in bench.md and bench.json."""

from whitecap.bench.grid import WHITECAP, Case
from whitecap.bench.run import Result
from whitecap.bench.table import Table, error_cell, ms

FULL_FRAME = ("frame", "finite-difference")  # what the peers compute, so every row compares like with like
HEIGHT_ONLY = ("height", None)
HEIGHT_ONLY_LABEL = ", height only"


def _row_name(case: Case, several_devices: bool) -> str:
    device = f" {case.device}" if several_devices and case.device != "cpu" else ""
    return case.implementation + device + (HEIGHT_ONLY_LABEL if case.outputs == "height" else "")


def summary_rows(results: list[Result]) -> dict[str, dict[int, Result]]:
    """Name -> N -> result, one-cascade full frames of every implementation and whitecap's height only."""
    several = len({r.case.device for r in results if r.case.device != "cpu"}) > 1
    rows: dict[str, dict[int, Result]] = {}
    for r in results:
        c = r.case
        wanted = (c.outputs, c.normals) == FULL_FRAME or (c.implementation == WHITECAP and (c.outputs, c.normals)
                                                            == HEIGHT_ONLY)
        if c.cascades == 1 and wanted:
            rows.setdefault(_row_name(c, several), {})[c.size] = r
    # whitecap's full frame first (the yardstick of the ratio column), its height-only frame next
    first = [name for name in (WHITECAP, WHITECAP + HEIGHT_ONLY_LABEL) if name in rows]
    return {name: rows[name] for name in [*first, *(n for n in rows if n not in first)]}


def _time(r: Result | None) -> str:
    if r is None:
        return ""
    return ms(r.timing.median_ms) if r.timing else "failed"


def summary_table(results: list[Result]) -> Table:
    rows = summary_rows(results)
    sizes = sorted({n for by_size in rows.values() for n in by_size})
    if not sizes:
        return Table("Full frame, one cascade: median ms per frame", ("implementation",), (), ("no full frame ran",))
    top = sizes[-1]
    whitecap = next((r for r in results if r.case.implementation == WHITECAP and r.case.size == top
                     and r.case.cascades == 1 and (r.case.outputs, r.case.normals) == FULL_FRAME), None)
    body = []
    for name, by_size in rows.items():
        r = by_size.get(top)
        ratio = (f"{r.timing.median_ms / whitecap.timing.median_ms:.2g}×"
                 if r and r.timing and whitecap and whitecap.timing else "-")
        errors = [x.errors.height for x in by_size.values() if x.errors.height is not None]
        body.append((name, *(_time(by_size.get(n)) for n in sizes), ratio, error_cell(max(errors) if errors else None)))
    resolution = "; ".join(_resolution(rows, n) for n in sizes)
    notes = (
        "ms: median wall time of one frame with its arrays on the host; the full frame is height, displacement,"
        " finite-difference normals and Jacobian.",
        f"× whitecap: time at {top}² over whitecap's; error: RMS height difference from the float64 reference"
        " at the same N, in σ_h (worst N).",
        f"Every implementation shares the error of the grid itself, against 2N: {resolution}.",
    )
    headers = ("implementation", *(f"{n}²" for n in sizes), "× whitecap", "error")
    return Table("Full frame, one cascade: median ms per frame", headers, tuple(body), notes)


def _resolution(rows: dict[str, dict[int, Result]], size: int) -> str:
    for by_size in rows.values():
        r = by_size.get(size)
        if r and r.resolution.height is not None:
            normal = f", normals {r.resolution.normal_deg:.2g}°" if r.resolution.normal_deg is not None else ""
            return f"{size}² {error_cell(r.resolution.height)} σ_h{normal}"
    return f"{size}² -"
