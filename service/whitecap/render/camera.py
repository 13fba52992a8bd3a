"""The view camera: a position in world metres (z up), a heading and a pitch, a vertical field of view."""

import math
from dataclasses import dataclass

import numpy as np

from whitecap.errors import WhitecapError

MIN_ALTITUDE, MAX_ALTITUDE = 1.0, 10_000.0  # the viewer's fly/orbit range, m
PITCH_LIMIT = 89.9  # degrees; keeps the basis away from the poles


@dataclass(frozen=True)
class Camera:
    position: tuple[float, float, float]  # world x, y, z (m); z is the height above the mean sea level
    yaw: float = 0.0  # degrees from +x towards +y
    pitch: float = 0.0  # degrees above the horizon
    fov: float = 60.0  # vertical field of view, degrees
    aspect: float = 16.0 / 9.0

    def __post_init__(self) -> None:
        values = (*self.position, self.yaw, self.pitch, self.fov, self.aspect)
        if len(self.position) != 3 or not all(math.isfinite(v) for v in values):
            raise WhitecapError("camera", f"position, yaw, pitch, fov and aspect must be finite, got {values}")
        if abs(self.pitch) > 90.0:
            raise WhitecapError("camera.pitch", f"must be in [-90, 90] degrees, got {self.pitch}")
        if not 1.0 <= self.fov <= 150.0:
            raise WhitecapError("camera.fov", f"must be in [1, 150] degrees, got {self.fov}")
        if not 0.05 <= self.aspect <= 20.0:
            raise WhitecapError("camera.aspect", f"must be in [0.05, 20], got {self.aspect}")

    @property
    def altitude(self) -> float:
        return float(self.position[2])

    @property
    def eye(self) -> np.ndarray:
        """The eye in render space: re-centred on the horizontal origin (the paper's fix for far flights)."""
        return np.array([0.0, 0.0, self.altitude])

    @property
    def offset(self) -> tuple[float, float]:
        """World horizontal position of the render-space origin."""
        return float(self.position[0]), float(self.position[1])
