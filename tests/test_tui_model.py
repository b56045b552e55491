"""The TUI's form model: parsing, unit conversion, the core's messages restated, presets."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from moored_body.tui.model import (
    FIELDS,
    PRESET_BY_KEY,
    PRESETS,
    FormError,
    case_from_texts,
    cda_from_text,
    cda_text,
    family,
    form_texts,
)
from moored_body.tui.study_jobs import case_count, parse_values

from moored_body import natural_frequencies, scheme_a
from moored_body.model.units import FT, LBF


@pytest.mark.parametrize("system", ["si", "us"])
def test_nominal_round_trip(system):
    """The form of Scheme A rebuilds Scheme A exactly (to the 6 digits shown)."""
    c0 = scheme_a()
    c1 = case_from_texts(form_texts(c0, system), system)
    assert c1.mooring.depth == pytest.approx(c0.mooring.depth, rel=1e-6)
    assert c1.mooring.cable_length == pytest.approx(c0.mooring.cable_length, rel=1e-6)
    assert c1.body.static_tension == pytest.approx(c0.body.static_tension, rel=1e-6)
    assert c1.heading == pytest.approx(c0.heading, rel=1e-6)
    assert c1.body.i_cg == pytest.approx(c0.body.i_cg, rel=1e-9)  # blank inertia: I_G proportional to the mass


def test_us_texts_are_the_reports_numbers():
    t = form_texts(scheme_a(), "us")
    assert (t["depth"], t["cable_length"], t["static_tension"], t["heading"]) == ("120", "20", "60", "180")
    assert t["zg"] == "-0.1917" and t["attachment_offset"] == "2" and t["snap_tension"] == "inf"


@settings(max_examples=40, deadline=None)
@given(depth=st.floats(60.0, 600.0), hb=st.floats(5.0, 50.0), ts=st.floats(5.0, 500.0))
def test_units_switch_is_the_same_case(depth, hb, ts):
    """A case typed in US units and shown in SI rebuilds the same case (property)."""
    t = dict(form_texts(scheme_a(), "us"), depth=f"{depth:.6g}", cable_length=f"{hb:.6g}", static_tension=f"{ts:.6g}")
    a = case_from_texts(t, "us")
    b = case_from_texts(form_texts(a, "si"), "si")
    assert b.mooring.depth == pytest.approx(a.mooring.depth, rel=1e-5)
    assert b.mooring.cable_length == pytest.approx(a.mooring.cable_length, rel=1e-5)
    assert b.body.static_tension == pytest.approx(a.body.static_tension, rel=1e-5)
    assert a.mooring.depth == pytest.approx(float(f"{depth:.6g}") * FT)


@pytest.mark.parametrize("field,text,words", [
    ("static_tension", "-5", ["Static tension", "allowed (0,", "lbf", "Got: -5 lbf"]),
    ("zg", "3", ["Vertical CG", "(-0.875, 0.875) ft", "Got: 3 ft"]),
    ("cable_length", "200", ["Cable length", "less than depth", "ft", "200"]),
    ("depth", "abc", ["Water depth", "a number", "ft", "'abc'"]),
    ("heading", "nan", ["Wave heading", "finite", "deg"]),
    ("drag_coefficient", "20", ["C_D", "[0, 10]", "Got: 20"]),
    ("static_tension", "", ["Static tension", "required", "lbf"]),
])
def test_invalid_messages_name_field_range_and_unit(field, text, words):
    t = dict(form_texts(scheme_a(), "us"), **{field: text})
    with pytest.raises(FormError) as ei:
        case_from_texts(t, "us")
    assert ei.value.field == field
    for w in words:
        assert w in str(ei.value)


def test_si_messages_keep_the_cores_range():
    t = dict(form_texts(scheme_a(), "si"), static_tension="-5")
    with pytest.raises(FormError) as ei:
        case_from_texts(t, "si")
    b = scheme_a().body.buoyancy
    assert f"(0, {b:g}) N" in str(ei.value) and "Got: -5 N" in str(ei.value)


def test_us_range_is_the_core_range_converted():
    """The restated US range is the core's SI range divided by the unit factor."""
    t = dict(form_texts(scheme_a(), "us"), static_tension="-5")
    with pytest.raises(FormError) as ei:
        case_from_texts(t, "us")
    b_lbf = scheme_a().body.buoyancy / LBF
    assert f"(0, {b_lbf:.5g}) lbf" in str(ei.value)


def test_infinite_depth_needs_infinite_cable_and_takes_submergence():
    t = dict(form_texts(scheme_a(), "us"), depth="inf", cable_length="inf", submergence="150")
    c = case_from_texts(t, "us")
    assert math.isinf(c.mooring.depth) and c.mooring.submergence == pytest.approx(150 * FT)
    with pytest.raises(FormError) as ei:
        case_from_texts(dict(t, depth="120"), "us")
    assert ei.value.field == "depth"
    with pytest.raises(FormError) as ei:
        case_from_texts(dict(form_texts(scheme_a(), "us"), submergence="90"), "us")
    assert ei.value.field == "submergence"


