"""Atomic files in a bake folder: written whole under .whitecap-partial/, fsynced, then renamed."""

import errno
import fcntl
import hashlib
import mmap
import os
import shutil
import threading
import uuid
from dataclasses import dataclass
from pathlib import Path

from whitecap.bake.stages import NO_CLOCK, StageClock

PARTIAL_DIR = ".whitecap-partial"
LOCK_FILE = ".whitecap.lock"
DIRECT_BLOCK = 4096  # O_DIRECT aligns the buffer's address, the file offset and the length to the logical block


class BakeError(RuntimeError):
    """A bake that cannot go on, said in one line that names the file or setting."""


@dataclass(frozen=True)
class FileRecord:
    name: str  # relative to the bake folder, '/'-separated
    sha256: str
    bytes: int

    def as_dict(self) -> dict:
        return {"name": self.name, "sha256": self.sha256, "bytes": self.bytes}


def sha256_file(path: Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def describe_os_error(error: OSError, path: Path | str) -> str:
    reason = "disk full" if error.errno in (errno.ENOSPC, errno.EDQUOT) else (error.strerror or str(error))
    return f"cannot write {path}: {reason}"


@dataclass(frozen=True)
class PartialFile:
    """A file written whole and fsynced under PARTIAL_DIR, not yet in place."""

    folder: Path
    partial: Path
    record: FileRecord

    @property
    def target(self) -> Path:
        return self.folder / self.record.name

    def commit(self, durable: bool = True) -> FileRecord:
        """Rename into place: the file then either does not exist or holds all of its data. durable: also
        fsync the folder, so that the name survives a crash; without, the caller fsyncs the folder (one
        fsync for many files) before anything relies on the name."""
        try:
            os.replace(self.partial, self.target)
            if durable:
                fsync_dir(self.target.parent)
        except OSError as error:
            self.discard()
            raise BakeError(describe_os_error(error, self.target)) from None
        return self.record

    def discard(self) -> None:
        self.partial.unlink(missing_ok=True)


def write_partial(folder: Path, name: str, data: bytes, clock: StageClock = NO_CLOCK) -> PartialFile:
    target = folder / name
    partial = folder / PARTIAL_DIR / f"{name.replace('/', '__')}.{uuid.uuid4().hex}"
    with clock("hash"):
        digest = hashlib.sha256(data).hexdigest()
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        partial.parent.mkdir(exist_ok=True)
        write_durable(partial, data, clock)
    except OSError as error:
        partial.unlink(missing_ok=True)
        raise BakeError(describe_os_error(error, target)) from None
    return PartialFile(folder, partial, FileRecord(name, digest, len(data)))


def write_durable(path: Path, data: bytes, clock: StageClock = NO_CLOCK) -> str:
    """data as the new file at path, on the device when this returns; how it went there: "direct" or
    "buffered". A bake writes each file once and does not read it back, so where the file system takes
    O_DIRECT the bytes go from an aligned buffer to the device, past the page cache: copying a 512²
    frame's 4.2 MB into fresh page cache had cost about as much CPU as the encode (1.3-12 ms per file
    here, against 0.8 direct, copy to the aligned buffer included)."""
    if hasattr(os, "O_DIRECT") and _write_direct(path, data, clock):
        return "direct"
    with open(path, "wb", buffering=0) as f:
        with clock("write"):
            f.write(data)
        with clock("fsync"):
            os.fsync(f.fileno())
    return "buffered"


class _AlignedBuffer(threading.local):
    """Each writer thread's buffer, page-aligned (anonymous mmap) and kept, so that its pages are not
    faulted in again for every file."""

    memory: mmap.mmap | None = None

    def holding(self, data: bytes) -> memoryview:
        """data, zero-padded to DIRECT_BLOCK, in this thread's buffer."""
        padded = -(-len(data) // DIRECT_BLOCK) * DIRECT_BLOCK
        if self.memory is None or len(self.memory) < padded:
            self.memory = mmap.mmap(-1, max(padded, DIRECT_BLOCK))
        self.memory[:len(data)] = data
        self.memory[len(data):padded] = bytes(padded - len(data))
        return memoryview(self.memory)[:padded]


_aligned = _AlignedBuffer()


_refusing_direct: set[int] = set()  # devices (st_dev) whose file system refused O_DIRECT: not tried again


def _write_direct(path: Path, data: bytes, clock: StageClock) -> bool:
    """False, leaving no data, where the file system refuses O_DIRECT (EINVAL at the open or the write)."""
    device = os.stat(path.parent).st_dev
    if device in _refusing_direct:
        return False
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_DIRECT, 0o666)
    except OSError as error:
        if error.errno == errno.EINVAL:
            _refusing_direct.add(device)
            return False
        raise
    refused = False
    try:
        with clock("write"):
            view, written = _aligned.holding(data), 0
            while written < len(view):
                written += os.write(fd, view[written:])
            os.ftruncate(fd, len(data))
        with clock("fsync"):
            os.fsync(fd)
    except OSError as error:
        if error.errno != errno.EINVAL:
            raise
        refused = True
    finally:
        os.close(fd)
    if refused:
        _refusing_direct.add(device)
        os.unlink(path)
    return not refused


def write_atomic(folder: Path, name: str, data: bytes) -> FileRecord:
    """Write folder/name so that it either does not exist or holds all of data, never a part."""
    return write_partial(folder, name, data).commit()


def fsync_dirs(folders: set[Path]) -> None:
    """Make the names renamed into these folders durable; a failure names the folder."""
    for folder in sorted(folders):
        try:
            fsync_dir(folder)
        except OSError as error:
            raise BakeError(describe_os_error(error, folder)) from None


def fsync_dir(folder: Path) -> None:
    fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def prepare_folder(folder: Path) -> None:
    """Create the bake folder or say in one line why it cannot hold a bake."""
    if folder.exists() and not folder.is_dir():
        raise BakeError(f"OUT_DIR {folder} exists and is not a directory")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f"{PARTIAL_DIR}.probe.{uuid.uuid4().hex}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as error:
        raise BakeError(f"OUT_DIR {folder} is not writable: {error.strerror or error}") from None


class FolderLock:
    """One bake at a time per folder (an advisory lock; the kernel drops it when a bake dies)."""

    def __init__(self, folder: Path) -> None:
        self.path = folder / LOCK_FILE
        self._fd: int | None = None

    def __enter__(self) -> "FolderLock":
        fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            os.close(fd)
            raise BakeError(f"another bake is running in {self.path.parent}; wait for it or stop it") from None
        self._fd = fd
        return self

    def __exit__(self, *exc: object) -> None:
        if self._fd is not None:
            fcntl.flock(self._fd, fcntl.LOCK_UN)
            os.close(self._fd)
            self._fd = None


def clear_partials(folder: Path) -> None:
    """Remove what killed bakes left half-written (never a finished file: those were renamed)."""
    shutil.rmtree(folder / PARTIAL_DIR, ignore_errors=True)


def remove_empty_partials(folder: Path) -> None:
    try:
        (folder / PARTIAL_DIR).rmdir()
    except OSError:
        pass
