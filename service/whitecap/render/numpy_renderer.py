"""The offscreen renderer in NumPy: the viewer's pipeline on the CPU. Vertex stage: projected grid,
displacement from the tiles filtered to each grid cell, waterline clamp; raster; fragment stage: slope
moments and foam coverage from the tiles' mip levels at each pixel's undisplaced position and
footprint, then the paper's lighting, seen through the air. The sea is curved: it falls below the plane
with distance, so what no triangle covers is sky above the dipped horizon and, below it, the sea beyond
the far plane lit by the BRDF alone, with every cascade's variance in it."""

from dataclasses import dataclass, replace
from typing import ClassVar

import numpy as np

from whitecap.render.atmosphere import aerial_perspective, curvature_drop, horizon_dip_sine, sea_distance
from whitecap.render.base import View
from whitecap.render.foam_detail import foam_cover, foam_detail, lattice_offset
from whitecap.render.lighting import Surface, flat_surface, footprint_lod, normalise, roughness_floor, shade_water, tonemap
from whitecap.render.projgrid import Grid, grid_points, projected_grid, unproject
from whitecap.render.raster import rasterize
from whitecap.render.scene import Scene
from whitecap.render.sky import sky_levels, sky_radiance, sun_disc

GRID_STEP = 2  # pixels per grid cell, along each axis
VERTEX_STRETCH, PIXEL_STRETCH = 1.0, 0.5  # footprint_lod's axis choice for the two stages


@dataclass(frozen=True)
class Layers:
    """A picture and what the fragment stage knew at each pixel (tests and tools look at these)."""

    image: np.ndarray  # (H, W, 3) uint8
    radiance: np.ndarray  # (H, W, 3) linear
    water: np.ndarray  # (H, W) bool: covered by the grid
    world: np.ndarray  # (H, W, 2) undisplaced world x, y of water pixels (nan elsewhere)
    directions: np.ndarray  # (H, W, 3) unit view ray of each pixel


class NumpyRenderer:
    name: ClassVar[str] = "numpy"

    def render(self, scene: Scene, view: View) -> np.ndarray:
        return self.layers(scene, view).image

    def layers(self, scene: Scene, view: View) -> Layers:
        camera = replace(view.camera, aspect=view.width / view.height)
        grid = projected_grid(camera, scene.bounds())
        sun = view.sun.direction
        sky = sky_levels(sun)
        slopes = scene.slope_variance()
        floor = roughness_floor(slopes, np.zeros(2), scene.wind_speed, scene.wind_direction)
        directions = pixel_directions(grid, camera.eye, view.width, view.height)
        water = np.zeros((view.height, view.width), bool)
        world = np.full((view.height, view.width, 2), np.nan)
        radiance = np.empty((view.height, view.width, 3))
        if grid.corners is not None:
            pixel_angle = 2.0 * np.tan(np.radians(camera.fov) / 2.0) / view.height
            water, base, displaced = surface_pixels(scene, grid, camera, view.width, view.height, pixel_angle)
            offset = np.array(camera.offset)
            world[water] = base[:, :2] + offset
            surface = fragment_surface(scene, base, displaced, camera.eye, offset, pixel_angle)
            to_water = displaced - camera.eye
            distance = np.linalg.norm(to_water, axis=1)
            radiance[water] = aerial_perspective(shade_water(surface, sun, sky, floor, view.optics, scene.depth),
                                                 to_water / distance[:, None], distance, sun, camera.eye[2])
        radiance[~water] = background(directions[~water], sun, sky, floor, slopes.sum(axis=0), view, scene.depth,
                                      camera.eye[2])
        return Layers(tonemap(radiance, view.optics.exposure), radiance, water, world, directions)


def pixel_directions(grid: Grid, eye: np.ndarray, width: int, height: int) -> np.ndarray:
    x = (np.arange(width) + 0.5) / width * 2.0 - 1.0
    y = 1.0 - (np.arange(height) + 0.5) / height * 2.0
    ndc = np.stack(np.broadcast_arrays(x[None, :], y[:, None], np.ones((height, 1))), axis=-1)
    return normalise(unproject(np.linalg.inv(grid.view_projection), ndc) - eye)


def background(directions: np.ndarray, sun: np.ndarray, sky: tuple[np.ndarray, ...], floor: np.ndarray,
               variance: np.ndarray, view: View, depth: float | None, altitude: float) -> np.ndarray:
    """The sky along directions (n, 3) above the dipped horizon, and below it the sea past the grid: every
    cascade's variance in the BRDF, as their coarsest levels give, through the air to the sphere."""
    up = directions[..., 2] >= -horizon_dip_sine(altitude)
    radiance = np.empty(directions.shape)
    radiance[up] = sky_radiance(directions[up], sun) + sun_disc(directions[up], sun)
    down = directions[~up]
    sea = shade_water(flat_surface(-down, variance), sun, sky, floor, view.optics, depth)
    radiance[~up] = aerial_perspective(sea, down, sea_distance(-down[:, 2], altitude), sun, altitude)
    return radiance


