"""The water lighting's maths: the shared vectors (Python's shade_water and the viewer's GLSL shadeWater,
on the viewer's own sky texture, give the same radiance and display values), and what the lighting
promises: foam blends linearly towards white, a rough sea reflects less at grazing angles, the glint
has no hole where the mean normal turns from the sun, and the sky's mip levels hold its mean."""

import functools
import http.server
import json
import math
import threading
from pathlib import Path

import numpy as np
import pytest

from whitecap.render.lighting import Optics, Surface, foam_radiance, glint, mean_fresnel, normalise, shade_water
from whitecap.render.lighting_vectors import air_vectors, foam_vectors, vectors
from whitecap.render.mips import pyramid, sample_tile
from whitecap.render.sky import Sun, sky_levels

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
VECTORS = HERE / "lighting_vectors.json"


def test_python_reproduces_the_shared_vectors():
    stored = json.loads(VECTORS.read_text())["cases"]
    fresh = vectors()
    assert len(stored) == len(fresh) >= 8
    for old, new in zip(stored, fresh):
        assert old["sun"] == new["sun"] and old["depth"] == new["depth"]
        np.testing.assert_allclose(new["radiance"], old["radiance"], rtol=1e-9, atol=1e-12)
        assert old["display"] == new["display"]
    stored_foam = json.loads(VECTORS.read_text())["foam"]
    for old, new in zip(stored_foam, foam_vectors(), strict=True):
        np.testing.assert_allclose(new["cover"], old["cover"], rtol=1e-9, atol=1e-12)
    for old, new in zip(json.loads(VECTORS.read_text())["air"], air_vectors(), strict=True):
        for name in ("sky", "hazed", "sea_distance"):
            np.testing.assert_allclose(new[name], old[name], rtol=1e-9, atol=1e-12)


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, format: str, *args) -> None:
        pass


@pytest.fixture(scope="module")
def repo_server():
    """The repository over HTTP on a loopback port, so a page can import the viewer's modules."""
    handler = functools.partial(QuietHandler, directory=str(REPO))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()
    thread.join()


@pytest.fixture(scope="module")
def parity_page(browser, repo_server):
    page = browser.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda e: errors.append(str(e)))
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.goto(f"{repo_server}/tests/render/lighting_parity.html")
    page.wait_for_function("window.parityReady === true", timeout=60_000)
    yield page, errors
    page.close()


def glsl_results(parity_page, key: str, function: str) -> tuple[list[dict], list[dict]]:
    """The shared vectors under `key`, and what the page's window.<function> gives for them."""
    page, errors = parity_page
    cases = json.loads(VECTORS.read_text())[key]
    results = page.evaluate(f"(cases) => window.{function}(cases)", cases)
    assert not errors, errors
    return cases, results


def test_the_glsl_lighting_gives_the_same_radiance(parity_page):
    cases, results = glsl_results(parity_page, "cases", "parity")
    worst_relative, worst_display = 0.0, 0
    for case, result in zip(cases, results):
        want, got = np.asarray(case["radiance"]), np.asarray(result["radiance"])
        relative = np.abs(got - want) / (np.abs(want) + 1e-3)
        worst_relative = max(worst_relative, float(relative.max()))
        worst_display = max(worst_display, int(np.abs(np.asarray(result["display"]) - np.asarray(case["display"])).max()))
    print(f"GLSL against Python: radiance within {worst_relative:.3%}, display within {worst_display}/255")
    assert worst_relative < 0.01, f"GLSL radiance differs by up to {worst_relative:.2%}"
    assert worst_display <= 1, f"GLSL display values differ by up to {worst_display}/255"


def test_the_glsl_foam_streaks_are_the_same(parity_page):
    cases, results = glsl_results(parity_page, "foam", "parityFoam")
    for case, result in zip(cases, results, strict=True):
        np.testing.assert_allclose(result["detail"], case["detail"], atol=2e-3)
        np.testing.assert_allclose(result["cover"], case["cover"], atol=2e-2)


