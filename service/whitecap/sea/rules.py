"""Which combinations of SeaState settings describe a sea; each message names the fields."""

from typing import TYPE_CHECKING

from .constants import CALM_WIND
from .resolve import wind_shaped

if TYPE_CHECKING:
    from .state import SeaState

_FETCHED = ("jonswap", "tma")


def _exclusive(state: "SeaState") -> list[str]:
    problems = []
    if state.wind_speed is not None and state.beaufort is not None:
        problems.append("give wind_speed or beaufort, not both")
    if state.hs_input is not None and state.douglas is not None:
        problems.append("give hs or douglas, not both")
    return problems


def _unused(state: "SeaState") -> list[str]:
    name, problems = state.spectrum, []
    if name == "table" and state.table is None:
        problems.append("spectrum='table' needs table: (omega rad/s, S m²·s/rad) pairs")
    if name != "table" and state.table is not None:
        problems.append(f"table is only read by spectrum='table', not spectrum={name!r}")
    if name == "tma" and state.depth is None:
        problems.append("spectrum='tma' needs depth (m)")
    if name not in _FETCHED and state.fetch is not None:
        problems.append(f"fetch is only read by spectrum='jonswap' or 'tma', not spectrum={name!r}")
    if name in ("phillips", "table") and state.tp_input is not None:
        problems.append(f"tp is not read by spectrum={name!r}: its peak comes from "
                        + ("wind_speed" if name == "phillips" else "the table"))
    elif state.tp_input is not None and state.target_hs is None:
        problems.append("tp needs a target height: give hs or douglas")
    return problems


def _wind(state: "SeaState") -> list[str]:
    name, height, u = state.spectrum, state.target_hs, state.wind_speed_u10
    if height == 0.0 or not wind_shaped(state):
        return []
    alternative = "" if name == "phillips" else ", or hs (or douglas) and tp"
    if u is None:
        need = "wind_speed or beaufort" + (" and fetch" if name in _FETCHED else "")
        return [f"spectrum={name!r} needs {need}{alternative}"]
    if u < CALM_WIND:
        if height is None:
            return []  # a calm, flat sea
        return [f"wind_speed below {CALM_WIND} m/s is calm and cannot shape a sea of hs/douglas "
                + ("height; raise wind_speed" if name == "phillips" else "height; give tp")]
    if name in _FETCHED and state.fetch is None:
        return [f"spectrum={name!r} from wind needs fetch (m){alternative}"]
    return []


def problems(state: "SeaState") -> list[str]:
    """Every inconsistency, or the first missing input once the settings agree."""
    return _exclusive(state) + _unused(state) or _wind(state)
