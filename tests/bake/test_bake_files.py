"""What a bake writes, read back with OpenEXR: channels, dtypes, header metadata and values."""

import hashlib
import json
from fractions import Fraction

import numpy as np
import OpenEXR
import pytest
from bake_helpers import SEA_FLAGS, bake_args, run_bake

from whitecap import Ocean, __version__
from whitecap.bake import BakeOptions, bake
from whitecap.bake.exr import read
from whitecap.config import load_config
from whitecap.settings import OUTPUTS

FPS = 4.0


def expected_ocean(device: str | None, cascades: int = 1, backend: str = "opencl") -> Ocean:
    """The Ocean the bake_args flags describe, built through the Python API."""
    config = load_config(None, {"sea": {"spectrum": "jonswap", "wind_speed": 14.0, "fetch": 8e4},
                                "ocean": {"size": 32, "patch": 200.0, "chop": 1.5, "cascades": cascades}})
    return Ocean.from_settings(config.sea, config.ocean, backend=backend, device=device)


@pytest.mark.parametrize("precision", ["float", "half"])
def test_channels_dtypes_header_and_values_match_ocean_frame(tmp_path, device, precision):
    extra = ["--cascades", "2", "--start", "3.5"] + (["--half"] if precision == "half" else [])
    out = run_bake(tmp_path, *bake_args(device, *extra, frames=4, fps=FPS))
    assert out.returncode == 0, out.stderr
    dtype = np.float16 if precision == "half" else np.float32
    ocean = expected_ocean(device, cascades=2)
    for i in range(4):
        t = 3.5 + i / FPS
        frame = ocean.frame(t, OUTPUTS, index=i)
        parts = read(tmp_path / f"frame_{i + 1:06d}.exr")
        assert [p.name for p in parts] == ["cascade0", "cascade1"]
        for c, part in enumerate(parts):
            fields = frame.cascade(c)
            expected = {"jacobian": fields["jacobian"], "foam": fields["foam"]}  # height: displacement.Z
            for name in ("displacement", "normal"):
                expected.update({f"{name}.{a}": fields[name][..., k] for k, a in enumerate("XYZ")})
            assert sorted(part.channels) == sorted(expected)
            assert np.array_equal(fields["height"], fields["displacement"][..., 2])  # nothing lost with it
            for name, value in expected.items():
                got = part.channels[name]
                assert got.dtype == dtype and got.shape == (32, 32)
                assert np.array_equal(got, value.astype(dtype)), name
            h = part.header
            assert h["compression"] == OpenEXR.RLE_COMPRESSION  # the default
            assert h["whitecap.frame"] == i + 1 and h["whitecap.cascade"] == c
            assert h["whitecap.time"] == pytest.approx(t, rel=1e-7)
            assert h["whitecap.fps"] == FPS and h["framesPerSecond"] == Fraction(4)
            assert h["whitecap.patch"] == pytest.approx(ocean.patches[c], rel=1e-7)
            assert "m" in h["whitecap.units"]
            meta = json.loads(h["whitecap.parameters"])
            assert meta["whitecap"] == __version__
            assert meta["frame"] == {"index": i, "number": i + 1, "t": t}
            assert meta["cascade"] == {"index": c, "count": 2, "patch": ocean.patches[c], "size": 32}
            assert meta["parameters"]["ocean"]["chop"] == 1.5 and meta["parameters"]["sea"]["fetch"] == 8e4
            assert meta["parameters"]["bake"]["precision"] == precision


def test_only_the_requested_outputs_and_the_chosen_compression(tmp_path, device):
    out = run_bake(tmp_path, *bake_args(device, "--outputs", "height,normal", "--compression", "piz", frames=1))
    assert out.returncode == 0, out.stderr
    (part,) = read(tmp_path / "frame_000001.exr")
    assert sorted(part.channels) == ["height", "normal.X", "normal.Y", "normal.Z"]
    assert part.header["compression"] == OpenEXR.PIZ_COMPRESSION


@pytest.mark.parametrize("height_channel", [False, True])
def test_height_has_a_channel_of_its_own_beside_displacement_only_when_asked(tmp_path, height_channel):
    config = load_config(None, {"sea": {"spectrum": "jonswap", "wind_speed": 14.0, "fetch": 8e4},
                                "ocean": {"size": 16}})
    options = BakeOptions(frames=1, fps=FPS, outputs=("height", "displacement"), precision="half",
                          backend="reference", height_channel=height_channel)
    bake(config, options, tmp_path, progress=False)
    (part,) = read(tmp_path / "frame_000001.exr")
    axes = ["displacement.X", "displacement.Y", "displacement.Z"]
    assert sorted(part.channels) == (axes + ["height"] if height_channel else axes)
    if height_channel:
        assert part.channels["height"].tobytes() == part.channels["displacement.Z"].tobytes()


def test_the_parameter_json_reproduces_the_frame(tmp_path):
    out = run_bake(tmp_path, *bake_args(None, "--backend", "reference", "--outputs", "height", frames=2))
    assert out.returncode == 0, out.stderr
    (part,) = read(tmp_path / "frame_000002.exr")
    meta = json.loads(part.header["whitecap.parameters"])
    config = load_config(None, {"sea": meta["parameters"]["sea"], "ocean": meta["parameters"]["ocean"]})
    again = Ocean.from_settings(config.sea, config.ocean, backend="reference").frame(meta["frame"]["t"])
    assert np.array_equal(part.channels["height"], again.height.astype(np.float32))


