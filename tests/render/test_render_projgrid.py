"""The projected grid's maths: the shared vectors (Python and the viewer's JavaScript give the same
matrices for the same camera), coverage of the screen, the re-centring and the waterline's r_safe."""

import json
import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from projgrid_vectors import case_camera, expected, vectors

from whitecap.render.camera import Camera
from whitecap.render.projgrid import Bounds, projected_grid, unproject

HERE = Path(__file__).resolve().parent
VECTORS = HERE / "projected_grid_vectors.json"


def worst_relative(want, got) -> float:
    if want is None or got is None:
        return 0.0 if want is got else math.inf
    a, b = np.asarray(want, float), np.asarray(got, float)
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(a)), 1e-300))


def test_python_reproduces_the_shared_vectors():
    stored = json.loads(VECTORS.read_text())["cases"]
    fresh = vectors()
    assert len(stored) == len(fresh) >= 8
    for old, new in zip(stored, fresh):
        assert old["camera"] == new["camera"] and old["bounds"] == new["bounds"]
        for key, want in old["expected"].items():
            assert worst_relative(want, new["expected"][key]) < 1e-12, key


def test_javascript_gives_the_same_matrices():
    node = shutil.which("node")
    assert node, "node (>= 18) is needed to run the viewer's projected-grid module"
    done = subprocess.run([node, str(HERE / "check_projgrid.mjs"), str(VECTORS)], capture_output=True, text=True,
                          timeout=60, check=True)
    report = json.loads(done.stdout)
    assert report["cases"] == len(json.loads(VECTORS.read_text())["cases"])
    assert set(report["worst"]) == set(expected(projected_grid(*case_camera(
        ((0.0, 0.0, 2.0), 0.0, -5.0, 60.0, 1.0, (-1.0, 1.0, 0.0))))))
    assert max(report["worst"].values()) < 1e-9, report["worst"]


def grid_parameters(grid, points: np.ndarray) -> np.ndarray:
    """(u, v) of base-plane points: projector clip -> NDC -> M_range^-1."""
    clip = np.concatenate([points, np.ones((len(points), 1))], axis=1) @ grid.projector_view_projection.T
    ndc = clip[:, :2] / clip[:, 3:]
    r = grid.range
    return np.stack([(ndc[:, 0] - r[0, 3]) / r[0, 0], (ndc[:, 1] - r[1, 3]) / r[1, 1]], axis=-1)


def pixel_rays(grid, camera: Camera, count: int = 41) -> np.ndarray:
    x, y = np.meshgrid(np.linspace(-1, 1, count), np.linspace(-1, 1, count))
    ndc = np.stack([x.ravel(), y.ravel(), np.ones(x.size)], axis=-1)
    far = unproject(np.linalg.inv(grid.view_projection), ndc)
    return far - camera.eye


@pytest.mark.parametrize("altitude, pitch", [(2.0, -5.0), (100.0, -20.0), (10_000.0, -10.0), (0.05, 0.0), (30.0, -89.0)])
def test_the_grid_covers_every_pixel_that_can_see_water(altitude, pitch):
    """Where a pixel's ray meets the upper plane, the lower plane or the base plane (within the far plane),
    the point below it lies inside the grid: tall waves leave no gap at the screen's edges."""
    camera = Camera((0.0, 0.0, altitude), 40.0, pitch, 60.0, 16 / 9)
    bounds = Bounds(-3.0, 3.0, 1.5)
    grid = projected_grid(camera, bounds)
    rays = pixel_rays(grid, camera)
    checked = 0
    for level in (bounds.lower, 0.0, bounds.upper):
        s = (level - camera.eye[2]) / rays[:, 2]
        hit = (s > 0) & (s <= 1)
        points = camera.eye + s[hit, None] * rays[hit]
        points[:, 2] = 0.0
        uv = grid_parameters(grid, points)
        assert np.all((uv > -1e-9) & (uv < 1 + 1e-9)), (level, uv.min(axis=0), uv.max(axis=0))
        checked += int(hit.sum())
    assert checked > 500


def test_looking_at_the_sky_draws_no_grid():
    grid = projected_grid(Camera((0.0, 0.0, 10.0), 0.0, 60.0), Bounds(-3.0, 3.0, 1.5))
    assert grid.range is None and grid.corners is None


def test_the_grid_is_recentred_so_far_flights_change_nothing_but_the_tile_offset():
    bounds = Bounds(-2.0, 2.0, 1.0)
    home = projected_grid(Camera((0.0, 0.0, 20.0), 75.0, -8.0), bounds)
    away = projected_grid(Camera((1.0e6, -2.5e5, 20.0), 75.0, -8.0), bounds)
    assert np.array_equal(home.corners, away.corners)
    # The shader adds the offset modulo the patch: float32 texture coordinates stay exact to 1e-4 texel,
    # where float32 world coordinates 1000 km out would be off by a hundredth of a texel or more.
    patch, size = 34.82, 256
    base = np.linspace(-50.0, 50.0, 1001)
    exact = np.mod(1.0e6 + base, patch) / patch
    offset = np.float32(np.mod(1.0e6, patch))
    recentred = np.mod((base.astype(np.float32) + offset) / np.float32(patch), 1.0)
    naive = np.mod((np.float32(1.0e6) + base.astype(np.float32)) / np.float32(patch), 1.0)
    def texels(u):
        return np.max(np.abs((u - exact + 0.5) % 1.0 - 0.5)) * size
    assert texels(recentred) < 1e-3 < texels(naive)


def test_r_safe_is_the_distance_to_the_near_planes_corner():
    camera = Camera((0.0, 0.0, 0.02), 10.0, 3.0, 70.0, 1.5)
    grid = projected_grid(camera, Bounds(-1.0, 1.0, 0.5))
    half = math.tan(math.radians(35.0))
    assert grid.r_safe == pytest.approx(grid.near * math.sqrt(1.0 + half**2 * (1.0 + 1.5**2)), rel=1e-9)
