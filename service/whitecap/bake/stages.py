"""Where a bake's time goes: seconds per stage, summed over the threads that run it (whitecap bench's
bake profile reads them; a plain bake keeps the null clock, which costs nothing)."""

import threading
import time
from collections import defaultdict
from collections.abc import Iterator
from contextlib import contextmanager

# in pipeline order: the profile's rows
STAGES = ("compute", "channels", "encode", "hash", "write", "fsync", "rename", "folder fsync", "manifest")


class StageClock:
    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)
        self._lock = threading.Lock()

    @contextmanager
    def __call__(self, stage: str) -> Iterator[None]:
        start = time.perf_counter()
        try:
            yield
        finally:
            elapsed = time.perf_counter() - start
            with self._lock:
                self.seconds[stage] += elapsed


class _NullClock(StageClock):
    @contextmanager
    def __call__(self, stage: str) -> Iterator[None]:
        yield


NO_CLOCK: StageClock = _NullClock()
