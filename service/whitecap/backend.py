"""The interface both engines implement: per cascade, fields at t and one foam lattice step."""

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

    def close(self) -> None: ...
