"""One `whitecap serve` subprocess for the tests, with its log, its port and a client."""

from pathlib import Path

from whitecap.server.process import ServiceProcess as _ServiceProcess
from whitecap.server.process import free_port
from whitecap_client import Client

SEA = ("--spectrum", "jonswap", "--wind-speed", "12", "--fetch", "1e5")
READY_SECONDS = 90.0
__all__ = ["SEA", "ServiceProcess", "free_port"]


class ServiceProcess(_ServiceProcess):
    def client(self, token: str | None = None) -> Client:
        return Client(self.url, token=token)

    @classmethod
    def start(cls, folder: Path, device: str, *args: str, sea: tuple[str, ...] = SEA) -> "ServiceProcess":
        return cls.launch(folder, "--device", device, *sea, *args, ready_seconds=READY_SECONDS)
