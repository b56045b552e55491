"""Helpers shared by the TUI pilot and snapshot tests (not a test module)."""

from __future__ import annotations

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
