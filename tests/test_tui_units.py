"""Unit switches never change an input (issue 13: "20, 60, 120" lbf became "20, 59.999, 120").

Property tests: any sequence of unit switches - on the input model alone, and through the
app with F2 - leaves every case and study input bit-identical, and shows the typed text
again in the units it was typed in.
"""

from __future__ import annotations

import asyncio
import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytest.importorskip("textual")

from moored_body.tui.app import MooredBodyApp  # noqa: E402
from moored_body.tui.case_panel import CasePanel  # noqa: E402
from moored_body.tui.model import CDA_CODEC, FIELDS, field_codec  # noqa: E402
from moored_body.tui.study_tab import StudyView, values_codec  # noqa: E402
from moored_body.tui.time_tab import TimeView  # noqa: E402
from moored_body.tui.units_input import UnitText  # noqa: E402
from textual.widgets import Input  # noqa: E402
from tui_helpers import settle  # noqa: E402

from moored_body.model.units import FORCE, LBF, LENGTH, SPEED  # noqa: E402

switches = st.lists(st.sampled_from(["si", "us"]), min_size=1, max_size=12)
number = st.floats(min_value=-1e4, max_value=1e4, allow_nan=False).map(lambda v: f"{v:.{len(str(v)) % 9 + 1}g}")
values_text = st.one_of(
    st.lists(st.floats(0.01, 1e3, allow_nan=False).map(lambda v: f"{v:.6g}"), min_size=1, max_size=15)
    .map(", ".join),
    st.tuples(st.integers(0, 100), st.integers(1, 300), st.integers(1, 60)).map(lambda t: f"{t[0]}:{t[1]}:{t[2]}"),
)


@settings(max_examples=300, deadline=None)
@given(text=values_text, typed=st.sampled_from(["si", "us"]), seq=switches,
       q=st.sampled_from([FORCE, LENGTH, SPEED]))
def test_sweep_values_survive_any_switches(text, typed, seq, q):
    codec = values_codec(q)
    u = UnitText(codec, text, typed)
    before = u.value(text)
    shown = text
    for system in seq:
        shown = u.switch(shown, system)
        assert u.value(shown) == before  # bit-identical SI values, whatever is displayed
    assert u.switch(shown, typed) == text  # back in its units: the text as typed


@settings(max_examples=200, deadline=None)
@given(text=number, typed=st.sampled_from(["si", "us"]), seq=switches, i=st.integers(0, len(FIELDS) - 1))
def test_case_fields_survive_any_switches(text, typed, seq, i):
    f = FIELDS[i]
    u = UnitText(field_codec(f), text, typed)
    try:
        before = u.value(text)
    except ValueError:
        before = None
    shown = text
    for system in seq:
        shown = u.switch(shown, system)
        if before is not None:
            assert u.value(shown) == before
    assert u.switch(shown, typed) == text


def test_the_issues_example():
    """ "20, 60, 120" lbf and 0:3:31 knot, F2 twice: unchanged, and 60 lbf exactly."""
    u = UnitText(values_codec(FORCE), "20, 60, 120", "us")
    si = u.switch("20, 60, 120", "si")
    assert si == "88.964, 266.89, 533.79"  # the display is converted (rounded for reading) ...
    assert u.value(si) == (20 * LBF, 60 * LBF, 120 * LBF)  # ... the value is not
    assert u.switch(si, "us") == "20, 60, 120"
    sp = UnitText(values_codec(SPEED), "0:3:31", "us")
    assert sp.switch(sp.switch("0:3:31", "si"), "us") == "0:3:31"
    # a text edited while shown in SI is then the origin, in SI
    u.switch("20, 60, 120", "si")
    assert u.value("100, 200") == (100.0, 200.0)
    assert u.switch("100, 200", "us") == "22.481, 44.962"
    c = UnitText(CDA_CODEC, "0.2, 1, 2", "us")
    assert c.switch(c.switch("0.2, 1, 2", "si"), "us") == "0.2, 1, 2"


def _inputs(app) -> dict:
    """Every case and study input's SI value (and the time-domain run's)."""
    panel = app.query_one(CasePanel)
    study = app.query_one(StudyView)
    spec = study.form_spec()
    return {"case": panel.read_case(), "cda": panel.read_cda(), "axes": spec["axes"],
            "settings": spec["settings"], "time": app.query_one(TimeView).values()}


def _texts(app) -> dict[str, str]:
    return {w.id: w.value for w in app.query(Input) if w.id}


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(presses=st.integers(1, 5), edits=st.lists(st.tuples(st.sampled_from(["si", "us"]), st.integers(0, 2)),
                                                  max_size=3))
def test_any_sequence_of_f2_leaves_every_input_bit_identical(presses, edits):
    """Through the app: edits typed in either unit system, then F2 pressed any number of
    times: every case, study and time-domain input is the same SI value, bit for bit, and
    after an even number of presses every field shows its text again."""
    texts = ["20, 60, 120", "7.5, 12.25", "0:2.5:11"]

    async def main():
        app = MooredBodyApp()
        async with app.run_test(size=(120, 40)) as pilot:
            await settle(pilot)
            app.query_one("#st-an-current").value = True
            app.query_one("#st-an-time").value = True
            for system, k in edits:  # a text typed while the app shows ``system``
                if app.units != system:
                    await pilot.press("f2")
                    await settle(pilot)
                app.query_one("#st-values-1", Input).value = texts[k]
                app.query_one("#st-cur-speeds", Input).value = texts[(k + 1) % 3]
                app.query_one("#f-static_tension", Input).value = ["60", "61.5", "266.9"][k]
                app.query_one("#td-amplitude", Input).value = ["1", "0.3", "2.5"][k]
                await pilot.pause()
            start_units = app.units
            before, shown = _inputs(app), _texts(app)
            for i in range(presses):
                await pilot.press("f2")
                await settle(pilot)
                assert app.units == ("si" if start_units == "us" else "us") if i % 2 == 0 else start_units
                after = _inputs(app)
                assert after == before, f"after {i + 1} presses: {after} != {before}"
            if presses % 2 == 0:
                assert _texts(app) == shown
            if not edits:  # the issue's case: the default axis 20, 60, 120 lbf
                assert before["axes"][1] == ("static_tension", (20 * LBF, 60 * LBF, 120 * LBF))
            assert math.isfinite(before["case"].body.static_tension)
    asyncio.run(main())
