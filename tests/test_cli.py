import os
import subprocess
import sys


def whitecap(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "whitecap.cli", *args], capture_output=True, text=True, timeout=300)


def test_info_lists_devices_the_choice_and_the_cache(device):
    out = whitecap("info", "--device", device)
    assert out.returncode == 0, out.stderr
    assert "OpenCL devices:" in out.stdout and f"using: {device}" in out.stdout
    assert f"FFT strategy at N=512: {os.environ['WHITECAP_FFT']}" in out.stdout
    assert "kernel cache:" in out.stdout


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
