import os
import subprocess
import sys

from helpers import whitecap

from whitecap import cli
from whitecap.settings import OceanSettings


def test_info_lists_devices_the_choice_and_the_cache(device):
    out = whitecap("info", "--device", device)
    assert out.returncode == 0, out.stderr
    assert "OpenCL devices:" in out.stdout and f"using: {device}" in out.stdout
    assert "kernel cache:" in out.stdout


def test_info_names_the_fft_strategy_at_the_default_or_the_asked_grid_size(device, tmp_path):
    default = OceanSettings().size
    out = whitecap("info", "--device", device)
    assert f"FFT strategy at N={default}: {os.environ['WHITECAP_FFT']}" in out.stdout, out.stdout
    config = tmp_path / "ocean.toml"
    config.write_text("[ocean]\nsize = 128\n")
    assert "FFT strategy at N=128:" in whitecap("info", "--device", device, "--config", str(config)).stdout
    assert "FFT strategy at N=512:" in whitecap("info", "--device", device, "--size", "512").stdout


def test_info_with_an_unknown_device_exits_2_with_one_line():
    out = whitecap("info", "--device", "quantum-annealer")
    assert out.returncode == 2
    assert out.stderr.count("\n") == 1 and "quantum-annealer" in out.stderr


def test_demo_runs_and_reports(device):
    out = whitecap("demo", "--device", device, "--size", "32", "--frames", "2", "--wind-speed", "9", "--fetch", "1e5")
    assert out.returncode == 0, out.stderr
    assert "hs_grid" in out.stdout and "ms/frame" in out.stdout


def test_bad_flags_exit_2_naming_the_field():
    for args, field in ((["--size", "100"], "size"), (["--wind-speed", "-3", "--fetch", "1e4"], "wind_speed")):
        out = whitecap("demo", *args)
        assert out.returncode == 2
        assert field in out.stderr and out.stderr.count("\n") == 1 and "Traceback" not in out.stderr


def test_a_command_imports_only_its_own_module_and_help_lists_every_command():
    probe = ("import sys; from whitecap import cli; code = cli.main(['info']); "
             "print(code, 'fastapi' in sys.modules, 'distributed' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.splitlines()[-1] == "0 False False"  # info needs neither the web stack nor Dask
    listed = whitecap("--help", timeout=120)
    assert listed.returncode == 0 and all(name in listed.stdout for name in cli.COMMANDS)
