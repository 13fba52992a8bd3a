"""SeaState: what the sea is, in users' terms, and the spectra the grid code samples."""

import math
from collections.abc import Mapping
from functools import cached_property
from typing import Any, Literal, Self

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from . import rules
from .dispersion import Dispersion
from .resolve import Resolved, resolve
from .scales import beaufort_to_u10, douglas_to_hs
from .spectra import PHILLIPS_AMPLITUDE
from .spreading import SpreadingName, spread

SpectrumName = Literal["phillips", "pierson-moskowitz", "jonswap", "tma", "table"]
TABLE_OMEGA = (1e-3, 1e3)  # rad/s: periods from 6 ms to 1.7 h
TABLE_S_MAX = 1e6  # m²·s/rad
HS_MAX = 30.0  # m: the largest Hs a sea may have, given (hs) or from a table
Table = tuple[tuple[float, float], ...]


class SeaState(BaseModel):
    """A sea state. SI units; angles in degrees; ω in rad/s, k in rad/m.

    `hs` and `tp` are read back as the sea's own Hs (4√m0) and peak period, which equal the
    inputs when given (the inputs are stored in `hs_input` and `tp_input`).
    """

    model_config = ConfigDict(
        frozen=True, extra="forbid", allow_inf_nan=False,
        validate_by_alias=True, validate_by_name=True, serialize_by_alias=True,
    )

    spectrum: SpectrumName = Field("jonswap", description="shape of the wave spectrum")
    wind_speed: float | None = Field(None, ge=0.0, le=60.0, description="wind speed U10, m/s; 0 is a calm sea")
    wind_direction: float = Field(0.0, description="direction the wind blows towards, degrees: 0 = +x, 90 = +y")
    fetch: float | None = Field(None, ge=10.0, le=1e7, description="distance the wind has blown over water, m")
    depth: float | None = Field(None, ge=0.1, le=1e5, description="water depth, m")
    hs_input: float | None = Field(None, alias="hs", ge=1e-6, le=HS_MAX,
                                   description="significant wave height Hs the sea is scaled to, m")
    tp_input: float | None = Field(None, alias="tp", ge=0.1, le=100.0,
                                   description="peak period, s (with hs or douglas)")
    gamma: float = Field(3.3, ge=1.0, le=7.0, description="JONSWAP peak enhancement γ")
    beaufort: float | None = Field(None, ge=0.0, le=12.0,
                                   description="wind as a Beaufort number, U10 = 0.836 B^1.5 (instead of wind_speed)")
    douglas: int | None = Field(None, ge=0, le=9, description="wave height as a Douglas sea degree (instead of hs)")
    spreading: SpreadingName = Field("donelan-banner", description="directional spreading function")
    swell: float = Field(0.0, ge=0.0, le=1.0, description="Horvath's swell parameter ξ, from 0 (wind sea) to 1")
    phillips_amplitude: float = Field(PHILLIPS_AMPLITUDE, ge=0.0, le=1.0,
                                      description="amplitude A of the Phillips spectrum")
    small_wave_cutoff: float = Field(0.0, ge=0.0, le=1e3,
                                     description="length l below which waves fade as exp(−k²l²), m")
    capillary: bool = Field(False, description="surface tension in the dispersion relation")
    loop_period: float | None = Field(None, ge=1.0, le=1e7,
                                      description="period after which the sea repeats, s (quantises ω)")
    table: Table | None = Field(None, description="(ω rad/s, S m²·s/rad) pairs for spectrum='table'")

    @field_validator("table")
    @classmethod
    def _check_table(cls, table: Table | None) -> Table | None:
        if table is None:
            return None
        omega = [w for w, _ in table]
        if len(table) < 2 or any(b <= a for a, b in zip(omega, omega[1:])):
            raise ValueError("table needs at least 2 (omega, S) pairs with strictly increasing omega")
        if not all(TABLE_OMEGA[0] <= w <= TABLE_OMEGA[1] and 0.0 <= s <= TABLE_S_MAX for w, s in table):
            raise ValueError(f"table omega must lie in [{TABLE_OMEGA[0]}, {TABLE_OMEGA[1]}] rad/s "
                             f"and S in [0, {TABLE_S_MAX}] m²·s/rad")
        return table

    @model_validator(mode="after")
    def _check_and_resolve(self) -> Self:
        found = rules.problems(self)
        if found:
            raise ValueError("; ".join(found))
        _ = self._resolved  # resolve now, so a target with no energy to scale is a ValidationError
        if self.spectrum == "table" and self.target_hs is None and self.hs > HS_MAX:
            raise ValueError(f"table: its Hs (4 sqrt(m0)) is {self.hs:.4g} m; at most {HS_MAX:g} m, as for hs "
                             "(or give hs to scale it)")
        return self

    @cached_property
    def _resolved(self) -> Resolved:
        # NOTE: a cached_property, not a PrivateAttr: pydantic's == compares private attributes
        # (these hold closures) but skips cached properties, so equal settings stay equal.
        return resolve(self)

    def model_copy(self, *, update: Mapping[str, Any] | None = None, deep: bool = False) -> Self:
        """A validated copy (`deep` is moot: the model is immutable). pydantic's own model_copy
        skips validation and would carry the original's cached spectrum into other settings."""
        fields = type(self).model_fields
        data = self.model_dump(by_alias=True)
        for key, value in (update or {}).items():
            data[(fields[key].alias or key) if key in fields else key] = value
        return type(self).model_validate(data)

    @property
    def wind_speed_u10(self) -> float | None:
        """U10 (m/s) from wind_speed or beaufort; None when neither is given."""
        if self.beaufort is not None:
            return beaufort_to_u10(self.beaufort)
        return self.wind_speed

    @property
    def target_hs(self) -> float | None:
        """The Hs the user asked for (hs, or the Douglas degree's height), m."""
        return douglas_to_hs(self.douglas) if self.douglas is not None else self.hs_input

    @property
    def target_variance(self) -> float | None:
        """(Hs_target/4)², m², when a target height was given; the grid scales Var[h] to it."""
        return None if self.target_hs is None else (self.target_hs / 4.0) ** 2

    @property
    def wind_unit(self) -> tuple[float, float]:
        angle = math.radians(self.wind_direction % 360.0)
        return math.cos(angle), math.sin(angle)

    @property
    def m0(self) -> float:
        """∫S dω = ∫∫Ψ d²k of the continuous spectrum, m²."""
        return self._resolved.radial.m0

    @property
    def hs(self) -> float:
        """4√m0, m: the target when one was given, 0 for a calm sea."""
        return 4.0 * math.sqrt(self.m0)

    @property
    def peak_omega(self) -> float:
        """ωp, rad/s: the JONSWAP/PM shape parameter, or the peak of S(ω) for phillips and
        table; 0 for a calm sea."""
        return self._resolved.radial.peak_omega

    @property
    def tp(self) -> float:
        """2π/ωp, s; 0 for a calm sea."""
        return 2.0 * math.pi / self.peak_omega if self.peak_omega > 0.0 else 0.0

    def dispersion(self, k: np.ndarray) -> np.ndarray:
        """ω(k), rad/s, with this sea's depth and capillary setting (not quantised)."""
        return Dispersion(self.depth, self.capillary).omega(k)

    def omega_spectrum(self, omega: np.ndarray) -> np.ndarray:
        """One-sided S(ω), m²·s/rad."""
        return self._resolved.radial.frequency(np.asarray(omega, dtype=np.float64))

    def directional_spectrum(self, kx: np.ndarray, ky: np.ndarray) -> np.ndarray:
        """Ψ(k) = S(ω(k)) D(ω, θ) (dω/dk)/k, m²·(rad/m)⁻², on wave vectors (kx, ky); Ψ(0) = 0."""
        kx, ky = np.broadcast_arrays(np.asarray(kx, dtype=np.float64), np.asarray(ky, dtype=np.float64))
        k = np.hypot(kx, ky)
        energy = self._resolved.radial.wavenumber(k)
        live = energy > 0
        out = np.zeros_like(k)
        if not live.any():
            return out
        (wx, wy), kxl, kyl, kl = self.wind_unit, kx[live], ky[live], k[live]
        theta = np.arctan2(kyl * wx - kxl * wy, kxl * wx + kyl * wy)
        ratio = self.dispersion(kl) / self.peak_omega
        shape = spread(self.spreading, ratio, theta, self.swell, self._resolved.wave_age)
        out[live] = energy[live] * shape / kl
        return out
