"""The time-domain wave field in other spectra and short-crested seas (issue 11, part 3)."""

from __future__ import annotations

import numpy as np
import pytest

from moored_body import scheme_a
from moored_body.model.errors import ParameterError
from moored_body.model.spectra import Jonswap
from moored_body.model.units import FT
from moored_body.model.waves import pm_spectrum
from moored_body.time_domain import TimeDomainSettings, WaveField, simulate
from moored_body.time_domain.wave_field import uniform_stream


def test_long_crested_components_are_todays():
    """The long-crested P-M field draws the same frequencies, amplitudes and phases as before issue 11: the
    portable stream (WAVE_GENERATOR), jitters then phases."""
    wf = WaveField(kind="irregular", hs=10 * FT, n_components=50, seed=7)
    u = uniform_stream(7, 1, 100)
    dw = (wf.omega_max - wf.omega_min) / 50
    w = wf.omega_min + dw * (np.arange(50) + u[:50])
    a = np.sqrt(2.0 * pm_spectrum(w, wf.hs) * dw)
    ph = (2 * np.pi) * u[50:]
    got = wf.components()
    for name, x, y in zip(("omega", "amplitude", "phase"), got, (w, a, ph)):
        np.testing.assert_array_equal(x, y, err_msg=name)
    np.testing.assert_array_equal(wf.directions(), np.zeros(50))


def test_short_crested_directions_continue_the_stream():
    wf = WaveField(kind="irregular", n_components=10, seed=3, spreading="cos-2s", n_directions=3)
    u = uniform_stream(3, 1, 60)
    w, _, ph = wf.components()
    np.testing.assert_array_equal(ph[20:30], (2 * np.pi) * u[50:60])  # direction 2: draws 41..60, phases last


def test_short_crested_components_carry_the_spreading_weights():
    wf = WaveField(kind="irregular", hs=3.0, spectrum="jonswap", tp=10.0, gamma=3.3, n_components=400,
                   spreading="cos-2s", spreading_exponent=3.0, n_directions=7, omega_min=0.05, omega_max=4.0)
    w, a, _ = wf.components()
    th = wf.directions()
    assert w.size == a.size == th.size == 7 * 400
    assert np.unique(th).size == 7
    var = 0.5 * np.sum(a**2)  # sum A_k^2 / 2 = m0 over the band
    assert var == pytest.approx(3.0**2 / 16, rel=0.01)
    theta, weights = wf.spreading_model().directions()
    for t, wt in zip(theta, weights):
        sel = th == t
        assert 0.5 * np.sum(a[sel] ** 2) == pytest.approx(wt * var, rel=0.05)
    ref = Jonswap(tp=10.0, gamma=3.3)
    assert wf.spectrum_model() == ref


def test_short_crested_head_sea_excites_sway_and_yaw():
    case = scheme_a()  # head seas: a long-crested sea excites no sway or yaw
    st = TimeDomainSettings(damping="quadratic")
    long = simulate(case, WaveField(kind="irregular", hs=10 * FT, n_components=40), st, duration=60.0, dt=0.5)
    short = simulate(case, WaveField(kind="irregular", hs=10 * FT, n_components=40, spreading="cos-n",
                                     spreading_exponent=2.0, n_directions=5), st, duration=60.0, dt=0.5)
    assert np.max(np.abs(long["sway"])) < 1e-12
    assert np.max(np.abs(short["sway"])) > 1e-3
    assert np.max(np.abs(short["yaw"])) > 1e-5


def test_bad_wave_field_sea_is_refused():
    with pytest.raises(ParameterError, match="^tp"):
        WaveField(kind="irregular", spectrum="jonswap")
    with pytest.raises(ParameterError, match="^spreading"):
        WaveField(kind="irregular", spreading="cos-4")
