"""`whitecap bench` as a user runs it: --quick end to end, and bad input refused in one line."""

import json
import subprocess
import sys

import pytest

from whitecap import cli
from whitecap.bench.table import TERMINAL_WIDTH

HANG_S = 600.0  # a stuck run fails here rather than holding CI


def test_quick_run_writes_its_files(tmp_path):
    command = [sys.executable, "-m", "whitecap.cli", "bench", "--quick", "--profile", "--out", str(tmp_path)]
    done = subprocess.run(command, capture_output=True, text=True, timeout=HANG_S)
    assert done.returncode == 0, done.stderr[-2000:]
    for title in ("Full frame, one cascade: median ms per frame", "Targets on ", "Profile: launches and device time",
                  "Throughput (frames/s)", "Foam: whitecap coverage of fully developed seas"):
        assert title in done.stdout
    assert "Every configuration" not in done.stdout  # the full grid is in the files
    wide = [line for line in done.stdout.splitlines() if len(line) > TERMINAL_WIDTH]
    assert not wide, wide
    assert "sea: JONSWAP, U10 10 m/s, fetch 100 km" in done.stdout
    data = json.loads((tmp_path / "bench.json").read_text())
    results = data["results"]
    whitecap_rows = [t for t in data["throughput"] if not t["what"].startswith("Blender")]
    # the bake and its codec bound; the stream to 1 and 8 subscribers, each beside the loopback socket's bound
    assert all((t["fps"] or 0) > 0 for t in whitecap_rows), whitecap_rows
    streams = [t["what"].split(",")[0] for t in whitecap_rows if t["what"].startswith(("stream", "loopback"))]
    assert streams == ["stream 512²", "loopback socket"] * 2, whitecap_rows
    [blender] = [t for t in data["throughput"] if t["what"].startswith("Blender")]  # quick: 484² only
    assert blender["what"].startswith("Blender bake 484²")
    assert (blender["fps"] or 0) > 0 or blender["detail"].startswith("not available: bpy"), blender
    sizes = {r["case"]["size"] for r in results}
    assert sizes == {256, 512}
    implementations = {r["case"]["implementation"] for r in results}
    assert {"whitecap", "numpy float64", "numpy complex64"} <= implementations
    assert all(r["timing"]["repeats"] >= 5 for r in results if r["timing"])
    markdown = (tmp_path / "bench.md").read_text()
    assert markdown.startswith("# whitecap bench") and "### Every configuration: run time against error" in markdown
    assert "Profile: launches and device time per stage" in markdown
    assert "Bake profile: where a 512² frame's time goes" in markdown and "EXR codecs: one 512² frame's" in markdown
    assert {c["name"] for c in data["codecs"] if c["lossless"]} >= {"none", "zip", "rle"}
    assert [row["wind"] for row in data["foam"]["coverage"]] == [3.0, 10.0, 20.0]
    assert (tmp_path / "foam.png").read_bytes()[:4] == b"\x89PNG"


@pytest.mark.parametrize("argv, field", [
    (["--sizes", "100"], "sizes"),
    (["--sizes", "4096"], "sizes"),
    (["--size", "8"], "size"),
    (["--load", "--load-subscribers", "0"], "load"),
    (["--wind-speed", "80"], "sea.wind_speed"),
])
def test_bad_input_is_one_line_naming_the_field(capsys, tmp_path, argv, field):
    assert cli.main(["bench", "--out", str(tmp_path), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("whitecap: error: ") and field in err


def test_an_unknown_output_set_is_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as exit_:
        cli.main(["bench", "--outputs", "height,colour"])
    assert exit_.value.code == 2 and "output sets are height,height+displacement,frame,all" in capsys.readouterr().err
