"""The live loop: one frame per tick on the shared clock, computing only the union of what its
consumers want (stream subscribers, the shared-memory ring, requests for "now"), published to all."""

import asyncio
import contextlib
import itertools
import logging
import math
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field

from whitecap.errors import WhitecapError
from whitecap.ocean import Frame
from whitecap.server.clock import SimClock
from whitecap.server.ring import ShmRing
from whitecap.server.simulation import Demand, Simulation, covers, merge
from whitecap.server.stream import Mailbox, View, encode_frame

log = logging.getLogger("whitecap.server")
NOW_STALE_S = 0.1  # a "now" request takes the latest frame only when it is younger than this and one tick
NOW_WAIT_S = 10.0  # a "now" request the loop has not answered by then gets a 503 and frees its slot
STALLED_AFTER_S = 2.0  # with consumers, no tick for this long (and five tick periods) is a stalled loop


@dataclass(frozen=True)
class _Waiting:
    """A request for the present, with the clock and sea versions it was made under."""
    demand: Demand
    future: asyncio.Future
    clock_version: int
    sea_version: int


@dataclass(eq=False)
class Subscriber:
    id: int
    view: View
    rate: float
    mailbox: Mailbox = field(default_factory=Mailbox)
    last_sent_at: float = -math.inf
    last_index: int = -1

    def due(self, now: float, tick: float) -> bool:
        return now - self.last_sent_at >= 1.0 / self.rate - 0.5 * tick

    def summary(self) -> dict:
        view = self.view
        return {"id": self.id, "channels": view.channels, "cascades": view.cascades, "lod": view.lod,
                "dtype": view.dtype, "rate": self.rate, "sent": self.mailbox.sent, "dropped": self.mailbox.dropped,
                "pending": self.mailbox.pending}


