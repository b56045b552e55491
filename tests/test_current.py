"""Steady current: static moments, equilibria, cable deflection, regimes, and the CLI commands.

Report values (DTNSRDC, "Body attitude in a steady current", "Cable orientation",
"Wave-current interactions") with stated tolerances, analytic cross-checks and properties.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from helpers import assert_all, assert_equal_elements
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from moored_body import scheme_a
from moored_body.cli.main import main
from moored_body.current.regimes import (
    REGIMES,
    RegimeThresholds,
    classify_regime,
    oscillation_velocity,
    oscillation_velocity_irregular,
)
from moored_body.current.statics import (
    TABLE_4,
    TABLE_5,
    StaticCoefficients,
    bifurcation_speed,
    cable_state,
    heading_equilibria,
    hydrodynamic_moment_coefficient,
    lateral_force,
    moment_slope,
    pitch_equilibria,
    pitch_moment,
    pitch_moment_coefficient,
    restoring_moment,
    stable_heading,
    yaw_moment,
    yaw_moment_coefficient,
)
from moored_body.frequency.rao import rao
from moored_body.frequency.seaway import default_omega, significant
from moored_body.model.errors import ParameterError
from moored_body.model.units import DEG, FT, KNOT, LBF, RHO_SEA
from moored_body.model.waves import pm_spectrum, wavelength_from_omega

INF = math.inf


def report_vertical_case(**kw):
    """The report's Figure 34 case: T_s = 60 lbf, z_G = -0.19 ft, h_B infinite."""
    return scheme_a(zg=-0.19 * FT, cable_length=INF, depth=INF, **kw)


def closed_form_root(case, speed):
    """Positive root of A cos a + B sin a = K / (rho/2 L^3 U^2) (Eq. 15a / sin a), or nan."""
    xg = case.body.x_g / case.body.hull.length
    a = TABLE_4.m_w - xg * TABLE_4.z_w
    b = TABLE_4.m_ww - xg * TABLE_4.z_ww
    lam = 0.0 if math.isinf(speed) else restoring_moment(case) / (0.5 * RHO_SEA * case.body.hull.length**3 * speed**2)
    r, phi = math.hypot(a, b), math.atan2(b, a)  # A cos + B sin = R cos(a - phi)
    if not (b <= lam < a):  # the range of A cos + B sin on (0, 90 deg] (B < 0 < A here)
        return math.nan
    return phi + math.acos(lam / r)


# -- tables and moments -------------------------------------------------------------------------
def test_tables_are_the_report_values_and_symmetric():
    # Table 4 and Table 5 as printed; the horizontal plane by the body's symmetry
    assert (TABLE_4.z_w, TABLE_4.z_ww, TABLE_4.m_w, TABLE_4.m_ww) == (-0.00676, -0.05771, 0.00571, -0.00680)
    assert (TABLE_4.y_v, TABLE_4.n_v, TABLE_4.n_vv) == (TABLE_4.z_w, -TABLE_4.m_w, -TABLE_4.m_ww)
    assert (TABLE_5.y_r, TABLE_5.n_r, TABLE_5.n_v, TABLE_5.y_rdot) == (0.00377, -0.00181, -0.00435, 0.00068)
    # Table 5's x'_G is the 2 ft attachment offset on the 20.104 ft hull (to its 5 printed digits)
    case = scheme_a()
    assert case.body.x_g / case.body.hull.length == pytest.approx(TABLE_5.x_g_prime, abs=5e-6)


def test_pitch_and_yaw_curves_coincide_at_infinite_speed():
    """The report: (15a) and (15b) "become identical at large current speed".  With the corrected
    -x_G Z in (15a) they coincide exactly; the transcript's +x_G Z would not."""
    case = report_vertical_case()
    a = np.linspace(-80, 80, 161) * DEG
    np.testing.assert_allclose(pitch_moment_coefficient(case, a, INF), yaw_moment_coefficient(case, a),
                               rtol=0, atol=1e-15)
    xg = case.body.x_g / case.body.hull.length
    printed = (TABLE_4.m_w + xg * TABLE_4.z_w) * np.cos(a) * np.sin(a) + (TABLE_4.m_ww + xg * TABLE_4.z_ww) * \
        np.sin(a) * np.abs(np.sin(a))
    diff = np.max(np.abs(printed - yaw_moment_coefficient(case, a)))
    assert diff > 1e-3, f"the printed +x_G Z agrees with (15b) to {diff}"  # the printed sign disagrees


