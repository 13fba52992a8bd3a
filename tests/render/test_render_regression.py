"""The visual regression suite: the fixed views of tests/render/views.py (Beaufort 2, 5, 8; 3 m to 5 km;
sun in front, behind, low) through `whitecap render`'s NumPy renderer, and the Beaufort 8 ones through
the viewer in headless Chromium, with image metrics asserted (tests/render/metrics.py): a horizon line
at 3 m, no tiling from 5 km, no sudden loss of detail towards the horizon, no holes in the glitter,
white whitecaps in a gale and none in a light breeze, and the two renderers agreeing. The pictures are
kept under /tmp/whitecap-screens/regression."""

import shutil
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import metrics
from views import BEAUFORT, SHOTS, Shot
from whitecap import Ocean, SeaState
from whitecap.render import Camera, Sun, View
from whitecap.render.numpy_renderer import NumpyRenderer
from whitecap.render.scene import Scene, scene_from_ocean

SCREENS = Path("/tmp/whitecap-screens/regression")
WIDTH, HEIGHT = 480, 270
SIZE, CASCADES, T = 128, 3, 20.0
VIEWER_SHOTS = [name for name, shot in SHOTS.items() if shot.beaufort == 8]


def sea(beaufort: int) -> SeaState:
    return SeaState(spectrum="pierson-moskowitz", beaufort=beaufort)


def keep(image: np.ndarray, folder: Path, name: str) -> None:
    Image.fromarray(image).save(folder / f"{name}.png")
    SCREENS.mkdir(parents=True, exist_ok=True)
    shutil.copy(folder / f"{name}.png", SCREENS / f"{name}.png")


def horizon(shot: Shot) -> float:
    return metrics.horizon_row(HEIGHT, shot.camera[4], shot.fov)


@pytest.fixture(scope="module")
def scenes(request) -> dict[int, Scene]:
    device = request.getfixturevalue("render_device")
    out = {}
    for b in BEAUFORT:
        with Ocean(sea(b), device=device, size=SIZE, cascades=CASCADES) as ocean:
            out[b] = scene_from_ocean(ocean, T)
    return out


@pytest.fixture(scope="module")
def render_device() -> str:
    from whitecap.runtime import choose_device

    return choose_device(None)[0].index


@pytest.fixture(scope="module")
def offscreen(scenes, tmp_path_factory) -> dict[str, np.ndarray]:
    folder = tmp_path_factory.mktemp("offscreen-regression")
    pictures = {}
    for name, shot in SHOTS.items():
        x, y, z, yaw, pitch = shot.camera
        view = View(Camera((x, y, z), yaw, pitch, shot.fov), WIDTH, HEIGHT, Sun(*shot.sun))
        pictures[name] = NumpyRenderer().render(scenes[shot.beaufort], view)
        keep(pictures[name], folder, f"numpy_{name}")
    return pictures


def white_fraction(image: np.ndarray) -> float:
    """Share of the near sea (the picture's bottom third, where foam's streaks are resolved) that is white:
    bright and nearly grey."""
    sea = np.asarray(image[-HEIGHT // 3:], float)
    bright = sea.mean(axis=2) >= 200.0
    grey = np.ptp(sea, axis=2) <= 40.0
    return float((bright & grey).mean())


def check_metrics(pictures: dict[str, np.ndarray], names: list[str]) -> list[str]:
    """Every metric that applies to each view; returns what failed, one line each."""
    failed = []
    for name in names:
        image, shot = pictures[name], SHOTS[name]
        row = horizon(shot)
        if shot.altitude <= 3.0:
            contrast = metrics.horizon_contrast(image, row)
            if contrast < 0.03:
                failed.append(f"{name}: horizon contrast {contrast:.3f} < 0.03")
        if 0.0 < row < HEIGHT - 4 * metrics.BAND:
            drop = metrics.contrast_drop(image, row)
            if drop > 2.5:
                failed.append(f"{name}: local contrast drops {drop:.2f}x between adjacent bands")
        if shot.altitude >= 5000.0 and shot.beaufort >= 5:
            tiling = metrics.tiling(image, max(row, 0.0))
            if tiling > 0.3:
                failed.append(f"{name}: autocorrelation {tiling:.2f} > 0.3 at 30-300 px")
        if shot.sun[1] == shot.camera[3] and shot.altitude <= 50.0:  # the sun in front: glitter
            holes = metrics.glint_holes(image, row)
            if holes > 1e-3:
                failed.append(f"{name}: {holes:.2%} of the glitter in holes")
    return failed


def test_the_numpy_renderer_passes_the_image_metrics(offscreen):
    failed = check_metrics(offscreen, list(SHOTS))
    assert not failed, "\n".join(failed)


def test_whitecaps_are_white_in_a_gale_and_absent_in_a_light_breeze(offscreen, scenes):
    gale, breeze = "b8_50m_sun_behind", "b2_50m_sun_behind"
    coverage = scenes[8].cascades[0].foam.mean()
    assert coverage > 0.02, "the gale's foam tile holds whitecaps"
    white = white_fraction(offscreen[gale])
    assert white > 0.5 * coverage, f"white {white:.4f} of the sea for a coverage of {coverage:.4f}"
    assert white_fraction(offscreen[breeze]) < 1e-3


@pytest.fixture(scope="module")
def gale_viewer(browser, tmp_path_factory, render_device, serve_viewer):
    from test_render_viewer import open_viewer

    service = serve_viewer(tmp_path_factory.mktemp("regression-service"), render_device, "--size", str(SIZE),
                           "--cascades", str(CASCADES), sea=("--spectrum", "pierson-moskowitz", "--beaufort", "8"))
    viewer = open_viewer(browser, f"{service.url}/viewer/?ui=0&t={T}&grid=2", {"width": WIDTH, "height": HEIGHT})
    viewer.wait("window.whitecap.state.drawn")
    yield viewer
    viewer.page.close()
    service.stop()


@pytest.fixture(scope="module")
def viewer_pictures(gale_viewer, tmp_path_factory) -> dict[str, np.ndarray]:
    folder = tmp_path_factory.mktemp("viewer-regression")
    pictures = {}
    for name in VIEWER_SHOTS:
        shot = SHOTS[name]
        gale_viewer.page.evaluate(f"window.whitecap.setSun({shot.sun[0]}, {shot.sun[1]})")
        pictures[name] = gale_viewer.show(shot.camera, T)
        keep(pictures[name], folder, f"viewer_{name}")
    return pictures


def test_the_viewer_passes_the_image_metrics(gale_viewer, viewer_pictures):
    assert not gale_viewer.errors, gale_viewer.errors
    failed = check_metrics(viewer_pictures, VIEWER_SHOTS)
    assert not failed, "\n".join(failed)


def test_the_viewer_and_the_numpy_renderer_agree(viewer_pictures, offscreen):
    """Same tiles (float16 on the wire), same maths: the pictures differ by little on average."""
    for name in VIEWER_SHOTS:
        difference = np.abs(viewer_pictures[name].astype(float) - offscreen[name].astype(float)).mean()
        assert difference < 8.0, f"{name}: mean difference {difference:.1f}/255"
