"""The wall clock: sim time from UTC, t = t0 + rate * (UTC now - epoch), so services on hosts whose
clocks are synchronised (NTP, PTP) agree on t and on the frame index without talking to each other.
Its live frames lie on the grid of --fps: frame = floor(t * fps), t = frame / fps."""

import argparse
import math
import time
from collections.abc import Callable
from datetime import UTC, datetime
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from whitecap.config import ConfigError, describe_validation_error
from whitecap.limits import T_MAX, time_in_range, time_range_text
from whitecap.server.clock import SimClock, utc_text

ClockMode = Literal["local", "wall"]


class ClockOptions(BaseModel):
    """`whitecap serve --clock wall --epoch E [--clock-t0 T] [--clock-rate R]`."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    mode: ClockMode = "local"
    epoch: float | None = Field(None, allow_inf_nan=False, description="UNIX seconds (UTC) at which t = t0")
    t0: float = Field(0.0, ge=-T_MAX, le=T_MAX, allow_inf_nan=False, description="sim time at the epoch, s")
    rate: float = Field(1.0, ge=0.0, allow_inf_nan=False, description="sim seconds per wall second")


def parse_epoch(text: str) -> float:
    """UNIX seconds ('1765800000', '1.7658e9') or ISO 8601 ('2026-12-15T12:00:00Z'; no offset: UTC)."""
    try:
        return float(text)
    except ValueError:
        pass
    try:
        moment = datetime.fromisoformat(text.strip())
    except ValueError:
        raise ValueError(f"must be UNIX seconds or ISO 8601 UTC such as 2026-12-15T12:00:00Z, got {text!r}") from None
    if moment.tzinfo is None:
        moment = moment.replace(tzinfo=UTC)
    return moment.timestamp()


GRID_SLACK = 0.25  # of a frame: a tick due that little after a grid moment takes it, rather than the next
TICK_MARGIN_S = 0.001  # a tick starts this long after its grid moment, so that a timer firing early still sees it


class WallClock(SimClock):
    """A SimClock on UTC (time.time) anchored at (t0, epoch); PUT /v1/clock re-anchors it as it does
    the local clock, and the new anchor is what GET /v1/clock then reports."""

    mode = "wall"

    def __init__(self, epoch: float, t0: float = 0.0, rate: float = 1.0, paused: bool = False, fps: float = 30.0,
                 wall: Callable[[], float] = time.time) -> None:
        super().__init__(t0, rate, paused, wall)
        self.fps = fps
        self.anchor(t0, epoch, rate, paused)
        self.version = 0

    def anchor(self, t0: float, epoch: float, rate: float, paused: bool) -> None:
        """Take this anchor as it is (a leader's, when following); bumps the version like any change."""
        self._anchor_t, self._anchor_wall = t0, epoch
        self.rate, self.paused = rate, paused
        self.version += 1

    def epoch(self) -> float:
        return self._anchor_wall

    def describe(self) -> dict:
        return {**super().describe(), "fps": self.fps}

    def now(self) -> float:
        return max(super().now(), -T_MAX)

    def tick_at(self, earliest: float) -> float:
        """A running clock's next grid moment at or after `earliest`: a tick there computes a frame whose
        t is the present (not up to a frame older), and services on synchronised hosts tick together."""
        if self.paused or self.rate <= 0.0 or not math.isfinite(earliest):
            return earliest
        now, t = time.monotonic(), self.now()
        grid = math.ceil((t + self.rate * (earliest - now)) * self.fps - GRID_SLACK) / self.fps
        return max(earliest, now + (grid - t) / self.rate + TICK_MARGIN_S)

    def tick(self, counter: int) -> tuple[int, float]:
        """A running clock's frames sit on the fps grid, so that every service computes the same t for
        the same frame; a paused one shows its exact t. Before t = 0 the frame index stays 0."""
        t = self.now()
        frame = math.floor(t * self.fps)
        if not self.paused:
            t = min(max(frame / self.fps, -T_MAX), T_MAX)
        return max(frame, 0), t


def make_clock(options: ClockOptions, fps: float) -> SimClock:
    if options.mode == "local":
        return SimClock(options.t0, options.rate)
    assert options.epoch is not None, "check_clock refuses a wall clock without an epoch"
    return WallClock(options.epoch, options.t0, options.rate, fps=fps)


def add_clock_options(parser: argparse.ArgumentParser) -> None:
    group = parser.add_argument_group("clock")
    group.add_argument("--clock", choices=("local", "wall"), default="local",
                       help="local: t runs from this process's start (default); wall: t = t0 + rate * (UTC now - "
                            "epoch), the same on every host with a synchronised clock")
    group.add_argument("--epoch", metavar="E", help="with --clock wall: the UTC moment of t = t0, as UNIX seconds or "
                                                    "ISO 8601 (2026-12-15T12:00:00Z)")
    group.add_argument("--clock-t0", type=float, default=0.0, metavar="S", help="sim time at the epoch, s (default 0)")
    group.add_argument("--clock-rate", type=float, default=1.0, metavar="X",
                       help="sim seconds per wall second (default 1)")
    group.add_argument("--follow", metavar="URL", help="mirror the sea state and clock of the leader service at URL "
                                                       "(http://host:port); its changes go to the leader")


def clock_options_from_args(args: argparse.Namespace) -> ClockOptions:
    if args.follow is not None and args.clock == "wall":
        raise ConfigError("clock: a follower runs on its leader's clock; leave out --clock wall with --follow")
    if args.epoch is not None and args.clock != "wall":
        raise ConfigError("epoch: --epoch sets the wall clock; add --clock wall")
    if args.clock == "wall" and args.epoch is None:
        raise ConfigError("epoch: --clock wall needs --epoch (UNIX seconds or ISO 8601 UTC)")
    try:
        epoch = None if args.epoch is None else parse_epoch(args.epoch)
    except ValueError as error:
        raise ConfigError(f"epoch: {error}") from None
    try:
        return ClockOptions(mode=args.clock, epoch=epoch, t0=args.clock_t0, rate=args.clock_rate)
    except ValidationError as error:
        raise ConfigError(describe_validation_error(error, "clock")) from None


def check_clock(options: ClockOptions, max_rate: float) -> None:
    """A clock the engine can run: its rate within --max-clock-rate, its t now within +-T_MAX."""
    if options.rate > max_rate:
        raise ConfigError(f"clock_rate: must be in [0, {max_rate:g}] (--max-clock-rate), got {options.rate:g}")
    if options.mode == "wall" and options.epoch is not None:
        t = options.t0 + options.rate * (time.time() - options.epoch)
        if not time_in_range(t):
            raise ConfigError(f"epoch: {utc_text(options.epoch)} puts t at {t:.6g} s now, but t "
                              f"{time_range_text()}; choose a later --epoch")
