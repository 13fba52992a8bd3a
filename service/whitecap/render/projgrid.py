"""The projected grid (paper section 4; Johanson 2004), in float64, mirrored by clients/web/js/projgrid.js.

Matrices are row-major and act on column vectors (clip = P @ V @ p). Render space is world space
shifted so that the eye sits above the horizontal origin. The projector is a second camera, lifted
above the upper bounding plane and always looking down; M_range maps the unit square onto the part of
its screen that can show water, and the grid's four corners are the homogeneous intersections of the
rays through the square's corners with the base plane z = 0: t = (w h - z) / (dz - dw h).
"""

import math
from dataclasses import dataclass

import numpy as np

from whitecap.render.camera import PITCH_LIMIT, Camera

UNIT_SQUARE = ((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0))
FRUSTUM_EDGES = ((0, 1), (2, 3), (4, 5), (6, 7), (0, 2), (1, 3), (4, 6), (5, 7), (0, 4), (1, 5), (2, 6), (3, 7))
MIN_W = 1e-9  # a point this close to the projector's eye plane is behind it
PULLS = (0.0, 0.25, 0.5, 0.75, 0.9, 1.0)  # tries of aimed_projector, the last always succeeds


@dataclass(frozen=True)
class Bounds:
    """What the displaced surface can reach: heights in [lower, upper], horizontal shift <= reach (m)."""

    lower: float
    upper: float
    reach: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.lower) and math.isfinite(self.upper) and math.isfinite(self.reach)):
            raise ValueError(f"bounds must be finite, got {self}")
        if self.lower > 0.0 or self.upper < 0.0 or self.reach < 0.0:
            raise ValueError(f"bounds need lower <= 0 <= upper and reach >= 0, got {self}")


@dataclass(frozen=True)
class Grid:
    near: float
    far: float
    view: np.ndarray
    projection: np.ndarray
    view_projection: np.ndarray
    projector_eye: np.ndarray
    projector_view: np.ndarray
    projector_view_projection: np.ndarray
    range: np.ndarray | None  # M_range; None when no water is in view
    projector: np.ndarray | None  # M_projector = (P Vp)^-1 M_range
    corners: np.ndarray | None  # (4, 4) homogeneous base-plane points at the unit square's corners
    r_safe: float  # eye to the near plane's top-left corner


def clip_planes(altitude: float) -> tuple[float, float]:
    """Near and far distances for an eye at this height: far enough that the sea meets the horizon."""
    height = max(abs(altitude), 1.0)
    return min(max(0.02 * height, 0.05), 50.0), min(max(20_000.0 * height, 5_000.0), 5.0e6)


