"""The bench's timing: warm-up excluded, the median's order-statistic interval, the repeat budget."""

import statistics

import pytest

from hypothesis import given, strategies as st

from whitecap.bench.timing import (CPU_TICK_S, MIN_CPU_TICKS, Budget, Timing, cpu_per_frame_ms, is_stable, measure,
                                   median_interval)


@given(st.lists(st.floats(1e-6, 10.0), min_size=1, max_size=300))
def test_median_interval_brackets_the_median(samples):
    lo, hi = median_interval(samples)
    assert min(samples) <= lo <= statistics.median(samples) <= hi <= max(samples)


def test_stability_needs_a_narrow_interval():
    assert is_stable([1.0] * 9, 0.05)
    assert is_stable([1.0, 1.01, 0.99, 1.0, 1.02, 0.98, 1.0], 0.05)
    assert not is_stable([0.5, 2.0, 1.0, 3.0, 0.2, 1.5, 0.7], 0.05)


def test_warm_up_calls_are_not_timed_and_indices_run_on():
    calls: list[int] = []
    marks: list[int] = []
    budget = Budget(warmup=3, min_repeats=4, max_repeats=4, seconds=0.0, max_seconds=10.0)
    timing = measure(calls.append, budget, started=lambda: marks.append(len(calls)))
    assert calls == list(range(7))
    assert marks == [3]  # started() ran once, after the warm-up
    assert timing.repeats == 4


def test_once_the_budget_is_spent_a_slow_case_stops_at_the_floor():
    calls: list[int] = []
    budget = Budget(warmup=2, min_repeats=50, floor_repeats=3, seconds=0.0, max_seconds=0.0)
    timing = measure(calls.append, budget)
    assert timing.repeats == 3 and len(calls) == 4  # one warm-up call: it already outlasted max_seconds


def test_timing_reports_milliseconds():
    timing = Timing((0.002, 0.001, 0.004))
    assert (timing.median_ms, timing.min_ms, timing.max_ms) == (2.0, 1.0, 4.0)


def test_cpu_per_frame_spans_the_first_and_last_polls_and_refuses_a_window_the_clock_cannot_resolve():
    enough = MIN_CPU_TICKS * CPU_TICK_S
    assert cpu_per_frame_ms([(3, 1.0), (5, 1.5), (7, 1.0 + 2 * enough)]) == pytest.approx(1e3 * 2 * enough / 4)
    assert cpu_per_frame_ms([(3, 1.0), (12, 1.0)]) is None  # nine fast frames inside one tick read no CPU
    assert cpu_per_frame_ms([(3, 1.0), (12, 1.0 + CPU_TICK_S)]) is None
    assert cpu_per_frame_ms([(3, 1.0)]) is None and cpu_per_frame_ms([(3, 1.0), (3, 1.0 + enough)]) is None
