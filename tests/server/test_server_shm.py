"""The shared-memory ring: a gcc-built C reader and a Python reader, each in its own process, read a
running service; a fast writer and several readers find no torn frame in 1e5 reads."""

import json
import re
import shutil
import subprocess
import sys
import uuid
from pathlib import Path

import numpy as np
import pytest
from whitecap_client import ShmReader

from whitecap.server.ring import RingGeometry

HERE = Path(__file__).resolve().parent
C_DIR = HERE.parents[1] / "clients" / "c"
PROGRAMS = HERE / "shm_programs.py"


@pytest.fixture
def ring_name() -> str:
    return f"whitecap-test-{uuid.uuid4().hex[:12]}"


@pytest.fixture(scope="module")
def c_reader(tmp_path_factory: pytest.TempPathFactory) -> Path:
    gcc = shutil.which("gcc")
    assert gcc, "the C reader test needs gcc"
    binary = tmp_path_factory.mktemp("c") / "whitecap_shm_example"
    subprocess.run([gcc, "-O2", "-std=c11", "-D_POSIX_C_SOURCE=200809L", "-Wall", "-Wextra", "-Werror",
                    "-o", str(binary), str(C_DIR / "example.c"), "-lrt"], check=True, capture_output=True)
    return binary


def python_program(*args: str) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, str(PROGRAMS), *args], stdout=subprocess.PIPE, text=True)


def finish(process: subprocess.Popen, timeout: float = 120) -> str:
    out, _ = process.communicate(timeout=timeout)
    assert process.returncode == 0, out
    return out


def test_c_and_python_readers_read_a_running_service(start_service, device, ring_name, c_reader):
    service = start_service(device, "--size", "32", "--cascades", "2", "--shm", ring_name, "--fps", "20",
                            "--shm-channels", "height,normal")
    c = subprocess.Popen([str(c_reader), ring_name, "6"], stdout=subprocess.PIPE, text=True)
    py = python_program("read", ring_name, "6")
    c_out, py_out = finish(c), json.loads(finish(py))
    lines = [line for line in c_out.splitlines() if line.startswith("frame ")]
    assert "N 32 cascades 2" in c_out and len(lines) == 6 and all(line.endswith("crc ok") for line in lines)
    c_frames = [int(re.match(r"frame (\d+)", line).group(1)) for line in lines]
    assert c_frames == sorted(set(c_frames))
    frames = py_out["frames"]
    assert [f["ok"] for f in frames] == [True] * 6 and np.all(np.diff([f["frame"] for f in frames]) > 0)
    assert np.all(np.diff([f["t"] for f in frames]) > 0)
    with service.client() as client:
        info = client.info()
        assert py_out["size"] == 32 and py_out["cascades"] == 2
        assert py_out["patches"] == pytest.approx([c["patch"] for c in info["cascades"]])
        assert py_out["channels"] == [["height", 0], ["height", 1], ["normal", 0], ["normal", 1]]
        tile = client.tile("height", t=frames[-1]["t"]).array
    np.testing.assert_allclose(np.array(py_out["last_height"]), tile, atol=1e-5 * np.abs(tile).max())
    assert service.stop() and not Path("/dev/shm", ring_name).exists()


def test_readers_map_read_only_and_see_the_writer_close(start_service, device, ring_name):
    service = start_service(device, "--size", "16", "--shm", ring_name)
    with ShmReader(ring_name) as reader:
        frame = reader.wait(timeout=30)
        assert frame.verify() and set(frame.arrays) == {(c, 0) for c in ("height", "displacement", "normal", "foam")}
        with pytest.raises(TypeError):
            reader.mem[0] = 0
        assert not reader.closed
        assert service.stop()
        assert reader.closed
    assert not Path("/dev/shm", ring_name).exists()


@pytest.mark.stress
def test_no_torn_frame_in_1e5_reads_with_a_fast_writer(ring_name, c_reader):
    writer = python_program("write", ring_name, "120")
    assert json.loads(writer.stdout.readline()) == {"ready": True}
    readers = [subprocess.Popen([str(c_reader), ring_name, "--stress", "40000"], stdout=subprocess.PIPE, text=True),
               python_program("stress", ring_name, "30000"), python_program("stress", ring_name, "30000")]
    outputs = [finish(r) for r in readers]
    writer.terminate()
    written = json.loads(finish(writer))["written"]
    c_stats = dict(zip(*[iter(outputs[0].splitlines()[-1].split())] * 2))
    py_stats = [json.loads(out) for out in outputs[1:]]
    assert int(c_stats["reads"]) + sum(s["reads"] for s in py_stats) == 100_000
    assert c_stats["torn"] == "0" and c_stats["busy"] == "0" and all(s["torn"] == 0 for s in py_stats)
    assert int(c_stats["distinct"]) > 50 and all(s["distinct"] > 50 for s in py_stats), (c_stats, py_stats)
    assert written > 1000 and not Path("/dev/shm", ring_name).exists()


def test_the_ring_holds_foam_in_cascade_0_alone_and_every_other_channel_in_each_cascade():
    geometry = RingGeometry(16, (400.0, 100.0, 25.0), ("height", "normal", "foam"), 2)
    assert [(int(e["cascade"]), e["name"].decode()) for e in geometry.entries()] == [
        (0, "height"), (0, "normal"), (0, "foam"), (1, "height"), (1, "normal"), (2, "height"), (2, "normal")]
