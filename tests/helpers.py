"""Error measures shared by the accuracy tests and the benchmarks' expectations."""

import numpy as np


def rms_relative(reference: np.ndarray, value: np.ndarray, scale: float) -> float:
    return float(np.sqrt(np.mean((np.asarray(value, float) - reference) ** 2)) / scale)


def rms_angle_degrees(reference: np.ndarray, value: np.ndarray) -> float:
    """RMS angle between unit vectors, by atan2 so float32 norms do not pollute it."""
    value = np.asarray(value, float)
    sine = np.linalg.norm(np.cross(reference, value), axis=-1)
    cosine = np.sum(reference * value, axis=-1)
    return float(np.degrees(np.sqrt(np.mean(np.arctan2(sine, cosine) ** 2))))
