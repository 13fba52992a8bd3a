"""The foam history rule: what makes foam a pure function of (parameters, seed, t) (MATH.md §Foam).

Foam holds the breaking source s(J) on the time lattice t_j = j * step, decaying between breaks:
    F(j) = max(a F(j-1), s(J(t_j))),   a = exp(-step / decay).
Two accumulators run half an epoch apart; accumulator c restarts from F = s at every lattice index
r = c R (mod 2R), R = ceil(warmup * decay / step). A frame blends them with weights that sum to one
and count an accumulator only once its history is half the warmup long:
    w_c = g(age_c), age_c = (j - c R) mod 2R,  g(a) = clamp(2a/R - 1, 0, 1) below R, 1 - g(a - R) above.
A frame at time t (lattice index L = floor(t / step)) then shows
    foam(t) = max(a_t (w_0 F_0(L) + w_1 F_1(L)), s(J(t))),   a_t = exp(-(t - L step) / decay).
Each F_c(L) is one fixed recursion from its last restart, so a frame's foam is the same bits whether
frames come in order, out of order or on different workers; and maxima and convex combinations of
values in [0, 1] keep foam in [0, 1] forever.
"""

import math
from dataclasses import dataclass

from whitecap.settings import FoamSettings

SKIP, CONTINUE, RESTART = 0, 1, 2  # per-accumulator step modes, shared with kernels/foam.cl


@dataclass(frozen=True)
class FoamMix:
    carry: float  # a_t
    weights: tuple[float, float]


@dataclass(frozen=True)
class FoamStep:
    index: int  # lattice index j
    time: float
    modes: tuple[int, int]


class FoamClock:
    def __init__(self, settings: FoamSettings) -> None:
        self.settings = settings
        self.step = settings.step
        self.decay_per_step = math.exp(-settings.step / settings.decay)
        self.epoch = max(1, math.ceil(settings.warmup * settings.decay / settings.step))

    def lattice(self, t: float) -> int:
        return math.floor(t / self.step)

    def age(self, accumulator: int, index: int) -> int:
        return (index - accumulator * self.epoch) % (2 * self.epoch)

    def weight(self, age: int) -> float:
        x = age / self.epoch
        ramp = min(max(2.0 * (x if x < 1.0 else x - 1.0) - 1.0, 0.0), 1.0)
        return ramp if x < 1.0 else 1.0 - ramp

    def mix(self, t: float) -> FoamMix:
        index = self.lattice(t)
        weights = tuple(self.weight(self.age(c, index)) for c in (0, 1))
        carry = math.exp(-(t - index * self.step) / self.settings.decay)
        return FoamMix(carry, weights)  # type: ignore[arg-type]

    def steps(self, done: int | None, target: int) -> list[FoamStep]:
        """Lattice steps that bring both accumulators from index `done` (None: no state) to `target`."""
        starts, restarts = [], []
        for c in (0, 1):
            restart = target - self.age(c, target)
            keep = done is not None and restart < done <= target
            starts.append(done + 1 if keep else restart + 1)
            restarts.append(not keep)
        steps = []
        for j in range(min(starts), target + 1):
            modes = tuple(
                SKIP if j < start else RESTART if (j == start and restart) else CONTINUE
                for start, restart in zip(starts, restarts)
            )
            steps.append(FoamStep(j, j * self.step, modes))  # type: ignore[arg-type]
        return steps