def test_the_glsl_sky_air_and_curved_sea_are_the_same(parity_page):
    cases, results = glsl_results(parity_page, "air", "parityAir")
    for case, result in zip(cases, results, strict=True):
        for name in ("sky", "hazed"):
            np.testing.assert_allclose(result[name], case[name], rtol=2e-3, atol=1e-4, err_msg=f"{name} {case['sun']}")
        np.testing.assert_allclose(result["seaDistance"], case["sea_distance"], rtol=2e-3, err_msg=f"{case['altitude']} m")


def surface(view_elevation: float, slope=(0.0, 0.0), variance=(0.01, 0.01), foam=0.0, count: int = 1) -> Surface:
    e = math.radians(view_elevation)
    view = np.tile([math.cos(e), 0.0, math.sin(e)], (count, 1))
    return Surface(np.tile(slope, (count, 1)), np.tile(variance, (count, 1)), view, np.zeros(count), np.full(count, foam))


def test_foam_is_a_linear_blend_towards_white_foam():
    sun = Sun(30.0, 0.0).direction  # behind the eye
    sky = sky_levels(sun)
    shades = [shade_water(surface(20.0, foam=w), sun, sky, np.zeros(2), Optics(), None)[0] for w in (0.0, 0.25, 0.5, 1.0)]
    np.testing.assert_allclose(shades[1], 0.75 * shades[0] + 0.25 * shades[3], rtol=1e-12)
    np.testing.assert_allclose(shades[2], 0.5 * shades[0] + 0.5 * shades[3], rtol=1e-12)
    white = foam_radiance(np.array([[0.0, 0.0, 1.0]]), sun, sky[0], Optics())[0]
    np.testing.assert_allclose(shades[3], white)
    assert np.ptp(white) / white.mean() < 0.25, "foam is white, not tinted"
    assert white.mean() > 8.0 * shades[0].mean(), "foam is far brighter than the water under it"


def test_a_rough_sea_reflects_less_at_grazing_angles():
    cosine = np.array([0.02, 0.1, 0.5, 1.0])
    mirror = mean_fresnel(cosine, np.zeros(4))
    np.testing.assert_allclose(mirror, 0.02 + 0.98 * (1.0 - cosine) ** 5)
    rough = mean_fresnel(cosine, np.full(4, 0.2))
    assert np.all(rough[:2] < 0.6 * mirror[:2]) and abs(rough[-1] - mirror[-1]) < 1e-12


def test_the_glint_has_no_hole_where_the_mean_normal_turns_from_the_sun():
    sun = normalise(np.array([[1.0, 0.0, 0.05]]))[0]  # a low sun
    tilt = np.linspace(-0.3, 0.3, 121)  # slope along the sun's azimuth: n turns away from the sun at tilt > 0.05
    n = normalise(np.stack([tilt, np.zeros_like(tilt), np.ones_like(tilt)], axis=-1))
    v = np.tile(normalise(np.array([[-1.0, 0.0, 0.1]]))[0], (len(tilt), 1))
    g = glint(n, v, sun, np.full((len(tilt), 2), 0.02))
    assert np.all(np.isfinite(g)) and np.all(g > 0.0)
    jumps = np.abs(np.diff(np.log(g)))
    assert jumps.max() < 0.5, "the glint changes smoothly with the normal"


def test_mip_levels_keep_the_mean_and_a_coarse_read_is_the_mean():
    rng = np.random.default_rng(3)
    tile = rng.normal(size=(32, 32, 2))
    levels = pyramid(tile)
    assert [level.shape[0] for level in levels] == [32, 16, 8, 4, 2, 1]
    for level in levels:
        np.testing.assert_allclose(level.mean(axis=(0, 1)), tile.mean(axis=(0, 1)), atol=1e-12)
    x, y = rng.uniform(0, 100, 50), rng.uniform(0, 100, 50)
    np.testing.assert_allclose(sample_tile(levels, 100.0, x, y, np.full(50, 9.0)), np.tile(tile.mean(axis=(0, 1)), (50, 1)),
                               atol=1e-12)
    exact = sample_tile(levels, 100.0, np.array([0.0, 100.0 / 32 * 5]), np.array([0.0, 100.0 / 32 * 7]), np.zeros(2))
    np.testing.assert_allclose(exact, tile[[0, 7], [0, 5]], atol=1e-12)
