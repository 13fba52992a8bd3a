"""Image metrics of the visual regression suite, on 8-bit pictures (H, W, 3) and the camera's horizon row.

- horizon_contrast: (sky - sea) / sky of the mean luminance just above and just below the horizon.
- tiling: the largest autocorrelation of the high-passed sea at shifts of 30-300 px (at 1280 px wide;
  scaled with the width), where a patch that repeats shows as a peak at its period.
- contrast_drop: the largest ratio of local contrast between a band of 12 rows and the next band up
  towards the horizon: a ring of detail and a featureless band past it show as a sudden drop.
- glint_holes: the fraction of the glitter's core in dark holes wider than the gaps between sparkles.
"""

import math

import numpy as np

LUMA = np.array([0.2126, 0.7152, 0.0722])
REFERENCE_WIDTH = 1280
BAND = 12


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


def band_contrasts(image: np.ndarray, horizon: float, margin: int = 6) -> np.ndarray:
    """Local contrast (std of the high-passed luminance over its mean) of 12-row bands, from the bottom up."""
    light = luminance(image)
    detail = high_pass(light, 3.0)
    top = max(int(math.ceil(horizon)), 0) + margin
    bands = []
    for bottom in range(image.shape[0], top + BAND - 1, -BAND):
        rows = slice(bottom - BAND, bottom)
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
