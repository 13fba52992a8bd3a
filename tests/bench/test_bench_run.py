"""A whole bench run on a tiny grid: every case timed, compared, counted, and written to its files."""

import functools
import json

import pytest

from whitecap.bench.grid import REFERENCE, WHITECAP, WHITECAP_GROUPS, Grid
from whitecap.bench.latency import Latency
from whitecap.bench.output import Extras, write_outputs
from whitecap.bench.peers import available_peers
from whitecap.bench.run import Plan, run
from whitecap.bench.table import TERMINAL_WIDTH
from whitecap.bench.timing import Budget
from whitecap.config import load_config
from whitecap.runtime import choose_device

TINY = Budget(warmup=1, min_repeats=2, floor_repeats=2, seconds=0.0, max_seconds=0.02)


@functools.cache
def bench(device: str) -> tuple[Plan, list]:
    """One run per device, shared by the tests of this file."""
    info = choose_device(device)[0]
    peers, _ = available_peers([info])
    grid = Grid(sizes=(16, 32), cascades=(1, 3), outputs=("height", "frame", "all"), devices=(device,))
    plan = Plan(load_config(None), grid, tuple(p for p in peers if p.name.startswith("numpy")), TINY, t=30.0)
    return plan, run(plan)


def test_every_case_is_timed_and_compared(device):
    plan, results = bench(device)
    # per N: 2 cascades x (height, frame fd, frame spectral, all fd, all spectral) on the device,
    # the groups FFT for height and frame fd at 1 cascade, 3 float64 cases (no foam), 2 NumPy peers
    assert len(results) == 2 * (10 + 2 + 3 + 2)
    for r in results:
        assert r.timing is not None and r.timing.repeats >= 2 and r.note == "", r.case
        if r.case.cascades > 1:
            assert r.resolution.values() == (None, None, None)  # the band split moves with N: no 2N reference
        else:
            assert 0.0 < r.resolution.height < 1.0, r.case
        if r.case.cascades == 1 and r.case.outputs in ("frame", "all"):
            assert r.resolution.normal_deg > 0.0 and r.resolution.jacobian > 0.0
        if r.case.implementation in (WHITECAP, WHITECAP_GROUPS):
            assert r.errors.height < 1e-5 and r.launches >= 2, r.case  # at least the FFT's two passes
        if r.case.implementation == REFERENCE:
            assert r.errors.height == 0.0 and r.launches is None
        if r.case.implementation == "numpy float64":
            assert r.errors.height < 1e-12


def test_a_frames_cascades_share_one_launch_sequence(device):
    _, results = bench(device)
    launches = {(r.case.size, r.case.outputs, r.case.normals, r.case.cascades): r.launches
                for r in results if r.case.implementation == WHITECAP}
    for (size, outputs, normals, cascades), count in launches.items():
        if cascades > 1:  # means over the timed frames, foam's history steps among them: within one launch
            assert count < launches[size, outputs, normals, 1] + 1.0, (size, outputs, normals)


def test_the_files_hold_the_run(device, tmp_path):
    plan, results = bench(device)
    sea_change = Latency("sea change at every follower (512², 3 cascades, 2 followers)", device, (0.4, 0.5, 0.6))
    extras = Extras(("pyfftw: not installed (pip install 'whitecap[peers]')",), (), (), displays=(sea_change,))
    text = write_outputs(tmp_path, plan, results, extras, [choose_device(device)[0]])
    assert "Full frame, one cascade" in text and "Targets on " in text and "CPU:" in text
    [target] = [line.split() for line in text.splitlines() if line.startswith("sea change at every follower")]
    assert target[-6:] == ["500", "ms", "≤", "1", "s", "met"]
    assert all(len(line) <= TERMINAL_WIDTH for line in text.splitlines()), text
    markdown = (tmp_path / "bench.md").read_text()
    # 20 rows of the full grid, 2 of the summary (N = 16 and 32 are its columns, not rows)
    assert markdown.count("| whitecap |") == 20 + 1 and "not run: pyfftw" in markdown
    grid = markdown[markdown.index("### Every configuration"):]
    assert "Several cascades have no @2N error" in grid and "all = frame + foam" in grid
    assert "### Several displays: latency (ms)" in markdown and "| sea change at every follower (512²" in markdown
    data = json.loads((tmp_path / "bench.json").read_text())
    assert len(data["results"]) == len(results) and data["machine"]["date"]
    assert data["config"] == plan.config.as_dict()
    assert data["displays"] == [sea_change.as_dict()] and data["displays"][0]["p50_ms"] == 500.0
    pytest.importorskip("matplotlib")
    from PIL import Image

    with Image.open(tmp_path / "bench.png") as image:
        assert image.format == "PNG" and image.size[0] > 1000
        assert "CPU:" in image.info["Description"] and "date:" in image.info["Description"]
