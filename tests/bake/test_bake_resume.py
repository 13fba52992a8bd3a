"""Killed, resumed, refused and failed bakes: what is on disk stays whole, and resuming gives the same bytes."""

import errno
import json
import os
import signal
import subprocess
import time

import pytest
from bake_helpers import SEA_FLAGS, assert_baked, bake_args, bake_beside, bake_command, run_bake, tree

from whitecap import cli
from whitecap.bake.exr import read
from whitecap.bake.files import PARTIAL_DIR, FolderLock


def visible_exrs(folder):
    return sorted(p for p in folder.rglob("*.exr") if PARTIAL_DIR not in p.parts)


def test_a_killed_bake_resumes_to_the_same_bytes_and_never_shows_a_partial_file(tmp_path, device):
    args = bake_args(device, size=256, frames=24, fps=24.0)
    out = tmp_path / "killed"
    whole = bake_beside(tmp_path / "whole", *args)  # uninterrupted, beside the one that is killed
    checked: set = set()
    with subprocess.Popen(bake_command(out, *args), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) as bake:
        deadline = time.monotonic() + 120
        while bake.poll() is None and time.monotonic() < deadline:
            for path in visible_exrs(out) if out.exists() else []:
                if path not in checked:  # a file under its final name is always whole
                    assert set(read(path)[0].channels) >= {"displacement.Z", "foam"}
                    checked.add(path)
            if len(checked) >= 8:
                bake.send_signal(signal.SIGKILL)
                break
            time.sleep(0.002)
        bake.wait(timeout=30)
    assert bake.returncode == -signal.SIGKILL, "the bake ended before it could be killed"
    manifest = json.loads((out / "manifest.json").read_text())
    assert not manifest["complete"]
    for path in visible_exrs(out):
        read(path)  # no partial EXR under a final name
    listed = {f["name"] for r in manifest["frame_files"] for f in r["files"]}
    assert listed <= {p.name for p in visible_exrs(out)}

    assert_baked(whole, timeout=120)
    again = run_bake(out, *args)
    assert again.returncode == 0, again.stderr
    assert tree(out) == tree(tmp_path / "whole")
    assert not (out / PARTIAL_DIR).exists()


def test_resume_bakes_only_missing_or_damaged_frames(tmp_path):
    folder, args = tmp_path / "bake", [*SEA_FLAGS, "--size", "16", "--fps", "24", "--backend", "reference"]
    assert run_bake(folder, *args, "--frames", "4", "--quiet").returncode == 0
    before = tree(folder)
    (folder / "frame_000002.exr").write_bytes(b"damaged")
    (folder / "frame_000003.exr").unlink()
    again = run_bake(folder, *args, "--frames", "6")
    assert again.returncode == 0, again.stderr
    assert "baked 4 of 6 frames (2 already complete)" in again.stdout
    after = tree(folder)
    assert all(after[name] == data for name, data in before.items() if name != "manifest.json")
    assert json.loads(after["manifest.json"])["frames"] == 6
    fresh = run_bake(tmp_path / "fresh", *args, "--frames", "6", "--quiet")
    assert fresh.returncode == 0 and tree(tmp_path / "fresh") == after
    redo = run_bake(folder, *args, "--frames", "6", "--no-resume")
    assert "baked 6 of 6" in redo.stdout and tree(folder) == after


def test_a_changed_parameter_is_refused_unless_overwrite(tmp_path):
    args = [*SEA_FLAGS, "--frames", "2", "--fps", "24", "--backend", "reference"]
    assert run_bake(tmp_path, *args, "--size", "16", "--quiet").returncode == 0
    before = tree(tmp_path)
    refused = run_bake(tmp_path, *args, "--size", "32", "--chop", "0.5")
    assert refused.returncode == 2 and refused.stderr.count("\n") == 1
    assert "ocean.chop: 1.0 -> 0.5" in refused.stderr and "ocean.size: 16 -> 32" in refused.stderr
    assert "--overwrite" in refused.stderr and tree(tmp_path) == before
    replaced = run_bake(tmp_path, *args, "--size", "32", "--layout", "blender", "--outputs", "height", "--overwrite",
                        "--quiet")
    assert replaced.returncode == 0, replaced.stderr
    assert sorted(p.name for p in visible_exrs(tmp_path)) == ["disp_0001.exr", "disp_0002.exr"]
    assert json.loads((tmp_path / "manifest.json").read_text())["parameters"]["ocean"]["size"] == 32


