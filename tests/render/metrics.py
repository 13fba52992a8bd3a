"""Image metrics of the visual regression suite, on 8-bit pictures (H, W, 3) and the camera's horizon row.

- horizon_contrast: (sky - sea) / sky of the mean luminance just above and just below the horizon.
- tiling: the largest autocorrelation of the high-passed sea at shifts of 30-300 px (at 1280 px wide;
  scaled with the width), where a patch that repeats shows as a peak at its period.
- contrast_drop: the largest ratio of local contrast between a band of 12 rows (in a picture 270 rows
  high; scaled with the height) and the next band up towards the horizon: a ring of detail and a
  featureless band past it show as a sudden drop.
- glint_holes: the fraction of the glitter's core in dark holes wider than the gaps between sparkles.
- flicker: 1 - the correlation between two frames dt apart of the high-passed sea in the rows that see it
  15-40 m away; implied_flicker: what the waves' own motion gives the finest waves shown there (moving at
  their phase speed, carried by the longer waves), while detail that aliases changes far more.
"""

import math

import numpy as np

from whitecap.render.lighting import LUMA
from whitecap.sea.constants import GRAVITY

REFERENCE_WIDTH = 1280
BAND = 12
BAND_HEIGHT = 270  # the picture height BAND is given for
FLICKER_BAND = (15.0, 40.0)  # m from the eye


def luminance(image: np.ndarray) -> np.ndarray:
    return np.asarray(image, float) @ LUMA


def horizon_row(height: int, pitch: float, fov: float) -> float:
    """Row of the eye-level horizon: the camera's pitch tilts it from the middle of the picture."""
    return height / 2.0 * (1.0 + math.tan(math.radians(pitch)) / math.tan(math.radians(fov / 2.0)))


def horizon_contrast(image: np.ndarray, horizon: float, rows: int = 4, gap: int = 2) -> float:
    light = luminance(image)
    h = int(round(horizon))
    sky = light[max(h - gap - rows, 0): h - gap].mean()
    sea = light[h + gap: h + gap + rows].mean()
    return float((sky - sea) / sky)


def blur(light: np.ndarray, sigma: float) -> np.ndarray:
    """Separable Gaussian blur, edges extended."""
    radius = int(math.ceil(3.0 * sigma))
    kernel = np.exp(-0.5 * (np.arange(-radius, radius + 1) / sigma) ** 2)
    kernel /= kernel.sum()
    out = np.asarray(light, float)
    for axis in (0, 1):
        padded = np.pad(out, [(radius, radius) if a == axis else (0, 0) for a in (0, 1)], mode="edge")
        out = np.apply_along_axis(lambda line: np.convolve(line, kernel, mode="valid"), axis, padded)
    return out


def high_pass(light: np.ndarray, sigma: float) -> np.ndarray:
    return light - blur(light, sigma)


def tiling(image: np.ndarray, horizon: float) -> float:
    """Largest normalised autocorrelation of the high-passed sea below the horizon at 30-300 px shifts."""
    scale = image.shape[1] / REFERENCE_WIDTH
    sea = luminance(image)[int(horizon) + 4:]
    detail = high_pass(sea, max(8.0 * scale, 2.0))
    detail -= detail.mean()
    rows, cols = detail.shape
    spectrum = np.fft.rfft2(detail, s=(2 * rows, 2 * cols))
    correlation = np.fft.irfft2(np.abs(spectrum) ** 2)[:rows, :cols]
    overlap = np.outer(rows - np.arange(rows), cols - np.arange(cols))
    correlation = correlation / overlap
    correlation /= correlation[0, 0]
    dy, dx = np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")
    shift = np.hypot(dx, dy)
    wanted = (shift >= 30 * scale) & (shift <= 300 * scale) & (overlap >= 0.25 * rows * cols)
    # both diagonals: the correlation at (dy, -dx) from the flipped picture
    flipped = np.fft.irfft2(np.abs(np.fft.rfft2(detail[:, ::-1], s=(2 * rows, 2 * cols))) ** 2)[:rows, :cols] / overlap
    flipped /= flipped[0, 0]
    return float(max(correlation[wanted].max(), flipped[wanted].max()))


def band_rows(height: int) -> int:
    return max(int(round(BAND * height / BAND_HEIGHT)), 4)


def band_contrasts(image: np.ndarray, horizon: float, margin: int = 6) -> np.ndarray:
    """Local contrast (std of the high-passed luminance over its mean) of bands of band_rows, from the bottom up."""
    light = luminance(image)
    detail = high_pass(light, 3.0)
    top = max(int(math.ceil(horizon)), 0) + margin
    band = band_rows(image.shape[0])
    bands = []
    for bottom in range(image.shape[0], top + band - 1, -band):
        rows = slice(bottom - band, bottom)
        bands.append(detail[rows].std() / max(light[rows].mean(), 1.0))
    return np.array(bands)


def contrast_drop(image: np.ndarray, horizon: float) -> float:
    bands = band_contrasts(image, horizon)
    return float(np.max(bands[:-1] / np.maximum(bands[1:], 1e-9))) if len(bands) > 1 else 1.0


def glint_holes(image: np.ndarray, horizon: float) -> float:
    """Within the glitter's core (luminance blurred over 8 px at least half its peak), the fraction of
    pixels under half that level when blurred over 2 px only: dark holes wider than the gaps between
    sparkles."""
    light = luminance(image)[max(int(horizon), 0) + 2:]
    wide, narrow = blur(light, 8.0), blur(light, 2.0)
    core = wide >= 0.5 * wide.max()
    return float((narrow[core] < 0.5 * wide[core]).mean())


def distance_rows(height: int, pitch: float, fov: float, altitude: float, near: float, far: float) -> slice:
    """Rows that see the flat sea between near and far metres from an eye at this altitude."""
    def row(distance: float) -> float:
        below_axis = math.atan2(altitude, distance) + math.radians(pitch)
        return height / 2.0 * (1.0 + math.tan(below_axis) / math.tan(math.radians(fov / 2.0)))
    return slice(max(int(math.ceil(row(far))), 0), min(int(row(near)), height))


def flicker(first: np.ndarray, second: np.ndarray, rows: slice) -> float:
    """1 - normalised correlation of the high-passed luminance of two frames over these rows."""
    a, b = (high_pass(luminance(image), 2.0)[rows] for image in (first, second))
    a, b = a - a.mean(), b - b.mean()
    return float(1.0 - (a * b).sum() / math.sqrt((a * a).sum() * (b * b).sum()))


def implied_flicker(wavelength: float, drift: float, dt: float) -> float:
    """1 - cos(k (c + u) dt): how far a deep-water wave of this length decorrelates in dt, moving at its phase
    speed c and carried by the surface's rms velocity u (the longer waves' orbits)."""
    k = 2.0 * math.pi / wavelength
    return 1.0 - math.cos(min(k * (math.sqrt(GRAVITY / k) + drift) * dt, math.pi))
