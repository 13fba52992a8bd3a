"""The WebGL2 viewer in real headless Chromium against a real service: pictures at 2 m, 100 m, 10 km,
1000 km from the origin and at the waterline show sky over water with no holes, change with sim time;
the live stream feeds it, and at high altitude it asks the service for fewer cascades."""

import io
import json
import time
from urllib.parse import parse_qs, urlsplit

import httpx
import numpy as np
import pytest
from PIL import Image
from pictures import SCREENS, keep

SIZE = {"width": 480, "height": 270}  # smaller, the haze of the 10 km view leaves too little motion to measure
WAIT_MS = 90_000
VIEWS = {  # name: (x, y, z, yaw, pitch)
    "altitude_2m": (0.0, 0.0, 2.0, 0.0, -4.0),
    "altitude_100m": (0.0, 0.0, 100.0, 30.0, -15.0),
    "altitude_10km": (0.0, 0.0, 10_000.0, 60.0, -20.0),
    "far_1000km": (1.0e6, 4.0e5, 20.0, 75.0, -6.0),
    "waterline": (0.0, 0.0, 0.0, 20.0, 3.0),
}


class Viewer:
    def __init__(self, page, errors: list[str]) -> None:
        self.page, self.errors = page, errors
        self.tiles: list[tuple[str, int]] = []  # (channel, cascade) of each tile the page asked for
        page.on("request", self._note_tile)

    def _note_tile(self, request) -> None:
        url = urlsplit(request.url)
        if url.path.startswith("/v1/tiles/"):
            self.tiles.append((url.path.rsplit("/", 1)[1], int(parse_qs(url.query)["cascade"][0])))

    def state(self) -> dict:
        return self.page.evaluate("window.whitecap.state")

    def wait(self, condition: str) -> None:
        self.page.wait_for_function(f"window.whitecap && window.whitecap.state.ready && ({condition})", timeout=WAIT_MS)

    def show(self, view: tuple, t: float) -> np.ndarray:
        x, y, z, yaw, pitch = view
        self.page.evaluate(f"window.whitecap.setTime({t})")
        self.page.evaluate(f"window.whitecap.setCamera({{position: [{x}, {y}, {z}], yaw: {yaw}, pitch: {pitch}}})")
        # framesDrawn restarts at setCamera; a frame that drew every cascade it wants at t, with this camera
        self.wait(f"window.whitecap.state.tilesT === {t} && window.whitecap.state.framesDrawn >= 1"
                  " && window.whitecap.state.shown.length === window.whitecap.state.wanted.length")
        return np.asarray(Image.open(io.BytesIO(self.page.locator("#view").screenshot(timeout=WAIT_MS))).convert("RGB"))


def open_viewer(browser, url: str, viewport: dict) -> Viewer:
    """A page on the viewer that records console errors and uncaught exceptions."""
    page = browser.new_page(viewport=viewport)
    errors: list[str] = []
    page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
    page.on("pageerror", lambda e: errors.append(str(e)))
    viewer = Viewer(page, errors)
    page.goto(url)
    return viewer


@pytest.fixture(scope="module")
def viewer(browser, viewer_service):
    view = open_viewer(browser, f"{viewer_service.url}/viewer/?ui=0&t=20&sun=22,0", SIZE)
    page = view.page
    view.wait("window.whitecap.state.drawn")
    yield view
    page.close()


def horizon_row(pitch: float, fov: float = 60.0) -> float:
    return SIZE["height"] / 2.0 * (1.0 + np.tan(np.radians(pitch)) / np.tan(np.radians(fov / 2.0)))


@pytest.fixture(scope="module")
def pictures(viewer, tmp_path_factory) -> dict[tuple[str, float], np.ndarray]:
    """Every view at t = 20 s, then at t = 23 s (two rounds of tile fetches in all)."""
    folder = tmp_path_factory.mktemp("viewer-pictures")
    taken = {}
    for t in (20.0, 23.0):
        for name, view in VIEWS.items():
            taken[name, t] = viewer.show(view, t)
            if t == 20.0:
                keep(taken[name, t], folder, f"viewer_{name}")
    return taken


