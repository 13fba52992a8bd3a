"""Every OpenEXR compression the bindings offer, on one baked 512² frame's file (all outputs, half):
its size, the CPU an encode costs (which bounds a bake to cores / that time however it overlaps work),
the CPU a decode costs, and whether the half bits come back unchanged (measured, not taken on trust)."""

import io
import tempfile
import time
from dataclasses import dataclass

import numpy as np

from whitecap.bench.run import one_line
from whitecap.bench.table import Table, ms
from whitecap.bench.throughput import Throughput
from whitecap.config import OceanConfig
from whitecap.cores import usable_cores

REPEATS = {True: 2, False: 5}  # by quick
BOUND_REPEATS = 15


@dataclass(frozen=True)
class Codec:
    name: str
    bytes: int
    encode_cpu_ms: float  # median, every thread of the process
    encode_wall_ms: float
    decode_cpu_ms: float
    lossless: bool  # every half value read back with the same bits


def codec_what(compression: str, size: int = 512) -> str:
    return f"EXR encode only, {size}², all outputs, half ({compression})"


def baked_image(config: OceanConfig, device: str, size: int):
    """The file a bake of the default options writes for one frame (an Image of whitecap.bake.layout)."""
    from whitecap import __version__
    from whitecap.bake.layout import frame_images
    from whitecap.bake.options import BakeJob, BakeOptions
    from whitecap.bake.worker import FrameBaker
    from whitecap.bench.bake import FPS, bake_config

    options = BakeOptions(frames=1, fps=FPS, precision="half")
    with tempfile.TemporaryDirectory(prefix="whitecap-bench-codec-") as folder:
        baker = FrameBaker(BakeJob.of(bake_config(config, size), options, folder, device))
        try:
            frame = baker.compute(0)
        finally:
            baker.close()
    [image] = frame_images(frame, options, baker.parameters, __version__)
    return image


def measure_codec(image, compression: str, repeats: int) -> Codec:
    from whitecap.bake.exr import encode

    cpu, wall = [], []
    for _ in range(repeats):
        start, start_cpu = time.perf_counter(), time.process_time()
        data = encode(image, "half", compression)
        cpu.append(time.process_time() - start_cpu)
        wall.append(time.perf_counter() - start)
    start_cpu = time.process_time()
    back = _decode(data)
    decode = time.process_time() - start_cpu
    written = {name: np.ascontiguousarray(v, np.float16) for part in image.parts for name, v in part.channels.items()}
    lossless = all(np.array_equal(back[name].view(np.uint16), v.view(np.uint16)) for name, v in written.items())
    return Codec(compression, len(data), 1e3 * _median(cpu), 1e3 * _median(wall), 1e3 * decode, lossless)


def _decode(data: bytes) -> dict[str, np.ndarray]:
    import OpenEXR

    with OpenEXR.File(io.BytesIO(data), separate_channels=True) as exr:
        return {name: channel.pixels for part in exr.parts for name, channel in part.channels.items()}


def _median(values: list[float]) -> float:
    return sorted(values)[len(values) // 2]


def measure_codecs(config: OceanConfig, device: str, quick: bool, size: int = 512) -> list[Codec] | str:
    """Every codec on the same frame's file; a sentence saying why where it could not run."""
    try:
        from whitecap.bake.exr import COMPRESSION

        image = baked_image(config, device, size)
        return [measure_codec(image, name, REPEATS[quick]) for name in COMPRESSION]
    except Exception as error:
        return f"failed: {one_line(error)}"


def codec_bound(config: OceanConfig, device: str, compression: str, size: int = 512,
                repeats: int = BOUND_REPEATS) -> Throughput:
    """The bake's ceiling set by the codec alone: one baked frame's file encoded again and again as the
    bake encodes it (on the calling thread), no compute, no disk; cores / the median CPU of an encode."""
    what = codec_what(compression, size)
    try:
        codec = measure_codec(baked_image(config, device, size), compression, repeats)
    except Exception as error:
        return Throughput(what, device, None, f"failed: {one_line(error)}")
    cores = usable_cores()
    return Throughput(what, device, cores / (codec.encode_cpu_ms * 1e-3),
                      f"{ms(codec.encode_cpu_ms)} ms of CPU per file ({codec.bytes / 1e6:.2f} MB), so at most this "
                      f"many frames/s on {cores} cores; {ms(codec.encode_wall_ms)} ms wall on the encoding thread, "
                      f"as the bake's writer threads encode", cpu_ms=codec.encode_cpu_ms)


def codec_table(codecs: list[Codec] | str, default: str) -> Table:
    title = "EXR codecs: one 512² frame's file, all outputs, half"
    headers = ("codec", "MB", "× none", "encode CPU ms", "decode CPU ms", "frames/s bound", "lossless")
    if isinstance(codecs, str):
        return Table(title, headers, (), (codecs,))
    raw = next((c.bytes for c in codecs if c.name == "none"), None)
    cores = usable_cores()
    rows = tuple((c.name + (" (default)" if c.name == default else ""), f"{c.bytes / 1e6:.2f}",
                  f"{c.bytes / raw:.2f}" if raw else "-", ms(c.encode_cpu_ms), ms(c.decode_cpu_ms),
                  f"{cores / (c.encode_cpu_ms * 1e-3):.0f}", "yes" if c.lossless else "no") for c in codecs)
    notes = ("encode/decode CPU: median over the repeats, every thread of the process; "
             f"frames/s bound: {cores} cores / encode CPU, the most a bake with that codec can write here.",
             "lossless: every half value read back bit for bit; htj2k and zstd files need OpenEXR 3.4 or later to "
             "read (Blender 4.x and most tools bundle older ones).")
    return Table(title, headers, rows, notes)
