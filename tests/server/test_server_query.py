"""Point queries invert the choppy displacement and agree with the tiles, all cascades summed."""

import json

import numpy as np

from whitecap.config import load_config
from whitecap.ocean import Ocean


def test_queries_at_displaced_vertices_return_those_vertices(start_service, device):
    service = start_service(device, "--size", "64", "--patch", "300", "--chop", "1.2")
    t, patch, n = 5.5, 300.0, 64
    with service.client() as client:
        displacement = client.tile("displacement", t=t).array.astype(float)
        normal = client.tile("normal", t=t).array.astype(float)
        rng = np.random.default_rng(4)
        iy, ix = rng.integers(0, n, 200), rng.integers(0, n, 200)
        grid = np.stack([ix, iy], axis=-1) * (patch / n)
        points = grid + displacement[iy, ix, :2]
        answer = client.query(points, t=t)
        shifted = client.query(points + [3 * patch, -2 * patch], t=t)
    assert answer["t"] == t and answer["frame"] == -1 and answer["count"] == 200
    assert np.abs(displacement[..., :2]).max() > 0.3  # the test only means something with real chop
    np.testing.assert_allclose(answer["height"], displacement[iy, ix, 2], atol=1e-4)
    np.testing.assert_allclose(answer["displacement"], displacement[iy, ix], atol=1e-4)
    np.testing.assert_allclose(np.mod(answer["source"] - grid + patch / 2, patch) - patch / 2, 0.0, atol=1e-3)
    np.testing.assert_allclose(answer["normal"], normal[iy, ix], atol=1e-4)
    assert answer["residual"].max() < 1e-4
    np.testing.assert_allclose(shifted["height"], answer["height"], atol=1e-4)


def test_queries_sum_all_cascades_consistently_with_ocean_frame(shared_service, device):
    t = 9.0
    config = load_config(None, {"sea": {"spectrum": "jonswap", "wind_speed": 12.0, "fetch": 1e5},
                                "ocean": {"size": 32, "cascades": 2, "patch": 400.0}})
    points = np.random.default_rng(1).uniform(-500.0, 900.0, (300, 2))
    with shared_service.client() as client:
        answer = client.query(points, t=t)
    with Ocean.from_settings(config.sea, config.ocean, device=device) as ocean:
        frame = ocean.frame(t, ("displacement", "normal"))
    x0, y0 = answer["source"].T
    displaced = frame.sample("displacement", x0, y0)
    np.testing.assert_allclose(answer["displacement"], displaced, rtol=1e-6, atol=1e-6)
    np.testing.assert_allclose(np.array([x0, y0]).T + displaced[:, :2], points, atol=1e-4)
    np.testing.assert_allclose(answer["height"], displaced[:, 2], atol=1e-6)
    assert answer["residual"].max() < 1e-4
    assert np.all(answer["normal"][:, 2] > 0.0)
    np.testing.assert_allclose(np.linalg.norm(answer["normal"], axis=1), 1.0, rtol=1e-9)


def test_ten_thousand_points_now(shared_service):
    points = np.random.default_rng(2).uniform(0.0, 400.0, (10_000, 2))
    with shared_service.client() as client:
        before = client.clock()["t"]
        answer = client.query(points)
        after = client.clock()["t"]
    assert answer["count"] == 10_000 and answer["frame"] >= 0 and before - 0.1 <= answer["t"] <= after
    assert answer["height"].shape == (10_000,) and answer["normal"].shape == (10_000, 3)
    assert np.isfinite(answer["height"]).all() and answer["residual"].max() < 1e-3


def test_bodies_only_the_json_module_reads_are_read_as_it_reads_them(shared_service):
    points = [[12.25, -3.5], [401.0, 77.125]]
    utf16 = json.dumps({"points": points, "t": 2.0}).encode("utf-16")
    with shared_service.client() as client:
        plain = client.http.post("/v1/query", json={"points": points, "t": 2.0})
        wide = client.http.post("/v1/query", content=utf16, headers={"content-type": "application/json"})
    assert plain.status_code == wide.status_code == 200 and wide.content == plain.content
