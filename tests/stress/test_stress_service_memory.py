"""Sea changes do not pile up: after a warm-up, 1 000 PUT /v1/sea leave the service's resident memory
within a bound. The service keeps a bounded number of versions, and the OpenCL engines of every sea
share one context and its programs per device (a context's native memory outlives its release)."""

import httpx
import pytest

from service_attacks import memory_kb, serving

from stress_scale import scaled

pytestmark = [pytest.mark.stress, pytest.mark.alone]
WARM_UP = 100
KB_PER_CHANGE = 1.5  # the bound, 1.5 MB over 1 000 changes: keeping every version cost 2.9 kB each here
MAX_WINDOWS = 8
SEAS = ({"spectrum": "jonswap", "wind_speed": 9.0, "fetch": 5e4}, {"spectrum": "jonswap", "hs": 1.5, "tp": 7.0})


def grown_kb(service, changes: int, warm_up: int = WARM_UP) -> int:
    with httpx.Client(base_url=service.url, timeout=60) as http:
        def change(count: int) -> None:
            for i in range(count):
                answer = http.put("/v1/sea", json=SEAS[i % 2])
                assert answer.status_code == 200, answer.text

        start = http.get("/v1/sea").json()["version"]
        change(warm_up)
        before = memory_kb(service.process.pid)
        change(changes)
        assert http.get("/v1/sea").json()["version"] == start + warm_up + changes
    return memory_kb(service.process.pid) - before


def test_a_thousand_sea_changes_keep_memory_bounded(tmp_path):
    changes = scaled(1000)
    with serving(tmp_path, "0", "--size", "16", "--backend", "reference") as service:
        grown = grown_kb(service, changes)
    assert grown < KB_PER_CHANGE * changes, f"{grown} kB over {changes} changes"


def test_sea_changes_on_opencl_keep_memory_bounded(tmp_path, device):
    """The driver's and the allocator's pools grow over the first thousand or so changes (2 MB here), then
    stop: a window of changes that grows less than the bound must come within MAX_WINDOWS. Memory kept
    per change (a leak) would grow every window by as much."""
    window, grown = scaled(250), []
    with serving(tmp_path, device, "--size", "16") as service:
        while len(grown) < MAX_WINDOWS and (not grown or grown[-1] >= KB_PER_CHANGE * window):
            grown.append(grown_kb(service, window, warm_up=0 if grown else WARM_UP))
    assert grown[-1] < KB_PER_CHANGE * window, f"kB grown in each window of {window} changes: {grown}"
