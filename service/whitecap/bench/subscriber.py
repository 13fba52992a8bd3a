"""One display of the fan-out bench, as a process of its own: `python -m whitecap.bench.subscriber
stream URL SECONDS EPOCH RATE` subscribes with whitecap_client (height + displacement + normal, f16)
and decodes every frame; `... socket PORT SECONDS` reads length-prefixed messages from a plain loopback
socket, the bound the socket itself sets. Once its first message is in, each says `ready`, reads the
window's start (UTC) from stdin, counts what arrives in [start, start + SECONDS), and prints one JSON
line: frames/s, latencies (stream: UTC at receipt - epoch - t) and its own CPU, in cores; or the
error that stopped it."""

import json
import socket
import struct
import sys
import time

CHANNELS = ("height", "displacement", "normal")
DTYPE = "f16"
LENGTH = struct.Struct("<Q")
READY_S = 120.0  # for the first frame: 32 displays and a 512² service on two busy cores take a while


def _start() -> float:
    """The window's start, which the bench sends once every display is ready."""
    print("ready", flush=True)
    return float(sys.stdin.readline())


def stream(url: str, seconds: float, epoch: float, rate: float) -> dict:
    from whitecap_client import Stream

    with Stream(url, CHANNELS, dtype=DTYPE, rate=rate, timeout=READY_S) as subscription:
        next(subscription.frames(1))
        start = _start()
        while time.time() < start:  # every client measures the same window
            next(subscription.frames(1))
        cpu, latencies = time.process_time(), []
        while time.time() < start + seconds:
            frame = next(subscription.frames(1))
            latencies.append(time.time() - epoch - frame.t)
        return {"rate": len(latencies) / seconds, "latencies": latencies,
                "cpu": (time.process_time() - cpu) / seconds}


def _read_exactly(sock: socket.socket, view: memoryview) -> None:
    while view:
        n = sock.recv_into(view)
        if not n:
            raise ConnectionError("the sender closed the socket")
        view = view[n:]


def _message(sock: socket.socket, head: bytearray, body: bytearray) -> bytearray:
    """The next message, read into body (a new buffer only when the length changes)."""
    _read_exactly(sock, memoryview(head))
    (length,) = LENGTH.unpack(head)
    if len(body) != length:
        body = bytearray(length)
    _read_exactly(sock, memoryview(body))
    return body


def plain_socket(port: int, seconds: float) -> dict:
    """Messages from the bench's sender into one reused buffer: no parsing, no copy beyond the kernel's."""
    with socket.create_connection(("127.0.0.1", port)) as sock:
        head = bytearray(LENGTH.size)
        body = _message(sock, head, bytearray())
        start = _start()
        frames, cpu = 0, None
        while time.time() < start + seconds:
            body = _message(sock, head, body)
            if time.time() >= start:
                cpu = time.process_time() if cpu is None else cpu
                frames += 1
        return {"rate": frames / seconds, "latencies": [],
                "cpu": (time.process_time() - (cpu or time.process_time())) / seconds}


def main(argv: list[str]) -> None:
    kind, *rest = argv
    try:
        if kind == "stream":
            url, seconds, epoch, rate = rest
            found = stream(url, float(seconds), float(epoch), float(rate))
        else:
            port, seconds = rest
            found = plain_socket(int(port), float(seconds))
    except Exception as error:  # the bench reports it beside the others' results
        found = {"error": f"{type(error).__name__}: {error}"}
    print(json.dumps(found), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
