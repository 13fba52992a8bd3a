"""The wall clock: t = t0 + rate * (UTC now - epoch), the same in every process that shares the epoch,
with live frames on the --fps grid so that two services send the same bytes for the same frame."""

import time

import pytest
from frames import frame_t, raw_frames
from helpers import whitecap
from whitecap_client import Stream

from whitecap.limits import T_MAX
from whitecap.server.clock import SimClock
from whitecap.server.wallclock import TICK_MARGIN_S, ClockOptions, WallClock, make_clock, parse_epoch

FPS = 30.0


class FakeUtc:
    def __init__(self, now: float) -> None:
        self.now = now

    def __call__(self) -> float:
        return self.now


def test_t_runs_from_the_epoch_and_frames_sit_on_the_fps_grid():
    utc = FakeUtc(1_000_100.0)
    clock = WallClock(epoch=1_000_000.0, t0=5.0, rate=2.0, fps=FPS, wall=utc)
    assert clock.now() == 5.0 + 2.0 * 100.0
    utc.now += 0.01  # between two frames of the grid
    index, t = clock.tick(0)
    assert index == int((205.0 + 0.02) * FPS) and t == index / FPS and t <= clock.now()
    assert clock.describe() == {"mode": "wall", "epoch": 1_000_000.0, "epoch_utc": "1970-01-12T13:46:40Z",
                                "t0": 5.0, "fps": FPS}


def test_a_running_wall_clock_ticks_at_its_frame_grid_so_that_a_frame_is_the_present():
    def grid_offset(clock: WallClock, earliest: float) -> tuple[float, float]:
        """(when tick_at schedules from earliest, the frames past the grid the clock's t is then)."""
        now = time.monotonic()
        at = clock.tick_at(earliest)
        frames = (clock.now() + clock.rate * (at - now)) * FPS
        return at, frames - round(frames)

    utc = FakeUtc(1_000_100.02)  # t = 5 + 2 * 100.02 = 205.04: frame 6151.2 of the 30 fps grid
    clock = WallClock(epoch=1_000_000.0, t0=5.0, rate=2.0, fps=FPS, wall=utc)
    margin = TICK_MARGIN_S * clock.rate * FPS  # in frames
    now = time.monotonic()
    assert clock.tick_at(now) == now  # 0.2 of a frame after frame 6151: it takes that one (within the slack)
    utc.now = 1_000_100.01  # frame 6150.6: the next is 6151, 0.4 of a frame (1/150 s of UTC) away
    at, past = grid_offset(clock, now)
    assert at > now and 0.0 <= past <= margin + 1e-3  # a thousandth of a frame: the microseconds between the calls
    later = time.monotonic() + 0.1  # a tick due later goes to the grid's moment after it
    at, past = grid_offset(clock, later)
    assert at >= later and 0.0 <= past <= margin + 1e-3
    clock.update(paused=True)
    assert clock.tick_at(later) == later  # a paused clock has no grid to wait for
    assert SimClock().tick_at(later) == later  # nor has the local one


def test_a_change_re_anchors_the_wall_clock_and_pausing_keeps_the_exact_t():
    utc = FakeUtc(2_000.0)
    clock = WallClock(epoch=1_000.0, fps=FPS, wall=utc)
    state = clock.update(t=42.01, paused=True)
    assert state.t == 42.01 and state.version == 1
    assert clock.tick(7) == (int(42.01 * FPS), 42.01)  # paused: the exact t, not the grid's
    assert clock.describe()["epoch"] == 2_000.0 and clock.describe()["t0"] == 42.01
    clock.update(paused=False)
    utc.now += 10.0
    assert clock.now() == pytest.approx(52.01, abs=1e-9)


def test_the_wall_clock_holds_at_t_max_either_side():
    clock = WallClock(epoch=0.0, t0=T_MAX - 1.0, fps=FPS, wall=FakeUtc(100.0))
    assert clock.now() == T_MAX and clock.tick(0)[1] <= T_MAX
    early = WallClock(epoch=100.0, t0=-T_MAX + 1.0, fps=FPS, wall=FakeUtc(0.0))
    assert early.now() == -T_MAX and early.tick(0) == (0, -T_MAX)  # before t = 0 the frame index stays 0


def test_the_default_clock_stays_the_local_one():
    clock = make_clock(ClockOptions(), FPS)
    assert type(clock) is SimClock and clock.describe()["mode"] == "local"
    assert clock.tick(12)[0] == 12  # the live loop's own count


def test_an_epoch_is_unix_seconds_or_iso_8601_utc():
    assert parse_epoch("1765800000") == 1765800000.0
    assert parse_epoch("2025-12-15T12:00:00Z") == 1765800000.0
    assert parse_epoch("2025-12-15T12:00:00") == 1765800000.0  # no offset: UTC
    assert parse_epoch("2025-12-15T13:00:00+01:00") == 1765800000.0
    with pytest.raises(ValueError, match="ISO 8601"):
        parse_epoch("noon")


@pytest.mark.parametrize(("flags", "field"), [
    (("--clock", "wall"), "epoch"),
    (("--clock", "wall", "--epoch", "yesterday"), "epoch"),
    (("--clock", "wall", "--epoch", "0"), "epoch"),  # t would be 1.8e9 s now, beyond T_MAX
    (("--epoch", "0"), "epoch"),
    (("--clock", "wall", "--epoch", "2026-01-01T00:00:00Z", "--clock-rate", "1e5"), "clock_rate"),
    (("--clock", "wall", "--epoch", "2026-01-01T00:00:00Z", "--follow", "http://127.0.0.1:9"), "clock"),
])
def test_a_bad_clock_flag_is_one_line_and_exit_code_2(flags, field):
    done = whitecap("serve", "--port", "0", *flags, timeout=60)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"whitecap: error: {field}"), done.stderr


def bracketed_clock(client) -> tuple[float, dict, float]:
    before = time.time()
    clock = client.clock()
    return before, clock, time.time()


def test_two_services_on_one_epoch_agree_on_t_and_send_the_same_frames(start_service, device):
    epoch = time.time() - 50.0
    flags = ("--size", "32", "--clock", "wall", "--epoch", repr(epoch), "--clock-t0", "1000", "--fps", str(FPS))
    first = start_service(device, *flags)
    second = start_service(device, *flags)  # started later, on the same clock
    with first.client() as a, second.client() as b:
        for client in (a, b):
            before, clock, after = bracketed_clock(client)
            assert clock["mode"] == "wall" and clock["epoch"] == epoch and clock["t0"] == 1000.0
            assert 1000.0 + (before - epoch) <= clock["t"] <= 1000.0 + (after - epoch)
        with Stream(first.ws_url, ["height", "normal"], rate=FPS, dtype="f16") as one, \
                Stream(second.ws_url, ["height", "normal"], rate=FPS, dtype="f16") as other:
            mine, theirs = raw_frames(one, 30), raw_frames(other, 30)
            deadline = time.monotonic() + 30.0
            while not mine.keys() & theirs.keys():  # a loaded machine may drop frames; the grid is the same
                assert time.monotonic() < deadline, (sorted(mine), sorted(theirs))
                mine.update(raw_frames(one, 5))
                theirs.update(raw_frames(other, 5))
        for index in mine.keys() & theirs.keys():
            assert frame_t(mine[index]) == index / FPS
            assert mine[index] == theirs[index]
        moved = a.set_clock(t=5.0)  # a change re-anchors that service's wall clock alone
        assert moved["mode"] == "wall" and moved["t0"] == 5.0 and moved["epoch"] > epoch
        assert b.clock()["epoch"] == epoch