def test_manifest_lists_parameters_version_device_and_every_file_with_its_hash(tmp_path, device):
    out = run_bake(tmp_path, *bake_args(device, frames=3))
    assert out.returncode == 0, out.stderr
    m = json.loads((tmp_path / "manifest.json").read_text())
    assert m["whitecap"] == __version__ and m["complete"] is True and m["frames"] == 3
    assert len(m["device"]) == 1 and "driver" in m["device"][0]
    assert m["parameters"]["ocean"]["size"] == 32 and m["parameters"]["bake"]["fps"] == 4.0
    assert [r["number"] for r in m["frame_files"]] == [1, 2, 3]
    for r in m["frame_files"]:
        (f,) = r["files"]
        data = (tmp_path / f["name"]).read_bytes()
        assert f["bytes"] == len(data) and f["sha256"] == hashlib.sha256(data).hexdigest()
        assert r["t"] == (r["index"]) / 4.0


def test_blender_layout_names_channels_and_conventions(tmp_path, device):
    out = run_bake(tmp_path, *bake_args(device, "--layout", "blender", frames=2))
    assert out.returncode == 0, out.stderr
    names = sorted(p.name for p in tmp_path.iterdir() if not p.name.startswith("."))
    assert names == ["disp_0001.exr", "disp_0002.exr", "foam_0001.exr", "foam_0002.exr", "manifest.json",
                     "normal_0001.exr", "normal_0002.exr"]
    frame = expected_ocean(device).frame(1 / FPS, OUTPUTS, index=1)
    files = {kind: read(tmp_path / f"{kind}_0002.exr") for kind in ("disp", "normal", "foam")}
    for (part,) in files.values():
        assert sorted(part.channels) == ["A", "B", "G", "R"]
        assert all(ch.dtype == np.float16 for ch in part.channels.values())
        assert part.header["compression"] == OpenEXR.RLE_COMPRESSION
        assert np.all(part.channels["A"] == 1.0)
    half = np.float16
    d, n, f = (files[k][0].channels for k in ("disp", "normal", "foam"))
    # Blender: R = x, G = up, B = y; first scanline is the last row of the tile
    assert np.array_equal(d["R"], np.flipud(frame.displacement[..., 0]).astype(half))
    assert np.array_equal(d["G"], np.flipud(frame.height).astype(half))
    assert np.array_equal(d["B"], np.flipud(frame.displacement[..., 1]).astype(half))
    assert np.array_equal(n["R"], np.flipud(frame.normal[..., 0]).astype(half))
    assert np.array_equal(n["G"], np.flipud(frame.normal[..., 2]).astype(half))
    assert np.array_equal(n["B"], np.flipud(frame.normal[..., 1]).astype(half))
    assert np.all(n["G"] > 0)  # up
    for channel in "RGB":
        assert np.array_equal(f[channel], np.flipud(frame.foam).astype(half))


def test_blender_layout_puts_each_cascade_in_its_own_cache_folder(tmp_path):
    out = run_bake(tmp_path, *bake_args(None, "--backend", "reference", "--layout", "blender", "--cascades", "2",
                                        "--outputs", "height", frames=1))
    assert out.returncode == 0, out.stderr
    assert sorted(str(p.relative_to(tmp_path)) for p in tmp_path.rglob("*.exr")) == [
        "cascade_0/disp_0001.exr", "cascade_1/disp_0001.exr"]
    patches = [read(tmp_path / f"cascade_{c}/disp_0001.exr")[0].header["whitecap.patch"] for c in (0, 1)]
    assert patches[0] == pytest.approx(200.0) and patches[1] < patches[0]


def test_progress_and_summary_unless_quiet(tmp_path):
    args = [*SEA_FLAGS, "--size", "16", "--frames", "3", "--fps", "24", "--backend", "reference"]
    loud = run_bake(tmp_path / "loud", *args)
    assert loud.returncode == 0, loud.stderr
    assert "frame/s" in loud.stderr and "3/3" in loud.stderr
    assert "baked 3 of 3 frames" in loud.stdout and "MB per frame" in loud.stdout and "s/frame" in loud.stdout
    quiet = run_bake(tmp_path / "quiet", *args, "--quiet")
    assert quiet.returncode == 0 and quiet.stdout == "" and quiet.stderr == ""


def test_a_config_file_sets_sea_and_ocean_and_flags_override_it(tmp_path):
    config = tmp_path / "sea.toml"
    config.write_text('[sea]\nspectrum = "jonswap"\nhs = 2.5\ntp = 8.0\n\n'
                      '[ocean]\nsize = 16\npatch = 300.0\nseed = 7\n\n[ocean.foam]\ndecay = 3.0\n')
    out = run_bake(tmp_path / "bake", "--config", str(config), "--seed", "9", "--tp", "9.5", "--frames", "1",
                   "--fps", "24", "--backend", "reference", "--quiet")
    assert out.returncode == 0, out.stderr
    parameters = json.loads((tmp_path / "bake" / "manifest.json").read_text())["parameters"]
    assert parameters["sea"]["hs"] == 2.5 and parameters["sea"]["tp"] == 9.5
    assert parameters["ocean"]["size"] == 16 and parameters["ocean"]["seed"] == 9
    assert parameters["ocean"]["foam"]["decay"] == 3.0
