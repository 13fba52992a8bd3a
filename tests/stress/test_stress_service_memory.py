"""Sea changes do not pile up: after a warm-up, 1 000 PUT /v1/sea leave the service's resident memory
within a bound (each kept version cost 50-65 kB without a plateau)."""

import httpx
import pytest

from service_attacks import memory_kb, serving

from stress_scale import scaled

pytestmark = pytest.mark.stress
WARM_UP = 100
CHANGES = scaled(1000)
SEAS = ({"spectrum": "jonswap", "wind_speed": 9.0, "fetch": 5e4}, {"spectrum": "jonswap", "hs": 1.5, "tp": 7.0})


def test_a_thousand_sea_changes_keep_memory_bounded(tmp_path, device):
    with serving(tmp_path, device, "--size", "16") as service, httpx.Client(base_url=service.url) as http:
        def change(count: int) -> None:
            for i in range(count):
                answer = http.put("/v1/sea", json=SEAS[i % 2], timeout=60)
                assert answer.status_code == 200, answer.text

        change(WARM_UP)
        before = memory_kb(service.process.pid)
        change(CHANGES)
        grown_kb = memory_kb(service.process.pid) - before
        version = http.get("/v1/sea").json()["version"]
    assert version == WARM_UP + CHANGES
    assert grown_kb < 8 * 1024, f"{grown_kb} kB over {CHANGES} changes"  # 50-65 MB before
