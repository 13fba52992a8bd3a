"""The simulation clock every consumer shares: sim time = anchor + rate * (wall time since the anchor),
held at +-T_MAX once it gets there (the engine's range of time)."""

import time
from collections.abc import Callable
from dataclasses import dataclass
from datetime import UTC, datetime

from whitecap.limits import T_MAX


@dataclass(frozen=True)
class ClockState:
    t: float
    paused: bool
    rate: float
    version: int  # bumps on every change, so the compute loop knows the clock jumped


def utc_text(seconds: float) -> str:
    return datetime.fromtimestamp(seconds, UTC).isoformat().replace("+00:00", "Z")


class SimClock:
    mode = "local"

    def __init__(self, t: float = 0.0, rate: float = 1.0, paused: bool = False,
                 wall: Callable[[], float] = time.monotonic) -> None:
        self._wall = wall
        self._anchor_t, self._anchor_wall, self._anchor_utc = t, wall(), time.time()
        self.rate, self.paused, self.version = rate, paused, 0

    def now(self) -> float:
        if self.paused:
            return self._anchor_t
        return min(self._anchor_t + self.rate * (self._wall() - self._anchor_wall), T_MAX)

    def tick(self, counter: int) -> tuple[int, float]:
        """The frame index and t of the live loop's next frame: its own count, the time now."""
        return counter, self.now()

    def tick_at(self, earliest: float) -> float:
        """When (time.monotonic) the live loop's next tick at or after `earliest` should start: then."""
        return earliest

    def epoch(self) -> float:
        """UNIX seconds (UTC) at which t was the anchor's t."""
        return self._anchor_utc

    def describe(self) -> dict:
        """How t is made: t = t0 + rate * (UTC now - epoch) while running."""
        return {"mode": self.mode, "epoch": self.epoch(), "epoch_utc": utc_text(self.epoch()), "t0": self._anchor_t}

    def state(self) -> ClockState:
        return ClockState(self.now(), self.paused, self.rate, self.version)

    def update(self, t: float | None = None, paused: bool | None = None, rate: float | None = None) -> ClockState:
        """Re-anchor at the current time, then apply the changes that were given."""
        current = self.now()
        self._anchor_t, self._anchor_wall = current if t is None else t, self._wall()
        self._anchor_utc = time.time()
        if paused is not None:
            self.paused = paused
        if rate is not None:
            self.rate = rate
        self.version += 1
        return self.state()
