"""The OpenCL context, worker thread and ring live exactly as long as the app's lifespan; `serve`
refuses bad settings with exit 2 and one line (docker/ is tested in tests/test_docker.py)."""

import asyncio
import re
import threading
import time
import uuid
from pathlib import Path

import httpx
import pytest
import pyopencl as cl
import uvicorn
from service_process import free_port

from whitecap import cli
from whitecap.config import load_config
from whitecap.server import ServiceOptions, create_app


def compute_threads() -> list[threading.Thread]:
    return [t for t in threading.enumerate() if t.name.startswith("whitecap-compute")]


def test_the_lifespan_opens_and_closes_the_context_the_worker_and_the_ring(device):
    """Real uvicorn in a thread runs the app's lifespan; the service exists only inside it."""
    config = load_config(None, {"sea": {"spectrum": "jonswap", "hs": 1.5, "tp": 7.0}, "ocean": {"size": 16}})
    name = f"whitecap-lifespan-{uuid.uuid4().hex[:8]}"
    app = create_app(config, ServiceOptions(device=device, shm=name))
    assert not hasattr(app.state, "service") and not compute_threads()
    server = uvicorn.Server(uvicorn.Config(app, host="127.0.0.1", port=free_port(), ws="websockets-sansio",
                                           log_level="warning", lifespan="on"))
    thread = threading.Thread(target=server.run, name="uvicorn")
    thread.start()
    try:
        deadline = time.monotonic() + 60
        while not server.started:
            assert thread.is_alive() and time.monotonic() < deadline, "uvicorn did not start"
            time.sleep(0.02)
        service = app.state.service
        runtime = service.sim.live.backend.runtime
        assert isinstance(runtime.context, cl.Context) and runtime.context.devices == [runtime.info.device]
        url = f"http://127.0.0.1:{server.config.port}"
        assert httpx.get(url + "/v1/health").json()["status"] == "ok"
        info = httpx.get(url + "/v1/info").json()
        assert info["device"].startswith(device) and info["devices"] and info["config"]["ocean"]["size"] == 16
        assert info["report"]["hs_spectrum"] == 1.5 and info["report"]["height_bound"] > 1.5
        assert info["report"]["tp"] == 7.0 and info["limits"]["max_points"] == 10_000
        paths = httpx.get(url + "/openapi.json").json()["paths"]
        assert {"/v1/health", "/v1/info", "/v1/sea", "/v1/clock", "/v1/tiles/{channel}", "/v1/query"} <= set(paths)
        docs = httpx.get(url + "/docs")
        assert docs.status_code == 200 and "//" not in docs.text.replace("http://", "").replace("https://", "")
        scripts = re.findall(r'(?:src|href)="([^"]+)"', docs.text)
        assert scripts and all(s.startswith("/docs/assets/") for s in scripts), scripts  # no CDN
        assert all(httpx.get(url + s).status_code == 200 for s in scripts)
        viewer = httpx.get(url + "/viewer", follow_redirects=True)
        assert viewer.status_code == 200 and viewer.headers["content-type"].startswith("text/html")
        assert Path("/dev/shm", name).exists() and len(compute_threads()) == 2  # live and archive
    finally:
        server.should_exit = True
        thread.join(timeout=60)
    assert not thread.is_alive()
    assert service.sim.closed and service.sim.live is None and service.sim.archive is None
    assert not compute_threads() and not Path("/dev/shm", name).exists()


def test_viewer_serves_a_folder_or_a_placeholder(tmp_path):
    config = load_config(None, {"sea": {"spectrum": "jonswap", "hs": 1.5, "tp": 7.0}, "ocean": {"size": 16}})
    (tmp_path / "index.html").write_text("<!doctype html><title>ocean viewer</title>")

    async def fetch(viewer: Path) -> httpx.Response:
        app = create_app(config, ServiceOptions(viewer=viewer))  # /viewer needs no lifespan
        async with httpx.AsyncClient(transport=httpx.ASGITransport(app), base_url="http://127.0.0.1") as client:
            return await client.get("/viewer/", follow_redirects=True)

    assert "ocean viewer" in asyncio.run(fetch(tmp_path)).text
    placeholder = asyncio.run(fetch(tmp_path / "missing"))
    assert placeholder.status_code == 200 and "not installed" in placeholder.text


def serve(capsys: pytest.CaptureFixture, *args: str) -> tuple[int, str]:
    code = cli.main(["serve", *args])
    return code, capsys.readouterr().err


def test_bad_settings_exit_2_with_one_line_naming_the_field(capsys, monkeypatch):
    def must_not_start(*args: object, **kwargs: object) -> None:
        raise AssertionError("serve started although its settings are bad")

    monkeypatch.setattr(uvicorn.Server, "run", must_not_start)
    cases = [(["--size", "2048"], "ocean.size"), (["--shm-channels", "salinity"], "shm_channels"),
             (["--shm", "a/b"], "shm"), (["--port", "70000"], "port"), (["--max-rate", "0"], "max_rate"),
             (["--fps", "-1"], "fps"), (["--token-file", "/nonexistent/token"], "token_file")]
    for args, field in cases:
        code, err = serve(capsys, "--hs", "2", "--tp", "8", *args)
        assert code == 2 and err.startswith(f"whitecap: error: {field}") and err.count("\n") == 1, (args, err)
    stale = f"whitecap-stale-{uuid.uuid4().hex[:8]}"
    Path("/dev/shm", stale).write_bytes(b"")
    try:
        code, err = serve(capsys, "--hs", "2", "--tp", "8", "--shm", stale)
        assert code == 2 and err.startswith("whitecap: error: shm:") and err.count("\n") == 1
    finally:
        Path("/dev/shm", stale).unlink()
