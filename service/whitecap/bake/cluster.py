"""Distributed bakes on Dask: each worker builds its engine once and bakes one contiguous range.

A range goes to its worker as a few tasks, run in frame order (so progress and the manifest move
while it runs); the worker process keeps its engine, and with it the foam history, between those
tasks, so only its first frame pays the foam warm-up (up to 2 * warmup * decay of lattice steps).
A task may still run elsewhere (a worker died, the scheduler balanced load): it then costs a foam
warm-up there, never different bytes.
"""

import dataclasses
import logging
import math
import socket
from collections import Counter
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from urllib.parse import urlsplit

from whitecap.bake.files import BakeError
from whitecap.bake.manifest import FrameRecord
from whitecap.bake.options import BakeJob
from whitecap.bake.worker import bake_frames

TASKS_PER_WORKER = 8
CONNECT_TIMEOUT_S = 15


def split(todo: list[int], parts: int) -> list[list[int]]:
    """todo cut into `parts` contiguous runs whose lengths differ by at most one (empty runs dropped)."""
    size, extra = divmod(len(todo), parts)
    runs, start = [], 0
    for p in range(parts):
        end = start + size + (p < extra)
        runs.append(todo[start:end])
        start = end
    return [run for run in runs if run]


def tasks(run: list[int]) -> list[list[int]]:
    size = max(1, math.ceil(len(run) / TASKS_PER_WORKER))
    return [run[i:i + size] for i in range(0, len(run), size)]


@contextmanager
def _client(workers: int, scheduler: str | None) -> Iterator:
    from distributed import Client, LocalCluster

    if scheduler is None:
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                          silence_logs=logging.CRITICAL) as cluster, Client(cluster) as client:
            yield client
        return
    try:
        _refused_at_once(scheduler)
        client = Client(scheduler, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as error:
        raise BakeError(f"cannot reach the Dask scheduler at {scheduler}: {error}") from None
    try:
        yield client
    finally:
        client.close()


def _refused_at_once(scheduler: str) -> None:
    """Raise ConnectionRefusedError where nothing listens at a tcp:// address, without waiting out
    Dask's connect timeout (it retries a refused connection until then); other schemes go to Dask."""
    address = urlsplit(scheduler)
    if address.scheme != "tcp" or address.hostname is None or address.port is None:
        return
    try:
        socket.create_connection((address.hostname, address.port), timeout=CONNECT_TIMEOUT_S).close()
    except ConnectionRefusedError:
        raise
    except OSError:
        return  # unreachable some other way: Dask says how, after its timeout


def _wait_for_a_worker(client) -> list[str]:
    try:
        client.wait_for_workers(1, timeout=CONNECT_TIMEOUT_S)
    except TimeoutError:
        return []
    return sorted(client.nthreads())


def _most_per_host(addresses: list[str]) -> int:
    """The most workers on one host, from their addresses: each one's writer pool takes that share of
    its host's cores and memory."""
    return max(Counter(urlsplit(address).hostname or address for address in addresses).values())


def bake_distributed(job: BakeJob, todo: list[int], done: Callable[[FrameRecord, str], None], workers: int,
                     scheduler: str | None) -> int:
    """Bake todo on Dask workers, calling done(record, device) as frames finish; the worker count."""
    from distributed import as_completed

    with _client(workers, scheduler) as client:
        addresses = sorted(client.nthreads()) or _wait_for_a_worker(client)
        if not addresses:
            raise BakeError(f"the Dask cluster at {scheduler} has no workers; start one with `dask worker {scheduler}`")
        job = dataclasses.replace(job, processes_per_host=_most_per_host(addresses))
        futures = [  # priority keeps a worker's tasks in frame order (Dask would run them newest first)
            client.submit(bake_frames, job, chunk, workers=[address], allow_other_workers=True, pure=False,
                          priority=-position)
            for address, run in zip(addresses, split(todo, len(addresses)), strict=False)  # split drops empty runs
            for position, chunk in enumerate(tasks(run))
        ]
        try:
            for future in as_completed(futures):
                records, device = future.result()
                for record in records:
                    done(record, device)
        except BakeError:
            raise
        except Exception as error:
            first = (str(error).splitlines() or [type(error).__name__])[0]
            raise BakeError(f"a Dask worker failed: {type(error).__name__}: {first}") from None
        finally:
            client.cancel(futures)
    return len(addresses)
