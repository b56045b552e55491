"""Helpers shared by the TUI pilot and snapshot tests (not a test module)."""

from __future__ import annotations

import asyncio

from textual.widgets import DirectoryTree
from textual.worker import WorkerCancelled


async def settle(pilot, rounds: int = 3) -> None:
    """Let the app's workers finish and their messages be handled (a DirectoryTree's
    loader worker never finishes by design, so it is not waited for)."""
    for _ in range(rounds):
        await pilot.pause()
        for w in [w for w in pilot.app.workers if not isinstance(w.node, DirectoryTree)]:
            try:
                await w.wait()
            except WorkerCancelled:
                pass
    await pilot.pause()


async def wait_until(pilot, cond, what: str, timeout: float = 120.0, poll: float = 0.02) -> None:
    """Wait (polling every ``poll`` s) until ``cond()`` holds, then settle; fail naming ``what`` after
    ``timeout`` s (long: the machine may be loaded; the test waits for the condition, not for a time)."""
    loop = asyncio.get_running_loop()
    t_end = loop.time() + timeout
    while not cond():
        assert loop.time() < t_end, f"not reached in {timeout} s: {what}"
        await pilot.pause(poll)
    await settle(pilot)


def drive(body, size=(120, 40), **kw) -> None:
    """Run ``body(app, pilot)`` inside a headless app of ``size`` (``kw``: the app's arguments), settled first."""
    from moored_body.tui.app import MooredBodyApp

    async def main():
        app = MooredBodyApp(**kw)
        async with app.run_test(size=size) as pilot:
            await settle(pilot)
            await body(app, pilot)
    asyncio.run(main())
