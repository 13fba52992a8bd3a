"""One `whitecap serve` subprocess with its log, its port and a client."""

import os
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import httpx
from whitecap_client import Client

SEA = ("--spectrum", "jonswap", "--wind-speed", "12", "--fetch", "1e5")
READY_SECONDS = 90.0


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@dataclass
class ServiceProcess:
    process: subprocess.Popen
    port: int
    log: Path
    args: tuple[str, ...]

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    @property
    def ws_url(self) -> str:
        return f"ws://127.0.0.1:{self.port}/v1/stream"

    def client(self, token: str | None = None) -> Client:
        return Client(self.url, token=token)

    def log_text(self) -> str:
        return self.log.read_text(errors="replace") if self.log.exists() else ""

    @classmethod
    def start(cls, folder: Path, device: str, *args: str, sea: tuple[str, ...] = SEA) -> "ServiceProcess":
        folder.mkdir(parents=True, exist_ok=True)
        port = free_port()
        log = folder / "serve.log"
        command = [sys.executable, "-m", "whitecap.cli", "serve", "--port", str(port), "--device", device,
                   "--log-level", "warning", *sea, *args]
        with log.open("wb") as out:
            process = subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT, env={**os.environ})
        service = cls(process, port, log, tuple(command))
        service.wait_ready()
        return service

    def wait_ready(self) -> None:
        """Poll /v1/health until it answers, the process dies, or the deadline passes."""
        deadline = time.monotonic() + READY_SECONDS
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"service exited with {self.process.returncode}:\n{self.log_text()}")
            try:
                if httpx.get(self.url + "/v1/health", timeout=2.0).status_code == 200:
                    return
            except httpx.TransportError:
                pass
            time.sleep(0.05)
        self.process.kill()
        raise RuntimeError(f"service not ready in {READY_SECONDS} s:\n{self.log_text()}")

    def stop(self) -> bool:
        """SIGTERM (uvicorn's graceful shutdown runs the lifespan's close), then wait. True when it
        stopped on its own: uvicorn re-raises the signal after a clean shutdown, so -SIGTERM counts."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGTERM)
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        return self.process.returncode in (0, -signal.SIGTERM)
