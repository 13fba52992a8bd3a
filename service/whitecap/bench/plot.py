"""The bench's PNG, two panels. How fast, against whom: median ms of a one-cascade full frame against
N, one line per implementation. How accurate: each implementation's height error against the float64
reference at the same N. The grid's own error against 2N, which every implementation shares, is named
once under the left panel. Machine and sea in the footer."""

from pathlib import Path

from whitecap.bench.machine import Machine
from whitecap.bench.run import Result
from whitecap.bench.summary import HEIGHT_ONLY_LABEL as HEIGHT_ONLY, summary_rows


def plot(results: list[Result], machine: Machine, sea: str, path: Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    rows = summary_rows(results)
    figure, (speed, accuracy) = plt.subplots(1, 2, figsize=(14, 6.5), width_ratios=(3, 2), constrained_layout=True)
    full = [name for name in rows if not name.endswith(HEIGHT_ONLY)]
    colours = {name: plt.get_cmap("tab10")(i % 10) for i, name in enumerate(full)}
    colours.update({name: colours.get(name.removesuffix(HEIGHT_ONLY), "black") for name in rows if name not in full})
    sizes = sorted({n for by_size in rows.values() for n in by_size})
    for name, by_size in rows.items():
        timed = [(n, r.timing.median_ms) for n, r in sorted(by_size.items()) if r.timing]
        if timed:
            ns, times = zip(*timed)
            style = "--" if name.endswith(HEIGHT_ONLY) else "-"
            speed.plot(ns, times, style, marker="o", color=colours[name], label=name, linewidth=2 if
                       name.startswith("whitecap") else 1.2)
    speed.set(xscale="log", yscale="log", xlabel="N (samples per side)", ylabel="median ms per frame",
              title="How fast: one cascade, full frame (height only dashed)")
    speed.set_xticks(sizes, [f"{n}²" for n in sizes])
    speed.xaxis.set_minor_formatter(NullFormatter())
    speed.yaxis.set_major_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    speed.yaxis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))
    speed.yaxis.set_minor_formatter(FuncFormatter(lambda value, _: f"{value:g}"))
    speed.grid(True, which="both", alpha=0.3)
    speed.legend(fontsize=8, loc="upper left")

    names, errors = [], []
    for name in full:
        worst = [r.errors.height for r in rows[name].values() if r.errors.height]
        if worst:
            names.append(name)
            errors.append(max(worst))
    accuracy.barh(names, errors, color=[colours[n] for n in names])
    for y, error in enumerate(errors):
        accuracy.annotate(f"{error:.1e}", (error, y), xytext=(4, 0), textcoords="offset points", va="center",
                          fontsize=8)
    accuracy.set(xscale="log", xlabel="RMS height error / σ_h,\nagainst float64 at the same N (worst N)",
                 title="How accurate: rounding against float64")
    if errors:
        accuracy.set_xlim(min(errors) / 10, max(errors) * 30)  # room for the labels
    accuracy.invert_yaxis()
    accuracy.grid(True, axis="x", alpha=0.3)
    accuracy.tick_params(axis="y", labelsize=8)
    resolution = [f"{n}²: {r.resolution.height:.2g} σ_h" for n in sizes
                  for r in [next((b[n] for b in rows.values() if n in b and b[n].resolution.height), None)] if r]
    if resolution:
        speed.annotate("the grid's own error against 2N, shared by every row: " + ", ".join(resolution),
                       (0.0, -0.14), xycoords="axes fraction", fontsize=8)
    figure.suptitle("whitecap bench: how fast, how accurate, against whom")
    figure.text(0.01, 0.0, f"sea: {sea}\n" + "  |  ".join(machine.lines()), fontsize=7, va="bottom", wrap=True)
    figure.get_layout_engine().set(rect=(0, 0.06, 1, 0.94))
    figure.savefig(path, dpi=110, metadata={"Description": "\n".join([*machine.lines(), f"sea: {sea}"])})
    plt.close(figure)
    return path
