"""whitecap bench: run time against error for whitecap and its peers, on this machine, in one run.

bench.run times every case of a grid.Grid and compares it with the float64 references (errors);
report, targets and profile turn the results into tables, plot into the PNG, output into the files.
"""

from whitecap.bench.grid import Case, Grid, quick_grid
from whitecap.bench.run import Plan, Result, run

__all__ = ["Case", "Grid", "Plan", "Result", "quick_grid", "run"]