def test_dimensional_moments_match_coefficients():
    case = scheme_a()
    a, u = np.linspace(-0.5, 0.5, 11), 1.3
    scale = 0.5 * RHO_SEA * case.body.hull.length**3 * u**2
    np.testing.assert_allclose(pitch_moment(case, a, u) / scale, pitch_moment_coefficient(case, a, u), rtol=1e-12)
    np.testing.assert_allclose(yaw_moment(case, a, u) / scale, yaw_moment_coefficient(case, a), rtol=1e-12)
    # zero speed: only the restoring moment of Eq. (14a), -[T_s R0 (1 + R0/h_B) - m g z_G] sin(alpha)
    np.testing.assert_allclose(pitch_moment(case, a, 0.0), -restoring_moment(case) * np.sin(a), rtol=1e-12)


def test_restoring_moment_eq14a():
    case = scheme_a()  # 60 lbf, 20 ft cable, z_G -0.1917 ft
    b = case.body
    expected = 60 * LBF * b.hull.radius * (1 + b.hull.radius / (20 * FT)) - b.weight * b.zg
    assert restoring_moment(case) == pytest.approx(expected, rel=1e-12)


def test_moment_slope_is_the_derivative():
    case = scheme_a()
    a, h = np.linspace(0.01, 1.2, 25), 1e-6
    fd = (hydrodynamic_moment_coefficient(case, a + h) - hydrodynamic_moment_coefficient(case, a - h)) / (2 * h)
    np.testing.assert_allclose(moment_slope(case, a), fd, rtol=1e-7, atol=1e-12)


# -- equilibria ---------------------------------------------------------------------------------
def test_equilibria_at_infinite_speed_report():
    """"At infinite current speed 0 and +-23 degree pitch angles are potential equilibrium orientations."
    The report reads 23 deg off its Figure 34; the fit of Table 4 puts the root at
    atan(A/|B|) = 21.88 deg.  Tolerance 1.5 deg: the figure-reading precision of a plotted curve
    (the report quotes whole degrees and its own prose says "near" elsewhere); the rounding of
    Table 4's five-decimal entries moves the root by < 0.05 deg."""
    case = report_vertical_case()
    eq = pitch_equilibria(case, INF)
    assert eq.size == 3 and eq[1] == 0.0
    assert abs(abs(eq[0]) / DEG - 23.0) < 1.5 and abs(eq[2] / DEG - 23.0) < 1.5
    assert eq[2] == pytest.approx(closed_form_root(case, INF), abs=1e-12)
    np.testing.assert_allclose(heading_equilibria(case), eq, atol=1e-12)  # yaw curve is the same curve


def test_three_pitch_equilibria_above_about_two_knots():
    """"For current speeds less than two knots, the total moment is zero only at zero angle ... For
    current speeds greater than approximately two knots, three equilibrium pitch angles are
    possible."  Window [2.0, 2.5] knots: "approximately two", and the report elsewhere says
    "roughly greater than two to three knots"."""
    case = report_vertical_case()
    ub = bifurcation_speed(case)
    assert 2.0 * KNOT < ub < 2.5 * KNOT
    assert pitch_equilibria(case, 1.99 * KNOT).size == 1
    assert pitch_equilibria(case, ub * (1 - 1e-6)).size == 1
    assert pitch_equilibria(case, ub * (1 + 1e-6)).size == 3
    for u in (2.5, 3.0, 5.0, 50.0):
        assert pitch_equilibria(case, u * KNOT).size == 3, f"u = {u} knot"
    # the non-zero roots grow from 0 at the bifurcation towards the infinite-speed root
    knots = np.array([2.3, 3.0, 5.0, 50.0])
    roots = np.array([pitch_equilibria(case, u * KNOT)[-1] for u in knots])
    assert_all(np.diff(roots) > 0, "non-zero pitch root grows with speed", u_knot=knots[1:], root_deg=roots[1:] / DEG,
               previous_deg=roots[:-1] / DEG)
    assert roots[-1] < pitch_equilibria(case, INF)[-1]


@settings(max_examples=60, deadline=None)
@given(speed=st.floats(0.05, 30.0), tension=st.floats(20.0, 120.0), zg=st.floats(-0.5, 0.5),
       cable=st.sampled_from([10.0, 20.0, 50.0, INF]))
