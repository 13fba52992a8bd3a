"""The live loop: one frame per tick on the shared clock, computing only the union of what its
consumers want (stream subscribers, the shared-memory ring, requests for "now"), published to all."""

import asyncio
import itertools
import logging
import math
import time
from dataclasses import dataclass, field

from whitecap.server.clock import SimClock
from whitecap.server.ring import ShmRing
from whitecap.server.simulation import Demand, SimFrame, Simulation, covers, merge
from whitecap.server.stream import Mailbox, View, encode_frame

log = logging.getLogger("whitecap.server")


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
                 ring_channels: tuple[str, ...] = (), ring_rate: float = 30.0) -> None:
        self.sim, self.clock, self.max_rate = sim, clock, max_rate
        self.ring, self.ring_channels, self.ring_rate = ring, ring_channels, ring_rate
        self.subscribers: dict[int, Subscriber] = {}
        self.latest: SimFrame | None = None
        self._latest_clock = -1
        self._latest_wall = -math.inf
        self._waiting: list[tuple[Demand, asyncio.Future]] = []
        self._wake = asyncio.Event()
        self._ids = itertools.count(1)
        self._last_start = -math.inf
        self._next_index = 0
        self._task: asyncio.Task | None = None
        self.errors = 0

    # consumers

    def add(self, view: View, rate: float) -> Subscriber:
        subscriber = Subscriber(next(self._ids), view, rate)
        self.subscribers[subscriber.id] = subscriber
        self.wake()
        return subscriber

    def change(self, subscriber: Subscriber, view: View, rate: float) -> None:
        subscriber.view, subscriber.rate, subscriber.last_index = view, rate, -1
        self.wake()

    def remove(self, subscriber: Subscriber) -> None:
        self.subscribers.pop(subscriber.id, None)
        self.wake()

    def broadcast(self, message: dict) -> None:
        for subscriber in self.subscribers.values():
            subscriber.mailbox.put_text(message)
        self.wake()

    def wake(self) -> None:
        self._wake.set()

    async def frame_now(self, demand: Demand) -> SimFrame:
        """The live frame for the clock's present that holds demand: the latest one when it is still
        current, else the next tick's (which then computes demand too)."""
        if self._current(demand):
            return self.latest  # type: ignore[return-value]
        future: asyncio.Future = asyncio.get_running_loop().create_future()
        self._waiting.append((demand, future))
        self.wake()
        return await future

    # the loop

    def demand(self) -> dict[int, frozenset[str]]:
        ring = {c: frozenset(self.ring_channels) for c in range(self.sim.cascade_count)} if self.ring else {}
        return merge([ring, *(s.view.demand for s in self.subscribers.values()), *(d for d, _ in self._waiting)])

    @property
    def tick_rate(self) -> float:
        rates = [s.rate for s in self.subscribers.values()] + ([self.ring_rate] if self.ring else [])
        return min(max(rates), self.max_rate) if rates else self.max_rate

    def _current(self, demand: Demand) -> bool:
        latest = self.latest
        if latest is None or latest.sea_version != self.sim.sea_version or self._latest_clock != self.clock.version:
            return False
        if not covers(latest.demand, demand):
            return False
        if self.clock.paused:
            return latest.t == self.clock.now()
        return time.monotonic() - self._latest_wall < 1.0 / self.tick_rate

    def start(self) -> None:
        self._task = asyncio.create_task(self._run(), name="whitecap-live-loop")

    async def stop(self) -> None:
        if self._task is not None:
            self._task.cancel()
            await asyncio.gather(self._task, return_exceptions=True)
        for _, future in self._waiting:
            if not future.done():
                future.set_exception(RuntimeError("the service is shutting down"))
        self._waiting.clear()

    async def _run(self) -> None:
        while True:
            self._wake.clear()
            try:
                progressed = await self._step()
            except Exception as error:  # one failed tick must not stop the service
                self.errors += 1
                log.exception("live tick failed")
                self._fail_waiting(error)
                await asyncio.sleep(1.0 / self.max_rate)
                continue
            if not progressed:
                await self._wake.wait()

    async def _step(self) -> bool:
        demand = self.demand()
        if not demand:
            return False
        if self._current(demand) and self.clock.paused:
            return await self._resend_latest()
        if self.subscribers or self.ring:
            delay = self._last_start + 1.0 / self.tick_rate - time.monotonic()
            if delay > 0.0:
                await asyncio.sleep(delay)
                demand = self.demand()
                if not demand:
                    return False
        self._last_start = now = time.monotonic()
        tick = 1.0 / self.tick_rate
        due = [s for s in self.subscribers.values() if s.due(now, tick)]
        index, clock_version, t = self._next_index, self.clock.version, self.clock.now()
        self._next_index += 1
        frame, messages = await self.sim.call(self._compute, t, demand, index, {s.view for s in due})
        self.latest, self._latest_clock, self._latest_wall = frame, clock_version, time.monotonic()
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

    def _compute(self, t: float, demand: Demand, index: int, views: set[View]) -> tuple[SimFrame, dict]:
        frame = self.sim.compute_live(t, demand, index)
        if self.ring is not None:
            arrays = {(c, name): frame.fields[c][name] for c in range(self.sim.cascade_count)
                      for name in self.ring_channels}
            self.ring.publish(index, t, frame.sea_version, arrays)
        return frame, _encode_views(frame, views)

    def _deliver(self, due: list[Subscriber], frame: SimFrame, messages: dict[View, bytes], now: float) -> None:
        for subscriber in due:
            if subscriber.view in messages and subscriber.id in self.subscribers:
                subscriber.mailbox.put_frame(messages[subscriber.view])
                subscriber.last_sent_at, subscriber.last_index = now, frame.index
        self._resolve_waiting(frame)

    def _resolve_waiting(self, frame: SimFrame) -> None:
        still = []
        for demand, future in self._waiting:
            if future.done():
                continue
            if covers(frame.demand, demand):
                future.set_result(frame)
            else:
                still.append((demand, future))
        self._waiting = still

    def _fail_waiting(self, error: Exception) -> None:
        for _, future in self._waiting:
            if not future.done():
                future.set_exception(error)
        self._waiting = []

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


def _encode_views(frame: SimFrame, views: set[View]) -> dict[View, bytes]:
    return {view: encode_frame(frame, view) for view in views if covers(frame.demand, view.demand)}
