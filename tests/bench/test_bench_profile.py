"""--profile: a profiling queue keeps each command's event under its stage; a plain queue keeps none."""

import pytest

from whitecap import Ocean
from whitecap.bench.grid import OUTPUT_SETS, WHITECAP, Case
from whitecap.bench.oceans import open_ocean
from whitecap.bench.profile import profile_case, profile_table
from whitecap.config import load_config

CONFIG = load_config(None)


@pytest.mark.parametrize("outputs, normals", [("height", None), ("frame", "finite-difference"), ("all", "spectral")])
def test_profile_counts_launches_and_times_every_stage(device, outputs, normals):
    case = Case(WHITECAP, device, 32, 1, outputs, normals)
    with open_ocean(CONFIG, device, 32, 1, normals or "spectral", profiling=True) as ocean:
        profile = profile_case(ocean, case, t=50.0, frames=4)
        fused = ocean.backend.fuses_height(frozenset(OUTPUT_SETS[outputs]))
    passes = ("fft pass 2 + height",) if fused else ("fft pass 2", "surface")
    computing = ("fft pass 1 + evolve", *passes)
    assert profile.launches >= len(computing)
    assert {*computing, "download"} <= set(profile.stages_ms)
    assert all(profile.stages_ms[stage] > 0.0 for stage in computing)
    assert profile.stages_ms["download"] >= 0.0  # a map of host memory on a CPU can take no time
    assert 0.0 < profile.device_ms <= profile.wall_ms * 1.05 + 0.05  # an in-order queue, finished in frame()
    assert "launches/frame" in profile_table([profile]).terminal()


def test_without_profiling_no_event_is_kept(device):
    with Ocean(CONFIG.sea, size=32, device=device) as ocean:
        ocean.frame(1.0, ("height", "normal"))
        assert ocean.backend.runtime.events == []
        with pytest.raises(ValueError, match="profiling queue"):
            profile_case(ocean, Case(WHITECAP, device, 32, 1, "height", None), t=1.0, frames=1)