def test_pitch_equilibria_are_roots_complete_and_symmetric(speed, tension, zg, cable):
    case = scheme_a(static_tension=tension * LBF, zg=zg * FT, cable_length=cable * FT if cable < INF else INF,
                    depth=120 * FT if cable < INF else INF)
    eq = pitch_equilibria(case, speed)
    scale = 0.5 * RHO_SEA * case.body.hull.length**3 * speed**2 + abs(restoring_moment(case))
    moment = pitch_moment(case, eq, speed)
    assert_all(np.abs(moment) < 1e-11 * scale, "pitch moment zero at the equilibria", angle=eq, moment=moment,
               bound=1e-11 * scale)  # they are roots
    np.testing.assert_allclose(eq, -eq[::-1], atol=0)  # symmetric in +-angle
    assert_all(np.diff(eq) > 1e-9, "equilibria distinct", angle=eq[1:], previous=eq[:-1])  # no duplicates
    root = closed_form_root(case, speed)  # complete: the closed form finds the same set
    if math.isnan(root):
        assert eq.size == 1
    else:
        assert eq.size == 3 and eq[-1] == pytest.approx(root, abs=1e-10)
    assert (eq.size == 3) == (speed > bifurcation_speed(case))


def test_heading_equilibria_for_other_coefficients():
    """The bracket search does not depend on the Table 4 shape: a fit with two positive roots."""
    coef = StaticCoefficients(z_w=0.0, z_ww=0.0, m_w=0.004, m_ww=-0.02)
    case = scheme_a(attachment_offset=0.0)  # x_G = 0: the moment is A cos sin + B sin|sin|
    eq = heading_equilibria(case, coef)
    assert eq.size == 3 and eq[-1] == pytest.approx(math.atan(0.004 / 0.02), abs=1e-12)
    coef2 = StaticCoefficients(z_w=0.0, z_ww=0.0, m_w=-0.004, m_ww=-0.02)  # stable everywhere: only 0
    assert heading_equilibria(case, coef2).size == 1


# -- cable --------------------------------------------------------------------------------------
def test_cable_at_one_knot_report():
    """"For current speeds, less than about one knot, the cable deflection is less than 20 degrees
    and static tension is virtually the same as the net buoyancy" (60 lbf, beta_0 = 23 deg).
    We get 11.2 deg and 61.2 lbf at 1 knot at our computed heading 21.9 deg (12.1 deg at the
    printed 23 deg).  "Virtually the same": within 3 %.  The report's conclusions say "less than
    10 degrees" instead; that is not consistent with Table 4 (documented here: 10 < theta < 20)."""
    case = scheme_a()
    knots = np.array([0.25, 0.5, 0.75, 1.0])
    cs = cable_state(case, knots * KNOT)
    assert_all(cs.deflection < 20 * DEG, "cable deflection below 20 deg", u_knot=knots,
               deflection_deg=cs.deflection / DEG)
    assert_all(np.abs(cs.tension / (60 * LBF) - 1) < 0.03, "static tension within 3 % of 60 lbf", u_knot=knots,
               tension_lbf=cs.tension / LBF)
    assert 10 * DEG < cs.deflection[-1] < 20 * DEG  # conclusions' "< 10 deg" is not reproduced
    at23 = cable_state(case, 1.0 * KNOT, heading=23 * DEG)
    assert 10 * DEG < float(at23.deflection) < 20 * DEG


