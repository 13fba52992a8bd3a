"""Offscreen rendering of the sea with the paper's projected grid and lighting (section 4)."""

from whitecap.render.base import Renderer, View
from whitecap.render.camera import Camera
from whitecap.render.lighting import Optics
from whitecap.render.registry import available, load_renderer
from whitecap.render.scene import CascadeTiles, Scene, scene_from_ocean
from whitecap.render.sky import Sun

__all__ = ["Camera", "CascadeTiles", "Optics", "Renderer", "Scene", "Sun", "View", "available", "load_renderer",
           "scene_from_ocean"]
