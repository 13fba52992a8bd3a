"""Turning frame indices into finished files: one engine per process, built once per bake.

The same code runs in the serial bake and inside every Dask worker (`bake_frames`), so a frame's
bytes never depend on where it was baked. Foam needs no coordination: its history rule
(whitecap.foam) makes frame i's foam the same whether this engine baked i - 1 before or not.
"""

import threading
from collections import OrderedDict
from pathlib import Path

from whitecap import __version__
from whitecap.bake.exr import encode
from whitecap.bake.files import write_atomic
from whitecap.bake.layout import frame_images
from whitecap.bake.manifest import FrameRecord
from whitecap.bake.options import BakeJob, BakeOptions, frame_number
from whitecap.ocean import Ocean
from whitecap.sea import SeaState
from whitecap.settings import OceanSettings

_KEPT_ENGINES = 2  # per worker process: a long-lived cluster serves one bake after another


def device_label(ocean: Ocean) -> str:
    runtime = getattr(ocean.backend, "runtime", None)
    if runtime is None:
        return f"{ocean.backend.name} (NumPy float64 on the host)"
    info = runtime.info
    return f"{info.name} ({info.platform}, {info.kind}, driver {runtime.driver})"


class FrameBaker:
    def __init__(self, job: BakeJob) -> None:
        parameters = job.parameters
        self.parameters = parameters
        self.options = BakeOptions(frames=1, **parameters["bake"])
        sea, settings = SeaState(**parameters["sea"]), OceanSettings(**parameters["ocean"])
        self.ocean = Ocean.from_settings(sea, settings, backend=self.options.backend, device=job.device)
        self.folder = Path(job.out_dir)
        self.device = device_label(self.ocean)

    def bake(self, index: int) -> FrameRecord:
        options = self.options
        t = options.time(index)
        frame = self.ocean.frame(t, options.outputs, index=index)
        files = tuple(
            write_atomic(self.folder, image.path, encode(image, options.precision, options.compression))
            for image in frame_images(frame, options, self.parameters, __version__)
        )
        return FrameRecord(index, frame_number(index), t, files)

    def close(self) -> None:
        self.ocean.close()


_engines: "OrderedDict[tuple, tuple[FrameBaker, threading.Lock]]" = OrderedDict()
_engines_lock = threading.Lock()


def _engine(job: BakeJob) -> tuple[FrameBaker, threading.Lock]:
    key = (job.fingerprint, job.out_dir, job.device)
    with _engines_lock:
        if key not in _engines:
            _engines[key] = (FrameBaker(job), threading.Lock())
            while len(_engines) > _KEPT_ENGINES:
                old, old_lock = _engines.popitem(last=False)[1]
                with old_lock:  # let a task still baking with it finish first
                    old.close()
        _engines.move_to_end(key)
        return _engines[key]


def bake_frames(job: BakeJob, indices: list[int]) -> tuple[list[FrameRecord], str]:
    """A Dask task: bake these frames with this process's engine; (records, device label)."""
    baker, lock = _engine(job)
    with lock:  # a worker with several threads shares one engine and its foam history
        return [baker.bake(i) for i in indices], baker.device
