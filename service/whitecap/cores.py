"""The CPU cores this process may run on: its affinity (a container's or taskset's share), not the
machine's count. The bake sizes its writer pool by it and the bench divides its codec bound by it, so
the bound a bake is held to is the one its own pool can reach."""

import os


def usable_cores() -> int:
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1
