"""A real `whitecap serve` (tests/server's ServiceProcess) and Debian's headless Chromium through
Playwright, with WebGL2 on SwiftShader, for the viewer tests."""

import shutil
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO / "clients" / "python"))
sys.path.insert(0, str(REPO / "tests" / "server"))

from service_process import ServiceProcess  # noqa: E402

from whitecap.runtime import choose_device  # noqa: E402

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--use-gl=angle", "--use-angle=swiftshader",
                 "--enable-unsafe-swiftshader", "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run"]
VIEWER_SEA = ("--spectrum", "jonswap", "--wind-speed", "12", "--fetch", "1e5")


@pytest.fixture(scope="module")
def viewer_service(tmp_path_factory: pytest.TempPathFactory):
    """N = 128, three cascades, on the default OpenCL device; the viewer is served from clients/web."""
    device = choose_device(None)[0].index
    service = ServiceProcess.start(tmp_path_factory.mktemp("viewer-service"), device, "--size", "128",
                                   "--cascades", "3", "--viewer", str(REPO / "clients" / "web"), sea=VIEWER_SEA)
    yield service
    service.stop()


@pytest.fixture(scope="module")
def browser():
    if not Path(CHROMIUM).exists() or shutil.which("node") is None:
        pytest.fail("the viewer tests need Debian's chromium (apt-get install chromium) and node")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
        yield chromium
        chromium.close()
