"""Sea-state figures of a configured ocean, for users and for renderers' height bounds."""

import math
from dataclasses import asdict, dataclass

from whitecap.plan import OceanPlan


@dataclass(frozen=True)
class SeaReport:
    hs_spectrum: float  # 4 sqrt(m0) of the continuous spectrum, m
    hs_grid: float  # 4 sigma of the discrete field, m
    m0: float  # m^2
    tp: float | None  # s
    missed_energy: float  # fraction of m0 the grid does not hold (before any target-Hs scaling); < 0: an excess
    expected_max_crest: float  # expected largest elevation in one tile of the largest patch, m
    height_bound: float  # guaranteed max |h| over all x and t, m (sum of amplitudes)
    cascade_hs: tuple[float, ...]  # 4 sigma of each cascade, m

    def as_dict(self) -> dict:
        return asdict(self)


def sea_report(plan: OceanPlan) -> SeaReport:
    sea = plan.sea
    m0 = sea.m0
    sigma = math.sqrt(plan.variance)
    missed = 1.0 - plan.raw_grid_variance / m0 if m0 > 0.0 else 0.0
    return SeaReport(
        hs_spectrum=sea.hs,
        hs_grid=4.0 * sigma,
        m0=m0,
        tp=sea.tp,
        missed_energy=min(missed, 1.0),
        expected_max_crest=sigma * math.sqrt(2.0 * math.log(max(_waves_per_tile(plan), 1.0))) if sigma else 0.0,
        height_bound=sum(c.amplitude_sum for c in plan.cascades),
        cascade_hs=tuple(4.0 * math.sqrt(c.variance) for c in plan.cascades),
    )


def _waves_per_tile(plan: OceanPlan) -> float:
    """Independent crests in one tile: (patch / peak wavelength)^2, at least e (so the log is >= 1)."""
    tp = plan.sea.tp
    if not tp or not math.isfinite(tp):
        return math.e
    peak_k = _peak_wave_number(plan, 2.0 * math.pi / tp)
    return max((plan.settings.patches[0] * peak_k / (2.0 * math.pi)) ** 2, math.e)


def _peak_wave_number(plan: OceanPlan, omega: float) -> float:
    """k with dispersion(k) = omega, by bisection on the sea's own dispersion."""
    lo, hi = 1e-9, 1e6
    for _ in range(200):
        mid = math.sqrt(lo * hi)
        if float(plan.sea.dispersion(mid)) < omega:
            lo = mid
        else:
            hi = mid
    return math.sqrt(lo * hi)
