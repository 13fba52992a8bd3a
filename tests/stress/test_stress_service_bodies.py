"""--max-body-bytes holds for chunked bodies too, and a change without the token is refused before
its body is read: a 100 MB chunked body leaves the service's memory and its health unmoved."""

import json

import httpx
import pytest

from service_attacks import chunk, memory_kb, raw_request, serving

pytestmark = pytest.mark.stress
LIMIT = 1 << 20
PIECE = b"[" + b"[1.0, 2.0]," * 6000  # 66 kB of a JSON body that never ends


def status_of(answer: bytes) -> tuple[int, dict]:
    head, _, body = answer.partition(b"\r\n\r\n")
    return int(head.split()[1]), json.loads(body)


def chunked_head(method: str, path: str, port: int, token: str | None = None) -> str:
    auth = f"\nAuthorization: Bearer {token}" if token else ""
    return (f"{method} {path} HTTP/1.1\nHost: 127.0.0.1:{port}\nContent-Type: application/json"
            f"\nTransfer-Encoding: chunked{auth}\n")


@pytest.fixture
def service(tmp_path, device):
    with serving(tmp_path, device, "--size", "16", "--token", "s3cret", "--max-body-bytes", str(LIMIT)) as running:
        yield running


def test_a_chunked_body_past_the_limit_is_413(service):
    parts = [chunk(PIECE)] * (LIMIT // len(PIECE) + 2)  # just past the limit, then no end
    status, body = status_of(raw_request(service.port, chunked_head("POST", "/v1/query", service.port),
                                         iter(parts)))
    assert status == 413 and body["field"] == "header.content-length" and str(LIMIT) in body["error"], body
    small = json.dumps({"points": [[1.0, 2.0]]}).encode()
    status, body = status_of(raw_request(service.port, chunked_head("POST", "/v1/query", service.port),
                                         iter([chunk(small), b"0\r\n\r\n"])))
    assert status == 200 and body["count"] == 1  # a chunked body within the limit is served


def test_a_change_without_the_token_is_refused_before_its_body(service):
    parts = iter([chunk(b'{"spectrum": "jonswap", "pad": "' + b"x" * 65536)])  # 30 MB would follow
    status, body = status_of(raw_request(service.port, chunked_head("PUT", "/v1/sea", service.port), parts))
    assert status == 401 and body["field"] == "header.authorization", body  # answered with the body unfinished
    status, body = status_of(raw_request(service.port, chunked_head("PUT", "/v1/sea", service.port, "s3cret"),
                                         iter([chunk(PIECE)] * (LIMIT // len(PIECE) + 2))))
    assert status == 413, body  # with the token, the limit still holds


def test_a_100_mb_chunked_body_moves_neither_memory_nor_health(service):
    before = memory_kb(service.process.pid, "VmHWM")
    health: list[int] = []  # asked from inside the body, so each answer comes while the body is unfinished

    def body():
        yield b'{"points": ['
        for piece in range(100 * 2**20 // len(PIECE)):
            if piece % 4 == 0:
                health.append(httpx.get(service.url + "/v1/health", timeout=10).status_code)
            yield PIECE

    try:
        httpx.post(service.url + "/v1/query", content=body(), timeout=60)
    except httpx.TransportError:
        pass  # the service answered 413 and closed while the rest was on its way
    grown_mb = (memory_kb(service.process.pid, "VmHWM") - before) / 1024
    assert grown_mb < 50, grown_mb  # the whole body held would be 100 MB, parsed 2.6 GB
    assert len(health) >= 3 and set(health) == {200}, health  # (health was once blocked for 19 s by such a body)
