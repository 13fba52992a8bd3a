"""The live loop answers a request for the present with a frame made for that present: a tick that was
already computing when the clock or the sea changed does not answer a request made after the change."""

import asyncio
import threading

from whitecap.config import load_config
from whitecap.server.clock import SimClock
from whitecap.server.loop import LiveLoop
from whitecap.server.simulation import Simulation

CONFIG = load_config(None, {"sea": {"spectrum": "jonswap", "hs": 1.5, "tp": 7.0}, "ocean": {"size": 16}})
HEIGHT = {0: frozenset({"height"})}


async def _hold_the_live_lane(sim: Simulation) -> tuple[threading.Event, asyncio.Task]:
    """The live lane's worker blocked until the returned event is set: a tick queued behind it is in
    flight (its t and clock version taken) but not computed."""
    gate, entered = threading.Event(), threading.Event()

    def hold() -> None:
        entered.set()
        gate.wait()

    held = asyncio.create_task(sim.call(hold))
    await asyncio.to_thread(entered.wait)
    return gate, held


async def _until(condition) -> None:
    while not condition():
        await asyncio.sleep(0)  # yields to the loop's task: progress, not time, ends the wait


def test_a_request_after_a_clock_change_waits_for_a_frame_of_the_new_clock(device):
    async def scenario() -> tuple[float, float]:
        sim = Simulation(CONFIG, device=device)
        await sim.open()
        clock = SimClock(t=5.0)
        loop = LiveLoop(sim, clock, max_rate=60.0)
        loop.start()
        try:
            gate, held = await _hold_the_live_lane(sim)
            before = asyncio.create_task(loop.frame_now(HEIGHT))
            await _until(lambda: loop.stats()["next_frame"] == 1)  # that tick took t before the change
            clock.update(t=777.7, paused=True)
            after = asyncio.create_task(loop.frame_now(HEIGHT))
            await asyncio.sleep(0)
            gate.set()
            await held
            return (await before).t, (await after).t
        finally:
            await loop.stop()
            await sim.close()

    before, after = asyncio.run(scenario())
    assert 5.0 <= before < 777.7
    assert after == 777.7
