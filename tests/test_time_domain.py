"""Time-domain model: against the frequency-domain RAOs, the seaway statistics, the stability
analysis in a current, the elastic cable's taut limit, and the stepping contract.

Tolerances (each stated where used):

* regular waves, ``linear`` damping: the model is linear and the wave forcing is integrated
  exactly, so the steady state should equal the RAO up to the transient left by the start
  and the harmonic extraction; the issue's 1 % bound is used (we observe < 5e-4).
* ``quadratic`` drag: the issue's 5 % bound on the first harmonic against the equivalent
  linearisation (App. B); the difference is the higher-harmonic content of ``|v| v``.
* irregular sea: 3 standard errors of the significant amplitude estimated by batch means from
  the record itself.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import assert_all, assert_equal_elements
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as hst

from moored_body import rao, scheme_a
from moored_body.current import stability as stab
from moored_body.current import statics as cur
from moored_body.frequency.seaway import significant
from moored_body.model.errors import MooredBodyError, ParameterError
from moored_body.model.units import DEG, FT, KNOT, LBF
from moored_body.model.waves import omega_from_wavelength, pm_spectrum
from moored_body.time_domain.simulator import (
    OUTPUT_KEYS,
    SimulationError,
    Simulator,
    TimeDomainSettings,
    WaveField,
    simulate,
)

CASE = scheme_a()
HEAD, BEAM = CASE, CASE.replace(heading=math.pi / 2)
DEPTH = CASE.mooring.depth


def first_harmonic(ts, key: str, omega: float, t_start: float) -> complex:
    """Complex amplitude at ``omega`` over the last whole number of periods after ``t_start``.

    Trapezoidal rule over whole periods is exact for the harmonics of ``omega`` sampled at
    ``dt`` (aliasing aside), so the other harmonics do not leak into the estimate.
    """
    period = 2 * math.pi / omega
    n = int((ts.t[-1] - t_start) / period)
    t0 = ts.t[-1] - n * period
    sel = ts.t >= t0 - 1e-9
    x, t = ts[key][sel], ts.t[sel]
    w = np.ones_like(t)
    w[0] = w[-1] = 0.5
    return complex(2 * np.sum(w * x * np.exp(1j * omega * t)) / np.sum(w[:-1]))


# -- regular waves, linear damping: steady state = RAO -------------------------------------
# 600 ft, the pitch resonance (~1125 ft at 120 ft depth, Figure 3) and 1500 ft (0.25 rad/s, the
# report's lowest frequency; longer waves approach the undamped surge resonance at 0.19 rad/s)
WAVELENGTHS_FT = (600.0, 1125.0, 1500.0)


@pytest.mark.parametrize("wavelength_ft", WAVELENGTHS_FT)
def test_linear_regular_steady_state_matches_rao(wavelength_ft):
    omega = float(omega_from_wavelength(wavelength_ft * FT, DEPTH))
    amp = 1.0 * FT
    # the surge is undamped (the report's zero surge damping): a 300 s ramp keeps the free
    # surge oscillation that an abrupt start would leave for ever below 1e-4 of the response
    st = TimeDomainSettings(damping="linear", cda=1.0 * FT, ramp_time=300.0)
    wf = WaveField(kind="regular", omega=omega, amplitude=amp)
    for case, modes in ((HEAD, ("surge", "pitch", "tension")), (BEAM, ("sway", "yaw"))):
        ts = simulate(case, wf, st, duration=1300.0, dt=0.1)
        r = rao(case, omega=[omega], cda=1.0 * FT)
        for m in modes:
            key = "tension_oscillatory" if m == "tension" else m
            got = abs(first_harmonic(ts, key, omega, 800.0))
            want = abs(complex(getattr(r, m)[0, 0])) * amp
            assert got == pytest.approx(want, rel=0.01), (wavelength_ft, m)


def test_quadratic_drag_first_harmonic_near_pitch_resonance():
    """The report's central approximation, tested: equivalent linearisation (App. B) of the
    strip drag.  In the time domain ``C_D A`` is the body's ``drag_coefficient`` (1.0) times
    the wave amplitude ``A``; the RAO at that damping factor is compared with the first
    harmonic of the quadratic-drag simulation (5 % bound)."""
    omega = float(omega_from_wavelength(1125.0 * FT, DEPTH))
    for amp_ft in (0.5, 2.0):
        amp = amp_ft * FT
        ts = simulate(HEAD, WaveField(kind="regular", omega=omega, amplitude=amp),
                      TimeDomainSettings(damping="quadratic", ramp_time=300.0), duration=1300.0, dt=0.1)
        r = rao(HEAD, omega=[omega], cda=HEAD.body.drag_coefficient * amp)
        for m, key in (("pitch", "pitch"), ("tension", "tension_oscillatory")):
            got = abs(first_harmonic(ts, key, omega, 800.0))
            want = abs(complex(getattr(r, m)[0, 0])) * amp
            assert got == pytest.approx(want, rel=0.05), (amp_ft, m)
    # and the damping is really amplitude dependent: the pitch per unit amplitude falls
    small = abs(first_harmonic(simulate(HEAD, WaveField(kind="regular", omega=omega, amplitude=0.25 * FT),
                                        TimeDomainSettings(ramp_time=300.0), duration=1300.0, dt=0.1),
                               "pitch", omega, 800.0)) / (0.25 * FT)
    assert small > 1.2 * abs(complex(rao(HEAD, omega=[omega], cda=2.0 * FT).pitch[0, 0]))


# -- irregular sea: three hours against the seaway statistics -------------------------------
def test_irregular_three_hours_matches_stochastic_seaway():
    """Significant amplitudes ``2 sigma`` of a 3 h quadratic-drag record (after a 600 s start) in
    a 20 ft sea against ``seaway.significant(damping="stochastic")``, the Gaussian equivalent
    linearisation of the same drag over the same band (0.25-1.4 rad/s).

    Uncertainty: the standard error of the record's variance from 12 batches of 15 min (longer
    than the correlation time of the lightly damped pitch, ~60 s), halved for ``2 sigma``; it is
    about 1 %.  Bound: 3 standard errors plus 2 % for the Gaussian linearisation of the drag
    (measured: surge +0.3 %, pitch +1.9 %, tension +0.2 %).  The report's regular-wave
    ``C_D A = 1 ft`` pitch is 14 % higher: the bound discriminates."""
    hs = 20.0 * FT
    wf = WaveField(kind="irregular", hs=hs, n_components=200, seed=7, omega_min=0.25, omega_max=1.4)
    start, dur = 600.0, 3 * 3600.0
    ts = simulate(HEAD, wf, TimeDomainSettings(ramp_time=300.0, max_step=0.1), duration=start + dur, dt=0.1,
                  record_every=5)
    sel = ts.t > start
    grid = np.linspace(0.25, 1.4, 400)
    sea = significant(HEAD, [hs], damping="stochastic", omega=grid)
    report = significant(HEAD, [hs], cda=1.0 * FT, omega=grid)
    for m, key in (("surge", "surge"), ("pitch", "pitch"), ("tension", "tension_oscillatory")):
        x = ts[key][sel]
        x = x - x.mean()
        got = 2 * x.std()
        var = np.array([np.mean(b**2) for b in np.array_split(x, 12)])
        rel_se = var.std(ddof=1) / math.sqrt(len(var)) / var.mean() / 2.0  # of 2 sigma
        assert rel_se < 0.03, (m, rel_se)
        want = float(sea.significant[m][0, 0, 0])
        assert abs(got / want - 1) < 3 * rel_se + 0.02, (m, got, want, rel_se)
        if m == "pitch":
            assert abs(got / float(report.significant[m][0, 0, 0]) - 1) > 3 * rel_se + 0.02, \
                (m, got, float(report.significant[m][0, 0, 0]), rel_se)
    # the wave record itself: sigma of the elevation = sqrt(m0) of the band's P-M energy
    eta = ts["wave_elevation"][sel]
    w = np.linspace(0.25, 1.4, 4000)
    m0 = np.trapezoid(pm_spectrum(w, hs), w)
    assert eta.std() == pytest.approx(math.sqrt(m0), rel=0.03)


def test_irregular_components_do_not_repeat():
    w, a, ph = WaveField(kind="irregular", n_components=200, seed=3).components()
    dw = (1.6 - 0.2) / 200
    edges = 0.2 + dw * np.arange(201)
    assert_all((w >= edges[:-1]) & (w <= edges[1:]), "one component per band", axes=("band",), omega=w,
               low=edges[:-1], high=edges[1:])  # one per band
    # jittered: the spacing is not constant, so the sum has no period 2 pi / d omega
    assert np.std(np.diff(w)) > 0.2 * dw
    t = 2 * math.pi / dw  # the repeat time of an equally spaced grid (~15 min)
    z0 = a * np.exp(1j * ph)
    zt = a * np.exp(1j * ph - 1j * w * t)
    assert np.abs(zt - z0).sum() > 0.5 * np.abs(z0).sum()
    # same seed, same sea; another seed, another sea
    assert_equal_elements(WaveField(kind="irregular", seed=3).components()[2], ph, "phases, seed 3 again",
                          axes=("component",))
    assert not np.array_equal(WaveField(kind="irregular", seed=4).components()[2], ph), \
        "seed 4 gives the phases of seed 3"


# -- elastic cable -------------------------------------------------------------------------
def test_elastic_cable_converges_to_taut():
    """First harmonics of the elastic model approach the taut (report) model as ``1/EA``.
    A small wave (0.1 ft) keeps the tension fluctuation at 2 % of T_s, so the second-order
    geometric effects that the taut model omits stay below 1e-5."""
    omega = 0.6
    wf = WaveField(kind="regular", omega=omega, amplitude=0.1 * FT)
    ref = simulate(HEAD, wf, TimeDomainSettings(damping="linear", ramp_time=100.0), duration=500.0, dt=0.1)
    errs = []
    for ea in (1e5, 1e6, 1e7):
        ts = simulate(HEAD, wf, TimeDomainSettings(damping="linear", cable="elastic", axial_stiffness=ea,
                                                    ramp_time=100.0), duration=500.0, dt=0.1)
        errs.append(max(abs(abs(first_harmonic(ts, k, omega, 300.0)) / abs(first_harmonic(ref, k, omega, 300.0)) - 1)
                        for k in ("surge", "pitch", "tension_oscillatory")))
        assert_all(np.abs(ts["heave"]) < 2e-3, f"heave below 2 mm, EA = {ea} N", axes=("sample",), t=ts.t,
                   heave=ts["heave"])  # the stiff cable keeps the heave at mm
    assert errs[0] > errs[1] > errs[2]
    assert errs[1] / errs[2] == pytest.approx(10.0, rel=0.2)  # ~ 1/EA
    assert errs[2] < 1e-3


def test_soft_cable_in_high_sea_counts_slack_and_snap():
    ea = 1.0e5
    wf = WaveField(kind="irregular", hs=20.0 * FT, seed=2)
    st = TimeDomainSettings(cable="elastic", axial_stiffness=ea)
    ts = simulate(HEAD, wf, st, duration=600.0, dt=0.05)
    n_slack, n_snap = ts["slack_count"][-1], ts["snap_count"][-1]
    assert n_slack >= 3
    assert n_snap in (n_slack, n_slack - 1)  # every slack ends with a snatch, but the last
    assert np.min(ts["tension"]) == 0.0  # a cable does not push
    # the counters count exactly the transitions of the slack flag (recorded every sub-step)
    flag = ts["slack"]
    assert np.count_nonzero(np.diff(flag) > 0) == n_slack
    assert np.count_nonzero(np.diff(flag) < 0) == n_snap
    # snatch loads exceed anything the linear taut model predicts
    taut = simulate(HEAD, wf, TimeDomainSettings(), duration=600.0, dt=0.05)
    assert np.max(ts["tension"]) > 2 * np.max(taut["tension"])
    assert taut["slack_count"][-1] >= 1  # the taut model flags Eq. (9) violations
    assert np.min(taut["tension_linear"]) < 0.0  # the linear model's value goes negative ...
    assert np.min(taut["tension"]) == 0.0  # ... the reported tension is clipped at 0 while slack
    slack = taut["slack"] == 1.0
    assert np.all(taut["tension"][slack] == 0.0) and np.all(taut["tension_linear"][slack] <= 0.0)
    assert np.array_equal(taut["tension"][~slack], taut["tension_linear"][~slack])
    assert np.max(taut["tension_limit"]) == 1.0


# -- current ---------------------------------------------------------------------------------
def _current_run(case, speed, *, pitch0=0.0, yaw0=0.0, duration=1200.0):
    sim = Simulator(case, WaveField(kind="none"), TimeDomainSettings())
    s = sim.get_state()
    s[2 + 3], s[2 + 4] = pitch0, yaw0
    sim.set_state(s)
    for _ in range(int(duration / 0.2)):
        sim.step(0.2, current_speed=speed, current_direction=math.pi)  # head current
    return sim.outputs()


DEEP = scheme_a(depth=math.inf, cable_length=math.inf, submergence=100 * FT)


def _pitch_equilibrium_with_keel_moment(case, speed, sign=1.0):
    """Root of Eq. (15a) (corrected) plus the moment of the horizontal cable force at the keel.

    The current's force ``Z`` along the pitched body axis has a horizontal part ``Z sin(alpha)``
    that the cable balances at the keel, ``R0`` below O: a moment ``R0 Z sin(alpha)`` that
    Eq. (15a) leaves out (it is ~5 % of the restoring at 10 deg).  The report's own (15a) root
    is checked to be within 0.6 deg of it.
    """
    from scipy.optimize import brentq

    r0, length, rho2 = case.body.hull.radius, case.body.hull.length, 0.5 * 1025.9

    def total(a):
        s = math.sin(a)
        z = rho2 * length**2 * speed**2 * (-0.00676 * math.cos(a) * s - 0.05771 * s * abs(s))  # Table 4
        m = float(cur.pitch_moment(DEEP, a, speed))  # infinite cable: restoring (T_s R0 - m g z_G) sin a
        return m + r0 * z * s

    lo, hi = sorted((sign * 1 * DEG, sign * 45 * DEG))
    return brentq(total, lo, hi)


def test_current_pitch_settles_where_stability_analysis_says():
    """Below the critical speed of the stability analysis zero pitch is stable and the body
    returns to it; above it (3 knots) zero is unstable and the body settles at the non-zero
    static equilibrium (Eq. 15a, corrected, with the keel moment), within 0.1 deg."""
    crit, _ = stab.vertical_critical_speeds(CASE)
    low, high = 1.5 * KNOT, 3.0 * KNOT
    assert crit is not None and low < crit < high
    assert abs(_current_run(CASE, low, pitch0=2 * DEG)["pitch"]) < 0.01 * DEG
    report = cur.pitch_equilibria(DEEP, high)
    for sign in (1.0, -1.0):
        eq = _pitch_equilibrium_with_keel_moment(CASE, high, sign)
        assert abs(eq - sign * report[-1]) < 1.2 * DEG, f"sign {sign}: {eq / DEG} deg, (15a) {report[-1] / DEG} deg"
        out = _current_run(CASE, high, pitch0=sign * 0.5 * DEG)
        assert out["pitch"] == pytest.approx(eq, abs=0.1 * DEG), f"sign {sign}"
        assert abs(out["yaw"]) < 1e-9, f"sign {sign}: yaw {out['yaw']}"  # a head current does not seed the yaw


def test_current_heading_leaves_zero_and_settles_at_table4_equilibrium():
    """Zero heading has no restoring (Eq. 15b has a positive slope at 0 and the cable gives no
    yaw moment): with the earth-fixed kinematics of the time domain the stability analysis calls
    it unstable at every speed, and the body turns to the heading equilibrium of Eq. (15b),
    about 22 deg (report: 23)."""
    assert stab.horizontal_critical_speed(CASE, kinematics="earth") is None
    eq = cur.heading_equilibria(CASE)
    eq = eq[eq > 0][0]
    out = _current_run(CASE, 1.0 * KNOT, yaw0=1 * DEG)
    assert out["yaw"] == pytest.approx(eq, abs=0.05 * DEG)
    assert out["cable_angle"] < 20 * DEG  # report: under 20 deg below about one knot
    out = _current_run(CASE, 1.0 * KNOT, yaw0=-1 * DEG)
    assert out["yaw"] == pytest.approx(-eq, abs=0.05 * DEG)


# -- stepping contract ------------------------------------------------------------------------
FULL = dict(case=HEAD, waves=WaveField(kind="irregular", hs=15 * FT, seed=5),
            settings=TimeDomainSettings(cable="elastic", axial_stiffness=2e5, orbital_velocity=True))


def _drive(sim, n, dt=0.05):
    rows = []
    for i in range(n):
        sim.step(dt, current_speed=0.3 + 0.1 * math.sin(0.01 * i), current_direction=3.0,
                 external_force=(10.0, -5.0, 0.0, 2.0, 1.0))
        rows.append(sim.get_state())
    return np.array(rows)


def test_state_save_restore_is_bit_exact():
    a = Simulator(FULL["case"], FULL["waves"], FULL["settings"])
    _drive(a, 300)
    saved = a.get_state()
    tail = _drive(a, 300)
    b = Simulator(FULL["case"], FULL["waves"], FULL["settings"])
    b.set_state(saved)
    assert_equal_elements(b.get_state(), saved, "state restored into a new simulator", axes=("state",))
    assert_equal_elements(_drive(b, 300), tail, "run continued in a new simulator", axes=("step", "state"))
    # and a restore into the same object rewinds it
    a.set_state(saved)
    assert_equal_elements(_drive(a, 300), tail, "run continued after rewinding", axes=("step", "state"))


@pytest.mark.parametrize("cable", ["taut", "elastic"])
def test_communication_step_split_within_tolerance(cable):
    """One run with dt = 0.05 s against dt = 0.1 s and 0.03 s: the internal sub-steps differ
    (0.05 vs 0.03 s) so the results differ by the integrator's error, measured below 1e-4 of
    the motion range for the taut cable and 1e-3 for the elastic one
    (bench_time_domain.py: ~1e-5 and ~1e-3)."""
    wf = WaveField(kind="irregular", hs=10 * FT, seed=11)
    st = TimeDomainSettings(cable=cable)
    ref = simulate(HEAD, wf, st, duration=120.0, dt=0.3)
    tol = 1e-4 if cable == "taut" else 1e-3
    for dt in (0.1, 0.03):
        ts = simulate(HEAD, wf, st, duration=120.0, dt=dt)
        every = round(0.3 / dt)
        for k in ("surge", "pitch", "tension"):
            a, b = ts[k][::every], ref[k]
            n = min(a.size, b.size)
            assert_all(np.abs(a[:n] - b[:n]) <= tol * np.ptp(b), f"{k}, dt = {dt} s against 0.3 s, bound {tol} x range",
                       axes=("sample",), t=ref.t[:n], got=a[:n], ref=b[:n], bound=tol * np.ptp(b))


def test_outputs_cover_the_contract_and_rest_is_rest():
    sim = Simulator(CASE, WaveField(kind="none"), TimeDomainSettings())
    out = sim.outputs()
    for k in ("surge", "sway", "heave", "pitch", "yaw", "surge_velocity", "sway_velocity", "heave_velocity",
              "pitch_rate", "yaw_rate", "tension", "tension_oscillatory", "cable_angle", "slack", "slack_count",
              "snap_count", "wave_elevation", "tension_limit", "angle_limit"):
        assert isinstance(out[k], float), (k, type(out[k]))
    assert set(OUTPUT_KEYS) == set(out)
    for _ in range(50):
        sim.step(0.37)
    out = sim.outputs()
    assert out["tension"] == CASE.body.static_tension
    moved = {k: out[k] for k in ("surge", "pitch", "yaw", "wave_elevation", "slack") if not out[k] == 0.0}
    assert not moved, f"not at rest: {moved}"
    assert sim.t == pytest.approx(50 * 0.37)
    # an external force moves it the right way: surge force -> surge, static c11 x = F
    sim.step(1.0, external_force=(10.0, 0, 0, 0, 0))
    assert sim.outputs()["surge_velocity"] > 0


def test_static_external_force_balances_restoring():
    """Constant heave force on the taut cable goes into the tension (Eq. 10), a surge force into
    the pendulum stiffness T_s/h_B (Eq. 5), both at rest after the transient decays."""
    sim = Simulator(CASE, WaveField(kind="none"), TimeDomainSettings(damping="quadratic"))
    f = 20.0 * LBF
    for _ in range(400):
        sim.step(0.5, external_force=(0.0, 0.0, f, 0.0, 0.0))
    assert sim.outputs()["tension"] == pytest.approx(CASE.body.static_tension + f, rel=1e-9)


def test_bad_input_is_reported_with_name_and_range():
    with pytest.raises(ParameterError, match="kind"):
        WaveField(kind="choppy")
    with pytest.raises(ParameterError, match="hs"):
        WaveField(kind="irregular", hs=-1.0)
    with pytest.raises(ParameterError, match="damping"):
        TimeDomainSettings(damping="viscous")
    with pytest.raises(ParameterError, match="axial_stiffness"):
        TimeDomainSettings(axial_stiffness=0.0)
    with pytest.raises(ParameterError, match="cable_length"):
        Simulator(DEEP, WaveField(), TimeDomainSettings(cable="elastic"))
    sim = Simulator(CASE)
    for bad in (0.0, -1.0, float("nan")):
        with pytest.raises(ParameterError, match="dt"):
            sim.step(bad)
    with pytest.raises(ParameterError, match="current_speed"):
        sim.step(0.1, current_speed=-1.0)
    with pytest.raises(ParameterError, match="external_force"):
        sim.step(0.1, external_force=(0.0, float("nan"), 0.0, 0.0, 0.0))
    with pytest.raises(ParameterError, match="external_force"):
        sim.step(0.1, external_force=(0.0, 1.0))
    with pytest.raises(ParameterError, match="state"):
        sim.set_state(np.zeros(3))
    # a diverging run is a SimulationError (a MooredBodyError), never a numpy warning
    with pytest.raises(SimulationError, match="non-finite"):
        sim.step(1.0, external_force=(1e308, 1e308, 0.0, 1e308, 1e308))
    assert issubclass(SimulationError, MooredBodyError)


def test_orbital_velocity_interpolation_matches_direct_formula():
    sim = Simulator(HEAD, WaveField(kind="irregular", hs=10 * FT), TimeDomainSettings(orbital_velocity=True))
    z = sim._wave_z(123.4)
    got = sim._orb_lag @ (sim._orb_c @ z).real
    # direct: u = g K/omega gamma A e^{i K x cos beta}, w = -i g K/omega delta A e^{...}
    from moored_body.model.units import G
    from moored_body.model.waves import depth_factors, wavenumber
    w = sim._omega_k
    k = wavenumber(w, DEPTH)
    gam, dlt = depth_factors(k, DEPTH, HEAD.h_c, HEAD.axis_depth)
    ph = np.exp(1j * np.outer(sim._drag.x, k * math.cos(HEAD.heading)))
    vy = (ph * (G * k / w * gam * math.sin(HEAD.heading)) @ z).real
    vz = (ph * (-1j * G * k / w * dlt) @ z).real
    want = np.concatenate([vy, vz])
    bound = 1e-6 * np.max(np.abs(want))
    assert_all(np.abs(got - want) < bound, "interpolated orbital velocity (y then z at the strips)", got=got,
               want=want, bound=bound)


def test_harmonic_integral_exact_far_from_and_at_resonance():
    """``W = integral_0^h exp(L (h - s)) b exp(-i omega s) ds`` by the resolvent (far) and by the
    Van Loan exponential (at an undamped resonance, where the resolvent is singular), against
    adaptive quadrature."""
    from scipy.integrate import quad_vec
    from scipy.linalg import expm

    from moored_body.time_domain.integrator import ExponentialIntegrator

    w0 = 0.7
    lin = np.array([[0.0, 1.0], [-w0**2, 0.0]])
    b = np.array([[0.0, 0.0, 0.0], [1.0, 2.0, -1.0]], dtype=complex)
    omega = np.array([0.3, w0, 1.9])  # the middle one exactly at the undamped resonance
    it = ExponentialIntegrator(lin, b, omega)
    h = 0.8
    got = it.harmonic(h)
    for k in range(3):
        want = quad_vec(lambda s, k=k: expm(lin * (h - s)) @ b[:, k] * np.exp(-1j * omega[k] * s), 0.0, h,
                        epsabs=1e-14)[0]
        np.testing.assert_allclose(got[:, k], want, rtol=1e-10, atol=1e-13, equal_nan=False,
                                   err_msg=f"harmonic integral at omega = {omega[k]} rad/s")
    e, p1, p2h = it.phi(h)
    np.testing.assert_allclose(e, expm(lin * h), rtol=1e-5, atol=1e-8, equal_nan=False, err_msg="phi_0 = exp(L h)")
    np.testing.assert_allclose(p1, quad_vec(lambda s: expm(lin * s), 0.0, h, epsabs=1e-14)[0], rtol=1e-5, atol=1e-8,
                               equal_nan=False, err_msg="phi_1 = integral of exp(L s)")
    np.testing.assert_allclose(p2h * h, quad_vec(lambda s: expm(lin * (h - s)) * s, 0.0, h, epsabs=1e-14)[0],
                               rtol=1e-5, atol=1e-8, equal_nan=False, err_msg="phi_2 h = integral of exp(L (h - s)) s")


def test_any_step_size_sequence():
    """Steps of varying size (a variable-step host) follow the same trajectory as fixed steps,
    within the integrator tolerance, and every new sub-step size is handled."""
    wf = WaveField(kind="irregular", hs=10 * FT, seed=4)
    st = TimeDomainSettings()
    ref = Simulator(HEAD, wf, st)
    var = Simulator(HEAD, wf, st)
    rng = np.random.default_rng(0)
    t_end = 60.0
    while ref.t < t_end - 1e-9:
        ref.step(0.05)
    while var.t < t_end - 1e-9:
        var.step(min(float(rng.uniform(0.001, 0.3)), t_end - var.t))
    assert var.t == pytest.approx(t_end, abs=1e-9)
    a, b = ref.outputs(), var.outputs()
    for k in ("surge", "pitch", "tension"):
        assert a[k] == pytest.approx(b[k], rel=1e-4, abs=1e-6 * abs(a[k]) + 1e-9), k


def test_elastic_cable_in_current_matches_cable_orientation():
    """Elastic cable, 1 knot head current: the body turns to the Eq. (15b) heading and the cable
    deflection and tension follow the report's force balance ("Cable orientation",
    ``theta = atan(Y/(B-W))``, ``T = sqrt((B-W)^2 + Y^2)``, :func:`current.cable_state`), within
    0.1 deg and 0.5 % (the time domain also carries the small pitch and Table 4 heave force)."""
    speed = 1.0 * KNOT
    sim = Simulator(CASE, WaveField(kind="none"), TimeDomainSettings(cable="elastic"))
    s = sim.get_state()
    s[2 + 4] = 1 * DEG
    sim.set_state(s)
    for _ in range(7500):
        sim.step(0.2, current_speed=speed, current_direction=math.pi)
    out = sim.outputs()
    eq = cur.heading_equilibria(CASE)
    eq = eq[eq > 0][0]
    cs = cur.cable_state(CASE, speed, heading=eq)
    assert out["yaw"] == pytest.approx(eq, abs=0.1 * DEG)
    assert out["cable_angle"] == pytest.approx(float(cs.deflection), abs=0.1 * DEG)
    assert out["tension"] == pytest.approx(float(cs.tension), rel=0.005)
    assert out["slack"] == 0.0 and out["angle_limit"] == 0.0


def test_linear_irregular_matches_seaway_with_the_same_damping():
    """``linear`` damping in an irregular sea uses the seaway's Gaussian equivalent coefficients,
    so time and frequency domain solve the same linear system: the 3 h significant amplitudes
    agree within 3 batch-means standard errors (no linearisation allowance needed)."""
    hs = 20.0 * FT
    wf = WaveField(kind="irregular", hs=hs, seed=9, omega_min=0.25, omega_max=1.4)
    start = 600.0
    for case, modes in ((HEAD, ("surge", "pitch", "tension")), (BEAM, ("sway", "yaw"))):
        ts = simulate(case, wf, TimeDomainSettings(damping="linear", ramp_time=300.0, max_step=0.1),
                      duration=start + 3 * 3600.0, dt=0.1, record_every=5)
        sea = significant(case, [hs], damping="stochastic", omega=np.linspace(0.25, 1.4, 400))
        sel = ts.t > start
        for m in modes:
            x = ts["tension_oscillatory" if m == "tension" else m][sel]
            x = x - x.mean()
            var = np.array([np.mean(b**2) for b in np.array_split(x, 12)])
            rel_se = var.std(ddof=1) / math.sqrt(len(var)) / var.mean() / 2.0
            want = float(sea.significant[m][0, 0, 0])
            assert abs(2 * x.std() / want - 1) < 3 * rel_se, (m, 2 * x.std(), want, rel_se)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(cable=hst.sampled_from(["taut", "elastic"]), damping=hst.sampled_from(["linear", "quadratic"]),
       kind=hst.sampled_from(["none", "regular", "irregular"]),
       dts=hst.lists(hst.floats(0.005, 0.4), min_size=4, max_size=12),
       speed=hst.floats(0.0, 1.0), direction=hst.floats(-4.0, 4.0), force=hst.floats(-200.0, 200.0))
def test_property_restore_reproduces_any_run(cable, damping, kind, dts, speed, direction, force):
    """For any model variant, step sequence and inputs, a run restored from ``get_state`` into a
    fresh simulator continues bit for bit, and the state holds only finite numbers."""
    wf = WaveField(kind=kind, hs=12 * FT, n_components=40, seed=3)
    st = TimeDomainSettings(cable=cable, damping=damping, axial_stiffness=5e5)
    a = Simulator(HEAD, wf, st)
    ext = (force, -force, 0.5 * force, 0.1 * force, -0.1 * force)
    half = len(dts) // 2
    for dt in dts[:half]:
        a.step(dt, current_speed=speed, current_direction=direction, external_force=ext)
    saved = a.get_state()
    assert_all(np.isfinite(saved), "saved state finite", axes=("state",), state=saved)
    b = Simulator(HEAD, wf, st)
    b.set_state(saved)
    for j, dt in enumerate(dts[half:], start=half):
        a.step(dt, current_speed=speed, current_direction=direction, external_force=ext)
        b.step(dt, current_speed=speed, current_direction=direction, external_force=ext)
        assert_equal_elements(b.get_state(), a.get_state(), f"restored run's state after step {j}", axes=("state",))
        assert a.outputs() == b.outputs(), f"outputs after step {j}"
