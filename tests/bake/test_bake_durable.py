"""How a bake's files reach the disk: straight from an aligned buffer to the device (O_DIRECT) where the
file system takes it, past the page cache, the exact bytes either way, and nothing left behind by a failure."""

import ctypes
import errno
import mmap
import os
from pathlib import Path

import pytest
from hypothesis import given, strategies as st

from whitecap.bake import files
from whitecap.bake.files import DIRECT_BLOCK, PARTIAL_DIR, BakeError, write_atomic, write_durable

DIRECT = getattr(os, "O_DIRECT", 0)


def _takes_direct(folder: Path) -> bool:
    probe = folder / "probe"
    try:
        os.close(os.open(probe, os.O_WRONLY | os.O_CREAT | DIRECT, 0o644))
        return bool(DIRECT)
    except OSError:
        return False
    finally:
        probe.unlink(missing_ok=True)


def _resident_pages(path: Path) -> int:
    """The file's pages in the page cache: mincore on a mapping that touches none of them."""
    libc = ctypes.CDLL(None, use_errno=True)
    libc.mmap.restype = ctypes.c_void_p
    libc.mmap.argtypes = (ctypes.c_void_p, ctypes.c_size_t, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_long)
    libc.mincore.argtypes = (ctypes.c_void_p, ctypes.c_size_t, ctypes.c_void_p)
    libc.munmap.argtypes = (ctypes.c_void_p, ctypes.c_size_t)
    size = path.stat().st_size
    pages = -(-size // mmap.PAGESIZE)
    fd = os.open(path, os.O_RDONLY)
    try:
        address = libc.mmap(None, size, mmap.PROT_READ, mmap.MAP_SHARED, fd, 0)
        assert address not in (None, ctypes.c_void_p(-1).value), os.strerror(ctypes.get_errno())
        try:
            vector = (ctypes.c_ubyte * pages)()
            assert libc.mincore(address, size, vector) == 0, os.strerror(ctypes.get_errno())
            return sum(v & 1 for v in vector)
        finally:
            libc.munmap(address, size)
    finally:
        os.close(fd)


def _file_system(path: Path) -> str:
    """The type of the file system holding path (its longest mount point in /proc/self/mounts)."""
    resolved, best, kind = path.resolve(), Path("/"), ""
    for line in Path("/proc/self/mounts").read_text().splitlines():
        _, point, fs_type, *_ = line.split()
        point = Path(point.replace("\\040", " "))
        if resolved.is_relative_to(point) and len(point.parts) >= len(best.parts):
            best, kind = point, fs_type
    return kind


def _on_disk(tmp_path: Path) -> Path:
    if not Path("/proc/self/mounts").exists() or _file_system(tmp_path) in ("tmpfs", "ramfs") \
            or not _takes_direct(tmp_path):
        pytest.skip("the test folder's file system takes no O_DIRECT or keeps every file in memory")
    return tmp_path


@given(st.integers(0, 3 * DIRECT_BLOCK + 7), st.binary(min_size=1, max_size=64))
def test_every_length_comes_back_exactly(tmp_path_factory, length, pattern):
    folder = tmp_path_factory.mktemp("durable")
    data = (pattern * (length // len(pattern) + 1))[:length]
    way = write_durable(folder / "a.bin", data)
    assert way == ("direct" if _takes_direct(folder) else "buffered")
    assert (folder / "a.bin").read_bytes() == data


def test_a_direct_file_leaves_the_page_cache_alone_where_a_buffered_one_fills_it(tmp_path):
    folder = _on_disk(tmp_path)
    data = os.urandom(64 * DIRECT_BLOCK + 100)
    assert write_durable(folder / "direct.bin", data) == "direct"
    with open(folder / "buffered.bin", "wb") as f:
        f.write(data)
    assert _resident_pages(folder / "direct.bin") <= 1  # the truncated tail may go through the cache (XFS, btrfs)
    assert _resident_pages(folder / "buffered.bin") > 60
    assert (folder / "direct.bin").read_bytes() == data


@pytest.mark.parametrize("refused_at", ["open", "write"])
def test_a_file_system_refusing_direct_io_gets_the_same_bytes_written_buffered(tmp_path, monkeypatch, refused_at):
    real_open, real_write, tries = os.open, os.write, []

    def refusing_open(path, flags, *args):
        tries.extend([path] if flags & DIRECT else [])
        if refused_at == "open" and flags & DIRECT:
            raise OSError(errno.EINVAL, os.strerror(errno.EINVAL))
        return real_open(path, flags, *args)

    def refusing_write(fd, data):
        if refused_at == "write":
            raise OSError(errno.EINVAL, os.strerror(errno.EINVAL))
        return real_write(fd, data)

    monkeypatch.setattr(os, "open", refusing_open)
    monkeypatch.setattr(os, "write", refusing_write)
    monkeypatch.setattr(files, "_refusing_direct", set())
    data = os.urandom(3 * DIRECT_BLOCK + 5)
    assert write_durable(tmp_path / "a.bin", data) == "buffered"
    assert (tmp_path / "a.bin").read_bytes() == data and os.listdir(tmp_path) == ["a.bin"]
    assert write_durable(tmp_path / "b.bin", data) == "buffered" and (tmp_path / "b.bin").read_bytes() == data
    assert tries == [tmp_path / "a.bin"]  # a file system that refused is not asked again


def test_a_full_disk_in_a_direct_write_leaves_no_partial_and_no_open_file(tmp_path, monkeypatch):
    folder = _on_disk(tmp_path)

    def full(fd, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "write", full)
    open_before = len(os.listdir("/proc/self/fd"))
    with pytest.raises(BakeError, match="a.exr: disk full"):
        write_atomic(folder, "a.exr", b"x" * 10_000)
    assert len(os.listdir("/proc/self/fd")) == open_before
    assert not (folder / "a.exr").exists() and list((folder / PARTIAL_DIR).iterdir()) == []
