"""Turning frame indices into finished files: one engine per process, built once per bake.

The same code runs in the serial bake and inside every Dask worker (`bake_frames`), so a frame's
bytes never depend on where it was baked. Foam needs no coordination: its history rule
(whitecap.foam) makes frame i's foam the same whether this engine baked i - 1 before or not.
"""

import threading
import time
from collections import OrderedDict, deque
from collections.abc import Iterable, Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

from whitecap import __version__
from whitecap.bake.exr import encode
from whitecap.bake.files import PartialFile, fsync_dirs, write_partial
from whitecap.bake.layout import frame_images
from whitecap.bake.manifest import FrameRecord
from whitecap.bake.options import BakeJob, BakeOptions, frame_number
from whitecap.bake.stages import NO_CLOCK, StageClock
from whitecap.cores import usable_cores
from whitecap.ocean import Frame, Ocean
from whitecap.schema import CHANNELS
from whitecap.sea import SeaState
from whitecap.settings import OceanSettings

_KEPT_ENGINES = 2  # per worker process: a long-lived cluster serves one bake after another
IN_FLIGHT_BYTES = 1 << 30  # what a host's frames queued or being written aim to hold at most
SYNC_EVERY_S = 0.2  # files renamed into place get their folders fsynced, and are reported, this often

Written = tuple[int, float, tuple[PartialFile, ...]]  # index, t, the frame's files not yet in place


def writer_threads(frame_bytes: int, cores: int, budget: int = IN_FLIGHT_BYTES) -> int:
    """Threads encoding, hashing, writing and fsyncing files while the next frame is computed: one per
    usable core, so that every core can encode (the codec bound assumes as much), and one more to encode
    while another waits on its fsync; fewer where frames that size would hold more than budget, never
    below two. W writers hold about (4 W + 1) frames' bytes: W + 1 frames in flight as arrays, and each
    writer's channel planes, file bytes and aligned write buffer (whitecap.bake.files)."""
    return max(2, min(cores + 1, (budget // frame_bytes - 1) // 4))


class _Renamed:
    """Frames whose files are renamed into place but whose folders are not fsynced yet: reported (and so
    listed in the manifest) only once their names are durable, one folder fsync for many files."""

    def __init__(self, clock: StageClock) -> None:
        self.clock = clock
        self.records: list[FrameRecord] = []
        self.folders: set[Path] = set()
        self.since = time.monotonic()

    def add(self, written: Written) -> None:
        index, t, partials = written
        with self.clock("rename"):
            files = tuple(p.commit(durable=False) for p in partials)
        self.folders.update(p.target.parent for p in partials)
        self.records.append(FrameRecord(index, frame_number(index), t, files))

    def due(self) -> bool:
        return time.monotonic() - self.since >= SYNC_EVERY_S

    def durable(self) -> list[FrameRecord]:
        with self.clock("folder fsync"):
            fsync_dirs(self.folders)
        done, self.records, self.folders, self.since = self.records, [], set(), time.monotonic()
        return done


class FrameBaker:
    def __init__(self, job: BakeJob, clock: StageClock = NO_CLOCK) -> None:
        parameters = job.parameters
        self.parameters = parameters
        self.options = BakeOptions(frames=1, **parameters["bake"])
        sea, settings = SeaState(**parameters["sea"]), OceanSettings(**parameters["ocean"])
        self.ocean = Ocean.from_settings(sea, settings, backend=self.options.backend, device=job.device)
        self.folder = Path(job.out_dir)
        self.device = self.ocean.backend.identity()
        self.clock = clock
        share = max(1, job.processes_per_host)
        self.writers = writer_threads(self._frame_bytes(settings.size, len(settings.patches)),
                                      max(1, usable_cores() // share), IN_FLIGHT_BYTES // share)

    def _frame_bytes(self, size: int, cascades: int) -> int:
        """What one frame's arrays hold: every file output in every cascade, as the files hold them."""
        samples = cascades * sum(CHANNELS[name] for name in self.options.file_outputs)
        return size * size * samples * (2 if self.options.precision == "half" else 4)

    def bake(self, index: int) -> FrameRecord:
        return next(self.bake_many([index]))

    def compute(self, index: int) -> Frame:
        options = self.options
        with self.clock("compute"):
            return self.ocean.frame(options.time(index), options.file_outputs, index=index,
                                    half=options.precision == "half")

    def bake_many(self, indices: Iterable[int]) -> Iterator[FrameRecord]:
        """Records in the order of indices, each once its files are in place for good. Frame i + 1 is
        computed while earlier frames are encoded, hashed, written and fsynced on other threads (EXR
        compression, hashing, file writes and the OpenCL queue all run outside the GIL); files are
        renamed into place here, in order, and their folders fsynced every SYNC_EVERY_S, so that a
        failure leaves exactly the frames before it, and every frame reported survives a crash."""
        pending: deque[Future[Written]] = deque()
        renamed = _Renamed(self.clock)
        with ThreadPoolExecutor(self.writers, thread_name_prefix="whitecap-bake-write") as writer:
            try:
                for index in indices:
                    pending.append(writer.submit(self._write, self.compute(index), index))
                    while len(pending) > self.writers or (pending and pending[0].done()):
                        renamed.add(pending.popleft().result())
                        if renamed.due():
                            yield from renamed.durable()
                while pending:
                    renamed.add(pending.popleft().result())
                yield from renamed.durable()
            except Exception:
                yield from renamed.durable()  # the frames before the failure, then the failure
                raise
            finally:
                for future in pending:
                    if not future.cancel() and future.exception() is None:
                        for partial in future.result()[2]:
                            partial.discard()

    def _write(self, frame: Frame, index: int) -> Written:
        options = self.options
        partials = tuple(
            write_partial(self.folder, image.path, encode(image, options.precision, options.compression, self.clock),
                          self.clock)
            for image in frame_images(frame, options, self.parameters, __version__)
        )
        return index, frame.t, partials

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
