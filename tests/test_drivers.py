"""OpenCL drivers: the environment's own handed to the ICD loader, a device whose compiler refuses
whitecap's kernels found before any kernel is built, and said in one line that names what to install."""

import tomllib
from pathlib import Path

import pytest

from whitecap.bake.options import BakeOptions
from whitecap.bake.run import bake
from whitecap.config import load_config
from whitecap.drivers import (CPU_FALLBACK, ENVIRONMENT_DRIVERS, INTEL_LOCAL_MEMORY, environment_drivers,
                              install_prefixes, register_environment_drivers, refusal, vendor_libraries, with_drivers)
from whitecap.runtime import (KINDS, KernelBuildError, NoDeviceError, build_program, choose_device, compiler_refusal,
                              device_line, list_devices, usable_devices)
from whitecap.strategies import STRATEGIES, choose_strategy

REPO = Path(__file__).resolve().parents[1]
# what PoCL 3.0's compiler says on a CPU its LLVM 14 does not know (an AMD Zen 5 here)
POCL_UNKNOWN_CPU_LOG = """clBuildProgram failed: BUILD_PROGRAM_FAILURE - clBuildProgram failed: BUILD_PROGRAM_FAILURE
Build on <pyopencl.Device 'pthread-AMD EPYC' on 'Portable Computing Language' at 0x55f854c5d7b0>:
error: unknown target CPU 'generic'
Device pthread-AMD EPYC failed to build the program
"""


def test_the_environments_drivers_follow_those_the_user_named_once_each(tmp_path):
    (tmp_path / "lib").mkdir()
    assert environment_drivers([tmp_path]) == []
    driver = tmp_path / "lib" / ENVIRONMENT_DRIVERS[0]
    driver.write_bytes(b"")
    assert environment_drivers([tmp_path / "none", tmp_path, tmp_path]) == [driver]
    assert with_drivers(None, [driver]) == str(driver)
    assert with_drivers("/opt/a.so", [driver]) == f"/opt/a.so:{driver}"
    assert with_drivers(f"{driver}:/opt/a.so", [driver]) == f"{driver}:/opt/a.so"
    assert with_drivers(None, []) is None and with_drivers("", []) is None
    environ = {"OCL_ICD_FILENAMES": "/opt/a.so"}
    register_environment_drivers(environ, [tmp_path], [])
    register_environment_drivers(environ, [tmp_path], [])
    assert environ == {"OCL_ICD_FILENAMES": f"/opt/a.so:{driver}", INTEL_LOCAL_MEMORY[0]: INTEL_LOCAL_MEMORY[1]}
    nothing_to_add: dict[str, str] = {INTEL_LOCAL_MEMORY[0]: "512KB"}  # the user's own setting stays
    register_environment_drivers(nothing_to_add, [tmp_path / "empty"], [])
    assert nothing_to_add == {INTEL_LOCAL_MEMORY[0]: "512KB"}


def test_a_driver_named_already_by_another_path_or_by_the_loaders_vendor_files_is_not_added_twice(tmp_path):
    (tmp_path / "lib").mkdir()
    driver = tmp_path / "lib" / ENVIRONMENT_DRIVERS[0]
    versioned = tmp_path / "lib" / f"{ENVIRONMENT_DRIVERS[0]}.2026.22"
    versioned.write_bytes(b"")
    driver.symlink_to(versioned.name)
    assert with_drivers(str(versioned), [driver]) == str(versioned)  # the same file
    assert with_drivers(f"/opt/oneapi/lib/{ENVIRONMENT_DRIVERS[0]}", [driver]) == f"/opt/oneapi/lib/{ENVIRONMENT_DRIVERS[0]}"
    assert with_drivers(None, [driver], [f"/opt/intel/lib/{ENVIRONMENT_DRIVERS[0]}.1"]) is None  # a system install
    assert with_drivers(None, [driver], ["libpocl.so.2"]) == str(driver)
    vendors = tmp_path / "vendors"
    vendors.mkdir()
    (vendors / "pocl.icd").write_text("libpocl.so.2\n")
    (vendors / "intel.icd").write_text(f"{versioned}\n")
    (vendors / "gone.icd").write_text("/opt/nowhere/libgone.so\n")  # a file that is not there names nothing
    assert vendor_libraries(vendors) == [str(versioned), "libpocl.so.2"]
    assert vendor_libraries(tmp_path / "no-such-folder") == []


