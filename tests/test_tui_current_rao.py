"""The current tab's waves-on-a-current view (issue 11, part 4): the RAOs in a current (speed, direction, wave
amplitude) beside the report's zero-current RAOs and their ratio, computed in a worker by the library's
``rao_in_current``; the numbers shown are the library's exactly; bad inputs refused in the one format."""

from __future__ import annotations

import asyncio
import math

import numpy as np
import pytest

pytest.importorskip("textual")

from functools import partial  # noqa: E402

from moored_body.tui.app import MooredBodyApp  # noqa: E402
from moored_body.tui.current_waves import WavesCurrentView  # noqa: E402
from moored_body.tui.jobs import compute_current_raos  # noqa: E402
from moored_body.tui.plots import RAO_QUANTITY  # noqa: E402
from textual.widgets import DataTable, Input, Static  # noqa: E402
from tui_helpers import settle, wait_until  # noqa: E402

from moored_body import rao, scheme_a  # noqa: E402
from moored_body.frequency.current_rao import rao_in_current  # noqa: E402
from moored_body.model.errors import REFUSAL_RE  # noqa: E402
from moored_body.model.units import FT, KNOT  # noqa: E402

MODES = ("surge", "sway", "pitch", "yaw", "tension")


def test_comparison_is_the_librarys():
    case = scheme_a(heading=math.radians(150))
    c = compute_current_raos(case, amplitude=0.5, speed=0.4, direction=1.2)
    r0 = rao(case, omega=c.omega, cda=case.body.drag_coefficient * 0.5)
    u0 = rao_in_current(case, c.omega, amplitude=0.5, current_speed=0.0)
    cur = rao_in_current(case, c.omega, amplitude=0.5, current_speed=0.4, current_direction=1.2)
    for m in MODES:
        np.testing.assert_array_equal(c.zero[m], np.abs(getattr(r0, m)[0]), err_msg=m)
        np.testing.assert_array_equal(c.zero[m], np.abs(getattr(u0, m)), err_msg=f"{m}: rao_in_current at U = 0")
        np.testing.assert_array_equal(getattr(c.current, m), getattr(cur, m), err_msg=m)
        ok = c.converged & (np.abs(getattr(cur, m)) > 0)
        np.testing.assert_allclose(c.ratio[m][ok], c.zero[m][ok] / np.abs(getattr(cur, m))[ok], rtol=0, atol=0,
                                   err_msg=m)
    assert np.all(np.diff(c.omega) > 0) and c.omega[0] == 0.25 and c.omega[-1] == 1.4


#: the first RAOs in a current take a few seconds on a loaded machine: polled less often, waited longer
_wait_rao = partial(wait_until, timeout=180.0, poll=0.05)


def drive(body, size=(120, 40)):
    async def main():
        app = MooredBodyApp()
        async with app.run_test(size=size) as pilot:
            await settle(pilot)
            app.action_show_tab("tab-current")
            await settle(pilot)
            app.query_one("#current-view").show_view("cur-waves")
            view = app.query_one(WavesCurrentView)
            await _wait_rao(pilot, lambda: view.data is not None or view.error, "the first RAOs in a current")
            await body(app, pilot, view)
    asyncio.run(main())




def _row(app, mode: str) -> list[str]:
    t = app.query_one("#cw-table", DataTable)
    rows = [[str(c) for c in t.get_row_at(i)] for i in range(t.row_count)]
    return next(r for r in rows if r[0].startswith(mode))


def test_the_view_shows_the_librarys_ratio_and_u0_gives_todays_raos():
    async def body(app, pilot, view):
        assert not view.error, view.error
        d = view.data
        assert (d.speed, d.direction, d.amplitude) == (0.6 * KNOT, math.pi / 2, 1.0 * FT)  # the fields' defaults
        want = compute_current_raos(scheme_a(), amplitude=1.0 * FT, speed=0.6 * KNOT, direction=math.pi / 2)
        row = _row(app, "pitch")
        q = RAO_QUANTITY["pitch"]
        i = int(np.nanargmax(np.where(want.converged, want.zero["pitch"], np.nan)))
        j = int(np.nanargmax(want.ratio["pitch"]))
        assert row[1:] == [f"{want.omega[i]:.3g}", f"{q.from_si(want.zero['pitch'][i], 'us'):.4g}",
                           f"{q.from_si(abs(want.current.pitch[i]), 'us'):.4g}", f"{want.ratio['pitch'][i]:.3g}",
                           f"{want.ratio['pitch'][j]:.3g}", f"{want.omega[j]:.3g}"], row
        assert want.ratio["pitch"][j] > 2  # a cross current damps the pitch resonance: the report's RAO too large
        assert _row(app, "sway")[1] == "not excited"  # head seas
        # no current: the RAOs are today's exactly, ratio 1 wherever the mode is excited
        u = app.query_one("#cw-speed", Input)
        u.focus()
        u.value = "0"
        await pilot.press("enter")
        await _wait_rao(pilot, lambda: view.data is not None and view.data.speed == 0.0, "the U = 0 RAOs")
        for m in MODES:
            np.testing.assert_array_equal(np.abs(getattr(view.data.current, m)), view.data.zero[m], err_msg=m)
        assert _row(app, "pitch")[4] == "1" and _row(app, "pitch")[5] == "1"
    drive(body)


@pytest.mark.parametrize("field, text, words", [
    ("speed", "-1", ("Current speed U", "[0, 97.1922] knot", "Got: -1 knot")),
    ("speed", "fast", ("Current speed U", "Got: 'fast'")),
    ("direction", "400", ("Current direction", "[-360, 360] deg")),
    ("amplitude", "0", ("Wave amplitude A", "(0, 98.4252] ft", "Got: 0")),
])
def test_bad_inputs_are_refused_in_the_one_format(field, text, words):
    async def body(app, pilot, view):
        before = view.data
        inp = app.query_one(f"#cw-{field}", Input)
        inp.focus()
        inp.value = text
        await pilot.press("enter")
        await settle(pilot)
        msg = str(app.query_one("#cw-error", Static).render())
        assert REFUSAL_RE.match(msg), msg
        for w in words:
            assert w in msg, (w, msg)
        assert inp.has_class("-invalid-field") and view.data is before  # nothing recomputed
    drive(body)


def test_fields_follow_the_units_switch():
    async def body(app, pilot, view):
        await pilot.press("f2")
        await settle(pilot)
        assert float(app.query_one("#cw-speed", Input).value) == pytest.approx(0.6 * KNOT, rel=5e-6)  # 6 digits
        assert str(app.query_one("#cw-u-speed").render()) == "m/s"
        assert "m/s" in str(app.query_one("#cw-status", Static).render())
        await pilot.press("f2")
        await settle(pilot)
        assert app.query_one("#cw-speed", Input).value == "0.6"
    drive(body)
