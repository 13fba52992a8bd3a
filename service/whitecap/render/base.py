"""The one small interface every renderer implements; third parties register theirs under the
`whitecap.renderers` entry-point group (see whitecap.render.registry)."""

from dataclasses import dataclass, field
from typing import ClassVar, Protocol, runtime_checkable

import numpy as np

from whitecap.render.camera import Camera
from whitecap.render.lighting import Optics
from whitecap.render.scene import Scene
from whitecap.render.sky import Sun

MAX_PIXELS = 4096 * 4096


@dataclass(frozen=True)
class View:
    """How to look at a scene: the camera, the sun, the picture size and the optics of the water."""

    camera: Camera
    width: int = 1280
    height: int = 720
    sun: Sun = field(default_factory=Sun)
    optics: Optics = field(default_factory=Optics)

    def __post_init__(self) -> None:
        if not (16 <= self.width <= 4096 and 16 <= self.height <= 4096):
            raise ValueError(f"width and height: must be in [16, 4096] pixels, got {self.width}x{self.height}")


@runtime_checkable
class Renderer(Protocol):
    name: ClassVar[str]

    def render(self, scene: Scene, view: View) -> np.ndarray:
        """An (height, width, 3) uint8 picture, display-encoded (gamma 2.2)."""
        ...
