"""Shared test vectors of the projected grid: cameras and bounds in, matrices and corners out, written
by this module and checked by both tests/render/test_render_projgrid.py and the JavaScript twin
(tests/render/check_projgrid.mjs). Regenerate: python tests/render/projgrid_vectors.py tests/render/projected_grid_vectors.json"""

import json
import sys
from pathlib import Path

import numpy as np

from whitecap.render.camera import Camera
from whitecap.render.projgrid import Bounds, Grid, projected_grid

CASES = (
    # (position, yaw, pitch, fov, aspect, (lower, upper, reach))
    ((0.0, 0.0, 2.0), 0.0, -5.0, 60.0, 16 / 9, (-3.0, 3.0, 1.5)),
    ((0.0, 0.0, 100.0), 30.0, -20.0, 60.0, 16 / 9, (-3.9, 3.2, 3.1)),
    ((0.0, 0.0, 10_000.0), 200.0, -10.0, 45.0, 4 / 3, (-3.9, 3.2, 3.1)),
    ((1.0e6, -2.5e5, 20.0), 75.0, -8.0, 60.0, 16 / 9, (-1.0, 1.2, 0.4)),
    ((0.0, 0.0, 0.05), 0.0, 2.0, 60.0, 16 / 9, (-3.0, 3.0, 1.5)),
    ((0.0, 0.0, -0.3), 310.0, 10.0, 70.0, 1.0, (-2.0, 2.5, 1.0)),
    ((5.0, 5.0, 10.0), 0.0, -90.0, 60.0, 16 / 9, (-3.0, 3.0, 1.5)),
    ((0.0, 0.0, 10.0), 90.0, 60.0, 60.0, 16 / 9, (-3.0, 3.0, 1.5)),
    ((0.0, 0.0, 1.0), 135.0, 0.0, 90.0, 2.0, (0.0, 0.0, 0.0)),
)


def case_camera(case: tuple) -> tuple[Camera, Bounds]:
    position, yaw, pitch, fov, aspect, bounds = case
    return Camera(position, yaw, pitch, fov, aspect), Bounds(*bounds)


def _rows(matrix: np.ndarray | None) -> list | None:
    return None if matrix is None else np.asarray(matrix).tolist()


def expected(grid: Grid) -> dict:
    return {
        "near": grid.near, "far": grid.far, "view": _rows(grid.view), "projection": _rows(grid.projection),
        "viewProjection": _rows(grid.view_projection), "projectorEye": _rows(grid.projector_eye),
        "projectorView": _rows(grid.projector_view), "range": _rows(grid.range),
        "projector": _rows(grid.projector), "corners": _rows(grid.corners), "rSafe": grid.r_safe,
    }


def vectors() -> list[dict]:
    out = []
    for case in CASES:
        camera, bounds = case_camera(case)
        out.append({
            "camera": {"position": list(camera.position), "yaw": camera.yaw, "pitch": camera.pitch,
                       "fov": camera.fov, "aspect": camera.aspect},
            "bounds": {"lower": bounds.lower, "upper": bounds.upper, "reach": bounds.reach},
            "expected": expected(projected_grid(camera, bounds)),
        })
    return out


def main(argv: list[str]) -> int:
    Path(argv[0]).write_text(json.dumps({"cases": vectors()}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
