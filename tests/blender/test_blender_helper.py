"""clients/blender/load_whitecap_bake.py in Blender (the bpy module): a `whitecap bake --layout blender`
loads in one step, each vertex shows whitecap's displacement at the point the half-texel mapping
names, a fractional patch keeps its size through the integer Spatial Size, and cascades stack as a sum.

Blender's Ocean modifier filters the cache image as it samples it: at a texel centre it returns a
weighted mean of the texel (weight c, 0.60 in Blender 5.0) and its four edge neighbours (weight s each,
c + 4s = 1), repeating the border texel past the tile's edge. The weights are Blender's; the test fits
them and requires one pair to explain every vertex of every component, which holds only where each
vertex reads the texel the mapping names.
"""

import subprocess
from pathlib import Path

import numpy as np
import pytest

from whitecap import cli
from whitecap.config import load_config
from whitecap.ocean import Ocean

REPO = Path(__file__).resolve().parents[2]
HELPER = REPO / "clients" / "blender" / "load_whitecap_bake.py"
EVALUATOR = REPO / "tests" / "blender" / "evaluate_in_blender.py"
FPS = 24.0
SIZE = 32
PATCH = 186.605  # the second cascade's patch of the default 1000 m ocean: not a whole number of metres


def bake(folder: Path, *flags: str, layout: str = "blender") -> None:
    precision = ("--no-half",) if layout == "blender" else ()
    assert cli.main(["bake", str(folder), "--frames", "2", "--fps", str(FPS), "--layout", layout, *precision,
                     "--quiet", *flags]) == 0