def test_every_field_has_a_unit_in_both_systems():
    for f in FIELDS:
        assert f.quantity.unit("si") and f.quantity.unit("us")


def test_presets_are_the_reports_families():
    base = scheme_a()
    depth = family(base, PRESET_BY_KEY["depth"])
    assert [round(c.mooring.depth / FT) for _, c in depth] == [120, 200, 400]
    assert all(c.mooring.submergence == pytest.approx(100 * FT) for _, c in depth)
    cable = family(base, PRESET_BY_KEY["cable"])
    assert [round(c.mooring.cable_length / FT) for _, c in cable] == [10, 20, 50]
    tens = family(base, PRESET_BY_KEY["tension"])
    assert [round(c.body.static_tension / LBF) for _, c in tens] == [20, 60, 120]
    # Table 2 ordering of the surge resonance with cable length (0.266, 0.188, 0.119 rad/s)
    nf = natural_frequencies([c for _, c in cable])
    assert nf.surge[0] > nf.surge[1] > nf.surge[2]
    for p in PRESETS:
        assert family(base, p)


def test_cda_list():
    assert cda_from_text("0.2, 1, 2", "us") == pytest.approx((0.2 * FT, FT, 2 * FT))
    assert cda_text(cda_from_text("0.2, 1, 2", "us"), "us") == "0.2, 1, 2"
    for bad in ("", "x", "-1", "inf"):
        with pytest.raises(FormError):
            cda_from_text(bad, "us")


def test_sweep_values_and_case_count():
    assert parse_values("10, 20, 50", lambda v: v * FT) == pytest.approx((10 * FT, 20 * FT, 50 * FT))
    assert parse_values("10:50:5", lambda v: v) == pytest.approx((10, 20, 30, 40, 50))
    assert parse_values("1:100:3:log", lambda v: v) == pytest.approx((1, 10, 100))
    for bad in ("", "a", "1:2", "1:2:x", "0:10:3:log", "1:2:0"):
        with pytest.raises(ValueError, match="allowed"):
            parse_values(bad, lambda v: v)
    assert case_count([100, 100]) == 10_000
    assert case_count([]) == 1
    assert case_count([3, 3], "zip") == 3


def test_run_study_is_the_librarys_runner_bit_for_bit():
    """The Study tab's runner (time-domain units with a progress hook) gives the arrays of
    executors.run: archive.compare finds no difference at zero tolerance."""
    from moored_body.tui.study_jobs import run_study

    from moored_body.studies import archive
    from moored_body.studies import runner as executors
    from moored_body.studies.definition import (
        CurrentAnalysis,
        NaturalFrequencyAnalysis,
        Study,
        SweepAxis,
        TimeDomainAnalysis,
    )

    st = Study(name="mix", axes=(SweepAxis(name="cable_length", values=(3.0, 15.0)),),
               analyses=(NaturalFrequencyAnalysis(), TimeDomainAnalysis(duration=30.0, dt=0.1, record_every=3),
                         CurrentAnalysis(speeds=(0.0, 0.5, 1.0))))
    seen = []
    res = run_study(st, progress=seen.append)
    assert archive.compare(res, executors.run(st)) == []
    assert (seen[-1].done, seen[-1].total, seen[-1].eta) == (6, 6, 0.0)
    fractional = [p.done for p in seen if p.done != int(p.done)]
    assert fractional and all(0 < d < 6 for d in fractional)  # progress inside the time-domain runs
    assert [p.done for p in seen] == sorted(p.done for p in seen)
    # the first unit of every kind runs first: after three units (2 + 1 + 1 case-analyses)
    # every kind has a measured rate, and the ETA is known from then on
    after = [p for p in seen if p.done >= 4]
    assert all(k[3] is not None for k in after[0].kinds), after[0]
    assert all(p.eta is not None for p in after)
    assert "case-analyses" not in seen[-1].detail() and "time domain 2/2" in seen[-1].detail()


def test_eta_uses_the_rate_of_each_kind():
    """Mixed fast and slow kinds: the ETA is the sum over kinds of cases left x that kind's
    measured seconds per case (a single average rate would be far off)."""
    from moored_body.tui.study_jobs import WorkRates

    from moored_body.studies.runner import Unit

    units = [Unit("rao", 0, 500), Unit("rao", 500, 1000)] + [Unit("time_domain", i, i + 1) for i in range(10)]
    r = WorkRates(units)
    assert r.progress().eta is None  # nothing measured
    r.add("rao", 500, 0.5)  # 1 ms per case
    assert r.progress().eta is None  # the time-domain rate is not known yet
    r.add("time_domain", 1, 2.0)  # 2 s per case
    p = r.progress()
    assert p.done == 501 and p.total == 1010
    assert p.eta == pytest.approx(500 * 1e-3 + 9 * 2.0)  # not (1010 - 501) x 2.5 s / 501
    half = r.progress(("time_domain", 0.5, 1.0))  # half-way through the next time-domain case
    assert half.done == 501.5 and half.eta == pytest.approx(500 * 1e-3 + 8.5 * 2.0)
