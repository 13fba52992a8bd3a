"""Tables for the terminal and Markdown, and number formats."""

from whitecap.bench.errors import Errors
from whitecap.bench.grid import WHITECAP, Case
from whitecap.bench.latency import Latency, latency_table
from whitecap.bench.run import Result
from whitecap.bench.sea import describe_run, describe_sea
from whitecap.bench.summary import summary_table
from whitecap.bench.table import TERMINAL_WIDTH, Table, error_cell, ms
from whitecap.bench.targets import display_targets, targets_table
from whitecap.bench.throughput import Throughput, throughput_table
from whitecap.bench.timing import Timing
from whitecap.config import load_config

TABLE = Table("Title", ("name", "ms"), (("whitecap", "1.5"), ("numpy float64", "-"), ("pyfftw", "12.3")), ("a note",))


def test_terminal_table_aligns_text_left_and_numbers_right():
    lines = TABLE.terminal().splitlines()
    assert lines[0] == "Title" and lines[-1] == "a note"
    header, rule, *rows = lines[1:-1]
    assert len({len(header), len(rule)}) == 1
    assert rows[0] == "whitecap        1.5"
    assert rows[1] == "numpy float64     -"
    assert rows[2] == "pyfftw         12.3"


def test_markdown_table_is_a_pipe_table():
    text = TABLE.markdown().splitlines()
    assert text[0] == "### Title"
    assert text[2:5] == ["| name | ms |", "| --- | ---: |", "| whitecap | 1.5 |"]
    assert text[-1] == "- a note"


def test_terminal_notes_wrap_to_the_terminal_width():
    long = Table("T", ("a",), (("1",),), ("word " * 60,))
    assert all(len(line) <= TERMINAL_WIDTH for line in long.terminal().splitlines())


def test_number_formats():
    assert [ms(0.41234), ms(12.345), ms(1234.5), ms(None)] == ["0.412", "12.3", "1234", "-"]
    assert [error_cell(1.5e-7), error_cell(0.0912), error_cell(4.08), error_cell(0.0), error_cell(None)] == [
        "1.5e-07", "0.0912", "4.08", "0", "-"]


def test_notes_speak_only_of_rows_the_table_has():
    bake = Throughput("bake 512², all outputs, half EXR (zip)", "0:0", 30.0, "marginal")
    blender = Throughput("Blender bake 484², disp + normal + foam, half EXR (zip)", "cpu", None, "not available: bpy")
    short = throughput_table([bake, blender], details=False)
    assert [n.split(":")[0] for n in short.notes] == ["bake", "Blender", blender.what]
    assert "detail" not in short.headers and short.notes[-1].endswith("not available: bpy")
    assert "detail" in throughput_table([bake]).headers and len(throughput_table([bake]).notes) == 1


def test_the_sea_is_said_in_words():
    assert describe_run(load_config(None), 100.0) == (
        "JONSWAP, U10 10 m/s, fetch 100 km, deep water (Hs 2.14 m, Tp 6.23 s); patch 1000 m, chop 1, seed 0, "
        "frame at t = 100 s")
    beaufort = load_config(None, {"sea": {"spectrum": "pierson-moskowitz", "beaufort": 6, "depth": 30}})
    assert describe_sea(beaufort.sea).startswith("Pierson–Moskowitz, Beaufort 6 (U10 12.3 m/s), depth 30 m (Hs ")


def _result(implementation: str, device: str, size: int, seconds: float, height_error: float) -> Result:
    case = Case(implementation, device, size, 1, "frame", "finite-difference")
    return Result(case, Timing((seconds,) * 5), None, Errors(height=height_error), Errors(height=0.1))


def test_with_two_devices_the_summary_names_each_and_the_targets_say_where():
    results = [_result(WHITECAP, "0:0", 512, 0.004, 2e-7), _result(WHITECAP, "1:0", 512, 0.001, 3e-7),
               _result("pyfftw complex64 x2", "cpu", 512, 0.012, 4e-6)]
    summary = summary_table(results)
    assert [row[0] for row in summary.rows] == ["whitecap 0:0", "whitecap 1:0", "pyfftw complex64 x2"]
    assert [row[2] for row in summary.rows] == ["1×", "0.25×", "3×"]  # against the first device's whitecap
    targets = targets_table(results, ("0:0", "1:0"))
    assert targets.title == "Targets" and targets.rows[0][0] == "full frame 512² vs pyFFTW complex64 (0:0)"
    assert all(len(line) <= TERMINAL_WIDTH for line in summary.terminal().splitlines() + targets.terminal().splitlines())


def _streams(fps: float, bound: float, ticks: float) -> tuple[Throughput, ...]:
    return (Throughput("stream 512², 1 subscriber process, f16", "0:0", 60.0, "", latency_ticks=0.5),
            Throughput("loopback socket, 1 reader process, 3.67 MB messages", "cpu", 400.0, ""),
            Throughput("stream 512², 8 subscriber processes, f16", "0:0", fps, "", latency_ticks=ticks),
            Throughput("loopback socket, 8 reader processes, 3.67 MB messages", "cpu", bound, ""))


def _queries(follower_ms: float, same: bool) -> tuple[Latency, ...]:
    return (Latency("sea change at every follower (512², 3 cascades, 2 followers)", "0:0", (0.4, 0.6, 0.5)),
            Latency("point query, 1000 points, leader, a repeated t", "0:0", (0.004, 0.0042)),
            Latency("point query, 1000 points, leader, now", "0:0", (0.009,)),  # waited for a frame: not judged
            Latency("point query, 1000 points, follower, a repeated t", "0:0", (follower_ms / 1e3,), "", same),
            Latency("point query, 1000 points, follower, now", "0:0", (0.0041,)))


def test_display_targets_judge_the_stream_against_its_bound_and_a_follower_by_its_bytes():
    def verdicts(throughput: tuple[Throughput, ...], displays: tuple[Latency, ...]) -> list[str]:
        return [t.row()[3] for t in display_targets(throughput, displays, "0:0")]

    assert verdicts(_streams(33.0, 90.0, 1.5), _queries(4.5, True)) == ["met"] * 5
    assert verdicts(_streams(21.0, 20.0, 2.5), _queries(4.5, False)) == ["met", "missed", "met", "met", "missed"]
    assert verdicts(_streams(19.0, 20.0, 1.0), _queries(5.5, True)) == ["missed", "met", "met", "met", "missed"]
    assert verdicts((), ()) == ["not measured"] * 5
    [_, _, sea, leader, follower] = display_targets(_streams(33.0, 90.0, 1.5), _queries(4.5, True), "0:0")
    assert (sea.measured, leader.measured, follower.measured) == ("500 ms", "4.1 ms", "4.5 ms, same bytes")


def test_a_latency_row_not_measured_says_why_and_has_no_percentiles():
    failed = Latency("a leader and its followers", "0:0", (), "failed: no leader")
    table = latency_table([failed, *_queries(4.5, True)])
    assert failed.p50_ms is None and table.rows[0][2:5] == ("-", "-", "0") and table.rows[0][5] == failed.detail
    assert table.rows[1][2] == "500" and failed.as_dict()["p99_ms"] is None
