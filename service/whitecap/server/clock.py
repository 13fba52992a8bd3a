"""The simulation clock every consumer shares: sim time = anchor + rate * (wall time since the anchor),
held at +-T_MAX once it gets there (the engine's range of time)."""

import time
from collections.abc import Callable
from dataclasses import dataclass

from whitecap.limits import T_MAX


@dataclass(frozen=True)
class ClockState:
    t: float
    paused: bool
    rate: float
    version: int  # bumps on every change, so the compute loop knows the clock jumped


class SimClock:
    def __init__(self, t: float = 0.0, rate: float = 1.0, paused: bool = False,
                 wall: Callable[[], float] = time.monotonic) -> None:
        self._wall = wall
        self._anchor_t, self._anchor_wall = t, wall()
        self.rate, self.paused, self.version = rate, paused, 0

    def now(self) -> float:
        if self.paused:
            return self._anchor_t
        return min(self._anchor_t + self.rate * (self._wall() - self._anchor_wall), T_MAX)

    def state(self) -> ClockState:
        return ClockState(self.now(), self.paused, self.rate, self.version)

    def update(self, t: float | None = None, paused: bool | None = None, rate: float | None = None) -> ClockState:
        """Re-anchor at the current time, then apply the changes that were given."""
        current = self.now()
        self._anchor_t, self._anchor_wall = current if t is None else t, self._wall()
        if paused is not None:
            self.paused = paused
        if rate is not None:
            self.rate = rate
        self.version += 1
        return self.state()
