"""RAOs in a steady current with the strip drag linearised about the current (issue 11, part 4): the
linearisation's limits and the zero-current identity."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.special import erf

from moored_body import rao, scheme_a
from moored_body.frequency.current_rao import gaussian_coefficients, harmonic_coefficients, rao_in_current
from moored_body.model.errors import ParameterError
from moored_body.model.units import FT

W = np.linspace(0.25, 1.4, 24)


def test_harmonic_balance_without_current_is_appendix_b():
    cy, cz, my, mz = harmonic_coefficients(0.0, 0.0, 0.3, 0.0)
    assert cy == pytest.approx(8 / (3 * math.pi) * 0.3, rel=1e-6) and cz == 0.0 and my == pytest.approx(0, abs=1e-12)


@pytest.mark.parametrize("u", [1e-3, 1e-2])
def test_small_oscillation_in_line_is_2U_across_is_U(u):
    """In line with the current the coefficient is 2|U|, across it |U| (not 2|U|)."""
    cy, cz, _, _ = harmonic_coefficients(0.8, 0.0, u, 1j * u)
    assert cy == pytest.approx(2 * 0.8, rel=1e-4)
    assert cz == pytest.approx(0.8, rel=1e-4)


def test_mean_increment_of_an_in_line_oscillation_below_the_current_speed():
    """|u| < V in line: f = -(V + u)^2, so <f> - f(V) = -<u^2> = -a^2/2 (no flow reversal)."""
    _, _, my, _ = harmonic_coefficients(1.0, 0.0, 0.4, 0.0)
    assert my == pytest.approx(-0.4**2 / 2, rel=1e-9)


def test_gaussian_in_line_is_borgman_and_across_tends_to_U():
    s, v = 0.3, 0.5
    gy, _ = gaussian_coefficients(v, 0.0, s, 1e-9, n=60)
    borgman = 2 * (s * math.sqrt(2 / math.pi) * math.exp(-v**2 / (2 * s**2)) + v * erf(v / (s * math.sqrt(2))))
    assert gy == pytest.approx(borgman, rel=1e-3)
    _, gz = gaussian_coefficients(v, 0.0, 1e-6, 1e-6)
    assert gz == pytest.approx(v, rel=1e-6)


def test_zero_current_equals_todays_rao_exactly():
    case = scheme_a(heading=2.5)
    a = rao_in_current(case, W, amplitude=1.0 * FT, current_speed=0.0)
    b = rao(case, omega=W, cda=1.0 * FT)
    for m in ("surge", "sway", "pitch", "yaw", "tension"):
        np.testing.assert_array_equal(getattr(a, m), getattr(b, m)[0], err_msg=m)
    assert np.all(a.mean_force == 0) and np.all(a.mean_tension == 0)


def test_lateral_current_damps_the_beam_sea_sway_and_pushes_the_body():
    """Beam seas on a beam current (0.3 m/s): the sway damping grows from 8/(3 pi) |u| to about 2|U| in line,
    so the sway near its resonance falls; the mean drag increment pushes the body downstream (against
    -V, i.e. with the current) and the fixed point converges at every frequency."""
    case = scheme_a(heading=math.pi / 2)
    r = rao_in_current(case, W, amplitude=1.0 * FT, current_speed=0.3, current_direction=math.pi / 2)
    r0 = rao(case, omega=W, cda=1.0 * FT)
    assert np.all(r.converged)
    ratio = np.abs(r.sway) / np.abs(r0.sway[0])
    assert ratio[0] < 0.6 and np.all(ratio < 1.0)
    assert np.all(r.mean_force[:, 1] > 0)  # +y: the current flows towards +y
    assert np.all(r.mean_offset[:, 1] > 0)


def test_bad_inputs_are_refused():
    with pytest.raises(ParameterError, match="^current_speed"):
        rao_in_current(scheme_a(), W, amplitude=0.3, current_speed=-1.0)
    with pytest.raises(ParameterError, match="^amplitude"):
        rao_in_current(scheme_a(), W, amplitude=0.0, current_speed=0.3)


def test_head_seas_on_a_cross_current_against_the_time_domain():
    """Named case 'across': head seas (1 ft, 0.33 rad/s, the pitch resonance) on a 0.3 m/s current across the
    body, the time-domain model with quadratic strip drag and the current (Table 4/5 loads off, the strip
    drag's increment only: the model linearised here).  First harmonics over the last 20 of 60 periods.
    Measured: surge 1.014, pitch 1.008, tension 0.999 (time / frequency domain); the zero-current RAO's
    pitch is 5.0 times the current-linearised one (the cross current damps the resonance)."""
    from moored_body.time_domain import TimeDomainSettings, WaveField, simulate

    case = scheme_a()
    a, w, u = 1.0 * FT, 0.33, 0.3
    period = 2 * math.pi / w
    ts = simulate(case, WaveField(kind="regular", amplitude=a, omega=w),
                  TimeDomainSettings(damping="quadratic", current_loads=False), duration=60 * period,
                  dt=period / 40, current_speed=u, current_direction=math.pi / 2)
    fd = rao_in_current(case, np.array([w]), amplitude=a, current_speed=u, current_direction=math.pi / 2)
    sel = ts.t >= 40 * period
    for m in ("surge", "pitch", "tension"):
        h1 = abs(2 * np.mean(ts[m][sel] * np.exp(1j * w * ts.t[sel])))
        assert h1 == pytest.approx(abs(getattr(fd, m)[0]) * a, rel=0.05), m
    zero = rao(case, omega=np.array([w]), cda=1.0 * FT)
    assert abs(zero.pitch[0, 0]) > 4 * abs(fd.pitch[0])


def test_cli_table_of_zero_current_against_current_linearised(capsys):
    """``moored-body rao --current-speed``: the reproduce-style table of where the zero-current RAOs go wrong."""
    import json

    from moored_body.cli import main
    assert main(["rao", "--units", "us", "--omega", "0.325", "1.0", "--current-speed", "0.6", "--current-direction",
                 "90", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["units"]["ratio_zero_to_current"]["pitch"] == "1"
    assert d["current_speed"] == pytest.approx(0.6 * 1852 / 3600)
    assert d["ratio_zero_to_current"]["pitch"][0] > 3  # at the pitch resonance the report's RAO is 5 times too big
    assert d["ratio_zero_to_current"]["pitch"][1] == pytest.approx(1.0, abs=0.05)  # away from it, close
    assert main(["rao", "--current-direction", "1"]) == 2
    assert "--current-direction: allowed only with --current-speed" in capsys.readouterr().err


def test_irregular_sea_on_a_current():
    """Gaussian linearisation per strip: zero current is ``seaway.significant(damping="stochastic")``
    exactly; a head current (no cross-flow at rest) stays within 0.3 % of it (strip against modal
    linearisation); a 0.3 m/s cross current damps the pitch (measured 0.915 and 0.771 of the zero-current
    significant pitch at h_1/3 = 10 and 20 ft) and pushes the body downstream."""
    from moored_body.frequency.current_rao import gaussian_mean_increment, significant_in_current
    from moored_body.frequency.seaway import significant

    case = scheme_a()
    hs = np.array([10.0, 20.0]) * FT
    ref = significant(case, hs, damping="stochastic")
    zero = significant_in_current(case, hs, current_speed=0.0)
    np.testing.assert_array_equal(zero.significant["pitch"], ref.significant["pitch"][0, 0])
    head = significant_in_current(case, hs, current_speed=0.3, current_direction=math.pi)
    cross = significant_in_current(case, hs, current_speed=0.3, current_direction=math.pi / 2)
    assert np.all(head.converged) and np.all(cross.converged)
    for m in ("surge", "pitch", "tension"):
        np.testing.assert_allclose(head.significant[m], ref.significant[m][0, 0], rtol=3e-3, err_msg=m)
    ratio = cross.significant["pitch"] / ref.significant["pitch"][0, 0]
    np.testing.assert_allclose(ratio, [0.915, 0.771], atol=0.01)
    assert np.all(cross.mean_force[:, 1] > 0)
    my, _ = gaussian_mean_increment(1.0, 0.0, 0.2, 1e-9)
    assert my == pytest.approx(-0.2**2, rel=1e-6)  # in line, no reversal: -(V + u)^2 -> -sigma^2
