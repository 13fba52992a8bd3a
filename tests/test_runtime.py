import numpy as np
import pytest

from whitecap.runtime import (KERNEL_SOURCES, PROGRAM_SOURCES, KernelBuildError, NoDeviceError, Runtime, cache_dir,
                              choose_device, kernel_dir)


def test_kernels_ship_with_the_package_and_include_one_complex_header():
    folder = kernel_dir()
    assert (folder / "complex.h").is_file()
    for name in KERNEL_SOURCES:
        text = (folder / name).read_text()
        assert '#include "complex.h"' in text
        assert "inline cfloat cmul(" not in text  # complex math lives only in the header


def test_cache_dir_follows_the_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("WHITECAP_CACHE_DIR", str(tmp_path))
    assert cache_dir() == tmp_path


def test_device_choice_by_index_and_a_clear_error_for_none(device):
    info, reason = choose_device(device)
    assert info.index == device and device in reason
    with pytest.raises(NoDeviceError, match="matches no OpenCL device"):
        choose_device("no-such-accelerator")


def test_a_failed_build_carries_its_log_options_and_files(device, monkeypatch, tmp_path):
    monkeypatch.setenv("WHITECAP_CACHE_DIR", str(tmp_path))
    runtime = Runtime(choose_device(device)[0])
    with pytest.raises(KernelBuildError) as error:
        runtime.program(PROGRAM_SOURCES["groups"], {"WC_N": 64})  # WC_WG and friends missing
    assert "WC_WG" in error.value.log or "WC_LOG2N" in error.value.log
    assert "-DWC_N=64" in error.value.options
    assert "fft_groups.cl" in str(error.value)


def test_host_outputs_recycle_memory_only_once_no_array_holds_it(device):
    runtime = Runtime(choose_device(device)[0])
    first, buffer = runtime.host_output((64, 64), np.float32)
    address, part = first.ctypes.data, first[3:5]
    del first, buffer
    second, buffer = runtime.host_output((64, 64), np.float32)
    assert second.ctypes.data != address  # `part` still views the first block
    del part, second, buffer
    third, buffer = runtime.host_output((64, 64), np.float32)
    assert third.ctypes.data == address
    assert third.ctypes.data % (runtime.info.device.mem_base_addr_align // 8) == 0
