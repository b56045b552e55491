"""RAOs in a steady current with the strip drag linearised about the current (issue 11, part 4): the
linearisation's limits and the zero-current identity."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st_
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


#: named cases of head seas on a 0.3 m/s current: (direction of the current, rad; time / frequency domain
#: first harmonics measured over periods 40-60, surge, pitch, tension)
NAMED = {"along": (math.pi, (1.016, 0.999, 0.990)), "across": (math.pi / 2, (1.014, 1.007, 0.999)),
         "oblique": (0.75 * math.pi, (1.014, 1.004, 1.000))}


@pytest.mark.parametrize("name", sorted(NAMED))
def test_named_cases_against_the_time_domain(name):
    """Named cases 'along' (head current), 'across' and 'oblique' (135 deg): head seas (1 ft, 0.33 rad/s, the
    pitch resonance) on a 0.3 m/s current; the time-domain model with quadratic strip drag and the current
    (Table 4/5 loads off, the strip drag's increment only: the model linearised here).  First harmonics over
    periods 40-60 of 60; the frequency domain linearised about the record's mean yaw (the strip drag gives
    the yaw no restoring: the body turns slowly, 1.4 deg across and 4.3 deg oblique in that window).

    Measured (time / frequency domain), surge, pitch, tension: along 1.016, 0.999, 0.990 (before the
    attitude's cross-flow ``U sin xi5`` was in the linearisation: pitch 0.973, tension 1.093); across 1.014,
    1.007, 0.999; oblique 1.014, 1.004, 1.000 (without the mean yaw: pitch 1.086).  The surge's 1.5 % is
    the undamped surge transient of the start (X_uu = 0), the same in every case.  Each ratio is also pinned
    at its measured value within 0.01 (a regression check; the 5 % is the issue's bound)."""
    from moored_body.time_domain import TimeDomainSettings, WaveField, simulate

    case = scheme_a()
    direction, measured = NAMED[name]
    a, w, u = 1.0 * FT, 0.33, 0.3
    period = 2 * math.pi / w
    ts = simulate(case, WaveField(kind="regular", amplitude=a, omega=w),
                  TimeDomainSettings(damping="quadratic", current_loads=False), duration=60 * period,
                  dt=period / 40, current_speed=u, current_direction=direction)
    sel = ts.t >= 40 * period
    yaw = float(np.mean(ts["yaw"][sel]))
    fd = rao_in_current(case, np.array([w]), amplitude=a, current_speed=u, current_direction=direction,
                        mean_yaw=yaw)
    assert fd.converged.all()
    for m, want in zip(("surge", "pitch", "tension"), measured):
        h1 = abs(2 * np.mean(ts[m][sel] * np.exp(1j * w * ts.t[sel])))
        ratio = h1 / (abs(getattr(fd, m)[0]) * a)
        assert ratio == pytest.approx(1.0, abs=0.05), f"{name} {m}: time / frequency domain = {ratio:.4f}"
        assert ratio == pytest.approx(want, abs=0.01), f"{name} {m}: time / frequency domain = {ratio:.4f}"
    if name == "across":
        zero = rao(case, omega=np.array([w]), cda=1.0 * FT)
        assert abs(zero.pitch[0, 0]) > 4 * abs(fd.pitch[0])  # the cross current damps the resonance
    if name == "along":  # the attitude's cross-flow is what the zero-current model and the old one lacked
        assert abs(yaw) == 0.0


def test_first_harmonic_is_the_harmonic_balance_and_the_attitude_enters_as_a_relative_velocity():
    """1-D: the complex first harmonic of -|v| v is -c a with App. B's / the in-line coefficients; a mean yaw
    is the current turned relative to the body (the same numbers)."""
    from moored_body.frequency.current_rao import first_harmonic

    fy, fz, my, _ = first_harmonic(0.0, 0.0, 0.3j, 0.0)
    assert fy == pytest.approx(-8 / (3 * math.pi) * 0.3 * 0.3j, rel=1e-6) and fz == 0
    fy, _, _, _ = first_harmonic(0.8, 0.0, 1e-3, 0.0)
    assert fy == pytest.approx(-2 * 0.8 * 1e-3, rel=1e-4)
    case = scheme_a()
    a = rao_in_current(case, W[:6], amplitude=0.3, current_speed=0.3, current_direction=2.0, mean_yaw=0.2)
    b = rao_in_current(case, W[:6], amplitude=0.3, current_speed=0.3, current_direction=1.8)
    for m in ("surge", "pitch", "tension"):
        np.testing.assert_allclose(getattr(a, m), getattr(b, m), rtol=1e-9, err_msg=m)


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
    exactly.  Measured, against it, at h_1/3 = 10 and 20 ft on 0.3 m/s: a cross current damps the pitch
    (0.915, 0.771); an oblique one (135 deg) less (0.954, 0.855); a head current raises it slightly (1.007,
    1.030: the attitude's cross-flow ``U sin xi5`` on every strip, a lift-like heave force whose moment about
    O is destabilising, outweighs its damping).  Across and oblique the mean drag increment pushes the body
    downstream and turns it (a negative mean yaw moment: the time domain's body turns the same way, towards
    the current, tests/test_current_rao.py::test_irregular_named_cases_against_the_time_domain)."""
    from moored_body.frequency.current_rao import gaussian_mean_increment, significant_in_current
    from moored_body.frequency.seaway import significant

    case = scheme_a()
    hs = np.array([10.0, 20.0]) * FT
    ref = significant(case, hs, damping="stochastic")
    zero = significant_in_current(case, hs, current_speed=0.0)
    np.testing.assert_array_equal(zero.significant["pitch"], ref.significant["pitch"][0, 0])
    for d, want in ((math.pi, [1.007, 1.030]), (math.pi / 2, [0.915, 0.771]), (0.75 * math.pi, [0.954, 0.855])):
        cur = significant_in_current(case, hs, current_speed=0.3, current_direction=d)
        assert np.all(cur.converged), d
        ratio = cur.significant["pitch"] / ref.significant["pitch"][0, 0]
        np.testing.assert_allclose(ratio, want, atol=0.005, err_msg=f"direction {d}")
        np.testing.assert_allclose(cur.significant["surge"], ref.significant["surge"][0, 0], rtol=2e-3)
        if d != math.pi:
            assert np.all(cur.mean_force[:, 1] > 0) and np.all(cur.mean_force[:, 4] < 0), cur.mean_force
        else:
            np.testing.assert_array_equal(cur.mean_force[:, [1, 4]], 0.0)
    my, _ = gaussian_mean_increment(1.0, 0.0, 0.2, 1e-9)
    assert my == pytest.approx(-0.2**2, rel=1e-6)  # in line, no reversal: -(V + u)^2 -> -sigma^2


@pytest.mark.parametrize("name", sorted(NAMED))
def test_irregular_named_cases_against_the_time_domain(name):
    """Significant values ``2 sigma`` of a 3 h quadratic-drag record (h_1/3 = 20 ft, 200 components, seed 7,
    0.25-1.4 rad/s; Table 4/5 loads off) on a 0.3 m/s current, after a 1800 s start, against
    ``significant_in_current`` linearised about the record's mean yaw.

    In irregular seas the mean yaw moment of the drag turns the body into the current within minutes
    (nothing restrains the yaw in this model): across and oblique the record's body lies along the current
    (mean yaw -90 and -45 deg, the current then from ahead), so those two cases check the linearisation at
    the turned attitude, the same relative flow as 'along'; at rest heading the frequency domain would be
    off by 36 % (across) and 23 % (oblique) in pitch.  Measured (time / frequency domain): surge 1.001,
    pitch 1.018, tension 0.986 in all three; the standard error of the record's ``2 sigma`` (12 batches) is
    1.1-1.4 %.  Pinned at those values within 0.01, and within the issue's 5 %."""
    from moored_body.frequency.current_rao import significant_in_current
    from moored_body.time_domain import TimeDomainSettings, WaveField, simulate

    case = scheme_a()
    direction, _ = NAMED[name]
    hs, u, start = 20.0 * FT, 0.3, 1800.0
    wf = WaveField(kind="irregular", hs=hs, n_components=200, seed=7, omega_min=0.25, omega_max=1.4)
    ts = simulate(case, wf, TimeDomainSettings(ramp_time=300.0, max_step=0.1, current_loads=False),
                  duration=start + 3 * 3600.0, dt=0.1, record_every=5, current_speed=u, current_direction=direction)
    sel = ts.t > start
    yaw = float(np.mean(ts["yaw"][sel]))
    assert direction - yaw == pytest.approx(math.pi, abs=0.01), f"{name}: the body lies along the current"
    fd = significant_in_current(case, [hs], current_speed=u, current_direction=direction, mean_yaw=yaw,
                                omega=np.linspace(0.25, 1.4, 400))
    assert fd.converged.all()
    for m, key, want in (("surge", "surge", 1.001), ("pitch", "pitch", 1.018), ("tension", "tension_oscillatory",
                                                                               0.986)):
        x = ts[key][sel]
        ratio = 2 * np.std(x) / float(fd.significant[m][0])
        assert ratio == pytest.approx(1.0, abs=0.05), f"{name} {m}: time / frequency domain = {ratio:.4f}"
        assert ratio == pytest.approx(want, abs=0.01), f"{name} {m}: time / frequency domain = {ratio:.4f}"


@settings(max_examples=50, deadline=None)
@given(v=st_.floats(min_value=0.05, max_value=2.0), frac=st_.floats(min_value=0.0, max_value=0.99),
       phase=st_.floats(min_value=0.0, max_value=2 * math.pi))
def test_first_harmonic_in_line_without_reversal_is_exact(v, frac, phase):
    """In line and below the current (no flow reversal) -|v| v = -(V + x)^2 = -V^2 - 2 V x - x^2: the first
    harmonic is exactly -2 V a (x^2 has none) and the mean -V^2 - |a|^2/2, at any phase of ``a``."""
    from moored_body.frequency.current_rao import first_harmonic

    a = frac * v * complex(math.cos(phase), math.sin(phase))
    fy, fz, my, mz = first_harmonic(v, 0.0, a, 0.0)
    assert abs(fy - (-2 * v * a)) <= 1e-12 * max(v * v, 1e-300) and abs(fz) <= 1e-15
    assert my == pytest.approx(-v * v - abs(a) ** 2 / 2, rel=1e-12)


def test_along_with_the_current_loads_against_the_time_domain_default():
    """Head seas on a 0.3 m/s head current with the current's Table 4 and Table 5 loads too (the time-domain
    model's default, ``current_loads=True``): 1 ft at 0.33 rad/s (the pitch resonance), first harmonics over
    periods 40-60.  Measured (time / frequency domain): surge 1.015, pitch 0.999, tension 1.001; the
    strip drag alone against the same record: pitch 0.534, tension 0.643 (Table 5's pitch damping M'_q and
    lift Z'_q and Table 4's Munk moment dominate the pitch in a head current)."""
    from moored_body.current.statics import TABLE_4, TABLE_5
    from moored_body.time_domain import TimeDomainSettings, WaveField, simulate

    case = scheme_a()
    a, w, u = 1.0 * FT, 0.33, 0.3
    period = 2 * math.pi / w
    ts = simulate(case, WaveField(kind="regular", amplitude=a, omega=w), TimeDomainSettings(damping="quadratic"),
                  duration=60 * period, dt=period / 40, current_speed=u, current_direction=math.pi)
    sel = ts.t >= 40 * period
    fd = rao_in_current(case, np.array([w]), amplitude=a, current_speed=u, current_direction=math.pi,
                        current_loads=(TABLE_4, TABLE_5))
    drag = rao_in_current(case, np.array([w]), amplitude=a, current_speed=u, current_direction=math.pi)
    assert fd.converged.all()
    for m, want, want_drag in (("surge", 1.015, 1.018), ("pitch", 0.999, 0.534), ("tension", 1.001, 0.643)):
        h1 = abs(2 * np.mean(ts[m][sel] * np.exp(1j * w * ts.t[sel])))
        ratio = h1 / (abs(getattr(fd, m)[0]) * a)
        assert ratio == pytest.approx(1.0, abs=0.05), f"{m}: time / frequency domain = {ratio:.4f}"
        assert ratio == pytest.approx(want, abs=0.01), f"{m}: time / frequency domain = {ratio:.4f}"
        assert h1 / (abs(getattr(drag, m)[0]) * a) == pytest.approx(want_drag, abs=0.01), m


def test_irregular_head_current_with_the_current_loads_against_the_time_domain_default():
    """The Gaussian linearisation with Table 4/5's loads too (``_loads_gaussian``) against the time domain's
    default model (``current_loads=True``): h_1/3 = 20 ft, 3 h after 1800 s (200 components, seed 7), head
    seas on a 0.3 m/s head current.  Measured (time / frequency domain): surge 1.002, pitch 1.004, tension
    0.990 (standard errors 1.1-1.4 %); the strip drag alone against the same record: pitch 0.877."""
    from moored_body.current.statics import TABLE_4, TABLE_5
    from moored_body.frequency.current_rao import significant_in_current
    from moored_body.time_domain import TimeDomainSettings, WaveField, simulate

    case = scheme_a()
    hs, u, start = 20.0 * FT, 0.3, 1800.0
    wf = WaveField(kind="irregular", hs=hs, n_components=200, seed=7, omega_min=0.25, omega_max=1.4)
    ts = simulate(case, wf, TimeDomainSettings(ramp_time=300.0, max_step=0.1), duration=start + 3 * 3600.0, dt=0.1,
                  record_every=5, current_speed=u, current_direction=math.pi)
    sel = ts.t > start
    grid = np.linspace(0.25, 1.4, 400)
    fd = significant_in_current(case, [hs], current_speed=u, current_direction=math.pi, omega=grid,
                                current_loads=(TABLE_4, TABLE_5))
    drag = significant_in_current(case, [hs], current_speed=u, current_direction=math.pi, omega=grid)
    assert fd.converged.all()
    for m, key, want in (("surge", "surge", 1.002), ("pitch", "pitch", 1.004), ("tension", "tension_oscillatory",
                                                                               0.990)):
        got = 2 * np.std(ts[key][sel])
        ratio = got / float(fd.significant[m][0])
        assert ratio == pytest.approx(1.0, abs=0.05), f"{m}: time / frequency domain = {ratio:.4f}"
        assert ratio == pytest.approx(want, abs=0.01), f"{m}: time / frequency domain = {ratio:.4f}"
    assert 2 * np.std(ts["pitch"][sel]) / float(drag.significant["pitch"][0]) == pytest.approx(0.877, abs=0.01)
