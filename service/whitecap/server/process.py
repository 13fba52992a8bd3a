"""`whitecap serve` as a child process on a free loopback port: the service `whitecap bench` loads and
streams from (whitecap.bench.service); the tests start theirs with it too."""

import os
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import httpx

HOST = "127.0.0.1"
READY_SECONDS = 120.0


def free_port() -> int:
    with socket.socket() as s:
        s.bind((HOST, 0))
        return s.getsockname()[1]


@dataclass
class ServiceProcess:
    process: subprocess.Popen
    port: int
    log: Path
    args: tuple[str, ...]

    @property
    def url(self) -> str:
        return f"http://{HOST}:{self.port}"

    @property
    def ws_url(self) -> str:
        return f"ws://{HOST}:{self.port}/v1/stream"

    def log_text(self) -> str:
        return self.log.read_text(errors="replace") if self.log.exists() else ""

    @classmethod
    def launch(cls, folder: Path, *args: str, ready_seconds: float = READY_SECONDS, port: int | None = None,
               entry: tuple[str, ...] = ("-m", "whitecap.cli")) -> "ServiceProcess":
        """Start `whitecap serve ARGS` on a free port (or the one given), logging to folder/serve.log, and
        wait until ready. entry: how the child's Python reaches whitecap's command line."""
        folder.mkdir(parents=True, exist_ok=True)
        port = free_port() if port is None else port
        log = folder / "serve.log"
        command = [sys.executable, *entry, "serve", "--host", HOST, "--port", str(port),
                   "--log-level", "warning", *args]
        with log.open("wb") as out:
            process = subprocess.Popen(command, stdout=out, stderr=subprocess.STDOUT, env=dict(os.environ))
        service = cls(process, port, log, tuple(command))
        service.wait_ready(ready_seconds)
        return service

    def wait_ready(self, seconds: float = READY_SECONDS) -> None:
        """Poll /v1/health until it answers, the process exits, or the deadline passes."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"whitecap serve exited with {self.process.returncode}:\n{self.log_text()[-4000:]}")
            try:
                if httpx.get(self.url + "/v1/health", timeout=2.0).status_code == 200:
                    return
            except httpx.TransportError:
                pass
            time.sleep(0.05)  # polling interval, not synchronisation: readiness is the health answer
        self.process.kill()
        raise RuntimeError(f"whitecap serve not ready in {seconds:.0f} s:\n{self.log_text()[-4000:]}")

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
