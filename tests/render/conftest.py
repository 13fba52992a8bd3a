"""A real `whitecap serve` serving the viewer from clients/web, and Debian's headless Chromium through
Playwright, with WebGL2 on SwiftShader, for the viewer tests."""

import shutil
from pathlib import Path

import pytest

from whitecap.runtime import choose_device
from whitecap.server.process import ServiceProcess

REPO = Path(__file__).resolve().parents[2]
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--use-gl=angle", "--use-angle=swiftshader",
                 "--enable-unsafe-swiftshader", "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--no-first-run"]
VIEWER_SEA = ("--spectrum", "jonswap", "--wind-speed", "12", "--fetch", "1e5")


def serve_viewer(folder: Path, device: str, *args: str, sea: tuple[str, ...] = VIEWER_SEA) -> ServiceProcess:
    """`whitecap serve` on this device with the viewer of clients/web; the caller stops it."""
    return ServiceProcess.launch(folder, "--device", device, *sea, *args, "--viewer", str(REPO / "clients" / "web"))


@pytest.fixture(scope="session", name="serve_viewer")
def serve_viewer_fixture():
    return serve_viewer


@pytest.fixture(scope="module")
def viewer_service(tmp_path_factory: pytest.TempPathFactory):
    """N = 128, three cascades, on the default OpenCL device."""
    service = serve_viewer(tmp_path_factory.mktemp("viewer-service"), choose_device(None)[0].index, "--size", "128",
                           "--cascades", "3")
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
