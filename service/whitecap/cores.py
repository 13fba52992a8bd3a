"""The CPU cores this process may run on: its affinity (taskset's share), cut to its cgroup's CPU
quota where it has one (a container's `--cpus`), not the machine's count. The bake sizes its writer
pool by it and the bench divides its codec bound by it, so the bound a bake is held to is the one its
own pool can reach."""

import math
import os
from pathlib import Path

CGROUP = Path("/sys/fs/cgroup")


def usable_cores() -> int:
    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    quota = quota_cores(Path("/proc/self/cgroup"), CGROUP)
    return max(1, min(cores, quota)) if quota else cores


def quota_cores(membership: Path, root: Path) -> int | None:
    """The CPU quota of the cgroup named in `membership` (/proc/self/cgroup), in cores rounded up, from
    cgroup v2's cpu.max or v1's cpu.cfs_quota_us and cpu.cfs_period_us under `root`; where the process's
    own path is not mounted (a container sees its cgroup as the root), the root's; None where none is set."""
    for line in _read(membership).splitlines():
        hierarchy, controllers, path = line.split(":", 2)
        if hierarchy == "0" and not controllers:
            folders = (root / path.lstrip("/"), root)
            limits = [_read(folder / "cpu.max").split()[:2] for folder in folders]
        elif "cpu" in controllers.split(","):
            mount = root / controllers if (root / controllers).is_dir() else root / "cpu"
            folders = (mount / path.lstrip("/"), mount)
            limits = [[_read(folder / "cpu.cfs_quota_us").strip(), _read(folder / "cpu.cfs_period_us").strip()]
                      for folder in folders]
        else:
            continue
        found = next((limit for limit in limits if len(limit) == 2 and all(limit)), None)
        if found is None:
            continue
        quota, period = found
        return math.ceil(int(quota) / int(period)) if quota not in ("max", "-1") and int(period) > 0 else None
    return None


def _read(path: Path) -> str:
    try:
        return path.read_text()
    except OSError:
        return ""