def basis(yaw: float, pitch: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """forward, right, up of a camera heading `yaw` and tilted `pitch` degrees (z up)."""
    psi = math.radians(yaw)
    theta = math.radians(max(-PITCH_LIMIT, min(PITCH_LIMIT, pitch)))
    forward = np.array([math.cos(theta) * math.cos(psi), math.cos(theta) * math.sin(psi), math.sin(theta)])
    right = np.array([math.sin(psi), -math.cos(psi), 0.0])
    return forward, right, np.cross(right, forward)


def look(eye: np.ndarray, forward: np.ndarray, up_hint: np.ndarray) -> np.ndarray:
    """View matrix of an eye looking along `forward` (GL: the camera looks down -z)."""
    f = forward / np.linalg.norm(forward)
    r = np.cross(f, up_hint)
    r /= np.linalg.norm(r)
    u = np.cross(r, f)
    view = np.eye(4)
    view[0, :3], view[1, :3], view[2, :3] = r, u, -f
    view[:3, 3] = -view[:3, :3] @ eye
    return view


def perspective(fov: float, aspect: float, near: float, far: float) -> np.ndarray:
    f = 1.0 / math.tan(math.radians(fov) / 2.0)
    return np.array([
        [f / aspect, 0.0, 0.0, 0.0],
        [0.0, f, 0.0, 0.0],
        [0.0, 0.0, (far + near) / (near - far), 2.0 * far * near / (near - far)],
        [0.0, 0.0, -1.0, 0.0],
    ])


def unproject(inverse: np.ndarray, ndc: np.ndarray) -> np.ndarray:
    """NDC points (..., 3) to space points (..., 3) through an inverse view-projection."""
    h = np.concatenate([ndc, np.ones(ndc.shape[:-1] + (1,))], axis=-1) @ inverse.T
    return h[..., :3] / h[..., 3:]


def frustum_corners(inverse: np.ndarray) -> np.ndarray:
    """The 8 corners, index bits (x, y, z) = (1, 2, 4): near plane first."""
    ndc = np.array([[(i & 1) * 2 - 1, (i >> 1 & 1) * 2 - 1, (i >> 2 & 1) * 2 - 1] for i in range(8)], float)
    return unproject(inverse, ndc)


def bounded_points(corners: np.ndarray, bounds: Bounds) -> np.ndarray:
    """Frustum points between the bounding planes: edge crossings of z = lower and z = upper, and the
    corners that lie between them. (K, 3), K may be 0."""
    points = [c for c in corners if bounds.lower <= c[2] <= bounds.upper]
    for a, b in FRUSTUM_EDGES:
        pa, pb = corners[a], corners[b]
        dz = pb[2] - pa[2]
        for level in (bounds.lower, bounds.upper):
            if dz != 0.0:
                s = (level - pa[2]) / dz
                if 0.0 <= s <= 1.0:
                    points.append(pa + s * (pb - pa))
    return np.array(points, float).reshape(-1, 3)


def projector_eye_and_view(eye: np.ndarray, yaw: float, pitch: float, bounds: Bounds, far: float
                           ) -> tuple[np.ndarray, np.ndarray]:
    """The projector: the eye lifted above the upper plane (mirrored when under water), aimed at a blend
    of where the (mirrored-down) view ray meets the base plane and a point ahead on the plane."""
    forward, _, _ = basis(yaw, pitch)
    ahead = np.array([math.cos(math.radians(yaw)), math.sin(math.radians(yaw)), 0.0])
    lift = max(0.25 * (bounds.upper - bounds.lower), 1.0)
    height = max(abs(eye[2]), bounds.upper + lift)
    p_eye = np.array([eye[0], eye[1], height])
    down = np.array([forward[0], forward[1], -abs(forward[2])])
    along = min(height / max(-down[2], MIN_W), far)
    hit = p_eye + along * down
    front = p_eye + 4.0 * height * ahead
    weight = abs(forward[2])
    aim = weight * hit + (1.0 - weight) * front
    aim[2] = 0.0
    return p_eye, aim


def aimed_projector(p_eye: np.ndarray, aim: np.ndarray, yaw: float, points: np.ndarray, reach: float,
                    projection: np.ndarray) -> np.ndarray:
    """The projector's view matrix, its aim pulled towards the point below it until every bounded point
    lies in front of it (straight down, every base-plane point does)."""
    ahead = np.array([math.cos(math.radians(yaw)), math.sin(math.radians(yaw)), 0.0])
    below = np.array([p_eye[0], p_eye[1], 0.0])
    flat = widened(points, reach)
    for pull in PULLS:
        view = look(p_eye, (1.0 - pull) * aim + pull * below - p_eye, ahead)
        if len(flat) == 0 or (homogeneous(flat) @ (projection @ view).T)[:, 3].min() > MIN_W:
            return view
    return view


def widened(points: np.ndarray, reach: float) -> np.ndarray:
    """Points dropped onto the base plane and each moved by +-reach in x and y: (4K, 3)."""
    flat = np.repeat(points, 4, axis=0)
    flat[:, 2] = 0.0
    flat[:, :2] += reach * np.tile([[1, 1], [1, -1], [-1, 1], [-1, -1]], (len(points), 1))
    return flat


def homogeneous(points: np.ndarray) -> np.ndarray:
    return np.concatenate([points, np.ones((len(points), 1))], axis=1)


def range_matrix(points: np.ndarray, projector_view_projection: np.ndarray, reach: float) -> np.ndarray | None:
    """M_range: the bounding box, on the projector's screen, of the bounded points widened by the reach."""
    if len(points) == 0:
        return None
    clip = homogeneous(widened(points, reach)) @ projector_view_projection.T
    clip = clip[clip[:, 3] > MIN_W]
    if len(clip) == 0:
        return None
    ndc = clip[:, :2] / clip[:, 3:]
    (x0, y0), (x1, y1) = ndc.min(axis=0), ndc.max(axis=0)
    return np.array([[x1 - x0, 0.0, 0.0, x0], [0.0, y1 - y0, 0.0, y0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])


def base_plane_corners(projector: np.ndarray, level: float = 0.0) -> np.ndarray:
    """Homogeneous intersections of the rays (u, v, -1..1) with z = level, t = (w h - z)/(dz - dw h)."""
    corners = []
    for u, v in UNIT_SQUARE:
        a = projector @ np.array([u, v, -1.0, 1.0])
        b = projector @ np.array([u, v, 1.0, 1.0])
        d = b - a
        t = (a[3] * level - a[2]) / (d[2] - d[3] * level)
        corners.append(a + t * d)
    return np.array(corners)


def projected_grid(camera: Camera, bounds: Bounds) -> Grid:
    near, far = clip_planes(camera.altitude)
    eye = camera.eye
    forward, _, up = basis(camera.yaw, camera.pitch)
    view = look(eye, forward, up)
    projection = perspective(camera.fov, camera.aspect, near, far)
    view_projection = projection @ view
    inverse = np.linalg.inv(view_projection)
    points = bounded_points(frustum_corners(inverse), bounds)
    p_eye, aim = projector_eye_and_view(eye, camera.yaw, camera.pitch, bounds, far)
    p_view = aimed_projector(p_eye, aim, camera.yaw, points, bounds.reach, projection)
    p_view_projection = projection @ p_view
    m_range = range_matrix(points, p_view_projection, bounds.reach)
    m_projector = None if m_range is None else np.linalg.inv(p_view_projection) @ m_range
    corners = None if m_projector is None else base_plane_corners(m_projector)
    top_left = unproject(inverse, np.array([-1.0, 1.0, -1.0]))
    return Grid(near, far, view, projection, view_projection, p_eye, p_view, p_view_projection,
                m_range, m_projector, corners, float(np.linalg.norm(top_left - eye)))


def grid_points(corners: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Base-plane points (..., 3) at grid coordinates (u, v): bilinear in homogeneous coordinates, then
    the divide (the vertex shader's step 4)."""
    u, v = u[..., None], v[..., None]
    h = (1 - v) * ((1 - u) * corners[0] + u * corners[1]) + v * ((1 - u) * corners[2] + u * corners[3])
    return h[..., :3] / h[..., 3:]
