"""Quadrature rules for the spectral moments (m0) of one-dimensional spectra."""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Rule:
    """Nodes and weights for ∫f(x)dx; `tail_power` p adds ∫_{x_max}^∞ f for f ∝ x^−p."""

    nodes: np.ndarray
    weights: np.ndarray
    tail_power: float | None = None

    def integrate(self, values: np.ndarray) -> float:
        total = float(np.dot(self.weights, values))
        if self.tail_power is not None:
            total += float(values[-1] * self.nodes[-1] / (self.tail_power - 1.0))
        return total


def log_rule(lo: float, hi: float, n: int = 8193, tail_power: float | None = None) -> Rule:
    """Trapezoid rule in ln x on [lo, hi]: ∫f dx = ∫f·x d(ln x), spectrally accurate for
    integrands that vanish smoothly at both ends."""
    nodes = np.geomspace(lo, hi, n)
    step = np.log(hi / lo) / (n - 1)
    weights = nodes * step
    weights[[0, -1]] *= 0.5
    return Rule(nodes, weights, tail_power)


def trapezoid_rule(nodes: np.ndarray) -> Rule:
    """Plain trapezoid rule on given nodes: exact for piecewise-linear integrands."""
    nodes = np.asarray(nodes, dtype=np.float64)
    gaps = np.diff(nodes)
    weights = np.zeros_like(nodes)
    weights[:-1] += 0.5 * gaps
    weights[1:] += 0.5 * gaps
    return Rule(nodes, weights)
