"""The bench's PNG: run time against resolution error, log-log, one marker per one-cascade configuration
(several cascades have no 2N reference) and the Pareto front (no other configuration is both faster and
more accurate), machine in the footer."""

from collections.abc import Callable
from pathlib import Path

from whitecap.bench.grid import Case, normals_label
from whitecap.bench.machine import Machine
from whitecap.bench.run import Result

MARKERS = {"height": "v", "height+displacement": "^", "frame": "o", "all": "s"}
PANELS: tuple[tuple[str, Callable[[Result], float | None]], ...] = (
    ("RMS height error / σ_h against 2N", lambda r: r.resolution.height),
    ("RMS normal angle error against 2N, degrees", lambda r: r.resolution.normal_deg),
)


def pareto_front(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The points no other point beats in both coordinates (smaller is better), by increasing x."""
    front: list[tuple[float, float]] = []
    for x, y in sorted(points):
        if not front or y < front[-1][1]:
            front.append((x, y))
    return front


def _series(case: Case) -> str:
    normals = "" if case.normals is None else f", {normals_label(case.normals)}"
    device = "" if case.device == "cpu" else f" {case.device}"
    return f"{case.implementation}{device}{normals}"


def _plain_labels(ax) -> None:
    """Ticks as plain numbers; an axis spanning under two decades also labels 2x and 5x (under one, all)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    plain = FuncFormatter(lambda value, _: f"{value:g}")
    for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        axis.set_major_formatter(plain)
        if hi < 10 * lo:
            axis.set_minor_formatter(plain)
        elif hi < 100 * lo:
            axis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))
            axis.set_minor_formatter(plain)
        else:
            axis.set_minor_formatter(NullFormatter())


def plot(results: list[Result], machine: Machine, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, len(PANELS), figsize=(16, 7.5), constrained_layout=True)
    series = sorted({_series(r.case) for r in results if r.timing and r.resolution.height is not None})
    colours = {name: plt.get_cmap("tab20")(i % 20) for i, name in enumerate(series)}
    for ax, (title, error_of) in zip(axes, PANELS):
        points = []
        for r in results:
            error = error_of(r)
            if r.timing is None or error is None or error <= 0.0:
                continue
            x = r.timing.median_ms
            points.append((x, error))
            ax.scatter(x, error, marker=MARKERS[r.case.outputs], color=colours[_series(r.case)], s=32)
            ax.annotate(str(r.case.size), (x, error), fontsize=6, xytext=(3, 2), textcoords="offset points")
        front = pareto_front(points)
        if front:
            xs, ys = zip(*front)
            ax.step(xs, ys, where="post", color="black", linewidth=1.0, label="Pareto front")
        ax.set(xscale="log", yscale="log", xlabel="median ms per frame", ylabel=title, title=title)
        ax.grid(True, which="both", alpha=0.3)
        _plain_labels(ax)
    handles = [plt.Line2D([], [], color=colours[n], marker="o", linestyle="", label=n) for n in series]
    handles += [plt.Line2D([], [], color="grey", marker=m, linestyle="", label=o) for o, m in MARKERS.items()]
    handles.append(plt.Line2D([], [], color="black", label="Pareto front"))
    figure.legend(handles=handles, fontsize=7, loc="outside right upper")
    figure.suptitle("whitecap bench: run time against resolution error, one cascade (numbers by the markers: N)")
    figure.text(0.01, 0.0, "  |  ".join(machine.lines()), fontsize=7, va="bottom", wrap=True)
    figure.get_layout_engine().set(rect=(0, 0.04, 1, 0.96))
    figure.savefig(path, dpi=110, metadata={"Description": "\n".join(machine.lines())})
    plt.close(figure)
    return path
