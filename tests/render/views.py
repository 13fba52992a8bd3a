"""The visual regression suite's fixed views: seas of Beaufort 2, 5 and 8 seen from 3 m to 5 km with the
sun in front, behind and low, shared by the tests (both renderers) and tests/render/gallery.py."""

from dataclasses import dataclass

BEAUFORT = (2, 5, 8)


@dataclass(frozen=True)
class Shot:
    beaufort: int
    camera: tuple[float, float, float, float, float]  # x, y, z, yaw, pitch
    sun: tuple[float, float]  # elevation, azimuth (degrees)
    fov: float = 60.0

    @property
    def altitude(self) -> float:
        return self.camera[2]


def _shots() -> dict[str, Shot]:
    shots = {}
    for b in BEAUFORT:
        shots[f"b{b}_3m_sun_behind"] = Shot(b, (0.0, 0.0, 3.0, 0.0, -3.0), (30.0, 180.0))
        shots[f"b{b}_3m_sun_front"] = Shot(b, (0.0, 0.0, 3.0, 0.0, -3.0), (20.0, 0.0))
        shots[f"b{b}_50m_sun_behind"] = Shot(b, (0.0, 0.0, 50.0, 0.0, -12.0), (35.0, 180.0))
        shots[f"b{b}_50m_low_sun"] = Shot(b, (0.0, 0.0, 50.0, 0.0, -6.0), (5.0, 0.0))
        shots[f"b{b}_1km"] = Shot(b, (0.0, 0.0, 1000.0, 30.0, -25.0), (40.0, 120.0))
        shots[f"b{b}_5km"] = Shot(b, (0.0, 0.0, 5000.0, 30.0, -35.0), (40.0, 120.0))
        shots[f"b{b}_5km_down"] = Shot(b, (0.0, 0.0, 5000.0, 30.0, -90.0), (40.0, 120.0))
    return shots


SHOTS = _shots()
