"""Renderers plug in through the `whitecap.renderers` entry-point group; `whitecap render` writes one
PNG (whole or not at all) and turns bad input into exit 2 with one line."""

import sys

import numpy as np
import pytest
from helpers import whitecap
from PIL import Image

from whitecap.cli import main
from whitecap.render import Renderer, available, load_renderer

PLUGIN = '''
import numpy as np

class FlatRenderer:
    name = "flat"

    def render(self, scene, view):
        return np.full((view.height, view.width, 3), 77, np.uint8)
'''


@pytest.fixture
def third_party(tmp_path, monkeypatch):
    """A distribution installed the ordinary way: a module and a dist-info with entry_points.txt."""
    (tmp_path / "flat_renderer.py").write_text(PLUGIN)
    info = tmp_path / "flat_renderer-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: flat-renderer\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[whitecap.renderers]\nflat = flat_renderer:FlatRenderer\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    yield
    sys.modules.pop("flat_renderer", None)


def test_the_numpy_renderer_is_built_in():
    renderer = load_renderer("numpy")
    assert isinstance(renderer, Renderer) and renderer.name == "numpy"


def test_a_third_party_renderer_plugs_in_through_the_entry_point_group(third_party, tmp_path, device):
    assert "flat" in available()
    assert load_renderer("flat").name == "flat"
    out = tmp_path / "flat.png"
    code = main(["render", "--renderer", "flat", "--out", str(out), "--width", "64", "--height", "32",
                 "--size", "16", "--device", device])
    assert code == 0
    assert np.all(np.asarray(Image.open(out)) == 77)


def test_an_unknown_renderer_names_the_ones_there_are(capsys, tmp_path):
    assert main(["render", "--renderer", "nope", "--out", str(tmp_path / "x.png")]) == 2
    assert "renderer: unknown renderer 'nope'; available: numpy" in capsys.readouterr().err


def test_whitecap_render_writes_a_png_of_the_asked_size(tmp_path, device):
    out = tmp_path / "sea.png"
    done = whitecap("render", "--out", str(out), "--time", "12", "--camera", "5,7,25", "--look", "30,-15",
                    "--width", "160", "--height", "90", "--size", "64", "--cascades", "2", "--device", device)
    assert done.returncode == 0, done.stderr
    picture = np.asarray(Image.open(out))
    assert picture.shape == (90, 160, 3)
    assert picture[:30].mean() > picture[-30:].mean()  # sky over water


@pytest.mark.parametrize("arguments, message", [
    (["--camera", "0,0"], "camera: expected 3 comma-separated finite numbers"),
    (["--camera", "0,0,nan"], "camera: expected 3 comma-separated finite numbers"),
    (["--camera", "0,0,20000"], "camera: altitude must be in [-10, 10000] m"),
    (["--look", "0,120"], "camera.pitch: must be in [-90, 90] degrees"),
    (["--sun", "95,0"], "sun: elevation must be in [-90, 90] degrees"),
    (["--width", "8"], "width and height: must be in [16, 4096] pixels"),
    (["--fov", "0"], "camera.fov: must be in [1, 150] degrees"),
])
def test_bad_input_is_one_line_and_leaves_no_file(tmp_path, capsys, arguments, message):
    out = tmp_path / "sea.png"
    assert main(["render", "--out", str(out), *arguments]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_the_output_must_be_a_png_in_an_existing_folder(tmp_path, capsys):
    assert main(["render", "--out", str(tmp_path / "sea.jpg")]) == 2
    assert main(["render", "--out", str(tmp_path / "missing" / "sea.png"), "--size", "16"]) == 2
    err = capsys.readouterr().err
    assert "out: must name a .png file" in err and "out: folder" in err
