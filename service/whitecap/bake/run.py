"""A whole bake: check the folder and its manifest, bake what is missing, keep the manifest current."""

import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from tqdm import tqdm

from whitecap import __version__
from whitecap.bake.files import (BakeError, FolderLock, clear_partials, prepare_folder, remove_empty_partials,
                                 sha256_file)
from whitecap.bake.layout import frame_paths
from whitecap.bake.manifest import MANIFEST, FrameRecord, Manifest
from whitecap.bake.options import BakeJob, BakeOptions, differences
from whitecap.bake.stages import NO_CLOCK, StageClock
from whitecap.config import OceanConfig

SAVE_EVERY_S = 0.5  # a killed bake re-bakes at most this much work that it had already finished


@dataclass(frozen=True)
class BakeSummary:
    folder: Path
    frames: int  # frames the command asked for
    baked: int  # frames written by this run
    kept: int  # frames already complete from an earlier run
    seconds: float
    bytes_per_frame: float
    workers: int  # 0: serial in this process
    devices: tuple[str, ...]

    def line(self) -> str:
        rate = f"{self.seconds / self.baked:.3f} s/frame" if self.baked else "nothing to bake"
        where = f"{self.workers} Dask workers" if self.workers else "serial"
        return (f"baked {self.baked} of {self.frames} frames ({self.kept} already complete) in {self.seconds:.1f} s, "
                f"{rate}, {where}; {self.bytes_per_frame / 1e6:.2f} MB per frame -> {self.folder}")


def bake(
    config: OceanConfig,
    options: BakeOptions,
    out_dir: str | Path,
    *,
    device: str | None = None,
    resume: bool | None = None,
    overwrite: bool = False,
    workers: int = 0,
    scheduler: str | None = None,
    progress: bool = True,
) -> BakeSummary:
    """Bake options.frames frames of the configured ocean into out_dir (see README.md here).

    resume None resumes when a manifest exists; False bakes every frame again (same parameters
    only); overwrite discards an existing bake with other parameters. workers > 0 runs a local
    Dask cluster of that many processes; scheduler uses an existing Dask cluster instead.
    """
    if options.backend == "opencl" and scheduler is None:  # this host's device: refused before OUT_DIR is touched
        from whitecap.runtime import choose_device

        choose_device(device)
    folder = Path(out_dir).absolute()
    prepare_folder(folder)
    job = BakeJob.of(config, options, str(folder), device)
    start = time.perf_counter()
    with FolderLock(folder):
        clear_partials(folder)
        manifest = _manifest(folder, job, options, overwrite)
        todo = _todo(manifest, folder, options, resume is not False)
        kept = options.frames - len(todo)
        manifest.save(folder)
        with _progress(options.frames, kept, progress) as bar, manifest_saver(manifest, folder) as record:
            def done(r: FrameRecord, device_label: str) -> None:
                manifest.add_device(device_label)
                record(r)
                bar.update(1)

            used = _run(job, todo, done, workers, scheduler) if todo else 0
        remove_empty_partials(folder)
    return BakeSummary(folder, options.frames, len(todo), kept, time.perf_counter() - start,
                       _bytes_per_frame(manifest, options.frames), used, tuple(manifest.devices))


def _run(job: BakeJob, todo: list[int], done: Callable[[FrameRecord, str], None], workers: int,
         scheduler: str | None) -> int:
    """Bake the todo frames; the number of Dask workers used (0: serial, in this process)."""
    if workers or scheduler:
        from whitecap.bake.cluster import bake_distributed

        return bake_distributed(job, todo, done, workers, scheduler)
    from whitecap.bake.worker import FrameBaker

    baker = FrameBaker(job)
    try:
        for record in baker.bake_many(todo):
            done(record, baker.device)
    finally:
        baker.close()
    return 0


def _manifest(folder: Path, job: BakeJob, options: BakeOptions, overwrite: bool) -> Manifest:
    old = _load(folder, overwrite)
    fresh = Manifest(job.parameters, options.frames, __version__)
    if old is None:
        strays = [p for i in range(options.frames) for p in frame_paths(i, options, _cascades(job))
                  if (folder / p).exists()]
        if strays and not overwrite:
            raise BakeError(f"{folder} holds {strays[0]} but no {MANIFEST}; pass --overwrite to replace such files, "
                            "or choose an empty OUT_DIR")
        return fresh
    if not old.records:  # nothing was baked under the old parameters: nothing to lose
        return fresh
    changed = differences({"whitecap": old.version, **old.parameters}, {"whitecap": __version__, **job.parameters})
    if not changed:
        old.frames = max(old.frames, options.frames)
        return old
    if not overwrite:
        raise BakeError(f"{folder / MANIFEST} was baked with other parameters ({'; '.join(changed[:3])}"
                        f"{'; ...' if len(changed) > 3 else ''}); pass --overwrite to replace that bake, "
                        "or choose another OUT_DIR")
    for r in old.records.values():
        for f in r.files:
            path = (folder / f.name).resolve()
            if path.is_relative_to(folder.resolve()):  # never outside OUT_DIR, whatever the manifest says
                path.unlink(missing_ok=True)
    return fresh


def _load(folder: Path, overwrite: bool) -> Manifest | None:
    try:
        return Manifest.load(folder)
    except BakeError:
        if overwrite:
            return None
        raise


def _cascades(job: BakeJob) -> int:
    ocean = job.parameters["ocean"]
    return len(ocean["cascade_patches"]) if ocean.get("cascade_patches") else int(ocean["cascades"])


def _todo(manifest: Manifest, folder: Path, options: BakeOptions, resume: bool) -> list[int]:
    """Indices below options.frames whose files are missing or differ from the manifest's record."""
    todo = []
    for index in range(options.frames):
        r = manifest.records.get(index)
        if resume and r is not None and all(_intact(folder / f.name, f.bytes, f.sha256) for f in r.files):
            continue
        manifest.records.pop(index, None)
        todo.append(index)
    return todo


def _intact(path: Path, size: int, digest: str) -> bool:
    return path.is_file() and path.stat().st_size == size and sha256_file(path) == digest


def _bytes_per_frame(manifest: Manifest, frames: int) -> float:
    sizes = [manifest.records[i].bytes for i in range(frames) if i in manifest.records]
    return sum(sizes) / len(sizes) if sizes else 0.0


@contextmanager
def _progress(total: int, initial: int, enabled: bool) -> Iterator[tqdm]:
    bar = tqdm(total=total, initial=initial, unit="frame", desc="bake", disable=not enabled, file=sys.stderr,
               dynamic_ncols=True, smoothing=0.1)
    try:
        yield bar
    finally:
        bar.close()


@contextmanager
def manifest_saver(manifest: Manifest, folder: Path,
                   clock: StageClock = NO_CLOCK) -> Iterator[Callable[[FrameRecord], None]]:
    """record(r) adds a finished frame; the manifest is saved at most every SAVE_EVERY_S and at the end,
    also when the bake stops on an error, so every frame it lists is whole on disk."""
    last = time.monotonic()

    def record(r: FrameRecord) -> None:
        nonlocal last
        manifest.records[r.index] = r
        if time.monotonic() - last >= SAVE_EVERY_S:
            with clock("manifest"):
                manifest.save(folder)
            last = time.monotonic()

    try:
        yield record
    except BaseException:
        try:
            manifest.save(folder)
        except BakeError:
            pass  # e.g. the disk is full: the last saved manifest stands, and the first error is the one to tell
        raise
    manifest.save(folder)