def test_an_unknown_cpu_is_said_with_what_to_install_and_any_other_refusal_with_its_error_line():
    said = refusal(POCL_UNKNOWN_CPU_LOG, "Portable Computing Language 3.0-rc2")
    assert said.startswith("Portable Computing Language 3.0-rc2's compiler does not know this CPU")
    assert f"pip install {' '.join(CPU_FALLBACK)}" in said and "\n" not in said
    other = refusal("Compilation started\nerror: kernel uses 'double' but cl_khr_fp64 is off\nmore", "Some CL 1.0")
    assert other == "Some CL 1.0's compiler refuses a one-line kernel: error: kernel uses 'double' but cl_khr_fp64 is off"
    assert refusal("", "Some CL 1.0").endswith(": no build log")


def test_the_intel_cpu_extra_installs_the_packages_the_refusal_names():
    extras = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["optional-dependencies"]
    names = [requirement.split(">=")[0].split(";")[0].strip() for requirement in extras["intel-cpu"]]
    assert names == list(CPU_FALLBACK)


def test_the_probe_agrees_with_the_kernels_on_every_device():
    """A device the probe passes builds whitecap's kernels; one it refuses fails them for the same cause."""
    checked = [d for d in list_devices() if d.fp64]
    assert checked, "no OpenCL device with fp64 here"
    for info in checked:
        said = compiler_refusal(info)
        defines = STRATEGIES["groups"](info, 64).defines()
        if said is None:
            assert build_program(info, ("surface.cl",), defines).all_kernels() and device_line(info) == info.label
            continue
        assert device_line(info) == f"{info.label}: not usable: {said}"
        with pytest.raises(KernelBuildError) as error:
            build_program(info, ("surface.cl",), defines)
        assert said == refusal(error.value.log, info.driver)
    usable = usable_devices()  # every one the probe passes, in the default's order of kinds
    assert {d.index for d in usable} == {d.index for d in checked if compiler_refusal(d) is None}
    assert [KINDS.index(d.kind) for d in usable] == sorted(KINDS.index(d.kind) for d in usable)


def test_a_refused_device_is_passed_over_by_default_and_refused_by_name():
    refused = [d for d in list_devices() if d.fp64 and compiler_refusal(d) is not None]
    if not refused:
        pytest.skip("every OpenCL device here builds whitecap's kernels")
    for info in refused:
        with pytest.raises(NoDeviceError) as error:
            choose_device(info.index)
        assert str(error.value) == (f"device='{info.index}' matches no device whose compiler builds whitecap's "
                                    f"kernels: {info.label}: {compiler_refusal(info)}")
        said = compiler_refusal(info)
        assert device_line(info, probe=False) == device_line(info) == f"{info.label}: not usable: {said}"
    for kind in {info.kind for info in refused}:  # a kind matching a refused device and a usable one takes the usable
        usable_of_kind = [d for d in usable_devices() if d.kind == kind]
        if usable_of_kind:
            assert choose_device(kind)[0] == usable_of_kind[0]
    usable = usable_devices()
    if usable:
        assert choose_device(None)[0] == usable[0] and usable[0] not in refused
    else:
        with pytest.raises(NoDeviceError, match="no OpenCL device here builds whitecap's kernels"):
            choose_device(None)


def test_the_environments_intel_runtime_reaches_the_loader_with_room_for_the_lanes_fft():
    if not environment_drivers(install_prefixes()):
        pytest.skip("no OpenCL driver library in this environment's lib folder (whitecap's intel-cpu extra)")
    intel = [d for d in list_devices() if d.platform.startswith("Intel")]
    assert intel
    for info in intel:  # the lanes FFT's lines at N = 2048 fit its local memory, and it is the CPU's choice there
        assert info.device.local_mem_size >= 2 << 20
        assert choose_strategy(info, 2048).name == "lanes"


def test_a_bake_on_a_device_it_cannot_use_leaves_its_folder_untouched(tmp_path):
    out = tmp_path / "bake"
    with pytest.raises(NoDeviceError, match="matches no OpenCL device"):
        bake(load_config(None), BakeOptions(frames=2, fps=24), out, device="no-such-accelerator", progress=False)
    assert not out.exists()