@pytest.mark.parametrize("name", list(VIEWS))
def test_pictures_show_sky_over_water_without_holes_and_move_with_time(viewer, pictures, name):
    first, later = pictures[name, 20.0], pictures[name, 23.0]
    assert not viewer.errors, viewer.errors
    assert viewer.state()["error"] is None
    light = first.astype(float).mean(axis=2)
    assert light.std() > 4.0, "the picture is blank"
    assert (light < 8.0).sum() == 0, "black (NaN) pixels"
    row = horizon_row(VIEWS[name][4])
    sky = first[: max(int(row) - 12, 1)].reshape(-1, 3).astype(float)
    water = first[int(row) + 12:].reshape(-1, 3).astype(float)
    assert len(sky) > 1000 and len(water) > 1000
    assert sky.mean() > water.mean() + 10.0, "sky above must be brighter than the water below"
    assert np.median(water[:, 2] - water[:, 0]) > 4.0, "the water below the horizon is blue"
    changed = np.abs(first[int(row) + 12:].astype(float) - later[int(row) + 12:].astype(float)).mean()
    assert changed > 0.5, "the sea must move between t = 20 s and t = 23 s"


def test_the_viewer_asks_for_the_foam_of_cascade_0_alone(viewer, pictures):
    """Foam is the whole surface's, in cascade 0's tile (the service's outputs say so)."""
    asked = {channel: {cascade for named, cascade in viewer.tiles if named == channel} for channel, _ in viewer.tiles}
    assert asked == {"displacement": {0, 1, 2}, "normal": {0, 1, 2}, "foam": {0}}


def test_the_live_stream_feeds_the_viewer_and_high_altitude_drops_cascades(browser, viewer_service):
    viewer = open_viewer(browser, f"{viewer_service.url}/viewer/?cam=0,0,30,0,-12", {"width": 320, "height": 180})
    page, errors = viewer.page, viewer.errors
    viewer.wait("window.whitecap.state.messages >= 3 && window.whitecap.state.drawn")
    assert viewer.state()["shown"] == [0, 1, 2]
    t0 = viewer.state()["tilesT"]
    viewer.wait(f"window.whitecap.state.tilesT > {t0}")
    page.evaluate("window.whitecap.setCamera({position: [0, 0, 10000], pitch: -30})")
    viewer.wait("window.whitecap.state.shown.length === 1 && window.whitecap.state.messages >= 6")
    before = httpx.get(viewer_service.url + "/v1/stats").json()["compute"]["outputs"]
    seen = viewer.state()["messages"]
    viewer.wait(f"window.whitecap.state.messages >= {seen + 3}")
    after = httpx.get(viewer_service.url + "/v1/stats").json()["compute"]["outputs"]
    assert after["0:displacement"] > before["0:displacement"]
    for cascade in (1, 2):
        assert after.get(f"{cascade}:displacement") == before.get(f"{cascade}:displacement"), json.dumps(after)
    assert not errors, errors
    page.close()


def test_the_viewer_draws_at_1280x720_and_its_overlay_counts_the_frame_rate(browser, viewer_service):
    """Records the headless SwiftShader frame rate at 1280 x 720 beside the screenshots (CPU rendering:
    a record, never a bound)."""
    page = browser.new_page(viewport={"width": 1280, "height": 720})
    page.goto(f"{viewer_service.url}/viewer/?t=20&cam=0,0,30,0,-12")
    page.wait_for_function("window.whitecap && window.whitecap.state.drawn && window.whitecap.state.tilesT === 20",
                           timeout=WAIT_MS)
    start = page.evaluate("window.whitecap.state.framesDrawn")
    began = time.monotonic()
    page.wait_for_function(f"window.whitecap.state.framesDrawn >= {start + 3}", timeout=WAIT_MS)
    fps = 3 / (time.monotonic() - began)
    SCREENS.mkdir(parents=True, exist_ok=True)
    overlay = page.evaluate("window.whitecap.state.fps")
    (SCREENS / "viewer_fps_1280x720.txt").write_text(f"{fps:.2f} fps (overlay: {overlay:.2f})\n")
    assert overlay > 0.0  # the overlay's rate over the frames it drew
    page.close()


def test_the_sea_panel_changes_the_services_sea(browser, viewer_service):
    viewer = open_viewer(browser, f"{viewer_service.url}/viewer/?t=20&grid=8", {"width": 480, "height": 420})
    viewer.wait("window.whitecap.state.drawn")
    version = viewer.state()["seaVersion"]
    status = "document.getElementById('panel').elements.status.value"
    viewer.page.fill("input[name=wind_speed]", "99")  # over the field's max: the browser refuses to submit
    viewer.page.click("button[type=submit]")
    assert viewer.page.evaluate(status) == ""
    viewer.page.fill("input[name=wind_speed]", "14")
    viewer.page.click("button[type=submit]")
    viewer.page.wait_for_function(f"{status} === 'applied'", timeout=WAIT_MS)
    viewer.wait(f"window.whitecap.state.seaVersion > {version} && window.whitecap.state.tilesT === 20")
    assert httpx.get(viewer_service.url + "/v1/sea").json()["sea"]["wind_speed"] == 14.0
    assert not viewer.errors, viewer.errors
    viewer.page.close()
