"""Turning frame indices into finished files: one engine per process, built once per bake.

The same code runs in the serial bake and inside every Dask worker (`bake_frames`), so a frame's
bytes never depend on where it was baked. Foam needs no coordination: its history rule
(whitecap.foam) makes frame i's foam the same whether this engine baked i - 1 before or not.
"""

import threading
from collections import OrderedDict, deque
from collections.abc import Iterable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

from whitecap import __version__
from whitecap.bake.exr import encode
from whitecap.bake.files import PartialFile, write_partial
from whitecap.bake.layout import frame_images
from whitecap.bake.manifest import FrameRecord
from whitecap.bake.options import BakeJob, BakeOptions, frame_number
from whitecap.ocean import Ocean
from whitecap.sea import SeaState
from whitecap.settings import OceanSettings

_KEPT_ENGINES = 2  # per worker process: a long-lived cluster serves one bake after another
_FRAMES_IN_FLIGHT = 3  # frames being encoded and written (on two threads) while the next is computed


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
        return next(self.bake_many([index]))

    def bake_many(self, indices: Iterable[int]) -> Iterator[FrameRecord]:
        """Records in the order of indices, each once its files are in place. Frame i + 1 is computed
        while earlier frames are encoded and written on other threads (EXR compression, file writes
        and the OpenCL queue all run outside the GIL); files are renamed into place here, in order, so
        that a failure leaves exactly the frames before it."""
        pending: deque[Future[tuple[int, float, tuple[PartialFile, ...]]]] = deque()

        def finish() -> FrameRecord:
            index, t, partials = pending.popleft().result()
            return FrameRecord(index, frame_number(index), t, tuple(p.commit() for p in partials))

        with ThreadPoolExecutor(_FRAMES_IN_FLIGHT - 1, thread_name_prefix="whitecap-bake-write") as writer:
            try:
                for index in indices:
                    options = self.options
                    t = options.time(index)
                    frame = self.ocean.frame(t, options.outputs, index=index, half=options.precision == "half")
                    pending.append(writer.submit(self._write, frame, index, t))
                    while len(pending) >= _FRAMES_IN_FLIGHT:
                        yield finish()
                while pending:
                    yield finish()
            finally:
                for future in pending:
                    if not future.cancel() and future.exception() is None:
                        for partial in future.result()[2]:
                            partial.discard()

    def _write(self, frame, index: int, t: float) -> tuple[int, float, tuple[PartialFile, ...]]:
        options = self.options
        partials = tuple(
            write_partial(self.folder, image.path, encode(image, options.precision, options.compression))
            for image in frame_images(frame, options, self.parameters, __version__)
        )
        return index, t, partials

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
        return list(baker.bake_many(indices)), baker.device
