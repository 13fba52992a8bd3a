"""The service over the engine's seam: the reference backend serves without the OpenCL stack, and an
internal bug is a logged 500, never a client's 4xx."""

import json
from pathlib import Path

from service_process import READY_SECONDS, SEA, ServiceProcess
from websockets.sync.client import connect

NO_OPENCL = "sys.modules['pyopencl'] = None  # any import of pyopencl now raises ImportError"
BROKEN_QUERY = ("import whitecap.server.query as query\n"
                "def broken(*args): raise ValueError('an internal invariant broke')\n"
                "query.answer = broken")


def serve(folder: Path, prelude: str) -> ServiceProcess:
    """`whitecap serve --backend reference` in a child that runs `prelude` first."""
    code = f"import sys\n{prelude}\nfrom whitecap.cli import main\nsys.exit(main(sys.argv[1:]))"
    return ServiceProcess.launch(folder, "--backend", "reference", "--size", "16", *SEA, entry=("-c", code),
                                 ready_seconds=READY_SECONDS)


def test_a_reference_service_never_imports_opencl(tmp_path):
    service = serve(tmp_path, NO_OPENCL)
    try:
        with service.client() as client:
            info = client.info()
            tile = client.http.get("/v1/tiles/foam?t=2&format=npy")
            points = client.query([[1.0, 2.0]], t=2.0)
        with connect(service.ws_url, open_timeout=30) as ws:
            assert json.loads(ws.recv(30))["type"] == "hello"
            ws.send(json.dumps({"type": "subscribe", "channels": ["height", "normal"], "rate": 5}))
            assert json.loads(ws.recv(30))["type"] == "subscribed"
            assert isinstance(ws.recv(30), bytes)  # a frame of the live loop
    finally:
        assert service.stop()
    assert info["backend"] == "reference" and info["device"].startswith("reference: NumPy")
    assert info["devices"] == [info["device"]]
    assert tile.status_code == 200 and points["count"] == 1
    log = service.log_text()
    assert "Traceback" not in log and "pyopencl" not in log, log


def test_an_internal_bug_is_a_500_with_its_traceback_logged_and_bad_input_still_a_4xx(tmp_path):
    service = serve(tmp_path, BROKEN_QUERY)
    try:
        with service.client() as client:
            bug = client.http.post("/v1/query", json={"t": 1.0, "points": [[1.0, 2.0]]})
            mistake = client.http.post("/v1/query", json={"t": 1.0, "points": [[1.0]]})
            health = client.http.get("/v1/health")
    finally:
        assert service.stop()
    assert bug.status_code == 500
    assert bug.json() == {"error": "internal error (ValueError)", "field": None, "status": 500}
    assert "Traceback" not in bug.text and "invariant" not in bug.text  # the client learns no internals
    assert mistake.status_code == 422 and mistake.json()["field"].startswith("body.points.0")
    assert health.status_code == 200  # the service goes on
    log = service.log_text()
    assert "Traceback" in log and "ValueError: an internal invariant broke" in log, log
    assert log.count("ValueError: an internal invariant broke") == 1  # logged once