@pytest.mark.parametrize("case", ["frames", "fps", "config", "table", "file", "strays", "workers"])
def test_bad_input_exits_2_with_one_line_and_keeps_what_was_baked(tmp_path, case):
    folder = tmp_path / "bake"
    good = [*SEA_FLAGS, "--size", "16", "--frames", "2", "--fps", "24", "--backend", "reference", "--quiet"]
    assert run_bake(folder, *good).returncode == 0
    before = tree(folder)
    config = tmp_path / "sea.toml"
    target, args = folder, list(good)
    if case == "frames":
        args[args.index("--frames") + 1] = "0"
    elif case == "fps":
        args[args.index("--fps") + 1] = "-24"
    elif case == "config":
        config.write_text('[sea]\nspectrum = "jonswap"\nwind_speed = 9\nfetch = 1e5\nwindspeed = 3\n')
        args = ["--config", str(config), *args[6:]]
    elif case == "table":
        config.write_text('[bake]\nframes = 3\n')
        args = ["--config", str(config), *args]
    elif case == "file":
        target = folder / "frame_000001.exr" / "sub"
    elif case == "strays":
        target = tmp_path / "strays"
        target.mkdir()
        (target / "frame_000001.exr").write_bytes(b"someone else's")
    elif case == "workers":
        args += ["--workers", "-1"]
    out = run_bake(target, *args)
    assert out.returncode == 2, out.stderr
    assert out.stderr.count("\n") == 1 and out.stderr.startswith("whitecap: error: ") and "Traceback" not in out.stderr
    word = {"frames": "frames", "fps": "fps", "config": "windspeed", "table": "[bake]", "file": "OUT_DIR",
            "strays": "manifest.json", "workers": "workers"}[case]
    assert word in out.stderr
    assert tree(folder) == before


def test_a_full_disk_stops_with_one_line_and_loses_no_finished_frame(tmp_path, monkeypatch, capsys, device):
    folder, flags = tmp_path / "disk", bake_args(device, frames=6)
    real_replace = os.replace

    def replace(src, dst, *a, **kw):
        if str(dst).endswith("frame_000004.exr"):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_replace(src, dst, *a, **kw)

    monkeypatch.setattr(os, "replace", replace)
    assert cli.main(["bake", str(folder), *flags]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "frame_000004.exr: disk full" in err
    manifest = json.loads((folder / "manifest.json").read_text())
    assert [r["number"] for r in manifest["frame_files"]] == [1, 2, 3]
    assert [p.name for p in visible_exrs(folder)] == [f"frame_00000{i}.exr" for i in (1, 2, 3)]
    assert not list((folder / PARTIAL_DIR).iterdir())
    monkeypatch.setattr(os, "replace", real_replace)
    assert cli.main(["bake", str(folder), *flags]) == 0
    whole = run_bake(tmp_path / "whole", *flags)
    assert whole.returncode == 0, whole.stderr
    assert tree(folder) == tree(tmp_path / "whole")


def test_a_second_bake_in_the_same_folder_is_refused(tmp_path):
    with FolderLock(tmp_path):
        out = run_bake(tmp_path, *SEA_FLAGS, "--size", "16", "--frames", "1", "--fps", "24", "--backend", "reference")
    assert out.returncode == 2 and "another bake is running" in out.stderr


def test_a_truncated_manifest_is_named_in_words(tmp_path):
    folder = tmp_path / "bake"
    assert run_bake(folder, *bake_args(None, frames=2)).returncode == 0
    manifest = folder / "manifest.json"
    text = manifest.read_text()
    only_format = json.dumps({"format": json.loads(text)["format"]})
    for broken, words in ((text[: len(text) // 2], "not complete JSON"), (only_format, "has no 'frame_files' entry")):
        manifest.write_text(broken)
        out = run_bake(folder, *bake_args(None, frames=2))
        assert out.returncode == 2 and words in out.stderr and "Traceback" not in out.stderr, out.stderr