def test_cable_state_force_balance_families():
    case = scheme_a()
    u = np.linspace(0.0, 3.0, 13)[:, None] * KNOT
    nb = np.array([20.0, 60.0, 120.0])[None, :] * LBF  # Figures 35-36: several net buoyancies
    cs = cable_state(case, u, net_buoyancy=nb)
    assert cs.deflection.shape == (13, 3)
    np.testing.assert_allclose(np.tan(cs.deflection) * cs.net_buoyancy, cs.lateral_force, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(cs.tension**2, cs.net_buoyancy**2 + cs.lateral_force**2, rtol=1e-12)
    axes = ("speed", "net_buoyancy")
    assert_all(np.diff(cs.deflection, axis=0) > 0 - 1e-15, "deflection grows with speed", axes=axes,
               u_knot=u[1:] / KNOT, nb_lbf=nb / LBF, step=np.diff(cs.deflection, axis=0))  # grows with speed
    assert_all(np.diff(cs.deflection[1:], axis=1) < 0, "deflection smaller for a larger net buoyancy", axes=axes,
               u_knot=u[1:] / KNOT, nb_lbf=nb[:, 1:] / LBF,
               step=np.diff(cs.deflection[1:], axis=1))  # smaller for a larger net buoyancy
    np.testing.assert_array_equal(cs.deflection[0], 0, err_msg="deflection at zero speed")
    np.testing.assert_allclose(cs.tension[0], nb[0], rtol=1e-5, atol=1e-8, equal_nan=False,
                               err_msg="tension at zero speed = net buoyancy")
    # small speeds: theta ~ Y / (B - W) ~ U^2
    small = cable_state(case, np.array([1e-3, 2e-3]))
    assert small.deflection[1] / small.deflection[0] == pytest.approx(4.0, rel=1e-5)


def test_cable_state_symmetric_in_heading():
    case = scheme_a()
    b = stable_heading(case)
    p, m = cable_state(case, 1.0, heading=b), cable_state(case, 1.0, heading=-b)
    assert float(p.deflection) == pytest.approx(-float(m.deflection), rel=1e-14)
    assert float(p.tension) == pytest.approx(float(m.tension), rel=1e-14)
    assert float(lateral_force(case, b, 1.0)) > 0  # Y_v < 0: the force opposes the drift


def test_cable_bad_input():
    with pytest.raises(ParameterError, match="speed"):
        cable_state(scheme_a(), -1.0)
    with pytest.raises(ParameterError, match="net_buoyancy"):
        cable_state(scheme_a(), 1.0, net_buoyancy=0.0)
    with pytest.raises(ParameterError, match=r"speed: allowed \[0, inf\]"):
        pitch_equilibria(scheme_a(), float("nan"))


# -- regimes ------------------------------------------------------------------------------------
def test_classify_regime_conditions():
    u = np.array([1.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0])
    v = np.array([0.0, 0.05, 0.2, 0.5, 3.0, 0.4, 0.0])
    np.testing.assert_array_equal(classify_regime(u, v), [1, 2, 3, 4, 4, 5, 5])
    th = RegimeThresholds(small=0.01, same_order=0.1)
    np.testing.assert_array_equal(classify_regime(1.0, [0.005, 0.05, 0.1], th), [2, 3, 4])
    assert set(REGIMES) == {1, 2, 3, 4, 5}
    with pytest.raises(ParameterError, match="velocity_amplitude"):
        classify_regime(1.0, -0.1)
    with pytest.raises(ParameterError):
        RegimeThresholds(small=0.5, same_order=0.1)


@settings(max_examples=50, deadline=None)
@given(u=st.floats(1e-3, 10.0), ratio=st.floats(0.0, 10.0), k=st.floats(0.1, 10.0))
def test_classify_regime_depends_on_the_ratio_only(u, ratio, k):
    th = RegimeThresholds()
    assume(min(abs(ratio - th.small), abs(ratio - th.same_order)) > 1e-9)  # rounding of V/U at a threshold
    assume(ratio == 0.0 or (ratio * u > 0.0 and ratio * k * u > 0.0))  # V underflowing to 0 is "no waves"
    assert classify_regime(u, ratio * u) == classify_regime(k * u, ratio * k * u)


def test_regime_of_a_long_wave_below_one_knot():
    """"For specified current speeds less than 1 knot, condition 4 is probably the most likely ...
    with constant wave slope A/lambda ~ 1/100 ... velocities > U_0."  Checked for the energetic long
    waves of the seaway (0.3-0.5 rad/s) from the zero-current RAOs.  (For shorter waves the body at
    100 ft sees much smaller velocities: at 0.7 rad/s the largest is about 0.56 knot.)"""
    case = scheme_a()
    for w in (0.3, 0.4, 0.5):
        a = float(np.ravel(wavelength_from_omega(w, case.mooring.depth))[0]) / 100.0
        vel = oscillation_velocity(case, omega=[w], amplitude=a)
        assert vel["max"][0] > 1.0 * KNOT, f"omega = {w} rad/s: {vel['max'][0] / KNOT} knot"
        np.testing.assert_array_equal(classify_regime(np.array([0.25, 0.5, 0.9]) * KNOT, vel["max"][0]), 4,
                                      err_msg=f"regime at omega = {w} rad/s, V = {vel['max'][0] / KNOT} knot")
    zero = oscillation_velocity(case, omega=[0.5], amplitude=0.0)
    assert zero["max"][0] == 0.0 and classify_regime(0.5, zero["max"][0]) == 1


def test_oscillation_velocity_is_linear_in_amplitude_without_damping():
    case = scheme_a()
    v1 = oscillation_velocity(case, omega=[0.4, 0.6], amplitude=1.0, cda=0.0)
    v2 = oscillation_velocity(case, omega=[0.4, 0.6], amplitude=2.0, cda=0.0)
    np.testing.assert_allclose(v2["surge"], 2 * v1["surge"], rtol=1e-10)
    np.testing.assert_allclose(v2["pitch"], 2 * v1["pitch"], rtol=1e-10)


# -- irregular seas ---------------------------------------------------------------------------
def _direct_velocity(case, hs, omega, cda, integrate):
    """2 sqrt(integral omega^2 |R|^2 S d omega) per mode, straight from rao and pm_spectrum."""
    r = rao(case, omega=omega, cda=cda)
    half = 0.5 * case.body.hull.length
    spec = pm_spectrum(omega[:, None], np.atleast_1d(hs)[None, :])
    out = {}
    for mode, scale in (("surge", 1.0), ("sway", 1.0), ("pitch", half), ("yaw", half)):
        amp2 = (omega * np.abs(getattr(r, mode)[0])) ** 2
        out[mode] = scale * 2.0 * np.sqrt(integrate(amp2[:, None] * spec, x=omega, axis=0))
    return out


@pytest.mark.parametrize("heading", [math.pi, 0.75 * math.pi])
def test_irregular_velocity_is_two_sqrt_m2_of_the_rao(heading):
    """Eq. (12) applied to the velocity operator omega |R|: on the seaway's own grid (trapezoid, to
    rounding) and, on a finer grid, against Simpson's rule (an independent quadrature, 1e-4)."""
    from scipy.integrate import simpson

    case = scheme_a(heading=heading)
    hs = np.array([10.0, 18.0, 25.0]) * FT
    w = default_omega()
    got = oscillation_velocity_irregular(case, hs, cda=0.6 * FT)
    ref = _direct_velocity(case, hs, w, 0.6 * FT, np.trapezoid)
    for mode in ("surge", "sway", "pitch", "yaw"):
        np.testing.assert_allclose(got[mode], ref[mode], rtol=1e-9, atol=1e-12, err_msg=mode)
    np.testing.assert_allclose(got["max"], np.maximum.reduce([ref[m] for m in ("surge", "sway", "pitch", "yaw")]))
    assert_all(got["converged"], "irregular velocity converged", hs_ft=hs / FT)
    if heading == math.pi:  # head seas excite no sway or yaw: exactly 0, not NaN
        np.testing.assert_array_equal(got["sway"], 0.0, err_msg="sway velocity, head seas")
        np.testing.assert_array_equal(got["yaw"], 0.0, err_msg="yaw velocity, head seas")
    else:
        assert_all(got["sway"] > 0, "sway velocity positive", hs_ft=hs / FT, velocity=got["sway"])
        assert_all(got["yaw"] > 0, "yaw velocity positive", hs_ft=hs / FT, velocity=got["yaw"])
    fine = np.linspace(0.25, 1.4, 801)
    got_f = oscillation_velocity_irregular(case, hs, cda=0.6 * FT, omega=fine)
    ref_f = _direct_velocity(case, hs, fine, 0.6 * FT, simpson)
    for mode in ("surge", "pitch"):
        np.testing.assert_allclose(got_f[mode], ref_f[mode], rtol=1e-4, err_msg=mode)


def test_irregular_velocity_stochastic_is_the_linearisation_sigma():
    """At the stochastic fixed point the drag was linearised with sigma_j = sqrt(m2_j): V = 2 sigma
    (L/2 times for pitch), an independent route through seaway's iteration."""
    case = scheme_a(depth=INF, cable_length=INF, heading=0.75 * math.pi)
    hs = np.array([10.0, 25.0]) * FT
    got = oscillation_velocity_irregular(case, hs, damping="stochastic")
    std = significant(case, hs, damping="stochastic").damping_velocity_std
    half = 0.5 * case.body.hull.length
    for mode, scale in (("surge", 1.0), ("sway", 1.0), ("pitch", half), ("yaw", half)):
        np.testing.assert_allclose(got[mode], 2 * scale * std[mode][0, 0], rtol=1e-6, err_msg=mode)
    with pytest.raises(ParameterError, match="cda"):
        oscillation_velocity_irregular(case, hs, cda=-1.0)


def test_report_below_one_knot_velocities_exceed_the_current():
    """Report: "for current speeds less than 1 knot, oscillation velocities are typically greater than
    the current speed" (condition 4).  What our numbers say, nominal case (120 ft depth, 20 ft cable,
    60 lbf, head seas, C_D A = 1 ft), significant velocities in knots:

    * h_1/3 = 15-25 ft: surge 1.24-2.98 kn > 1 knot > U_0, condition 4 (V > U_0 literally) holds;
    * h_1/3 = 10 ft: surge 0.56 kn.  V > U_0 only for U_0 < 0.56 kn; with our reading of "same order"
      (V/U >= 0.5) it is still condition 4 up to 1 knot, but only just (ratio 0.56 at 1 knot);
    * deep water, infinite cable (the pitch worst case): 0.35 kn at 10 ft, so at 0.9 knot this is
      condition 3; at 15 ft and above 0.73 kn or more (pitch, L/2 xi_5dot, dominating from 20 ft:
      1.30 and 2.06 kn at 20 and 25 ft with I_G proportional to the mass), condition 4 below 1 knot.

    So the statement holds for sea states 5-6 and up; for h_1/3 = 10 ft it is marginal, pinned here.
    """
    speeds = np.array([0.1, 0.25, 0.5, 0.75, 0.9, 1.0]) * KNOT
    hs = np.array([10.0, 15.0, 20.0, 25.0]) * FT
    nominal = oscillation_velocity_irregular(scheme_a(), hs)
    np.testing.assert_allclose(nominal["max"] / KNOT, [0.56, 1.24, 2.06, 2.98], atol=0.01)  # pinned, ours
    assert_equal_elements(nominal["max"], nominal["surge"], "largest velocity is the surge")  # in head seas
    assert_all(nominal["max"][1:] > 1.0 * KNOT, "V > 1 knot", hs_ft=hs[1:] / FT,
               v_knot=nominal["max"][1:] / KNOT)  # literal V > U_0 below 1 knot for 15-25 ft
    np.testing.assert_array_equal(classify_regime(speeds[:, None], nominal["max"][None, :]), 4,
                                  err_msg="regime (speed x h_1/3), nominal case")
    deep = oscillation_velocity_irregular(scheme_a(depth=INF, cable_length=INF), hs)
    np.testing.assert_allclose(deep["max"] / KNOT, [0.35, 0.73, 1.30, 2.06], atol=0.01)  # pinned, ours
    regime = classify_regime(speeds[:, None], deep["max"][None, :])
    np.testing.assert_array_equal(regime[:, 1:], 4, err_msg="regime (speed x h_1/3 15-25 ft), deep case")
    np.testing.assert_array_equal(regime[:, 0], [4, 4, 4, 3, 3, 3])  # 10 ft, deep: not condition 4 above 0.7 kn


# -- CLI ----------------------------------------------------------------------------------------
def run_json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_cli_stability_json(capsys):
    d = run_json(capsys, ["stability", "--json", "--units", "us", "--zg", "-0.19", "--cable-length", "inf"])
    assert set(d) >= {"vertical", "horizontal", "units", "case", "speed"}
    assert d["speed"] == "inf" and d["case"]["cable_length"] == "inf"
    assert d["vertical"]["critical_speed"] / KNOT == pytest.approx(2.4, abs=0.05)
    assert d["horizontal"]["critical_speed"] is None  # infinite cable: unstable at every speed
    angles = [e["angle"] for e in d["vertical"]["equilibria"]]
    assert len(angles) == 3 and angles[1] == 0.0 and angles[0] == -angles[2]
    assert [e["stable"] for e in d["vertical"]["equilibria"]] == [True, False, True]
    assert all(set(e) == {"angle", "stable"} for e in d["horizontal"]["equilibria"])
    assert d["units"]["vertical"]["critical_speed"] == "m/s" and d["units"]["speed"] == "m/s"
    assert "slope" in d["vertical"]["details"][0]["assumption"]


def test_cli_stability_speed_in_knots(capsys):
    d = run_json(capsys, ["stability", "--json", "--units", "us", "--speed", "3"])
    assert d["speed"] == pytest.approx(3 * KNOT)
    assert d["horizontal"]["critical_speed"] / KNOT == pytest.approx(1.75, abs=0.03)
    assert len(d["vertical"]["equilibria"]) == 3


def test_cli_current_json(capsys):
    d = run_json(capsys, ["current", "--json", "--units", "us", "--speed", "0", "0.5", "1", "3",
                          "--oscillation-velocity", "1"])
    for key in ("speed", "equilibrium_pitch", "equilibrium_heading", "cable_deflection", "static_tension"):
        assert len(d[key]) == 4, key
    assert d["speed"][2] == pytest.approx(KNOT)
    assert d["equilibrium_heading"][0] is None  # no preferred heading at rest
    assert d["equilibrium_pitch"][:3] == [0.0, 0.0, 0.0] and d["equilibrium_pitch"][3] > 0
    assert d["static_tension"][2] / LBF == pytest.approx(61.2, abs=0.1)
    assert d["regime"]["condition"] == [5, 4, 4, 3]
    assert d["units"]["cable_deflection"] == "rad" and "case" in d


def test_cli_current_human_readable(capsys):
    assert main(["current", "--units", "us", "--speed", "1"]) == 0
    out = capsys.readouterr().out
    assert "knot" in out and "lbf" in out and "11.19" in out


def test_cli_current_regime_in_a_seaway(capsys):
    """--hs in ft with --units us: the regime from the library's significant velocities (JSON in SI)."""
    d = run_json(capsys, ["current", "--json", "--units", "us", "--speed", "0.25", "0.9", "3", "--hs", "10",
                          "--cda", "0.6"])
    ref = oscillation_velocity_irregular(scheme_a(), [10 * FT], cda=0.6 * FT)
    r = d["regime"]
    assert r["hs"] == pytest.approx(10 * FT) and r["cda"] == pytest.approx(0.6 * FT) and r["damping"] == "equivalent"
    assert r["oscillation_velocity"] == pytest.approx(float(ref["max"][0]), rel=1e-12)
    assert r["velocity_by_mode"]["surge"] == pytest.approx(float(ref["surge"][0]), rel=1e-12)
    assert r["velocity_by_mode"]["sway"] == 0.0 and r["converged"] is True
    assert r["condition"] == list(classify_regime(np.array([0.25, 0.9, 3.0]) * KNOT, ref["max"][0]))
    assert r["condition"] == [4, 4, 3]
    assert d["units"]["regime"]["hs"] == "m" and d["units"]["regime"]["velocity_by_mode"]["pitch"] == "m/s"
    assert len(d["speed"]) == 3 and d["case"]["static_tension"] == pytest.approx(60 * LBF)
    # stochastic damping, SI input
    d = run_json(capsys, ["current", "--json", "--speed", "0.3", "--hs", "3", "--damping", "stochastic"])
    ref = oscillation_velocity_irregular(scheme_a(), [3.0], damping="stochastic")
    assert d["regime"]["oscillation_velocity"] == pytest.approx(float(ref["max"][0]), rel=1e-12)
    assert d["regime"]["cda"] is None and d["regime"]["damping"] == "stochastic"
    assert main(["current", "--units", "us", "--speed", "0.5", "--hs", "25"]) == 0
    out = capsys.readouterr().out
    assert "h_1/3 25 ft" in out and "2.976 knot" in out


def test_cli_current_tension_families(capsys):
    """--tensions: the Figures 35-36 families as (n_tensions, n_speeds); each row is the single --tension
    run, the lateral force does not depend on B - W, and T_s^2 = (B - W)^2 + Y^2 row by row."""
    speeds = ["0.5", "1", "2"]
    tens = [20.0, 60.0, 100.0]
    d = run_json(capsys, ["current", "--json", "--units", "us", "--speed", *speeds, "--hs", "15",
                          "--tensions", *map(str, tens)])
    assert d["tension"] == pytest.approx([t * LBF for t in tens]) and d["units"]["tension"] == "N"
    assert len(d["speed"]) == 3 and d["case"]["static_tension"] == pytest.approx(20 * LBF)
    for k in ("equilibrium_pitch", "equilibrium_heading", "zero_heading_stable", "cable_deflection",
              "static_tension", "lateral_force"):
        assert np.shape(d[k]) == (3, 3), k
    assert np.shape(d["bifurcation_speed"]) == (3,) and np.shape(d["regime"]["oscillation_velocity"]) == (3,)
    assert np.shape(d["regime"]["condition"]) == (3, 3) and np.shape(d["regime"]["description"]) == (3, 3)
    assert np.shape(d["regime"]["velocity_by_mode"]["surge"]) == (3,)
    y = np.array(d["lateral_force"])
    np.testing.assert_allclose(y, np.broadcast_to(y[0], y.shape), rtol=1e-12)
    nb = np.array(d["tension"])[:, None]
    np.testing.assert_allclose(np.array(d["static_tension"]), np.hypot(nb, y), rtol=1e-12)
    np.testing.assert_allclose(np.array(d["cable_deflection"]), np.arctan2(y, nb), rtol=1e-12)
    assert d["static_tension"][1][1] / LBF == pytest.approx(61.2, abs=0.1)  # the 60 lbf row at 1 knot, as above
    for i, t in enumerate(tens):
        one = run_json(capsys, ["current", "--json", "--units", "us", "--speed", *speeds, "--hs", "15",
                                "--tension", str(t)])
        for k in ("cable_deflection", "static_tension", "equilibrium_heading", "zero_heading_stable"):
            assert d[k][i] == one[k], (k, t)
        assert d["bifurcation_speed"][i] == one["bifurcation_speed"], f"bifurcation_speed, tension {t} lbf"
        assert d["regime"]["oscillation_velocity"][i] == one["regime"]["oscillation_velocity"], \
            f"oscillation_velocity, tension {t} lbf"
        assert d["regime"]["condition"][i] == one["regime"]["condition"], f"condition, tension {t} lbf"


def test_cli_current_single_tension_is_backward_compatible(capsys):
    argv = ["current", "--json", "--units", "us", "--speed", "0", "1", "3", "--oscillation-velocity", "1"]
    old = run_json(capsys, [*argv, "--tension", "40"])
    new = run_json(capsys, [*argv, "--tensions", "40"])
    assert new == old and "tension" not in new
    assert main(["current", "--units", "us", "--speed", "1", "--tensions", "20", "60"]) == 0
    out = capsys.readouterr().out
    assert out.count("Static tension T_s = B - W") == 2 and "= 20 lbf:" in out and "= 60 lbf:" in out
    assert out.count("speed knot") == 2 and "11.19" in out


@pytest.mark.parametrize("argv, text", [
    (["current", "--speed", "1", "--tensions", "60", "-1"], "--tensions: allowed (0, inf) N. Got: -1 N"),
    (["current", "--speed", "1", "--tensions", "60", "1e7", "--units", "us"], "--tensions: allowed (0, "),  # (0, B), B
    (["current", "--speed", "1", "--tensions", "60", "--tension", "50"], "--tensions: allowed without --tension"),
    (["current", "--speed", "1", "--hs", "-3", "--units", "us"], "--hs: allowed [0.0328084, 164.042] ft. Got: -3 ft"),
    (["current", "--speed", "1", "--hs", "3", "--wave-amplitude", "1", "--omega", "0.4"],
     "--wave-amplitude: allowed without --hs"),
    (["current", "--speed", "1", "--hs", "3", "--cda", "-1"], "--cda: allowed [0, 30.48] m. Got: -1 m"),
    (["current", "--speed", "1", "--cda", "1"], "--cda: allowed only with --wave-amplitude or --hs"),
    (["current", "--speed", "1", "--damping", "stochastic"], "--damping: allowed stochastic only with --hs"),
    (["current", "--speed", "1", "--hs", "3", "--damping", "stochastic", "--cda", "1"], "--cda: allowed only with"),
    (["current", "--speed", "-1"], "--speed: allowed [0, 50] m/s. Got: -1 m/s"),
    (["current", "--speed", "inf"], "--speed: allowed [0, 50] m/s. Got: inf m/s"),
    (["stability", "--speed", "0", "--units", "us"], "--speed: allowed (0, inf] knot. Got: 0 knot"),
    (["current", "--speed", "1", "--wave-amplitude", "1"], "--omega"),
    (["current", "--speed", "1", "--tension", "-5"], "--tension"),
])
def test_cli_bad_input(capsys, argv, text):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert text in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
