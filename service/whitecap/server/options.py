"""What a running service is allowed to do: its limits, its token, its shared-memory ring and CORS."""

from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator

from whitecap.server.wallclock import ClockOptions
from whitecap.settings import OUTPUTS, Output


class Limits(BaseModel):
    """Per-request and per-service bounds; every one is a flag of `whitecap serve`."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    max_size: int = Field(1024, ge=16, le=4096, description="largest grid N the service accepts")
    max_tile_samples: int = Field(1 << 22, ge=1, description="most samples in one tile after LOD")
    max_points: int = Field(10_000, ge=1, le=1_000_000, description="most points in one query")
    max_rate: float = Field(60.0, gt=0.0, le=240.0, description="highest stream rate and tick rate, Hz")
    max_subscribers: int = Field(16, ge=0, le=1024, description="most WebSocket subscribers at once")
    max_pending: int = Field(32, ge=1, le=4096, description="most tile and query computations waiting")
    max_body_bytes: int = Field(4 << 20, ge=1024, description="largest request body, bytes")
    max_clock_rate: float = Field(64.0, ge=0.0, le=1.0e4, description="fastest simulation clock, sim s per s")
    max_connections: int = Field(256, ge=1, le=65536, description="most open connections; more are answered 503")
    keep_alive: float = Field(5.0, gt=0.0, le=600.0, description="seconds an idle keep-alive connection stays open")
    head_timeout: float = Field(10.0, gt=0.0, le=600.0, description="seconds a new connection has to send its request head")


class ServiceOptions(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid")

    host: str = "127.0.0.1"
    port: int = Field(8000, ge=0, le=65535)
    token: str | None = Field(None, min_length=1)
    device: str | None = None
    backend: Literal["opencl", "reference"] = "opencl"
    fps: float = Field(30.0, gt=0.0, le=240.0, description="tick rate of the shared-memory ring, Hz")
    shm: str | None = Field(None, min_length=1, max_length=200, pattern=r"^/?[A-Za-z0-9_.-]+$")
    shm_slots: int = Field(4, ge=2, le=64)
    shm_channels: tuple[Output, ...] = ("height", "displacement", "normal", "foam")
    cors_origins: tuple[str, ...] = ()
    allowed_hosts: tuple[str, ...] = ()  # Host names served besides addresses and localhost; "*": any
    viewer: Path | None = None
    limits: Limits = Limits()
    clock: ClockOptions = ClockOptions()
    follow: str | None = Field(None, pattern=r"^https?://", description="the leader's URL, when following one")

    @field_validator("shm_channels")
    @classmethod
    def _known_order(cls, channels: tuple[str, ...]) -> tuple[str, ...]:
        if not channels:
            raise ValueError(f"shm_channels must name at least one of {OUTPUTS}")
        return tuple(name for name in OUTPUTS if name in channels)

    @property
    def shm_name(self) -> str | None:
        return None if self.shm is None else self.shm.lstrip("/")
