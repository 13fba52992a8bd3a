"""How big the stress suites run: WHITECAP_STRESS_SCALE=1 (default) is CI-sized; 10 is the full run."""

import os


def stress_scale() -> float:
    value = os.environ.get("WHITECAP_STRESS_SCALE", "1")
    try:
        scale = float(value)
    except ValueError:
        raise ValueError(f"WHITECAP_STRESS_SCALE must be a positive number, got {value!r}") from None
    if not scale > 0:
        raise ValueError(f"WHITECAP_STRESS_SCALE must be a positive number, got {value!r}")
    return scale


def scaled(count: int) -> int:
    return max(1, round(count * stress_scale()))
