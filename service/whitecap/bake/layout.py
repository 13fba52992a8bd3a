"""Which files a frame becomes, and what each channel and row of them means (README.md here).

whitecap layout: one file per frame, `frame_000001.exr`, one part per cascade (part `cascade0`, ...),
channels `height`, `displacement.X/Y/Z`, `normal.X/Y/Z`, `jacobian`, `foam` as in `Ocean.frame`:
row j, column i hold the sample at (x, y) = (i, j) * patch / N, the first row first.

blender layout: Blender's Ocean-modifier cache, `disp_0001.exr`, `normal_0001.exr`, `foam_0001.exr`
(one folder per cascade when there are several). RGBA; Blender's ocean is Y-up inside, so
disp = (Dx, h, Dy, 1), normal = (nx, nz, ny, 1), foam = (f, f, f, 1); rows run bottom to top (row 0
of the file is y = (N - 1) * patch / N), since Blender flips EXR rows into its bottom-up images.
"""

import json
from dataclasses import dataclass
from typing import Any

import numpy as np

from whitecap.bake.options import BakeOptions, frame_number
from whitecap.ocean import Frame
from whitecap.schema import EXR_CHANNELS

FILE_DIGITS = {"whitecap": 6, "blender": 4}
WHITECAP_UNITS = "height, displacement: m; normal: unit vector, z up; jacobian, foam: dimensionless"
BLENDER_UNITS = "disp: m (R = x, G = up, B = y); normal: unit vector (R = x, G = up, B = y); foam: 0..1"
WHITECAP_AXES = "column i: x = i * patch / N; row j (first row first): y = j * patch / N; z up"
BLENDER_AXES = "column i: x = i * patch / N; row j (first row last): y = (N - 1 - j) * patch / N"


@dataclass(frozen=True)
class Part:
    name: str
    channels: dict[str, np.ndarray]  # 2-D, [row, column]
    attributes: dict[str, Any]


@dataclass(frozen=True)
class Image:
    path: str  # relative to the bake folder, '/'-separated
    parts: tuple[Part, ...]


def frame_images(frame: Frame, options: BakeOptions, parameters: dict[str, Any], version: str) -> list[Image]:
    """The files of one frame, in a fixed order."""
    if options.layout == "blender":
        return _blender(frame, options, parameters, version)
    return [_whitecap(frame, options, parameters, version)]


def frame_paths(index: int, options: BakeOptions, cascades: int) -> list[str]:
    """The same names frame_images gives, without computing the frame."""
    number = frame_number(index)
    if options.layout == "whitecap":
        return [f"frame_{number:0{FILE_DIGITS['whitecap']}d}.exr"]
    return [f"{_folder(c, cascades)}{kind}_{number:0{FILE_DIGITS['blender']}d}.exr"
            for c in range(cascades) for kind, _ in _blender_kinds(options.outputs)]


def attributes(frame: Frame, cascade: int, options: BakeOptions, parameters: dict[str, Any], version: str,
               units: str, axes: str) -> dict[str, Any]:
    number, patch = frame_number(frame.index), frame.patches[cascade]
    size = next(iter(frame.cascade(cascade).values())).shape[0]
    description = {
        "whitecap": version,
        "parameters": parameters,
        "frame": {"index": frame.index, "number": number, "t": frame.t},
        "cascade": {"index": cascade, "count": len(frame.patches), "patch": patch, "size": size},
        "units": units,
        "axes": axes,
    }
    return {
        "framesPerSecond": options.fps_rational,
        "whitecap.time": frame.t,
        "whitecap.frame": number,
        "whitecap.fps": options.fps,
        "whitecap.patch": patch,
        "whitecap.cascade": cascade,
        "whitecap.units": units,
        "whitecap.parameters": json.dumps(description, sort_keys=True, allow_nan=False),
    }


def _whitecap(frame: Frame, options: BakeOptions, parameters: dict[str, Any], version: str) -> Image:
    parts = []
    for c, fields in _cascades(frame):
        channels: dict[str, np.ndarray] = {}
        for name in options.file_outputs:
            value = fields[name]
            if value.ndim == 3:
                channels.update({channel: value[..., i] for i, channel in enumerate(EXR_CHANNELS[name])})
            else:
                channels[name] = value
        meta = attributes(frame, c, options, parameters, version, WHITECAP_UNITS, WHITECAP_AXES)
        parts.append(Part(f"cascade{c}", channels, meta))
    return Image(frame_paths(frame.index, options, len(frame.patches))[0], tuple(parts))


def _cascades(frame: Frame) -> list[tuple[int, dict[str, np.ndarray]]]:
    """(index, fields) of every cascade: a bake computes them all."""
    return [(c, frame.cascade(c)) for c in range(len(frame.patches))]


def _folder(cascade: int, cascades: int) -> str:
    return "" if cascades == 1 else f"cascade_{cascade}/"


def _blender_kinds(outputs: tuple[str, ...]) -> list[tuple[str, str]]:
    """(file prefix, output it comes from) for the outputs asked for."""
    kinds = []
    if "displacement" in outputs or "height" in outputs:  # disp holds h in G, from either
        kinds.append(("disp", "displacement" if "displacement" in outputs else "height"))
    kinds += [(kind, name) for kind, name in (("normal", "normal"), ("foam", "foam")) if name in outputs]
    return kinds


def blender_rgba(kind: str, value: np.ndarray) -> np.ndarray:
    """(N, N, 4) RGBA in Blender's cache convention from a whitecap output [iy, ix]."""
    if kind == "disp" and value.ndim == 2:  # height only: no chop, as Blender bakes with chop 0
        value = np.stack([np.zeros_like(value), np.zeros_like(value), value], axis=-1)
    if kind in ("disp", "normal"):
        rgb = value[..., [0, 2, 1]]  # whitecap (x, y, z-up) -> Blender (x, up, y)
    else:
        rgb = np.repeat(value[..., None], 3, axis=-1)
    rgba = np.concatenate([rgb, np.ones_like(rgb[..., :1])], axis=-1)
    return np.flipud(rgba)


def _blender(frame: Frame, options: BakeOptions, parameters: dict[str, Any], version: str) -> list[Image]:
    images = []
    paths = iter(frame_paths(frame.index, options, len(frame.patches)))
    for c, fields in _cascades(frame):
        meta = attributes(frame, c, options, parameters, version, BLENDER_UNITS, BLENDER_AXES)
        for kind, name in _blender_kinds(options.outputs):
            rgba = blender_rgba(kind, fields[name])
            channels = {channel: rgba[..., i] for i, channel in enumerate("RGBA")}
            images.append(Image(next(paths), (Part("", channels, meta),)))
    return images
