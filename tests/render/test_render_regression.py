"""The visual regression suite: the fixed views of tests/render/views.py (Beaufort 2, 5, 8; 3 m to 5 km;
sun in front, behind, low) through `whitecap render`'s NumPy renderer and, at a lower resolution, through
the viewer in headless Chromium, with image metrics asserted (tests/render/metrics.py): a horizon line
at 3 m, no tiling from 5 km, no sudden loss of detail towards the horizon, no holes in the glitter, no
more flicker 15-40 m ahead than the waves' motion implies, white whitecaps in a gale and none in a light
breeze, and the two renderers agreeing. The pictures are kept under /tmp/whitecap-screens/regression."""

from pathlib import Path

import httpx
import numpy as np
import pytest

import metrics
from pictures import SCREENS, keep
from views import BEAUFORT, SHOTS, Shot
from whitecap import Ocean, SeaState
from whitecap.render import Camera, Sun, View
from whitecap.render.numpy_renderer import NumpyRenderer
from whitecap.render.scene import Scene, scene_from_ocean

KEPT = SCREENS / "regression"
WIDTH, HEIGHT = 480, 270
VIEWER_SIZE = {"width": 320, "height": 180}  # software GL draws a quarter of a million pixels a second or so
SIZE, CASCADES, T = 128, 3, 20.0
DT = 1.0 / 30.0  # between the frames whose flicker is measured
FLICKER_SHOTS = [f"b{b}_3m_sun_behind" for b in BEAUFORT]
# every gale view; in the lighter seas, those whose metrics apply to them (horizon, flicker, glitter, tiling)
VIEWER_SHOTS = {8: [name for name, shot in SHOTS.items() if shot.beaufort == 8],
                5: ["b5_3m_sun_behind", "b5_3m_sun_front", "b5_5km"], 2: ["b2_3m_sun_behind", "b2_3m_sun_front"]}


def sea(beaufort: int) -> SeaState:
    return SeaState(spectrum="pierson-moskowitz", beaufort=beaufort)


def horizon(shot: Shot, height: int) -> float:
    return metrics.horizon_row(height, shot.camera[4], shot.fov)


@pytest.fixture(scope="module")
def scenes(request) -> dict[tuple[int, float], Scene]:
    """Each sea at T, and at T + DT for the views whose flicker is measured."""
    device = request.getfixturevalue("render_device")
    out = {}
    for b in BEAUFORT:
        with Ocean(sea(b), device=device, size=SIZE, cascades=CASCADES) as ocean:
            out[b, T] = scene_from_ocean(ocean, T)
            out[b, T + DT] = scene_from_ocean(ocean, T + DT)
    return out


@pytest.fixture(scope="module")
def render_device() -> str:
    from whitecap.runtime import choose_device

    return choose_device(None)[0].index


def render(scene: Scene, shot: Shot, width: int, height: int) -> np.ndarray:
    x, y, z, yaw, pitch = shot.camera
    return NumpyRenderer().render(scene, View(Camera((x, y, z), yaw, pitch, shot.fov), width, height, Sun(*shot.sun)))


class Offscreen(dict):
    """The NumPy renderer's picture of each (view, t), rendered when first asked for: a test of two views
    renders two. Each picture at T is kept as an artefact."""

    def __init__(self, scenes: dict[tuple[int, float], Scene], folder: Path) -> None:
        super().__init__()
        self.scenes, self.folder = scenes, folder

    def __missing__(self, key: tuple[str, float]) -> np.ndarray:
        name, t = key
        shot = SHOTS[name]
        picture = self[key] = render(self.scenes[shot.beaufort, t], shot, WIDTH, HEIGHT)
        if t == T:
            keep(picture, self.folder, f"numpy_{name}", KEPT)
        return picture


@pytest.fixture(scope="module")
def offscreen(scenes, tmp_path_factory) -> Offscreen:
    return Offscreen(scenes, tmp_path_factory.mktemp("offscreen-regression"))


