"""A user's mistake is one line and exit 2; a bug keeps its traceback and exits 1."""

import os
import socket
import subprocess
import sys

import pytest
from helpers import whitecap


def one_line(done: subprocess.CompletedProcess) -> str:
    assert done.returncode == 2, done.stderr[-3000:]
    assert done.stderr.count("\n") == 1 and "Traceback" not in done.stderr, done.stderr
    return done.stderr


def closed_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_render_from_a_service_that_is_not_there_is_one_line(tmp_path):
    url = f"http://127.0.0.1:{closed_port()}"
    said = one_line(whitecap("render", "--out", str(tmp_path / "sea.png"), "--service", url))
    assert said == f"whitecap: error: service: cannot reach the service at {url}: connection refused\n"


@pytest.mark.parametrize("url", ["127.0.0.1:8000", "ftp://127.0.0.1", "http://"])
def test_render_from_a_url_without_scheme_or_host_is_one_line(url, tmp_path):
    said = one_line(whitecap("render", "--out", str(tmp_path / "sea.png"), "--service", url))
    assert "expected a URL such as http://127.0.0.1:8000" in said and repr(url) in said


def test_render_says_where_it_wrote_the_picture(tmp_path, device):
    out = tmp_path / "sea.png"
    done = whitecap("render", "--out", str(out), "--width", "32", "--height", "16", "--size", "16", "--device", device)
    assert done.returncode == 0, done.stderr[-3000:]
    assert done.stdout.startswith(f"wrote {out.resolve()}: 32x16") and out.stat().st_size > 0


@pytest.mark.parametrize("args, message", [
    (["demo", "--frames", "0"], "frames: must be at least 1, got 0"),
    (["bake", "out", "--frames", "2", "--fps", "24", "--workers", "-1"], "workers: must be 0 (serial) or more"),
    (["bake", "out", "--frames", "0", "--fps", "24"], "frames: "),
    (["bench", "--sizes", "100"], "sizes: each N must be a power of two"),
    (["render", "--out", "sea.jpg"], "out: must name a .png file"),
    (["demo", "--config", "/nonexistent/ocean.toml"], "config: cannot read /nonexistent/ocean.toml"),
])
def test_a_user_mistake_is_one_line_naming_the_field(args, message):
    assert message in one_line(whitecap(*args))


def test_an_outputs_typo_in_the_engine_is_a_user_error_naming_the_field():
    from whitecap.errors import WhitecapError
    from whitecap.settings import parse_outputs

    with pytest.raises(WhitecapError) as raised:
        parse_outputs(("height", "heigth"))
    assert raised.value.field == "outputs"


@pytest.mark.parametrize("bug, said", [
    ("raise ValueError('an internal invariant broke')", "ValueError: an internal invariant broke"),
    # a model that the code, not the user, filled wrongly: a bug too, not a one-line validation error
    ("from whitecap.settings import OceanSettings; OceanSettings(size=3)", "ValidationError"),
])
def test_a_bug_keeps_its_traceback_and_exits_1(bug, said):
    probe = ("import sys; import whitecap.commands.info as info\n"
             f"def broken(args): {bug}\n"
             "info.run = broken\n"
             "from whitecap.cli import main; sys.exit(main(['info']))")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert done.returncode == 1
    assert "Traceback" in done.stderr and said in done.stderr


@pytest.mark.parametrize("chosen", ["", "no-such-accelerator"])  # the command succeeding, and failing
def test_a_reader_that_leaves_early_ends_the_command_quietly(chosen):
    """`whitecap info | head -1`: the rest of its lines meet a closed pipe, and exit 141 as a shell tool does."""
    reader, writer = os.pipe()
    os.close(reader)
    done = subprocess.run([sys.executable, "-m", "whitecap.cli", "info"], stdout=writer, stderr=subprocess.PIPE,
                          text=True, timeout=120, env={**os.environ, "WHITECAP_DEVICE": chosen})
    os.close(writer)
    assert done.returncode == 141 and "Traceback" not in done.stderr, done.stderr
