"""manifest.json: a bake's parameters, whitecap version, devices and every finished frame's files.

It holds nothing about how the bake ran (no times, no worker count), so a bake gives the same
manifest serially, on a Dask cluster or resumed after a kill.
"""

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from whitecap.bake.files import BakeError, FileRecord, write_atomic
from whitecap.bake.options import fingerprint

MANIFEST = "manifest.json"
FORMAT = "whitecap-bake/1"


@dataclass(frozen=True)
class FrameRecord:
    index: int  # 0-based position in the bake
    number: int  # the number in the file names
    t: float  # s
    files: tuple[FileRecord, ...]

    def as_dict(self) -> dict[str, Any]:
        return {"index": self.index, "number": self.number, "t": self.t, "files": [f.as_dict() for f in self.files]}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> "FrameRecord":
        files = tuple(FileRecord(f["name"], f["sha256"], int(f["bytes"])) for f in data["files"])
        return cls(int(data["index"]), int(data["number"]), float(data["t"]), files)

    @property
    def bytes(self) -> int:
        return sum(f.bytes for f in self.files)


@dataclass
class Manifest:
    parameters: dict[str, Any]
    frames: int
    version: str
    devices: list[str] = field(default_factory=list)
    records: dict[int, FrameRecord] = field(default_factory=dict)

    @property
    def complete(self) -> bool:
        return all(i in self.records for i in range(self.frames))

    def add_device(self, label: str) -> None:
        if label not in self.devices:
            self.devices = sorted([*self.devices, label])

    def as_dict(self) -> dict[str, Any]:
        return {
            "format": FORMAT,
            "whitecap": self.version,
            "device": self.devices,
            "fingerprint": fingerprint(self.parameters),
            "parameters": self.parameters,
            "frames": self.frames,
            "complete": self.complete,
            "frame_files": [self.records[i].as_dict() for i in sorted(self.records)],
        }

    def to_bytes(self) -> bytes:
        return (json.dumps(self.as_dict(), indent=1, sort_keys=True, allow_nan=False) + "\n").encode()

    def save(self, folder: Path) -> None:
        write_atomic(folder, MANIFEST, self.to_bytes())

    @classmethod
    def load(cls, folder: Path) -> "Manifest | None":
        path = folder / MANIFEST
        if not path.exists():
            return None
        try:
            data = json.loads(path.read_text())
            if data.get("format") != FORMAT:
                raise ValueError(f"format {data.get('format')!r}")
            records = [FrameRecord.from_dict(r) for r in data["frame_files"]]
            return cls(data["parameters"], int(data["frames"]), str(data["whitecap"]), list(data["device"]),
                       {r.index: r for r in records})
        except (OSError, ValueError, KeyError, TypeError, AttributeError) as error:
            raise BakeError(f"{path} is not a whitecap bake manifest ({_problem(error)}); "
                            "use --overwrite to start the bake again") from None


def _problem(error: Exception) -> str:
    """What is wrong with a manifest, in words: a missing key is named as one."""
    if isinstance(error, KeyError):
        return f"it has no {error.args[0]!r} entry"
    if isinstance(error, json.JSONDecodeError):
        return f"not complete JSON: {error.msg} at line {error.lineno} column {error.colno}"
    return str(error) or type(error).__name__
