"""EXR bytes of an Image through the official OpenEXR bindings, and the way back."""

import io
from dataclasses import dataclass
from typing import Any

import numpy as np
import OpenEXR

from whitecap.bake.layout import Image
from whitecap.bake.stages import NO_CLOCK, StageClock

COMPRESSION = {
    "none": OpenEXR.NO_COMPRESSION,
    "rle": OpenEXR.RLE_COMPRESSION,
    "zips": OpenEXR.ZIPS_COMPRESSION,
    "zip": OpenEXR.ZIP_COMPRESSION,
    "piz": OpenEXR.PIZ_COMPRESSION,
    "pxr24": OpenEXR.PXR24_COMPRESSION,
    "b44": OpenEXR.B44_COMPRESSION,
    "b44a": OpenEXR.B44A_COMPRESSION,
    "dwaa": OpenEXR.DWAA_COMPRESSION,
    "dwab": OpenEXR.DWAB_COMPRESSION,
}
_NEWER = {"htj2k256": "HTJ2K256_COMPRESSION", "htj2k32": "HTJ2K32_COMPRESSION", "zstd": "ZSTD_COMPRESSION"}  # 3.4+
COMPRESSION.update({name: getattr(OpenEXR, attr) for name, attr in _NEWER.items() if hasattr(OpenEXR, attr)})
DTYPES = {"half": np.float16, "float": np.float32}


def encode(image: Image, precision: str, compression: str, clock: StageClock = NO_CLOCK) -> bytes:
    """The file's bytes: the same image, precision and compression always give the same bytes. Encoded
    on the calling thread: a bake's parallelism is its writer threads, and OpenEXR's pool, a task per
    chunk (one scanline for none, rle and zips), cost more CPU than it saved: 2.0 -> 4.2 ms per 512²
    file uncompressed on 2 threads, 18 ms on one; rle 11 -> 17, zip 50 -> 52."""
    if OpenEXR.global_thread_count() != 0:
        OpenEXR.set_global_thread_count(0)
    dtype = DTYPES[precision]
    parts = []
    with clock("channels"):  # one plane per channel, out of the (N, N, 3) outputs
        for part in image.parts:
            header = {"compression": COMPRESSION[compression], "type": OpenEXR.scanlineimage, **part.attributes}
            channels = {name: np.ascontiguousarray(value, dtype=dtype) for name, value in part.channels.items()}
            parts.append((part.name, header, channels))
    with clock("encode"):
        if len(parts) == 1 and not parts[0][0]:
            exr = OpenEXR.File(parts[0][1], parts[0][2])
        else:
            exr = OpenEXR.File([OpenEXR.Part(header, channels, name) for name, header, channels in parts])
        stream = io.BytesIO()
        exr.write(stream)
        return stream.getvalue()


@dataclass(frozen=True)
class ReadPart:
    name: str
    header: dict[str, Any]
    channels: dict[str, np.ndarray]


def read(path: str) -> list[ReadPart]:
    """Every part of an EXR file with its header and one 2-D array per channel."""
    with OpenEXR.File(str(path), separate_channels=True) as exr:
        return [
            ReadPart(str(part.header.get("name", "")), dict(part.header),
                     {name: channel.pixels for name, channel in part.channels.items()})
            for part in exr.parts
        ]
