"""The bench's foam rows: coverage against Monahan on the run's grid, the cost of foam, the plot."""

from whitecap.bench.foam import QUICK_WINDS, foam_table, measure_foam, plot_foam
from whitecap.settings import OceanSettings
from whitecap.whitecaps import monahan_coverage


def test_foam_rows_measure_coverage_beside_monahan(device, tmp_path):
    run = measure_foam(OceanSettings(size=64, patch=400.0), device, quick=True)
    assert [c.wind for c in run.coverage] == list(QUICK_WINDS)
    assert all(c.monahan == monahan_coverage(c.wind) for c in run.coverage)
    assert run.coverage[-1].measured > run.coverage[0].measured > 0.0
    assert all(cost.median_ms > 0.0 for cost in run.costs) and run.costs[-1].outputs.endswith("foam")
    table = foam_table(run)
    assert len(table.rows) == len(QUICK_WINDS) and "Monahan" in table.terminal()
    png = plot_foam(run, tmp_path / "foam.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
