"""Grid, output and foam settings of an ocean (not physics: the sea state lives in whitecap.sea)."""

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from whitecap.errors import WhitecapError
from whitecap.schema import OUTPUTS

Output = Literal[OUTPUTS]  # type: ignore[valid-type]
NormalsMethod = Literal["spectral", "finite-difference"]

# Successive cascade patches shrink by this irrational ratio, so their tilings never line up.
CASCADE_RATIO = 1.0 + math.sqrt(19.0)


class FoamSettings(BaseModel):
    """Whitecap coverage from the folding of the whole surface (MATH.md §Foam): a texel breaks where the
    Jacobian J of all cascades' summed displacement falls below the threshold; its foam then decays
    with the e-folding time `decay`. The threshold is calibrated so that the sea's mean foam is
    `coverage` times Monahan and O'Muircheartaigh's (1980) whitecap fraction, unless given."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    coverage: float = Field(1.0, ge=0.0, le=10.0,
                            description="whitecap coverage as a multiple of Monahan's observed fraction (1 = nature)")
    decay: float = Field(3.5, gt=0.0, le=60.0, description="e-folding time of a whitecap's foam, s")
    step: float = Field(0.25, gt=0.0, le=10.0, description="time step of the foam history, s")
    threshold: float | None = Field(None, ge=-2.0, le=1.0,
                                    description="Jacobian below which the surface breaks (default: calibrated)")
    ramp: float = Field(0.1, gt=0.0, le=2.0, description="Jacobian span over which breaking grows from 0 to full")
    warmup: float = Field(6.0, gt=0.0, le=100.0, description="history kept, in decay times")


class OceanSettings(BaseModel):
    """Everything about an ocean that is not the sea state."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    size: int = Field(256, ge=16, le=4096, description="grid samples per side N, a power of two")
    patch: float = Field(1000.0, ge=0.01, le=1.0e6, description="side of the largest patch, m")
    seed: int = Field(0, ge=0, lt=2**63, description="random seed of the wave amplitudes and phases")
    chop: float = Field(1.0, ge=0.0, le=3.0, description="choppiness λ, the scale of the horizontal displacement")
    cascades: int = Field(1, ge=1, le=4, description="number of patches, each 1+√19 times smaller than the last")
    cascade_patches: tuple[float, ...] | None = Field(
        None, description="explicit patch sides, largest first (overrides patch and cascades)"
    )
    normals: NormalsMethod = Field("spectral", description="how normals and the Jacobian are computed")
    foam: FoamSettings = FoamSettings()

    @field_validator("size")
    @classmethod
    def _power_of_two(cls, n: int) -> int:
        if n & (n - 1):
            raise ValueError(f"size must be a power of two from 16 to 4096, got {n}")
        return n

    @field_validator("cascade_patches")
    @classmethod
    def _patches(cls, patches: tuple[float, ...] | None) -> tuple[float, ...] | None:
        if patches is None:
            return None
        if not 1 <= len(patches) <= 4:
            raise ValueError("cascade_patches takes 1 to 4 patch sides")
        if any(not (0.01 <= p <= 1.0e6) for p in patches):
            raise ValueError("cascade_patches must each lie in [0.01, 1e6] m")
        if any(b >= a for a, b in zip(patches, patches[1:])):
            raise ValueError("cascade_patches must be strictly decreasing")
        return tuple(float(p) for p in patches)

    @property
    def patches(self) -> tuple[float, ...]:
        if self.cascade_patches is not None:
            return self.cascade_patches
        return tuple(self.patch / CASCADE_RATIO**c for c in range(self.cascades))


def parse_outputs(outputs: str | tuple[str, ...] | list[str]) -> frozenset[str]:
    names = (outputs,) if isinstance(outputs, str) else tuple(outputs)
    unknown = [name for name in names if name not in OUTPUTS]
    if unknown or not names:
        raise WhitecapError("outputs", f"must be a non-empty subset of {OUTPUTS}, got {names!r}")
    return frozenset(names)
