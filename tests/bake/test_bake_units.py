"""The pure parts of a bake: options, names, Blender's conventions, atomic files, the manifest."""

import errno
import json
import os
from fractions import Fraction

import numpy as np
import pytest
from bake_helpers import SEA_FLAGS, run_bake, tree
from pydantic import ValidationError

from whitecap.bake import bake
from whitecap.bake.cluster import _most_per_host, split, tasks
from whitecap.bake.files import PARTIAL_DIR, BakeError, FileRecord, FolderLock, write_atomic
from whitecap.bake.layout import blender_rgba, frame_paths
from whitecap.bake.manifest import FrameRecord, Manifest
from whitecap.bake.options import BakeOptions, differences, fingerprint
from whitecap.config import load_config


def test_options_order_outputs_and_time_frames_from_start():
    o = BakeOptions(frames=3, fps=24.0, start=10.0, outputs=("foam", "height", "foam"))
    assert o.outputs == ("height", "foam")
    assert o.time(0) == 10.0 and o.time(48) == 12.0
    assert o.fps_rational == Fraction(24) and BakeOptions(frames=1, fps=29.97).fps_rational == Fraction(2997, 100)


@pytest.mark.parametrize("values, field", [
    ({"frames": 0}, "frames"),
    ({"fps": 0.0}, "fps"),
    ({"fps": float("nan")}, "fps"),
    ({"outputs": ("velocity",)}, "outputs"),
    ({"outputs": ()}, "outputs"),
    ({"layout": "blender", "outputs": ("jacobian",)}, "outputs"),
    ({"compression": "lzma"}, "compression"),
    ({"colour": "red"}, "colour"),
])
def test_bad_options_name_the_field(values, field):
    with pytest.raises(ValidationError) as error:
        BakeOptions(**{"frames": 2, "fps": 24.0, **values})
    assert error.value.errors()[0]["loc"][0] == field


def test_the_frame_count_is_not_part_of_a_bakes_identity():
    a, b = BakeOptions(frames=2, fps=24.0), BakeOptions(frames=900, fps=24.0)
    assert a.identity() == b.identity() and "frames" not in a.identity()
    assert fingerprint(a.identity()) != fingerprint(BakeOptions(frames=2, fps=25.0).identity())


def test_differences_name_each_changed_path():
    old = {"sea": {"fetch": 1e4, "hs": None}, "ocean": {"size": 256}}
    new = {"sea": {"fetch": 1e4, "hs": 2.0}, "ocean": {"size": 512}}
    assert differences(old, new) == ["ocean.size: 256 -> 512", "sea.hs: null -> 2.0"]
    assert differences(old, old) == []


def test_file_names_of_both_layouts():
    whitecap = BakeOptions(frames=1, fps=24.0)
    blender = BakeOptions(frames=1, fps=24.0, layout="blender", outputs=("displacement", "normal", "foam"))
    assert frame_paths(0, whitecap, 3) == ["frame_000001.exr"]
    assert frame_paths(41, blender, 1) == ["disp_0042.exr", "normal_0042.exr", "foam_0042.exr"]
    assert frame_paths(9999, blender, 1)[0] == "disp_10000.exr"
    kinds = ("disp", "normal", "foam")
    assert frame_paths(0, blender, 2) == [f"cascade_{c}/{k}_0001.exr" for c in (0, 1) for k in kinds]
    height_only = BakeOptions(frames=1, fps=24.0, layout="blender", outputs=("height",))
    assert frame_paths(0, height_only, 1) == ["disp_0001.exr"]


def test_blender_rgba_is_y_up_inside_and_bottom_row_first():
    n = 4
    iy, ix = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    displacement = np.stack([ix * 1.0, iy * 10.0, ix + 100.0 * iy], axis=-1)  # (Dx, Dy, h) [iy, ix]
    rgba = blender_rgba("disp", displacement)
    assert rgba.shape == (n, n, 4)
    row0 = rgba[0]  # the file's first scanline is the last row of the tile, y = (N - 1) dx
    assert np.array_equal(row0[:, 0], ix[-1]) and np.array_equal(row0[:, 2], iy[-1] * 10.0)
    assert np.array_equal(row0[:, 1], ix[-1] + 100.0 * (n - 1))
    assert np.array_equal(rgba[..., 3], np.ones((n, n)))
    normal = np.zeros((n, n, 3))
    normal[..., 1], normal[..., 2] = 0.6, 0.8
    n_rgba = blender_rgba("normal", normal)
    assert np.allclose(n_rgba[..., :3], [0.0, 0.8, 0.6])
    foam = np.flipud(np.linspace(0, 1, n * n).reshape(n, n))
    f_rgba = blender_rgba("foam", foam)
    assert all(np.array_equal(f_rgba[..., c], np.flipud(foam)) for c in range(3))
    height = np.arange(n * n, dtype=float).reshape(n, n)
    h_rgba = blender_rgba("disp", height)
    assert np.array_equal(h_rgba[..., 1], np.flipud(height)) and not h_rgba[..., [0, 2]].any()


