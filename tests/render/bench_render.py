"""Benchmark of both renderers at 1280 x 720: the viewer's frames/s in headless Chromium (SwiftShader, CPU
WebGL2) against a real service, and `whitecap render`'s NumPy seconds per still (tiles already computed).
Usage: python tests/render/bench_render.py [--seconds S]"""

import argparse
import sys
import tempfile
import time
from pathlib import Path

from conftest import CHROMIUM, CHROMIUM_ARGS, REPO

from whitecap import Ocean, SeaState
from whitecap.render import Camera, Sun, View
from whitecap.render.numpy_renderer import NumpyRenderer
from whitecap.render.scene import scene_from_ocean
from whitecap.runtime import choose_device
from whitecap.server.process import ServiceProcess

SEA = ("--spectrum", "pierson-moskowitz", "--wind-speed", "17")  # Beaufort 7-8
SIZE, CASCADES = "256", "3"
CAMERA = (0.0, 0.0, 30.0, 0.0, -12.0)


def still_seconds(repeats: int = 2) -> float:
    with Ocean(SeaState(spectrum="pierson-moskowitz", wind_speed=17.0), size=int(SIZE), cascades=int(CASCADES)) as ocean:
        scene = scene_from_ocean(ocean, 20.0)
    x, y, z, yaw, pitch = CAMERA
    view = View(Camera((x, y, z), yaw, pitch), 1280, 720, Sun(25.0, 180.0))
    renderer = NumpyRenderer()
    best = float("inf")
    for _ in range(repeats):
        began = time.perf_counter()
        renderer.render(scene, view)
        best = min(best, time.perf_counter() - began)
    return best


def viewer_fps(seconds: float, web: Path) -> float:
    from playwright.sync_api import sync_playwright

    device = choose_device(None)[0].index
    with tempfile.TemporaryDirectory() as folder:
        service = ServiceProcess.launch(Path(folder), "--device", device, *SEA, "--size", SIZE, "--cascades", CASCADES,
                                        "--viewer", str(web))
        try:
            with sync_playwright() as playwright:
                browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
                page = browser.new_page(viewport={"width": 1280, "height": 720})
                cam = ",".join(str(v) for v in CAMERA)
                page.goto(f"{service.url}/viewer/?t=20&ui=0&sun=25,180&cam={cam}")
                page.wait_for_function("window.whitecap && window.whitecap.state.drawn && window.whitecap.state.tilesT === 20",
                                       timeout=120_000)
                start = page.evaluate("window.whitecap.state.framesDrawn")
                began = time.monotonic()
                page.wait_for_timeout(seconds * 1000)
                frames = page.evaluate("window.whitecap.state.framesDrawn") - start
                browser.close()
                return frames / (time.monotonic() - began)
        finally:
            service.stop()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="how long to count the viewer's frames")
    parser.add_argument("--web", type=Path, default=REPO / "clients" / "web", help="the viewer's folder to serve")
    args = parser.parse_args()
    print(f"viewer, 1280x720, N={SIZE}, {CASCADES} cascades: {viewer_fps(args.seconds, args.web):.2f} frames/s")
    print(f"whitecap render, 1280x720, N={SIZE}, {CASCADES} cascades: {still_seconds():.2f} s per still")
    return 0


if __name__ == "__main__":
    sys.exit(main())
