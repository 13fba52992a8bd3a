"""16-bit PNG previews. Written here because Pillow cannot write 16-bit-per-channel RGB."""

import struct
import zlib

import numpy as np

SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _chunk(tag: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + tag + data + struct.pack(">I", zlib.crc32(tag + data))


def png16(image: np.ndarray) -> bytes:
    """uint16 (h, w) grey or (h, w, 3) RGB as a PNG, each row filter 0 (none)."""
    if image.ndim not in (2, 3) or (image.ndim == 3 and image.shape[2] != 3):
        raise ValueError(f"png16 takes (h, w) or (h, w, 3) arrays, got shape {image.shape}")
    height, width = image.shape[:2]
    rows = np.ascontiguousarray(image, ">u2").view(np.uint8).reshape(height, -1)
    scanlines = np.hstack([np.zeros((height, 1), np.uint8), rows])
    colour = 0 if image.ndim == 2 else 2
    header = struct.pack(">IIBBBBB", width, height, 16, colour, 0, 0, 0)
    return SIGNATURE + _chunk(b"IHDR", header) + _chunk(b"IDAT", zlib.compress(scanlines.tobytes(), 6)) + _chunk(
        b"IEND", b"")


def quantise(values: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """Map [lo, hi] linearly onto [0, 65535], clipping outside."""
    scaled = (np.asarray(values, np.float64) - lo) * (65535.0 / (hi - lo))
    return np.clip(np.rint(scaled), 0, 65535).astype(np.uint16)
