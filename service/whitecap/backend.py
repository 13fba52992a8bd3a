"""The interface both engines implement: per cascade, fields at t, one foam lattice step, and the
label of what computes them."""

from typing import Protocol

import numpy as np

from whitecap.foam import FoamMix


class Backend(Protocol):
    name: str
    dtype: type

    def compute_frame(self, t: float, cascades: tuple[int, ...], outputs: frozenset[str], mix: FoamMix | None,
                      half: bool = False) -> list[dict[str, np.ndarray]]:
        """The requested outputs of each chosen cascade at time t, in the backend's dtype, or float16 when half.
        Foam, the whole surface's (blended from the history by mix), is carried by cascade 0's tile;
        other cascades' foam tiles are zero."""
        ...

    def accumulate_foam(self, t: float, modes: tuple[int, int]) -> None:
        """One foam history step at time t: accumulator c skips, continues or restarts by modes[c]."""
        ...

    def identity(self) -> str:
        """The one label of the engine's device: everything besides the configuration that decides a
        frame's bits (the device and its driver, or the NumPy build), for people and for config ids."""
        ...

    def close(self) -> None: ...


def opencl_identity(label: str, driver: str) -> str:
    """An OpenCL device's identity: its label (index, name, platform, kind) and its driver version."""
    return f"{label}, driver {driver}"