class LiveLoop:
    def __init__(self, sim: Simulation, clock: SimClock, max_rate: float, ring: ShmRing | None = None,
                 ring_rate: float = 30.0, sea_notice: Callable[[], dict] | None = None) -> None:
        self.sim, self.clock, self.max_rate = sim, clock, max_rate
        self.sea_notice, self._announced = sea_notice, sim.sea_version
        self.ring, self.ring_rate = ring, ring_rate
        self.subscribers: dict[int, Subscriber] = {}
        self.latest: Frame | None = None
        self._latest_clock = -1
        self._latest_wall = -math.inf
        self._waiting: list[_Waiting] = []
        self._wake = asyncio.Event()
        self._ids = itertools.count(1)
        self._last_start = -math.inf
        self._next_index = 0
        self._task: asyncio.Task | None = None
        self.errors = 0
        self.last_error: tuple[float, str] | None = None  # (monotonic time, what failed)
        self._ticks: deque[float] = deque(maxlen=512)  # when recent ticks ended, monotonic
        self._progress = time.monotonic()  # the last tick, or the moment the loop went idle or woke

    # consumers

    def add(self, view: View, rate: float) -> Subscriber:
        subscriber = Subscriber(next(self._ids), view, rate)
        self.subscribers[subscriber.id] = subscriber
        self.wake()
        return subscriber

    def change(self, subscriber: Subscriber, view: View, rate: float) -> None:
        subscriber.view, subscriber.rate, subscriber.last_index = view, rate, -1
        subscriber.last_sent_at = -math.inf  # its next frame is the next tick's
        self.wake()

    def remove(self, subscriber: Subscriber) -> None:
        self.subscribers.pop(subscriber.id, None)
        self.wake()

    def broadcast(self, message: dict) -> None:
        for subscriber in self.subscribers.values():
            subscriber.mailbox.put_text(message)
        self.wake()

    def announce_sea(self) -> None:
        """The sea notice, once per sea version and before any frame of that version."""
        version = self.sim.sea_version
        if version > self._announced and self.sea_notice is not None:
            self._announced = version
            for subscriber in self.subscribers.values():
                subscriber.mailbox.withdraw_frame()  # texts go first: an old sea's frame must not follow
                subscriber.last_sent_at = -math.inf
            self.broadcast(self.sea_notice())

    def wake(self) -> None:
        self._wake.set()

    async def frame_now(self, demand: Demand) -> Frame:
        """The live frame for the clock's present that holds demand: the latest one when it is still
        current, else the next tick's (which then computes demand too)."""
        if self._current(demand, half_serves=False):
            return self.latest  # type: ignore[return-value]
        future: asyncio.Future = asyncio.get_running_loop().create_future()
        self._waiting.append(_Waiting(demand, future, self.clock.version, self.sim.sea_version))
        self.wake()
        try:
            return await asyncio.wait_for(future, NOW_WAIT_S)
        except TimeoutError:
            raise WhitecapError(None, f"the live loop made no frame within {NOW_WAIT_S:g} s; see /v1/health",
                                503) from None

    # the loop

    def demand(self) -> dict[int, frozenset[str]]:
        # every cascade the ring's channels, as View.demand asks: one launch sequence for all cascades
        ring = {c: frozenset(self.ring.geometry.channels) for c in range(self.sim.cascade_count)} if self.ring else {}
        return merge([ring, *(s.view.demand for s in self.subscribers.values()), *(w.demand for w in self._waiting)])

    @property
    def tick_rate(self) -> float:
        rates = [s.rate for s in self.subscribers.values()] + ([self.ring_rate] if self.ring else [])
        return min(max(rates), self.max_rate) if rates else self.max_rate

    def _half_serves(self) -> bool:
        """Every consumer takes full-resolution half floats: subscribers alone, no ring, no request for
        the present. The engine then rounds to half itself, as numpy would, instead of the host
        converting float32 (a fifth of the service's CPU with 8 subscribers at 512²)."""
        return (self.ring is None and not self._waiting and bool(self.subscribers)
                and all(s.view.takes_half for s in self.subscribers.values()))

    def _current(self, demand: Demand, half_serves: bool) -> bool:
        latest = self.latest
        if latest is None or latest.sea_version != self.sim.sea_version or self._latest_clock != self.clock.version:
            return False
        if latest.half and not half_serves:
            return False
        if not covers(latest.demand, demand):
            return False
        if self.clock.paused:
            return latest.t == self.clock.now()
        return time.monotonic() - self._latest_wall < min(1.0 / self.tick_rate, NOW_STALE_S)

    def start(self) -> None:
        self._task = asyncio.create_task(self._run(), name="whitecap-live-loop")

    async def stop(self) -> None:
        if self._task is not None:
            self._task.cancel()
            await asyncio.gather(self._task, return_exceptions=True)
        for waiting in self._waiting:
            if not waiting.future.done():
                waiting.future.set_exception(RuntimeError("the service is shutting down"))
        self._waiting.clear()

    async def _run(self) -> None:
        while True:
            self._wake.clear()
            try:
                progressed = await self._step()
            except Exception as error:  # one failed tick must not stop the service
                self.errors += 1
                self.last_error = (time.monotonic(), f"{type(error).__name__}: {error}"[:300])
                log.exception("live tick failed")
                self._fail_waiting(error)
                await asyncio.sleep(1.0 / self.max_rate)  # not woken early: a failing tick must not spin
                continue
            if not progressed:
                self._progress = time.monotonic()
                await self._wake.wait()
                self._progress = time.monotonic()

    async def _sleep_until(self, deadline: float) -> None:
        """Until the deadline or a wake(), whichever comes first."""
        with contextlib.suppress(TimeoutError):
            await asyncio.wait_for(self._wake.wait(), max(0.0, deadline - time.monotonic()))

    def _next_tick(self) -> float:
        """Now for a waiting request or a new subscriber, else one tick period after the last (on a
        wall clock, at the frame grid's next moment from then); never sooner than the highest rate
        allows."""
        soonest = self._last_start + 1.0 / self.max_rate
        urgent = self._waiting or any(s.last_index < 0 for s in self.subscribers.values())
        if urgent or not (self.subscribers or self.ring):
            return soonest
        return self.clock.tick_at(max(soonest, self._last_start + 1.0 / self.tick_rate))

    async def _step(self) -> bool:
        demand = self.demand()
        if not demand:
            return False
        half = self._half_serves()
        if self._current(demand, half) and self.clock.paused:
            return await self._resend_latest()
        due_at = self._next_tick()
        if time.monotonic() < due_at:
            await self._sleep_until(due_at)
            return True  # look again: the wake may have changed what is due
        now = time.monotonic()
        # A tick keeps its schedule's moment, so that a late wake (the event loop busy writing frames)
        # does not push every later tick back; one a whole period late starts the schedule again.
        self._last_start = due_at if now - due_at < 1.0 / self.tick_rate else now
        tick = 1.0 / self.tick_rate
        due = [s for s in self.subscribers.values() if s.due(now, tick)]
        clock_version, (index, t) = self.clock.version, self.clock.tick(self._next_index)
        self._next_index += 1
        frame, messages = await self.sim.call(self._compute, t, demand, index, {s.view for s in due}, half)
        self.latest, self._latest_clock, self._latest_wall = frame, clock_version, time.monotonic()
        self._ticks.append(self._latest_wall)
        self._progress = self._latest_wall
        self._deliver(due, frame, messages, now)
        return True

    async def _resend_latest(self) -> bool:
        """Paused: nothing new to compute, but new or changed subscribers still get the frame."""
        frame = self.latest
        assert frame is not None
        stale = [s for s in self.subscribers.values() if s.last_index != frame.index]
        self._resolve_waiting(frame)
        if not stale:
            return False
        messages = await self.sim.call(_encode_views, frame, {s.view for s in stale})
        self._deliver(stale, frame, messages, time.monotonic())
        return True

    def _compute(self, t: float, demand: Demand, index: int, views: set[View], half: bool) -> tuple[Frame, dict]:
        frame = self.sim.compute_live(t, demand, index, half)
        if self.ring is not None:
            arrays = {(c, name): frame.fields[c][name] for c, name in self.ring.geometry.keys()}
            self.ring.publish(index, t, frame.sea_version, arrays)
        return frame, _encode_views(frame, views)

    def _deliver(self, due: list[Subscriber], frame: Frame, messages: dict[View, bytes], now: float) -> None:
        if frame.sea_version > self._announced:
            self.announce_sea()
        if frame.sea_version < self._announced:
            due = []  # computed before the sea change whose notice has gone out: the next tick's is new
        for subscriber in due:
            if subscriber.view in messages and subscriber.id in self.subscribers:
                subscriber.mailbox.put_frame(messages[subscriber.view])
                subscriber.last_sent_at, subscriber.last_index = now, frame.index
        self._resolve_waiting(frame)

    def _resolve_waiting(self, frame: Frame) -> None:
        """Answers the requests this frame holds, and that came before it began: a tick that started
        before a clock or sea change does not answer a request made after it, nor a half-float frame
        a request (which reads float32)."""
        still = []
        for waiting in self._waiting:
            if waiting.future.done():
                continue
            if (not frame.half and covers(frame.demand, waiting.demand) and self._latest_clock >= waiting.clock_version
                    and frame.sea_version >= waiting.sea_version):
                waiting.future.set_result(frame)
            else:
                still.append(waiting)
        self._waiting = still

    def _fail_waiting(self, error: Exception) -> None:
        for waiting in self._waiting:
            if not waiting.future.done():
                waiting.future.set_exception(error)
        self._waiting = []

    def health(self) -> dict:
        """What a monitor needs to see a stalled or failing loop: 'ok', 'stalled', 'failing' or 'stopped'."""
        now = time.monotonic()
        busy = bool(self.subscribers or self.ring or self._waiting)
        last_tick = self._ticks[-1] if self._ticks else None
        allowance = max(STALLED_AFTER_S, 5.0 / self.tick_rate)
        if self._task is None or self._task.done():
            status = "stopped"
        elif self.last_error is not None and (last_tick is None or self.last_error[0] > last_tick):
            status = "failing"
        elif busy and now - self._progress > allowance:
            status = "stalled"
        else:
            status = "ok"
        return {
            "status": status,
            "ticks_last_second": sum(1 for at in self._ticks if now - at <= 1.0),
            "tick_rate": self.tick_rate if (self.subscribers or self.ring) else 0.0,
            "last_tick_age": None if last_tick is None else round(now - last_tick, 3),
            "waiting": len(self._waiting),
            "errors": self.errors,
            "last_error": None if self.last_error is None else {
                "age": round(now - self.last_error[0], 3), "error": self.last_error[1]},
        }

    def stats(self) -> dict:
        latest = self.latest
        return {
            "tick_rate": self.tick_rate if (self.subscribers or self.ring) else 0.0,
            "next_frame": self._next_index,
            "errors": self.errors,
            "latest": None if latest is None else {
                "frame": latest.index, "t": latest.t, "sea_version": latest.sea_version,
                "outputs": {str(c): sorted(outs) for c, outs in latest.demand.items()},
            },
            "subscribers": [s.summary() for s in self.subscribers.values()],
            "shm": None if self.ring is None else {"name": self.ring.name, "published": self.ring.published},
        }


def _encode_views(frame: Frame, views: set[View]) -> dict[View, bytes]:
    return {view: encode_frame(frame, view) for view in views if covers(frame.demand, view.demand)}
