"""What a bake is: the ocean configuration plus how frames are timed, chosen and stored.

Everything here except `frames` decides the bytes of a frame, so it is the bake's identity: a
manifest written with other values is refused on resume. `frames` only says how many to bake, so a
larger `frames` extends a finished bake.
"""

import hashlib
import json
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator

from whitecap.config import OceanConfig
from whitecap.settings import OUTPUTS

Layout = Literal["whitecap", "blender"]
Precision = Literal["half", "float"]
Compression = Literal["none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab",
                      "htj2k256", "htj2k32", "zstd"]  # the last three: OpenEXR 3.4 and later (bake.exr.COMPRESSION)
Backend = Literal["opencl", "reference"]
BLENDER_OUTPUTS = ("displacement", "normal", "foam")
# lossless, read by every OpenEXR, and the most bytes saved per CPU second of the codecs that are
# (whitecap bench's codec table): ocean fields are noise to zip, which saves 14 % more for 4x the CPU
DEFAULT_COMPRESSION = "rle"
MAX_FRAMES = 999_999  # frame_NNNNNN.exr names then sort in frame order


class BakeOptions(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

    frames: int = Field(ge=1, le=MAX_FRAMES, description="frames to bake")
    fps: float = Field(gt=0.0, le=1000.0, description="frames per second")
    start: float = Field(0.0, ge=-1e9, le=1e9, description="time of the first frame, s")
    layout: Layout = "whitecap"
    outputs: tuple[str, ...] = OUTPUTS
    precision: Precision = "float"
    compression: Compression = DEFAULT_COMPRESSION
    backend: Backend = "opencl"
    height_channel: bool = Field(False, description="whitecap layout: write height as a channel of its own "
                                                    "also where displacement.Z holds the same values")

    @field_validator("outputs")
    @classmethod
    def _known_outputs(cls, outputs: tuple[str, ...], info: ValidationInfo) -> tuple[str, ...]:
        unknown = [name for name in outputs if name not in OUTPUTS]
        if unknown or not outputs:
            raise ValueError(f"must be a non-empty subset of {', '.join(OUTPUTS)}")
        extra = [name for name in outputs if name not in ("height", *BLENDER_OUTPUTS)]
        if info.data.get("layout") == "blender" and extra:
            raise ValueError(f"the blender layout has no file for {', '.join(extra)}; "
                             f"choose among height, {', '.join(BLENDER_OUTPUTS)}")
        return tuple(name for name in OUTPUTS if name in outputs)  # canonical order, no repeats

    @field_validator("height_channel")
    @classmethod
    def _height_channel_in_its_layout(cls, height_channel: bool, info: ValidationInfo) -> bool:
        if height_channel and info.data.get("layout") == "blender":
            raise ValueError("the blender layout keeps height in its disp file's G channel; leave it off or "
                             "choose the whitecap layout")
        return height_channel

    @property
    def file_outputs(self) -> tuple[str, ...]:
        """The outputs the files hold, and so the ones computed: height alone only where no
        displacement.Z holds it already (or height_channel asks for it)."""
        if "displacement" in self.outputs and not self.height_channel:
            return tuple(name for name in self.outputs if name != "height")
        return self.outputs

    def time(self, index: int) -> float:
        """t of frame `index` (0-based): start + index / fps, in float64."""
        return self.start + index / self.fps

    @property
    def fps_rational(self) -> Fraction:
        return Fraction(repr(self.fps)).limit_denominator(1_000_000)

    def identity(self) -> dict[str, Any]:
        return self.model_dump(mode="json", exclude={"frames"})


@dataclass(frozen=True)
class BakeJob:
    """A bake as a worker needs it: plain, JSON-able parameters plus where files go."""

    parameters: dict[str, Any]  # {"sea": ..., "ocean": ..., "bake": BakeOptions.identity()}
    out_dir: str
    device: str | None = None
    processes_per_host: int = 1  # bake processes sharing a host's cores and memory (Dask workers on it)

    @classmethod
    def of(cls, config: OceanConfig, options: BakeOptions, out_dir: str, device: str | None = None) -> "BakeJob":
        return cls(canonical({**config.as_dict(), "bake": options.identity()}), out_dir, device)

    @property
    def fingerprint(self) -> str:
        return fingerprint(self.parameters)


def canonical(value: Any) -> Any:
    """value as it reads back from JSON, so a parameter set compares equal to its stored copy."""
    return json.loads(json.dumps(value, sort_keys=True, allow_nan=False))


def fingerprint(parameters: dict[str, Any]) -> str:
    text = json.dumps(parameters, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def differences(old: Any, new: Any, prefix: str = "") -> list[str]:
    """Dotted paths where two parameter sets differ, with both values: 'ocean.size: 256 -> 512'."""
    if isinstance(old, dict) and isinstance(new, dict):
        found = []
        for key in sorted(set(old) | set(new)):
            path = f"{prefix}.{key}" if prefix else key
            found += differences(old.get(key, "(unset)"), new.get(key, "(unset)"), path)
        return found
    return [] if old == new else [f"{prefix}: {_short(old)} -> {_short(new)}"]


def _short(value: Any) -> str:
    text = json.dumps(value) if not isinstance(value, str) else value
    return text if len(text) <= 40 else text[:37] + "..."


def frame_number(index: int) -> int:
    """Frame numbers count from 1 (Blender's first frame), indices from 0."""
    return index + 1
