"""What the service attacks share: a real `whitecap serve` on a loopback port, its memory as /proc
tells it, raw sockets for what httpx will not send, and the frames a subscriber gets in a while."""

import json
import socket
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from helpers import wait_until
from websockets.sync.client import ClientConnection, connect

from whitecap.server.process import HOST, ServiceProcess

SEA = ("--spectrum", "jonswap", "--wind-speed", "12", "--fetch", "1e5")


@contextmanager
def serving(folder: Path, device: str, *args: str) -> Iterator[ServiceProcess]:
    service = ServiceProcess.launch(folder, "--device", device, *SEA, *args)
    try:
        yield service
    finally:
        assert service.stop(), service.log_text()[-3000:]


def memory_kb(pid: int, key: str = "VmRSS") -> int:
    """VmRSS (now) or VmHWM (peak) of a process, kB."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith(key + ":"):
            return int(line.split()[1])
    raise KeyError(key)


def raw_request(port: int, head: str, body_parts: Iterator[bytes] = iter(()), timeout: float = 30.0) -> bytes:
    """Send a request head and body parts as given (chunk framing included), then read one response
    (its head and Content-Length bytes)."""
    with socket.create_connection((HOST, port), timeout=timeout) as sock:
        sock.sendall(head.replace("\n", "\r\n").encode() + b"\r\n")
        try:
            for part in body_parts:
                sock.sendall(part)
        except (BrokenPipeError, ConnectionResetError):
            pass  # the service answered and closed before the whole body went
        answer = b""
        try:
            while not _complete(answer) and (data := sock.recv(65536)):
                answer += data
        except ConnectionResetError:
            pass
        return answer


def _complete(answer: bytes) -> bool:
    head, separator, body = answer.partition(b"\r\n\r\n")
    lengths = [line.split(b":", 1)[1] for line in head.lower().split(b"\r\n") if line.startswith(b"content-length:")]
    return bool(separator) and bool(lengths) and len(body) >= int(lengths[0])


def chunk(data: bytes) -> bytes:
    return f"{len(data):x}\r\n".encode() + data + b"\r\n"


@contextmanager
def subscribed(service: ServiceProcess, **message: Any) -> Iterator[ClientConnection]:
    """A WebSocket past its hello, with the subscribe message sent."""
    with connect(service.ws_url, max_size=None, open_timeout=30, compression=None) as ws:
        assert json.loads(ws.recv(30))["type"] == "hello"
        ws.send(json.dumps({"type": "subscribe", "channels": ["height"], **message}))
        yield ws


def frames_within(ws: ClientConnection, seconds: float) -> list[float]:
    """Arrival times of the binary frames received in the next `seconds`."""
    arrivals, deadline = [], time.monotonic() + seconds
    while (left := deadline - time.monotonic()) > 0:
        try:
            message = ws.recv(left)
        except TimeoutError:
            break
        if isinstance(message, bytes):
            arrivals.append(time.monotonic())
    return arrivals


def next_frame(ws: ClientConnection, timeout: float = 60.0) -> float:
    """Seconds until the next binary frame (texts before it are skipped); the first frames of a new
    demand may wait for kernels that PoCL builds at their first launch."""
    started = time.monotonic()
    wait_until(lambda: isinstance(ws.recv(timeout), bytes) or None, timeout, "a frame")
    return time.monotonic() - started
