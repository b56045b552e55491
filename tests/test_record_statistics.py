"""``moored_body.time_domain.statistics``: the statistics of a record, checked on signals with known answers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from moored_body.model.errors import ParameterError
from moored_body.time_domain.statistics import statistics


def test_sine_statistics():
    """A sine of amplitude a about a mean m: std a/sqrt(2), extremes m +- a, T_z its period."""
    a, m, period = 3.0, 10.0, 12.5
    t = np.linspace(0.0, 1000.0, 200_001)
    x = m + a * np.sin(2 * np.pi * t / period + 0.3)
    st = statistics(t, {"pitch": x}, start=100.0, keys=("pitch",))
    v = st.values["pitch"]
    assert_allclose(v["mean"], m, atol=2e-3, err_msg="mean")
    assert_allclose(v["std"], a / math.sqrt(2), rtol=2e-3, err_msg="std of a sine")
    assert_allclose([v["min"], v["max"]], [m - a, m + a], rtol=1e-6, err_msg="extremes")
    assert_allclose(v["max_abs"], a, atol=abs(v["mean"] - m) + 1e-6, err_msg="max |x - mean| (about the sample mean)")
    assert_allclose(v["significant"], 2 * v["std"], rtol=1e-15)
    assert_allclose(v["zero_crossing_period"], period, rtol=0.02, err_msg="zero-crossing period")
    assert st.start == pytest.approx(100.0) and st.duration == pytest.approx(900.0)
    n = st.duration / v["zero_crossing_period"]
    assert_allclose(v["most_probable_max"], v["std"] * math.sqrt(2 * math.log(n)), rtol=1e-12,
                    err_msg="sigma sqrt(2 ln N)")


def test_gaussian_noise_most_probable_max_for_an_exposure():
    """With an exposure of 3 h the most probable maximum uses N = 3 h / T_z (Rayleigh, as seaway)."""
    rng = np.random.default_rng(4)
    t = np.arange(0.0, 3600.0, 0.1)
    x = np.convolve(rng.standard_normal(t.size), np.ones(40) / 40, mode="same")
    st = statistics(t, {"surge": x}, exposure=3 * 3600.0, keys=("surge",))
    v = st.values["surge"]
    assert_allclose(v["most_probable_max"], v["std"] * math.sqrt(2 * math.log(3 * 3600.0 / v["zero_crossing_period"])),
                    rtol=1e-12)
    assert v["most_probable_max"] > statistics(t, {"surge": x}, keys=("surge",)).values["surge"]["most_probable_max"]


def test_slack_events_count_only_the_window():
    t = np.arange(0.0, 100.0, 1.0)
    slack = np.zeros_like(t)
    slack[[5, 6, 40, 41, 42, 70]] = 1.0  # onsets at 5, 40 and 70
    count = np.cumsum(np.r_[0.0, (np.diff(slack) > 0).astype(float)])
    st = statistics(t, {"slack": slack, "slack_count": count}, start=20.0, keys=())
    assert st.slack_events == 2, "onsets at 40 and 70 s only (the one at 5 s is before the window)"
    assert_allclose(st.slack_rate, 2 / st.duration * 3600, rtol=1e-12)
    assert_allclose(st.slack_fraction, 4 / 80, rtol=1e-12, err_msg="4 slack samples of 80 in the window")


@pytest.mark.parametrize("kw,name", [({"start": 500.0}, "start"), ({"start": float("nan")}, "start"),
                                     ({"exposure": 0.0}, "exposure")])
def test_bad_arguments(kw, name):
    t = np.linspace(0, 100, 11)
    with pytest.raises(ParameterError) as ei:
        statistics(t, {"pitch": np.sin(t)}, **kw)
    assert ei.value.name == name and "allowed" in str(ei.value), str(ei.value)
