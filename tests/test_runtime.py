import dataclasses
import gc

import numpy as np
import pyopencl as cl
import pytest

from whitecap import opencl, strategies
from whitecap.runtime import (KernelBuildError, NoDeviceError, Runtime, build_program, build_source, cache_dir,
                              choose_device, kernel_dir)
from whitecap.strategies import STRATEGIES, KernelArgs

KERNEL_FILES = sorted(path.name for path in kernel_dir().glob("*.cl"))
# each kernel's typed arguments (whitecap.strategies, whitecap.opencl)
LAUNCH_ARGS = {
    "inverse_fft_columns_evolved_lanes": strategies.LanesColumnsArgs,
    "inverse_fft_rows_lanes": strategies.LanesRowsArgs,
    "inverse_fft_rows_to_height_lanes": strategies.LanesHeightArgs,
    "inverse_fft_rows_evolved": strategies.EvolveArgs,
    "inverse_fft_columns": strategies.GroupsColumnsArgs,
    "assemble_surface": opencl.SurfaceArgs,
    "texel_strain": opencl.TexelStrainArgs,
    "summed_strain": opencl.StrainArgs,
    "accumulate_foam": opencl.FoamStepArgs,
}


def test_kernels_ship_with_the_package_and_include_one_complex_header():
    folder = kernel_dir()
    assert (folder / "complex.h").is_file()
    assert '#include "lanes.h"' in (folder / "complex.h").read_text()  # the real type, the one root header
    assert {"fft_groups.cl", "fft_lanes.cl", "foam.cl", "surface.cl"} <= set(KERNEL_FILES)
    for name in (*KERNEL_FILES, *(path.name for path in folder.glob("*.h"))):
        text = (folder / name).read_text()
        assert name == "lanes.h" or "#include" in text
        assert "inline cfloat cmul(" not in text or name == "complex.h"  # complex math lives only in the header


@pytest.mark.parametrize("name", KERNEL_FILES)
def test_each_kernel_file_builds_alone(device, name):
    """No kernel file leans on another joined before it: each includes the headers it uses."""
    info = choose_device(device)[0]
    strategy = STRATEGIES["lanes" if name == "fft_lanes.cl" else "groups"](info, 64)
    program = build_program(info, (name,), strategy.defines())
    assert program.all_kernels()


@pytest.mark.parametrize("strategy", sorted(STRATEGIES))
def test_every_kernel_has_typed_arguments_in_its_own_order(device, strategy, monkeypatch, tmp_path):
    monkeypatch.setenv("WHITECAP_CACHE_DIR", str(tmp_path))  # a source build: one from a cached binary has no arg info
    info = choose_device(device)[0]
    chosen = STRATEGIES[strategy](info, 64)
    source = "\n".join((kernel_dir() / name).read_text() for name in chosen.sources)
    program = build_source(Runtime(info).context, source,
                           ["-cl-kernel-arg-info", f"-I{kernel_dir()}", *(f"-D{k}={v}" for k, v in chosen.defines().items())])
    for kernel in program.all_kernels():
        args = LAUNCH_ARGS[kernel.function_name]
        assert issubclass(args, KernelArgs)
        names = [kernel.get_arg_info(i, cl.kernel_arg_info.NAME) for i in range(kernel.num_args)]
        assert names == [f.name for f in dataclasses.fields(args)], kernel.function_name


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
    with pytest.raises(KernelBuildError) as error:
        build_program(choose_device(device)[0], ("fft_groups.cl",), {"WC_N": 64, "WC_LANES": 1})  # no WC_WG
    assert "WC_WG" in error.value.log or "WC_LOG2N" in error.value.log
    assert "-DWC_N=64" in error.value.options
    assert "fft_groups.cl" in str(error.value)


def test_host_outputs_recycle_memory_only_once_no_array_holds_it(device):
    runtime = Runtime(choose_device(device)[0])
    first = runtime.host_output((64, 64), np.float32)
    buffer = runtime.host_buffer(first)
    address, part = first.ctypes.data, first[3:5].reshape(-1)[1:]
    del first, buffer
    gc.collect()
    second = runtime.host_output((64, 64), np.float32)
    assert second.ctypes.data != address  # `part` still views the first block
    del part
    gc.collect()
    third = runtime.host_output((64, 64), np.float32)
    assert third.ctypes.data == address
    assert third.ctypes.data % (runtime.info.device.mem_base_addr_align // 8) == 0
    third[...] = 1.0  # writable


def test_a_cache_entry_another_process_is_rewriting_is_built_anew(device, monkeypatch, tmp_path):
    """Two processes on one kernel cache (pytest's workers, a bake's): one may meet an entry the other has
    not finished. The build goes on from source, without a warning (an error under pytest here)."""
    monkeypatch.setenv("WHITECAP_CACHE_DIR", str(tmp_path))
    info = choose_device(device)[0]
    source = "__kernel void twice(__global float *x) { x[get_global_id(0)] *= 2.0f; }"
    build_source(Runtime(info).context, source, [])
    entries = [path for path in tmp_path.rglob("info")]
    if not entries:
        pytest.skip(f"{info.platform} keeps its own build cache: pyopencl writes none")
    for path in entries:
        path.unlink()  # as an entry whose writer has made its folder and not yet its info file
    assert build_source(Runtime(info).context, source, []).all_kernels()
