"""The guards before the application: Host (DNS rebinding), WebSocket Origin, malformed HTTP, idle
connections, and the start of `serve` itself (its message, a port in use)."""

import json
import socket
import time

import httpx
import pytest
from websockets.exceptions import InvalidStatus
from websockets.sync.client import connect

from whitecap import cli
from whitecap.server.command import listen

VIEWER = "http://viewer.example:8080"


@pytest.fixture
def guarded(start_service, device):
    return start_service(device, "--size", "16", "--cors-origin", VIEWER, "--allow-host", "ocean.local")


def hello(url: str, origin: str | None) -> dict:
    with connect(url, origin=origin, open_timeout=30) as ws:  # type: ignore[arg-type]
        return json.loads(ws.recv(30))


def test_a_foreign_host_is_refused_and_changes_nothing(guarded):
    with httpx.Client(base_url=guarded.url) as http:
        before = http.get("/v1/clock").json()["version"]
        for host in ("attacker.example", f"attacker.example:{guarded.port}", "127.0.0.1.nip.io"):
            answer = http.put("/v1/clock", json={"paused": True}, headers={"Host": host})
            assert answer.status_code == 400 and answer.json()["field"] == "header.host", answer.text
            assert http.get("/v1/health", headers={"Host": host}).status_code == 400
        assert http.get("/v1/clock").json()["version"] == before
        for host in (f"127.0.0.1:{guarded.port}", f"localhost:{guarded.port}", "ocean.local", "[::1]:80"):
            assert http.get("/v1/health", headers={"Host": host}).status_code == 200, host


def test_a_websocket_from_a_foreign_page_is_refused(guarded):
    with pytest.raises(InvalidStatus) as refused:
        hello(guarded.ws_url, "http://attacker.example")
    assert refused.value.response.status_code == 403
    for origin in (None, VIEWER, guarded.url):  # a program, the allowed viewer, a page of the service itself
        assert hello(guarded.ws_url, origin)["type"] == "hello"


def test_malformed_http_gets_the_json_error(shared_service):
    with socket.create_connection(("127.0.0.1", shared_service.port), timeout=10) as sock:
        sock.sendall(b"GET /v1/health HTTP/1.1\r\nHost 127.0.0.1\r\n\r\n")
        answer = b""
        while chunk := sock.recv(4096):
            answer += chunk
    head, _, body = answer.partition(b"\r\n\r\n")
    assert head.startswith(b"HTTP/1.1 400") and b"application/json" in head
    assert json.loads(body) == {"error": "request: malformed HTTP request", "field": "request", "status": 400}


def test_405_names_the_allowed_methods_and_the_schema_lists_the_errors(shared_service):
    with httpx.Client(base_url=shared_service.url) as http:
        answer = http.delete("/v1/clock")
        assert answer.status_code == 405 and set(answer.headers["allow"].split(", ")) == {"GET", "PUT"}
        paths = http.get("/openapi.json").json()["paths"]
    assert {"400", "401", "413", "422"} <= set(paths["/v1/clock"]["put"]["responses"])
    assert {"400", "409", "413", "422", "429", "503"} <= set(paths["/v1/tiles/{channel}"]["get"]["responses"])


def test_an_error_does_not_echo_a_huge_input(shared_service):
    answer = httpx.put(shared_service.url + "/v1/clock", json={"k" * 60_000: 1})
    assert answer.status_code == 422 and len(answer.content) < 1000, len(answer.content)


@pytest.mark.stress
def test_a_connection_that_sends_no_request_is_closed(start_service, device):
    head_timeout = 1.0
    service = start_service(device, "--size", "16", "--head-timeout", str(head_timeout))
    assert httpx.get(service.url + "/v1/info").json()["limits"]["head_timeout"] == head_timeout
    started = time.monotonic()
    with socket.create_connection(("127.0.0.1", service.port), timeout=head_timeout + 20) as sock:
        sock.sendall(b"GET /v1/health HTTP/1.1\r\n")  # and never the rest
        assert sock.recv(4096) == b""  # closed by the service
    assert head_timeout <= time.monotonic() - started < head_timeout + 10


def test_serve_says_where_it_is_at_start(shared_service):
    log = shared_service.log_text()
    assert "whitecap serve: " in log and f"{shared_service.url}/viewer/" in log, log[:2000]
    assert f"{shared_service.url}/docs" in log and "shm     off" in log


def test_the_token_may_come_from_a_file(start_service, device, tmp_path):
    (tmp_path / "token").write_text("from-a-file\n")
    service = start_service(device, "--size", "16", "--token-file", str(tmp_path / "token"))
    assert "from-a-file" not in " ".join(service.args)  # nothing for `ps` to show
    with httpx.Client(base_url=service.url) as http:
        assert http.put("/v1/clock", json={"paused": True}).status_code == 401
        owner = {"Authorization": "Bearer from-a-file"}
        assert http.put("/v1/clock", json={"paused": True}, headers=owner).json()["paused"] is True


def test_a_port_in_use_is_one_line_and_exit_2(capsys):
    with listen("127.0.0.1", 0) as taken:
        port = taken.getsockname()[1]
        code = cli.main(["serve", "--port", str(port), "--backend", "reference", "--size", "16"])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("whitecap: error: port: ") and err.count("\n") == 1, err
    assert str(port) in err