def test_atomic_write_leaves_the_whole_file_and_no_partial(tmp_path):
    record = write_atomic(tmp_path, "sub/a.exr", b"x" * 1000)
    assert (tmp_path / "sub/a.exr").read_bytes() == b"x" * 1000
    assert record.bytes == 1000 and len(record.sha256) == 64
    assert list((tmp_path / PARTIAL_DIR).iterdir()) == []


def test_a_full_disk_leaves_neither_the_file_nor_a_partial(tmp_path, monkeypatch):
    write_atomic(tmp_path, "a.exr", b"old")

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(BakeError, match="disk full") as error:
        write_atomic(tmp_path, "a.exr", b"new")
    assert "a.exr" in str(error.value)
    assert (tmp_path / "a.exr").read_bytes() == b"old"
    assert list((tmp_path / PARTIAL_DIR).iterdir()) == []


def test_one_bake_per_folder(tmp_path):
    with FolderLock(tmp_path):
        with pytest.raises(BakeError, match="another bake is running"):
            FolderLock(tmp_path).__enter__()
    with FolderLock(tmp_path):
        pass


def test_manifest_round_trips_and_lists_frames_in_order(tmp_path):
    m = Manifest({"bake": {"fps": 24.0}}, 3, "0.1.0", ["dev"])
    m.records[2] = FrameRecord(2, 3, 0.5, (FileRecord("frame_000003.exr", "ab" * 32, 10),))
    m.records[0] = FrameRecord(0, 1, 0.0, (FileRecord("frame_000001.exr", "cd" * 32, 12),))
    m.save(tmp_path)
    data = json.loads((tmp_path / "manifest.json").read_text())
    assert [r["index"] for r in data["frame_files"]] == [0, 2] and data["complete"] is False
    back = Manifest.load(tmp_path)
    assert back.to_bytes() == m.to_bytes()


def test_a_damaged_manifest_is_refused_with_what_to_do(tmp_path):
    (tmp_path / "manifest.json").write_text("{not json")
    with pytest.raises(BakeError, match="--overwrite"):
        Manifest.load(tmp_path)


def test_workers_on_one_host_share_its_cores():
    assert _most_per_host(["tcp://127.0.0.1:4001", "tcp://127.0.0.1:4002", "tcp://10.0.0.7:4001"]) == 2
    assert _most_per_host(["tcp://10.0.0.7:4001", "tcp://10.0.0.8:4001"]) == 1


def test_work_is_split_into_contiguous_ranges_and_ordered_tasks():
    todo = [0, 1, 2, 3, 4, 7, 8, 9, 10, 11, 12]
    runs = split(todo, 3)
    assert [len(r) for r in runs] == [4, 4, 3] and sum(runs, []) == todo
    assert split([5], 4) == [[5]]
    assert sum(tasks(list(range(100))), []) == list(range(100)) and len(tasks(list(range(100)))) <= 8


def test_the_python_api_bakes_what_the_command_bakes(tmp_path):
    sea = {"spectrum": "jonswap", "wind_speed": 14.0, "fetch": 8e4}
    config = load_config(None, {"sea": sea, "ocean": {"size": 16}})
    summary = bake(config, BakeOptions(frames=3, fps=24.0, backend="reference"), tmp_path / "api", progress=False)
    assert (summary.frames, summary.baked, summary.kept, summary.workers) == (3, 3, 0, 0)
    assert summary.bytes_per_frame > 0 and "reference" in summary.devices[0]
    out = run_bake(tmp_path / "cli", *SEA_FLAGS, "--size", "16", "--frames", "3", "--fps", "24", "--backend",
                   "reference", "--quiet")
    assert out.returncode == 0 and tree(tmp_path / "cli") == tree(tmp_path / "api")