def evaluate(python: str, folder, mode: str, tmp_path) -> dict[str, np.ndarray]:
    out = tmp_path / f"{mode}.npz"
    done = subprocess.run([python, str(EVALUATOR), str(HELPER), str(folder), "2", str(out), mode],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    with np.load(out) as data:
        return dict(data)


def whitecap_displacement(ocean_flags: dict) -> tuple[np.ndarray, ...]:
    """Frame 2 (t = 1/fps) of the baked ocean, (dx, dy, h) [iy, ix, 3] per cascade."""
    config = load_config(None, {"ocean": ocean_flags})
    with Ocean.from_settings(config.sea, config.ocean) as ocean:
        frame = ocean.frame(1.0 / FPS, ("displacement",))
    return tuple(fields["displacement"].astype(np.float64) for fields in frame.fields.values())


def edge_neighbours(field: np.ndarray) -> np.ndarray:
    """The sum of each texel's four edge neighbours, the border texel repeated past the tile's edge (as
    Blender's filter does: it clamps, it does not wrap)."""
    padded = np.pad(field, ((1, 1), (1, 1), (0, 0)), mode="edge")
    return padded[:-2, 1:-1] + padded[2:, 1:-1] + padded[1:-1, :-2] + padded[1:-1, 2:]


def fit_filter(expected: np.ndarray, got: np.ndarray) -> tuple[float, float, float]:
    """(c, s, worst residual) of got = c * texel + s * neighbours, least squares over every value."""
    a = np.stack([expected.ravel(), edge_neighbours(expected).ravel()], axis=1)
    (c, s), *_ = np.linalg.lstsq(a, got.ravel(), rcond=None)
    return c, s, float(np.abs(a @ (c, s) - got.ravel()).max())


def test_a_fractional_patch_shows_whitecaps_displacement_where_the_half_texel_mapping_says(bpy_python, tmp_path):
    bake(tmp_path / "bake", "--size", str(SIZE), "--patch", str(PATCH))
    data = evaluate(bpy_python, tmp_path / "bake", "stacked", tmp_path)
    assert list(data["modifiers"]) == ["OCEAN"]
    assert data["spatial_size"][0] == round(PATCH) and data["spatial_size"][0] * data["size"][0] == pytest.approx(
        PATCH, rel=1e-6)
    rest, moved = data["rest"], data["moved"][0]
    # the helper's grid: vertex (i, j) at object x = (i + 1/2) * patch / N - patch / 2, rows of increasing y
    i = (rest[:, 0] + PATCH / 2) * SIZE / PATCH - 0.5
    j = (rest[:, 1] + PATCH / 2) * SIZE / PATCH - 0.5
    assert np.allclose(i, np.tile(np.arange(SIZE), SIZE), atol=1e-3)
    assert np.allclose(j, np.repeat(np.arange(SIZE), SIZE), atol=1e-3)
    got = (moved - rest).reshape(SIZE, SIZE, 3)  # [j, i, object (x, y, z)] = whitecap (dx, dy, h)
    [expected] = whitecap_displacement({"size": SIZE, "patch": PATCH})
    scale = np.abs(expected).max()
    c, s, residual = fit_filter(expected, got)
    assert data["resolution"][0] ** 2 >= 2 * SIZE  # the narrowest filter Blender has
    assert c + 4 * s == pytest.approx(1.0, abs=1e-3) and c > 0.5, (c, s)  # a mean, mostly of the texel itself
    assert residual < 1e-4 * scale, (residual, scale)
    # the old reading (whitecap's x = i * patch / N at object x = i * patch / N - patch / 2) puts each
    # vertex half a texel off: no filter of that shape explains it
    half_off = 0.5 * (expected + np.roll(expected, -1, axis=1))
    assert fit_filter(half_off, got)[2] > 30 * residual


def test_cascades_stack_as_the_sum_of_each_cascade_at_the_rest_point(bpy_python, tmp_path):
    bake(tmp_path / "bake", "--size", "16", "--cascades", "3")
    stacked = evaluate(bpy_python, tmp_path / "bake", "stacked", tmp_path)
    each = evaluate(bpy_python, tmp_path / "bake", "each", tmp_path)
    assert list(stacked["modifiers"]) == ["NODES", "OCEAN", "NODES", "OCEAN", "NODES", "OCEAN", "NODES"]
    patches = stacked["spatial_size"] * stacked["size"]
    assert patches == pytest.approx([1000.0, 186.605, 34.8213], rel=1e-4)
    assert np.array_equal(stacked["rest"], each["rest"])
    rest = stacked["rest"]
    parts = each["moved"] - rest  # [cascade, vertex, xyz]
    assert all(np.abs(p).max() > 0.01 for p in parts)  # every cascade moves the surface
    total = stacked["moved"][0] - rest
    assert np.abs(total - parts.sum(axis=0)).max() < 1e-4
    # without the parking nodes the third cascade (texels of 2.2 m) would be read up to this far off
    assert np.abs(parts[:2, :, :2].sum(axis=0)).max() > 0.3


@pytest.mark.parametrize("make, message", [
    (Path.mkdir, "is not a whitecap bake: no manifest.json"),
    (lambda folder: bake(folder, "--size", "16", layout="whitecap"),
     "was baked with --layout whitecap; Blender reads --layout blender"),
])
def test_a_folder_blender_cannot_read_is_one_line_and_exit_2(bpy_python, tmp_path, make, message):
    folder = tmp_path / "bake"
    make(folder)
    done = helper(bpy_python, str(folder))
    errors = [line for line in done.stderr.splitlines() if line.startswith("load_whitecap_bake:")]
    assert done.returncode == 2 and errors == [f"load_whitecap_bake: error: {folder} {message}"], done.stderr
    assert "Traceback" not in done.stderr


def helper(python: str, *argv: str) -> subprocess.CompletedProcess:
    return subprocess.run([python, str(HELPER), "--", *argv], capture_output=True, text=True, timeout=300)


def test_the_helper_runs_as_a_script_and_says_what_it_loaded(bpy_python, tmp_path):
    bake(tmp_path / "bake", "--size", "16", "--cascades", "2")
    done = helper(bpy_python, str(tmp_path / "bake"))
    assert done.returncode == 0, done.stderr[-2000:]
    assert f"load_whitecap_bake: whitecap bake: 2 cascades from {tmp_path / 'bake'}" in done.stdout
    onto = helper(bpy_python, str(tmp_path / "bake"), "--object", "Cube")  # the bpy module's startup scene
    assert onto.returncode == 0 and "load_whitecap_bake: Cube: 2 cascades from" in onto.stdout, onto.stderr[-2000:]
    missing = helper(bpy_python, str(tmp_path / "bake"), "--object", "Nope")
    assert missing.returncode == 2 and missing.stderr.strip().splitlines()[-1] == (
        "load_whitecap_bake: error: --object: no mesh object named 'Nope'")


def test_the_add_on_imports_a_bake_from_the_file_menu_operator(bpy_python, tmp_path):
    bake(tmp_path / "bake", "--size", "16")
    script = (f"import importlib.util, bpy\n"
              f"spec = importlib.util.spec_from_file_location('load_whitecap_bake', {str(HELPER)!r})\n"
              f"addon = importlib.util.module_from_spec(spec); spec.loader.exec_module(addon); addon.register()\n"
              f"print(bpy.ops.import_scene.whitecap_bake(directory={str(tmp_path / 'bake')!r}))\n"
              f"print([m.type for o in bpy.data.objects if o.name.startswith('whitecap') for m in o.modifiers])\n")
    done = subprocess.run([bpy_python, "-c", script], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    assert "{'FINISHED'}" in done.stdout and "['OCEAN']" in done.stdout
