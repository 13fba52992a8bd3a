"""The bake's codec ceiling: a real baked frame encoded by the official OpenEXR bindings, timed alone."""

import OpenEXR

from whitecap.bench.throughput import codec_throughput
from whitecap.config import load_config


def test_the_codec_row_times_a_real_frames_file_on_openexrs_pool():
    row = codec_throughput(load_config(None), "cpu", "zip", size=64, repeats=3)
    assert row.what == "EXR encode only, 64², all outputs, half (zip)"
    assert row.fps is not None and row.fps > 0, row.detail
    assert f"on OpenEXR's {OpenEXR.global_thread_count()} threads" in row.detail and "ms of CPU per file" in row.detail


def test_an_unknown_codec_is_a_failed_row_not_an_exception():
    row = codec_throughput(load_config(None), "cpu", "lzw", size=64, repeats=1)
    assert row.fps is None and row.detail.startswith("failed: ") and "lzw" in row.detail
