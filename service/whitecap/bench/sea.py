"""The sea and ocean of a bench run in words, as a user would say them: "JONSWAP, U10 10 m/s, fetch 100 km"."""

from whitecap.config import OceanConfig
from whitecap.sea.state import SeaState

SPECTRA = {"phillips": "Phillips", "pierson-moskowitz": "Pierson–Moskowitz", "jonswap": "JONSWAP", "tma": "TMA",
           "table": "tabulated spectrum"}
GAMMA = SeaState.model_fields["gamma"].default
SPREADING = SeaState.model_fields["spreading"].default


def _number(value: float) -> str:
    """Three significant figures, whole numbers from 100 up."""
    return f"{value:.0f}" if abs(value) >= 100 else f"{value:.3g}"


def _distance(metres: float) -> str:
    return f"{_number(metres / 1000)} km" if metres >= 1000 else f"{_number(metres)} m"


def describe_sea(sea: SeaState) -> str:
    """What was asked for, then the sea's own Hs and Tp."""
    words = [SPECTRA[sea.spectrum]]
    if sea.beaufort is not None:
        words.append(f"Beaufort {_number(sea.beaufort)} (U10 {_number(sea.wind_speed_u10)} m/s)")
    elif sea.wind_speed is not None:
        words.append(f"U10 {_number(sea.wind_speed)} m/s")
    if sea.wind_direction:
        words.append(f"wind towards {_number(sea.wind_direction)}°")
    if sea.fetch is not None:
        words.append(f"fetch {_distance(sea.fetch)}")
    if sea.douglas is not None:
        words.append(f"Douglas {sea.douglas}")
    elif sea.hs_input is not None:
        words.append(f"Hs {_number(sea.hs_input)} m asked")
    if sea.tp_input is not None:
        words.append(f"Tp {_number(sea.tp_input)} s asked")
    if sea.spectrum in ("jonswap", "tma") and sea.gamma != GAMMA:
        words.append(f"γ {_number(sea.gamma)}")
    words.append(f"depth {_distance(sea.depth)}" if sea.depth is not None else "deep water")
    if sea.spreading != SPREADING:
        words.append(f"{sea.spreading} spreading")
    if sea.swell:
        words.append(f"swell {_number(sea.swell)}")
    return ", ".join(words) + f" (Hs {_number(sea.hs)} m, Tp {_number(sea.tp)} s)"


def describe_run(config: OceanConfig, t: float) -> str:
    ocean = config.ocean
    return (f"{describe_sea(config.sea)}; patch {_number(ocean.patch)} m, chop {_number(ocean.chop)}, "
            f"seed {ocean.seed}, frame at t = {_number(t)} s")