def grid_coordinates(width: int, height: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(u, v) of the grid's vertices in [0, 1], and its triangles (two per cell)."""
    cols, rows = width // GRID_STEP + 1, height // GRID_STEP + 1
    u, v = np.meshgrid(np.linspace(0.0, 1.0, cols), np.linspace(0.0, 1.0, rows))
    index = np.arange(rows * cols).reshape(rows, cols)
    a, b, c, d = index[:-1, :-1], index[:-1, 1:], index[1:, :-1], index[1:, 1:]
    triangles = np.concatenate([np.stack([a, b, d], -1).reshape(-1, 3), np.stack([a, d, c], -1).reshape(-1, 3)])
    return u.ravel(), v.ravel(), triangles


def displace(scene: Scene, base: np.ndarray, offset: np.ndarray) -> np.ndarray:
    moved = base.copy()
    for index in range(len(scene.cascades)):
        moved += scene.read(index, "displacement", base, offset)
    return moved


def displace_filtered(scene: Scene, base: np.ndarray, offset: np.ndarray, eye: np.ndarray, cell_angle: float
                      ) -> np.ndarray:
    """Each vertex moved by the displacement filtered to its grid cell, so far waves do not alias."""
    to_eye = eye - base
    distance = np.linalg.norm(to_eye, axis=1)
    view_z = to_eye[:, 2] / np.maximum(distance, 1e-9)
    moved = base.copy()
    for index, cascade in enumerate(scene.cascades):
        lod = footprint_lod(distance, view_z, cell_angle, cascade.texel, VERTEX_STRETCH)
        moved += scene.read(index, "displacement", base, offset, lod)
    return moved


def waterline_clamp(scene: Scene, displaced: np.ndarray, base: np.ndarray, grid: Grid, eye: np.ndarray,
                    offset: np.ndarray) -> np.ndarray:
    """The paper's r_safe: near the eye, keep the surface r_safe below it (eye above the water under it)
    or above it (eye under water), so the near plane never cuts the surface."""
    under_eye = displace(scene, np.zeros((1, 3)), offset)[0, 2]
    r = grid.r_safe
    clamped = np.minimum(displaced[:, 2], eye[2] - r) if eye[2] >= under_eye else np.maximum(displaced[:, 2], eye[2] + r)
    near = np.clip(1.0 - (np.hypot(base[:, 0], base[:, 1]) - 2.0 * r) / (6.0 * r), 0.0, 1.0)
    out = displaced.copy()
    out[:, 2] += near * (clamped - displaced[:, 2])
    return out


def surface_pixels(scene: Scene, grid: Grid, camera, width: int, height: int, pixel_angle: float
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vertex stage and raster: the water mask and, at each water pixel, base and displaced positions."""
    u, v, triangles = grid_coordinates(width, height)
    offset = np.array(camera.offset)
    base = grid_points(grid.corners, u, v)
    moved = displace_filtered(scene, base, offset, camera.eye, GRID_STEP * pixel_angle)
    level = waterline_clamp(scene, moved, base, grid, camera.eye, offset)
    displaced = level - np.stack([np.zeros(len(base)), np.zeros(len(base)), curvature_drop(base[:, 0], base[:, 1])], -1)
    clip = np.concatenate([displaced, np.ones((len(displaced), 1))], axis=1) @ grid.view_projection.T
    w = clip[:, 3]
    safe_w = np.where(w > 0.0, w, 1.0)
    ndc = clip[:, :3] / safe_w[:, None]
    screen = np.stack([(ndc[:, 0] + 1.0) * 0.5 * width, (1.0 - ndc[:, 1]) * 0.5 * height], axis=-1)
    coverage = rasterize(screen, np.where(w > 0.0, ndc[:, 2], 2.0), np.where(w > 0.0, 1.0 / safe_w, -1.0),
                         triangles, width, height)
    return coverage.mask, coverage.interpolate(triangles, base), coverage.interpolate(triangles, displaced)


def fragment_surface(scene: Scene, base: np.ndarray, displaced: np.ndarray, eye: np.ndarray,
                     offset: np.ndarray, pixel_angle: float) -> Surface:
    """Slope moments of every cascade and the foam coverage (carried by the coarsest), read at each pixel's
    undisplaced position and footprint, and the foam's streaks below the tile's texel."""
    to_eye = eye - displaced
    distance = np.linalg.norm(to_eye, axis=1)
    view = to_eye / distance[:, None]
    slope, variance = np.zeros((len(base), 2)), np.zeros((len(base), 2))
    for index, cascade in enumerate(scene.cascades):
        lod = footprint_lod(distance, view[:, 2], pixel_angle, cascade.texel, PIXEL_STRETCH)
        read = scene.read(index, "surface", base, offset, lod)
        slope += read[:, :2]
        variance += np.maximum(read[:, 2:4] - read[:, :2] ** 2, 0.0)
        if index == 0:  # the foam coverage of the whole surface is carried by the coarsest cascade's tile
            foam = read[:, 4]
    detail = foam_detail(base[:, :2], lattice_offset(offset, scene.wind_direction), scene.wind_direction)
    footprint = distance * pixel_angle / np.sqrt(np.maximum(np.abs(view[:, 2]), 1e-3))
    level = displaced[:, 2] + curvature_drop(base[:, 0], base[:, 1])  # the height over the sea's own mean level
    return Surface(slope, variance, view, level, foam_cover(foam, detail, footprint))
