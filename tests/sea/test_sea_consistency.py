"""∫∫Ψ d²k = m0 = ∫S dω for every spectrum × spreading: the directional spectrum, the frequency
spectrum and the closed-form/quadrature m0 all describe one sea."""

import numpy as np
import pytest

from whitecap.sea import SeaState

SPECTRA = {
    "phillips": dict(spectrum="phillips", wind_speed=9.0, small_wave_cutoff=0.02),
    "pierson-moskowitz": dict(spectrum="pierson-moskowitz", wind_speed=11.0, depth=30.0),
    "jonswap": dict(spectrum="jonswap", wind_speed=10.0, fetch=1e5, capillary=True),
    "jonswap-hs-tp": dict(spectrum="jonswap", hs=2.0, tp=7.0, gamma=6.0),
    "tma": dict(spectrum="tma", wind_speed=14.0, fetch=4e4, depth=4.0),
    "table": dict(spectrum="table", table=[(0.4, 0.0), (0.7, 2.0), (1.1, 0.8), (3.0, 0.0)], hs=1.5),
}
SPREADINGS = ["cos2", "cos2-symmetric", "donelan-banner", "hasselmann", "mitsuyasu"]


@pytest.mark.parametrize("spreading", SPREADINGS)
@pytest.mark.parametrize("name", SPECTRA)
@pytest.mark.parametrize("swell", [0.0, 0.6])
def test_directional_integral_is_m0(polar, name, spreading, swell):
    sea = SeaState(**SPECTRA[name], spreading=spreading, swell=swell, wind_direction=37.0)
    assert polar(sea) == pytest.approx(sea.m0, rel=1e-3)


@pytest.mark.parametrize("name", SPECTRA)
def test_frequency_spectrum_integrates_to_m0(name):
    sea = SeaState(**SPECTRA[name])
    w = np.geomspace(0.01, 1e3, 400_001) * sea.peak_omega
    assert float(np.trapezoid(sea.omega_spectrum(w), w)) == pytest.approx(sea.m0, rel=1e-4)
    assert sea.hs == pytest.approx(4.0 * np.sqrt(sea.m0), rel=1e-15)
