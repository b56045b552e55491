"""Snapshot tests of the TUI's main screens (pytest-textual-snapshot).

Deterministic by construction: fixed terminal size, fixed theme, no clock in the header,
and only screens without timing text (elapsed times and ETAs are not snapshotted).
Update with ``pytest tests/test_tui_snapshots.py --snapshot-update`` after checking the
new SVGs by eye.
"""

from __future__ import annotations

import pytest

pytest.importorskip("textual")
pytest.importorskip("pytest_textual_snapshot")

from moored_body.tui.app import MooredBodyApp  # noqa: E402
from textual.widgets import Input  # noqa: E402
from tui_helpers import settle  # noqa: E402

SIZE = (150, 45)


def _app() -> MooredBodyApp:
    app = MooredBodyApp()
    app.theme = "textual-dark"
    return app


def test_snapshot_main_screen_rao(snap_compare):
    """Opens on the nominal case: RAO tab, pitch against wavelength, three damping factors."""
    assert snap_compare(_app(), terminal_size=SIZE, run_before=settle)


def test_snapshot_natural_frequencies(snap_compare):
    async def before(pilot):
        await settle(pilot)
        pilot.app.action_show_tab("tab-natural")
        await pilot.pause()
    assert snap_compare(_app(), terminal_size=SIZE, run_before=before)


def test_snapshot_seaway(snap_compare):
    async def before(pilot):
        await settle(pilot)
        pilot.app.action_show_tab("tab-seaway")
        await pilot.pause()
    assert snap_compare(_app(), terminal_size=SIZE, run_before=before)


def test_snapshot_invalid_case_us_units(snap_compare):
    async def before(pilot):
        await settle(pilot)
        inp = pilot.app.query_one("#f-static_tension", Input)
        inp.focus()
        inp.value = "-5"
        await pilot.press("enter")
        await settle(pilot)
    assert snap_compare(_app(), terminal_size=SIZE, run_before=before)


def test_snapshot_si_units_depth_family(snap_compare):
    async def before(pilot):
        await settle(pilot)
        await pilot.press("f2")
        await settle(pilot)
        pilot.app.query_one("#preset").value = "depth"
        await settle(pilot)
    assert snap_compare(_app(), terminal_size=SIZE, run_before=before)


def test_snapshot_study_tab(snap_compare):
    async def before(pilot):
        await settle(pilot)
        pilot.app.action_show_tab("tab-study")
        await pilot.pause()
    assert snap_compare(_app(), terminal_size=SIZE, run_before=before)


def test_snapshot_current(snap_compare):
    async def before(pilot):
        await settle(pilot)
        pilot.app.action_show_tab("tab-current")
        await settle(pilot)
    assert snap_compare(_app(), terminal_size=SIZE, run_before=before)


def test_snapshot_time_tab_before_run(snap_compare):
    async def before(pilot):
        await settle(pilot)
        pilot.app.action_show_tab("tab-time")
        await pilot.pause()
    assert snap_compare(_app(), terminal_size=SIZE, run_before=before)


def test_snapshot_help(snap_compare):
    async def before(pilot):
        await settle(pilot)
        await pilot.press("f1")
        await pilot.pause()
    assert snap_compare(_app(), terminal_size=SIZE, run_before=before)