def white_fraction(image: np.ndarray) -> float:
    """Share of the near sea (the picture's bottom third, where foam's streaks are resolved) that is white:
    bright and nearly grey."""
    sea = np.asarray(image[-HEIGHT // 3:], float)
    bright = sea.mean(axis=2) >= 200.0
    grey = np.ptp(sea, axis=2) <= 40.0
    return float((bright & grey).mean())


def check_metrics(pictures: dict[tuple[str, float], np.ndarray], names: list[str]) -> list[str]:
    """Every metric that applies to each view at T; returns what failed, one line each."""
    failed = []
    for name in names:
        image, shot = pictures[name, T], SHOTS[name]
        row = horizon(shot, image.shape[0])
        if shot.altitude <= 3.0:
            contrast = metrics.horizon_contrast(image, row)
            if contrast < 0.03:
                failed.append(f"{name}: horizon contrast {contrast:.3f} < 0.03")
        if 0.0 < row < image.shape[0] - 4 * metrics.band_rows(image.shape[0]):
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


def surface_speed(scenes: dict[tuple[int, float], Scene], beaufort: int) -> float:
    """rms speed of the sea's surface points between T and T + DT (every cascade's displacement)."""
    steps = [later.displacement - now.displacement
             for now, later in zip(scenes[beaufort, T].cascades, scenes[beaufort, T + DT].cascades)]
    return float(np.sqrt(sum(np.mean(np.sum(step * step, axis=-1)) for step in steps))) / DT


def check_flicker(pictures: dict[tuple[str, float], np.ndarray], scenes: dict[tuple[int, float], Scene]) -> list[str]:
    """Flicker 15-40 m ahead within what the finest waves shown there imply: those two pixels long at 15 m
    or two texels of the finest cascade, whichever is longer, moving and carried by the sea."""
    failed = []
    for name in FLICKER_SHOTS:
        shot, (first, second) = SHOTS[name], (pictures[name, T], pictures[name, T + DT])
        height = first.shape[0]
        near, far = metrics.FLICKER_BAND
        rows = metrics.distance_rows(height, shot.camera[4], shot.fov, shot.altitude, near, far)
        pixel = 2.0 * np.tan(np.radians(shot.fov / 2.0)) / height * near
        wavelength = max(2.0 * pixel, 2.0 * scenes[shot.beaufort, T].cascades[-1].texel)
        implied = metrics.implied_flicker(wavelength, surface_speed(scenes, shot.beaufort), DT)
        measured = metrics.flicker(first, second, rows)
        if measured > implied:
            failed.append(f"{name}: flicker {measured:.3f} over the {implied:.3f} the waves imply")
    return failed


def test_the_numpy_renderer_passes_the_image_metrics(offscreen, scenes):
    failed = check_metrics(offscreen, list(SHOTS)) + check_flicker(offscreen, scenes)
    assert not failed, "\n".join(failed)


def test_whitecaps_are_white_in_a_gale_and_absent_in_a_light_breeze(offscreen, scenes):
    gale, breeze = "b8_50m_sun_behind", "b2_50m_sun_behind"
    coverage = scenes[8, T].cascades[0].foam.mean()
    assert coverage > 0.02, "the gale's foam tile holds whitecaps"
    white = white_fraction(offscreen[gale, T])
    assert white > 0.5 * coverage, f"white {white:.4f} of the sea for a coverage of {coverage:.4f}"
    assert white_fraction(offscreen[breeze, T]) < 1e-3


@pytest.fixture(scope="module")
def viewer_pictures(browser, tmp_path_factory, render_device, serve_viewer) -> dict[tuple[str, float], np.ndarray]:
    """One service and one page; each sea put to the service in turn, the page reloaded on it."""
    from test_render_viewer import open_viewer

    service = serve_viewer(tmp_path_factory.mktemp("regression-service"), render_device, "--size", str(SIZE),
                           "--cascades", str(CASCADES), sea=("--spectrum", "pierson-moskowitz", "--beaufort", "8"))
    folder = tmp_path_factory.mktemp("viewer-regression")
    viewer = open_viewer(browser, f"{service.url}/viewer/?ui=0&t={T}&grid=2", VIEWER_SIZE)
    pictures = {}
    try:
        for b in sorted(BEAUFORT, reverse=True):
            if b != 8:
                httpx.put(service.url + "/v1/sea", json=sea(b).model_dump(exclude_none=True)).raise_for_status()
                viewer.page.reload()
            viewer.wait(f"window.whitecap.state.drawn && window.whitecap.state.tilesT === {T}")
            for name in VIEWER_SHOTS[b]:
                shot = SHOTS[name]
                viewer.page.evaluate(f"window.whitecap.setSun({shot.sun[0]}, {shot.sun[1]})")
                for t in (T, T + DT) if name in FLICKER_SHOTS else (T,):
                    pictures[name, t] = viewer.show(shot.camera, t)
                keep(pictures[name, T], folder, f"viewer_{name}", KEPT)
        assert not viewer.errors, viewer.errors
    finally:
        viewer.page.close()
        service.stop()
    return pictures


@pytest.fixture(scope="module")
def offscreen_at_viewer_size(scenes, viewer_pictures) -> dict[tuple[str, float], np.ndarray]:
    return {(name, t): render(scenes[SHOTS[name].beaufort, t], SHOTS[name], VIEWER_SIZE["width"], VIEWER_SIZE["height"])
            for name, t in viewer_pictures if t == T}


def test_the_viewer_passes_the_image_metrics(viewer_pictures, scenes):
    names = [name for name, t in viewer_pictures if t == T]
    failed = check_metrics(viewer_pictures, names) + check_flicker(viewer_pictures, scenes)
    assert not failed, "\n".join(failed)


def test_the_viewer_and_the_numpy_renderer_agree(viewer_pictures, offscreen_at_viewer_size):
    """Same tiles (float16 on the wire), same maths: the pictures differ by little on average."""
    for key, picture in offscreen_at_viewer_size.items():
        difference = np.abs(viewer_pictures[key].astype(float) - picture.astype(float)).mean()
        assert difference < 8.0, f"{key[0]}: mean difference {difference:.1f}/255"
