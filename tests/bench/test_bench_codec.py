"""The bake's codec rows: a real baked frame encoded by the official OpenEXR bindings with every codec
they offer, its bits read back to say which are lossless, and the zip encode timed alone as the bound."""

import OpenEXR

from whitecap.bench.codecs import codec_bound, codec_table, measure_codecs
from whitecap.config import load_config


def test_the_codec_bound_times_a_real_frames_file_encoded_as_the_bake_encodes_it():
    row = codec_bound(load_config(None), "cpu", "zip", size=64, repeats=3)
    assert row.what == "EXR encode only, 64², all outputs, half (zip)"
    assert row.fps is not None and row.fps > 0 and row.cpu_ms > 0, row.detail
    assert "on the encoding thread" in row.detail and "ms of CPU per file" in row.detail
    assert OpenEXR.global_thread_count() == 0  # OpenEXR's pool idle: the bake's writer threads are its parallelism


def test_an_unknown_codec_is_a_failed_row_not_an_exception():
    row = codec_bound(load_config(None), "cpu", "lzw", size=64, repeats=1)
    assert row.fps is None and row.detail.startswith("failed: ") and "lzw" in row.detail


def test_every_codec_is_measured_and_the_lossy_ones_are_found_by_their_bits():
    codecs = measure_codecs(load_config(None), "cpu", quick=True, size=64)
    by_name = {c.name: c for c in codecs}
    assert {"none", "rle", "zips", "zip", "piz", "pxr24", "b44", "dwaa"} <= set(by_name)
    assert all(by_name[name].lossless for name in ("none", "rle", "zips", "zip", "piz", "pxr24"))
    assert not by_name["b44"].lossless and not by_name["dwaa"].lossless
    assert by_name["zip"].bytes < by_name["none"].bytes and all(c.encode_cpu_ms > 0 for c in codecs)
    table = codec_table(codecs, "rle")
    assert [row[0] for row in table.rows].count("rle (default)") == 1
    assert dict((row[0], row[-1]) for row in table.rows)["b44"] == "no"
