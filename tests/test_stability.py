"""Dynamic stability in a steady current (Appendix C, Eqs. 16-17, Table 5).

Report limits with stated tolerances, closed forms, Routh-Hurwitz against eigenvalues of the
systems themselves, symmetry, and the Eq. (17) reproduction.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from helpers import assert_all
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from moored_body import scheme_a
from moored_body.current import stability as S
from moored_body.current.statics import TABLE_5, StabilityDerivatives, moment_slope
from moored_body.model.units import DEG, FT, KNOT, LBF, RHO_SEA, G

INF = math.inf


def vertical_case(**kw):
    """The report's vertical-plane statement: T_s = 60 lbf, z_G = -0.19 ft, h_B infinite."""
    return scheme_a(zg=-0.19 * FT, cable_length=INF, depth=INF, **kw)


def cable_case(hb_ft: float, **kw):
    if math.isinf(hb_ft):
        return scheme_a(cable_length=INF, depth=INF, **kw)
    return scheme_a(cable_length=hb_ft * FT, depth=max(120.0, hb_ft + 100.0) * FT, **kw)


def c7_speed(case, derivatives=TABLE_5) -> float:
    """Closed form of Eq. (16)/(C7) at zero pitch: U^2 = (T_s R0 - m g z_G) / (rho/2 L^3 M'_w)."""
    b = case.body
    return math.sqrt((b.static_tension * b.hull.radius - b.mass * G * b.zg)
                     / (0.5 * RHO_SEA * b.hull.length**3 * derivatives.m_w))


def horizontal_closed_form(case, **kw) -> float:
    """(C13) is linear in tau = T_s / (rho/2 L h_B U^2) for the cubic s^3 + b2 s^2 + (c0 + c1 tau) s + d1 tau:
    c0 + c1 tau > 0, d1 tau > 0 and b2 (c0 + c1 tau) - d1 tau > 0.  For Table 5 all bounds are lower
    bounds on tau, i.e. stability below a speed."""
    e = S.eq17_coefficients(case, **kw)
    assert e["b2"] > 0 and e["c1"] > 0 and e["d1"] > 0 and e["b2"] * e["c1"] - e["d1"] > 0
    tau_c = max(-e["c0"] / e["c1"], -e["b2"] * e["c0"] / (e["b2"] * e["c1"] - e["d1"]), 0.0)
    b = case.body
    return math.sqrt(b.static_tension / (0.5 * RHO_SEA * b.hull.length * case.mooring.cable_length * tau_c))


# -- vertical plane -----------------------------------------------------------------------------
def test_vertical_critical_speed_report():
    """"With T_s = 60 pounds, z_G = -0.19 feet, and M_w' given from Table 5 vertical plane stability is
    obtained when U_0 < 2.4 knots."  Printed to 0.1 knot: tolerance 0.05 knot.  We get 2.383."""
    case = vertical_case()
    quartic, simple = S.vertical_critical_speeds(case)
    assert quartic / KNOT == pytest.approx(2.4, abs=0.05)
    assert simple / KNOT == pytest.approx(2.4, abs=0.05)
    # brentq against the closed form of Eq. (16) (to brentq's tolerance)
    assert simple == pytest.approx(c7_speed(case), rel=1e-9)
    # with an infinite cable the quartic is s'^2 times the decoupled pitch quadratic: same limit
    assert quartic == pytest.approx(simple, rel=1e-9)


@pytest.mark.parametrize("hb", [10.0, 20.0, 50.0])
def test_vertical_quartic_divergence_equals_eq16_for_finite_cables(hb):
    """With a finite cable the quartic's constant term is kappa c (lambda c - M'_w) (the R0/h_B part of
    (C4) cancels against the surge coupling), so the coupled system loses stability by divergence
    exactly where Eq. (16) says; no flutter appears first for Table 5."""
    case = cable_case(hb, zg=-0.19 * FT)
    quartic, simple = S.vertical_critical_speeds(case)
    assert quartic == pytest.approx(simple, rel=1e-8)
    p = S.vertical_polynomial(case, np.array([0.9, 1.1]) * quartic)
    assert p[0, -1] > 0 > p[1, -1]


def test_vertical_equilibria_stability_report():
    """(a) stable at zero pitch below 2.4 knots; (b) above, unstable at zero but stable at the +- equilibria,
    which deviate from zero with speed, +-23 deg (ours 21.9) at infinite speed."""
    case = vertical_case()
    low = S.vertical_equilibria(case, 2.0 * KNOT)
    assert [(e.angle, e.stable, e.stable_simplified) for e in low] == [(0.0, True, True)]
    for u in (3.0 * KNOT, 10.0 * KNOT, INF):
        eq = S.vertical_equilibria(case, u)
        assert [e.stable for e in eq] == [True, False, True], f"u = {u / KNOT} knot"
        assert [e.stable_simplified for e in eq] == [True, False, True], f"u = {u / KNOT} knot"
        assert eq[0].assumption and "slope" in eq[0].assumption and eq[1].assumption is None, f"u = {u / KNOT} knot"
        assert eq[1].derivative == TABLE_5.m_w, f"u = {u / KNOT} knot: M'_w at zero pitch {eq[1].derivative}"
        assert eq[2].derivative < TABLE_5.m_w, f"u = {u / KNOT} knot: slope estimate {eq[2].derivative}"
    inf_eq = S.vertical_equilibria(case, INF)
    assert abs(inf_eq[2].angle / DEG - 23) < 1.5 and inf_eq[2].derivative < 0
    # "For static angles of attack greater than approximately 10 degrees, the slope ... becomes negative":
    # the slope A cos 2a + B sin 2a vanishes at a = atan(A/|B|)/2 = 10.9 deg
    a = np.linspace(0, 30, 3001) * DEG
    a0 = a[np.argmax(moment_slope(case, a) < 0)]
    assert 9 * DEG < a0 < 12 * DEG


def test_vertical_slope_estimate_at_zero_angle():
    """The report: "At alpha_0 = 0 this slope is equal to the value of M_w' given in Table 5".  With Table 4
    about O the slope is 0.00504, Table 5 gives 0.00435: equal only to 16 %.  Documented here, and the
    consequence: the static bifurcation (Table 4, 2.21 kn) precedes the dynamic limit (Table 5, 2.38 kn)."""
    case = vertical_case()
    slope0 = float(moment_slope(case, 0.0))
    assert slope0 == pytest.approx(TABLE_5.m_w, rel=0.2) and abs(slope0 / TABLE_5.m_w - 1) > 0.1
    from moored_body.current.statics import bifurcation_speed

    assert bifurcation_speed(case) < S.vertical_critical_speeds(case)[0]


# -- horizontal plane ---------------------------------------------------------------------------
#: Worst-case change of the critical speeds when every Table 5 entry moves by half a unit of its
#: last printed digit (5e-6): 0.010 knot (20 ft) and 0.006 knot (50 ft), computed in
#: test_table5_rounding_sensitivity.  Tolerance 0.03 knot (under 2 %) = that rounding, the report's
#: own printing (0.005 knot), and the report's unstated constants (rho, L, unit factors).
H_TOL_KNOT = 0.03


@pytest.mark.parametrize("hb, report", [(20.0, 1.75), (50.0, 1.10)])
def test_horizontal_critical_speed_report(hb, report):
    """"For a nominal static cable tension of 60 pounds and minimum cable length of 20 feet, the stability
    requirements ... (C-13) ... are satisfied when U_o < 1.75 knots ... 50 feet ... U_o < 1.10 knots."
    Ours: 1.730 and 1.094 knots (Table 5 mass properties)."""
    case = cable_case(hb)
    crit = S.horizontal_critical_speed(case)
    assert crit / KNOT == pytest.approx(report, abs=H_TOL_KNOT)
    assert crit == pytest.approx(horizontal_closed_form(case), rel=1e-9)  # brentq vs the closed form
    eq0 = [e for e in S.horizontal_equilibria(case, 0.99 * crit) if e.angle == 0.0][0]
    eq1 = [e for e in S.horizontal_equilibria(case, 1.01 * crit) if e.angle == 0.0][0]
    assert eq0.stable and not eq1.stable


def test_table5_rounding_sensitivity():
    """The tolerance above: half a unit of the fifth decimal on every Table 5 entry."""
    for hb, bound in ((20.0, 0.012), (50.0, 0.008)):
        case = cable_case(hb)
        base = S.horizontal_critical_speed(case)
        total = 0.0
        for f in dataclasses.fields(StabilityDerivatives):
            d = dataclasses.replace(TABLE_5, **{f.name: getattr(TABLE_5, f.name) + 5e-6})
            total += abs(S.horizontal_critical_speed(case, derivatives=d) - base)
        assert total / KNOT < bound, f"h_B = {hb} ft: {total / KNOT} knot"  # 0.010 and 0.006 knot
        assert total / KNOT + 0.005 < H_TOL_KNOT, f"h_B = {hb} ft: {total / KNOT} knot"


def test_horizontal_infinite_cable_unstable_at_every_speed():
    """"For infinite cable length Equation (17) reduces to a quadratic, the third term of which is
    negative, thus indicating the body to be unstable at all current speeds.\""""
    case = cable_case(INF)
    assert S.horizontal_critical_speed(case) is None
    u = np.array([0.1, 1.0, 10.0])
    p = S.horizontal_cubic(case, u)
    np.testing.assert_array_equal(p[:, 3], 0.0, err_msg="constant term of the cubic, infinite cable")
    assert_all(p[:, 2] / p[:, 0] < 0, "third term of the quadratic negative, infinite cable", speed=u,
               ratio=p[:, 2] / p[:, 0])
    assert S.eq17_coefficients(case)["c0"] < 0
    assert S.horizontal_stability(case, 1.0).critical_speed is None


def test_horizontal_shorter_cable_more_stable():
    """(b) "As the cable length increases the stable speed range at zero heading is reduced"."""
    hbs = np.array([10.0, 20.0, 50.0, 100.0, 300.0])
    speeds = np.array([S.horizontal_critical_speed(cable_case(hb)) for hb in hbs])
    assert_all(np.diff(speeds) < 0, "critical speed falls as the cable lengthens", h_b_ft=hbs[1:],
               speed_knot=speeds[1:] / KNOT, previous_knot=speeds[:-1] / KNOT)


@pytest.mark.parametrize("hb", [10.0, 20.0, 50.0, INF])
@pytest.mark.parametrize("tension", [20.0, 60.0, 120.0])
def test_headings_23_deg_stable_for_all_conditions(hb, tension):
    """(a) "dynamically stable at heading angles of +-23 degrees ... for all current speed, tension, and
    cable length conditions", with the report's estimate of N'_v from the slope of Eq. (15b)."""
    case = cable_case(hb, static_tension=tension * LBF)
    for u in (0.05, 0.5, 1.0, 2.0, 5.0, 20.0, INF):
        eq = S.horizontal_equilibria(case, u)
        assert len(eq) == 3, f"u = {u} m/s"
        assert eq[0].stable and eq[2].stable and eq[2].derivative > 0 and "slope" in eq[2].assumption, \
            f"u = {u} m/s: {eq}"


def test_eq17_reproduced_from_c12():
    """Eq. (17) from (C12) with Table 5.  The three consistent coefficients agree within 3 %: the
    half-unit rounding of Table 5 alone moves them by 0.016, 0.010 and 0.38 (b2, c0, d1), i.e. 0.9 %,
    1.4 % and 1.5 %, plus the printing of (17).  The fourth, the tension part of the s' coefficient,
    is c1 = -(N'_rdot - I'_z)/a = 56.2, not the printed 26.30; (17) also drops rho.  The printed 26.30
    cannot be what the report used for its limits: with it (C13) gives 0.95 knot for the 20 ft
    cable (1.35 knots if, as printed, rho is dropped in US units), with (C12) 1.73, and the report
    states 1.75."""
    e = S.eq17_coefficients(scheme_a())
    assert e["b2"] == pytest.approx(1.80, rel=0.03)
    assert e["c0"] == pytest.approx(-0.73, rel=0.03)
    assert e["d1"] == pytest.approx(24.60, rel=0.03)
    assert not e["c1"] == pytest.approx(26.30, rel=0.5)  # the printed value is not reproduced
    assert e["c1"] == pytest.approx(56.23, rel=1e-3)
    # the printed coefficients through (C13): b2 (c0 + c1 tau) > d1 tau
    tau_printed = -1.80 * -0.73 / (1.80 * 26.30 - 24.60)
    b = scheme_a().body
    u_printed = math.sqrt(b.static_tension / (0.5 * RHO_SEA * b.hull.length * 20 * FT * tau_printed))
    assert u_printed / KNOT == pytest.approx(0.95, abs=0.01)
    # literally as printed, T_s / (1/2 L h_B U^2) in lbf, ft, ft/s (rho dropped)
    u_literal = math.sqrt(60.0 / (0.5 * b.hull.length / FT * 20.0 * tau_printed)) * FT
    assert u_literal / KNOT == pytest.approx(1.35, abs=0.01)
    ours = S.horizontal_critical_speed(scheme_a()) / KNOT
    assert abs(ours - 1.75) < min(abs(u_printed / KNOT - 1.75), abs(u_literal / KNOT - 1.75))


def test_mass_properties_choice():
    """Table 5's m', I', x'_G (default) against the case's (m' 0.01045, I'_z 0.000824 with I_G proportional to
    the mass, issue 11): both reproduce the report's 1.75 and 1.10 knot within 0.02 knot (Table 5's: 1.730,
    1.094; the case's: 1.765, 1.116).  Table 5's I' = 0.00086 fits Table 1 neither way (REPORT-NOTES): the
    case's I'_z is 4 % below it."""
    for hb, report in ((20.0, 1.75), (50.0, 1.10)):
        case = cable_case(hb)
        table = S.horizontal_critical_speed(case, source="table") / KNOT
        own = S.horizontal_critical_speed(case, source="case") / KNOT
        assert abs(table - report) < 0.02 and abs(own - report) < 0.02, f"h_B = {hb} ft: table {table}, case {own}"
        assert own > table, f"h_B = {hb} ft"  # the lighter case body is stable up to a higher speed
    mp = S.mass_properties(scheme_a(), "case")
    assert mp.m == pytest.approx(TABLE_5.m_prime, rel=0.03) and mp.i_z == pytest.approx(TABLE_5.i_prime, rel=0.05)
    # the vertical limit does not depend on it (the restoring uses the case's weight)
    v = vertical_case()
    assert S.vertical_critical_speeds(v, source="case")[0] == pytest.approx(S.vertical_critical_speeds(v)[0],
                                                                            rel=1e-9)
    with pytest.raises(Exception, match="mass_properties"):
        S.mass_properties(v, "other")


def test_critical_speed_inf_when_stable_everywhere():
    """A negative M'_w (stabilising) gives stability at every speed: critical speed inf."""
    d = dataclasses.replace(TABLE_5, m_w=-0.001)
    assert S.vertical_critical_speeds(vertical_case(), derivatives=d) == (INF, INF)


# -- Routh-Hurwitz against the systems' eigenvalues -------------------------------------------
def _sorted(z):
    z = np.asarray(z)
    return z[np.lexsort((z.imag, z.real))]


@pytest.mark.parametrize("hb", [20.0, 50.0])
def test_polynomials_are_the_characteristic_polynomials_of_the_systems(hb):
    case = cable_case(hb, zg=-0.19 * FT)
    for u in (0.3, 1.0, 3.0):
        ev = S.vertical_eigenvalues(case, u, alpha0=0.1, m_w=0.002)
        roots = np.roots(S.vertical_polynomial(case, u, alpha0=0.1, m_w=0.002))
        np.testing.assert_allclose(_sorted(ev), _sorted(roots), rtol=1e-8, atol=1e-10, err_msg=f"vertical, u = {u}")
        ev = S.horizontal_eigenvalues(case, u)
        roots = np.roots(S.horizontal_cubic(case, u))
        np.testing.assert_allclose(_sorted(ev), _sorted(roots), rtol=1e-8, atol=1e-10, err_msg=f"horizontal, u = {u}")


def test_routh_hurwitz_determinants_known_polynomials():
    assert S.hurwitz_stable([1, 6, 11, 6])  # (s+1)(s+2)(s+3)
    assert not S.hurwitz_stable([1, 1, 1, 6])  # b c - a d = 1 - 6 < 0 (C13 b fails)
    assert not S.hurwitz_stable([1, 2, -1, 1])  # a sign change (C13 a fails)
    assert S.hurwitz_stable([1, 3, 2, 0])  # structural zero root stripped: s (s+1)(s+2)
    np.testing.assert_allclose(S.routh_hurwitz([1, 6, 11, 6]), [6, 60, 360])


@settings(max_examples=80, deadline=None)
@given(speed=st.floats(0.05, 10.0), hb=st.sampled_from([10.0, 20.0, 50.0, 200.0, INF]),
       tension=st.floats(20.0, 120.0), n_v=st.floats(-0.02, 0.02), m_w=st.floats(-0.02, 0.02),
       alpha0=st.floats(0.0, 0.6))
def test_verdicts_agree_with_eigenvalues(speed, hb, tension, n_v, m_w, alpha0):
    """Routh-Hurwitz (C13 and its quartic analogue) agrees with the sign of the real parts of the
    eigenvalues of the state matrices ((C3)-(C4) and (C10)-(C11)), away from the margin itself."""
    case = cable_case(hb, static_tension=tension * LBF, zg=-0.19 * FT)
    n0 = int(math.isinf(hb))
    ev = S.horizontal_eigenvalues(case, speed, n_v=n_v)
    ev = ev[np.argsort(np.abs(ev))[n0:]]
    assume(np.min(np.abs(ev.real)) > 1e-7)
    assert S.hurwitz_stable(S.horizontal_cubic(case, speed, n_v=n_v)) == bool(np.all(ev.real < 0)), \
        f"horizontal: Routh-Hurwitz disagrees with the eigenvalues {ev}"
    ev = S.vertical_eigenvalues(case, speed, alpha0=alpha0, m_w=m_w)
    ev = ev[np.argsort(np.abs(ev))[2 * n0:]]  # free surge drift: two zero roots with an infinite cable
    assume(np.min(np.abs(ev.real)) > 1e-7)
    assert S.hurwitz_stable(S.vertical_polynomial(case, speed, alpha0=alpha0, m_w=m_w)) == bool(np.all(ev.real < 0)), \
        f"vertical: Routh-Hurwitz disagrees with the eigenvalues {ev}"


@settings(max_examples=40, deadline=None)
@given(speed=st.floats(0.1, 20.0), hb=st.sampled_from([20.0, 50.0, INF]))
def test_symmetric_in_angle(speed, hb):
    case = cable_case(hb, zg=-0.19 * FT)
    for plane, eqs in (("vertical", S.vertical_equilibria(case, speed)),
                       ("horizontal", S.horizontal_equilibria(case, speed))):
        angles = np.array([e.angle for e in eqs])
        np.testing.assert_allclose(angles, -angles[::-1], atol=0, err_msg=plane)
        assert [e.stable for e in eqs] == [e.stable for e in eqs[::-1]], plane
        assert [e.derivative for e in eqs] == [e.derivative for e in eqs[::-1]], f"{plane}: derivatives not symmetric"
    a = 0.3
    np.testing.assert_array_equal(S.vertical_polynomial(case, speed, alpha0=a, m_w=float(moment_slope(case, a))),
                                  S.vertical_polynomial(case, speed, alpha0=-a, m_w=float(moment_slope(case, -a))))


# -- beyond the report ------------------------------------------------------------------------
@pytest.mark.parametrize("hb", [20.0, 50.0])
def test_earth_kinematics_zero_heading_diverges(hb):
    """With the cable force on the earth-fixed displacement (y' = v + U psi_6) the yaw angle itself
    makes a lateral flow, the static yaw moment (slope of 15b, N'_v < 0) has no restoring partner
    and the zero heading diverges (a real positive root) at every speed; the report's (C10) form
    does not contain this term.  A finding, not a report value."""
    case = cable_case(hb)
    for u in (0.1, 0.5, 1.0, 3.0):
        ev = S.horizontal_eigenvalues(case, u, kinematics="earth")
        real_pos = ev[(np.abs(ev.imag) < 1e-12) & (ev.real > 0)]
        assert real_pos.size == 1, f"u = {u} m/s: eigenvalues {ev}"
    assert S.horizontal_critical_speed(case, kinematics="earth") is None
    # the report's kinematics: stable at 0.5 knot
    ev = S.horizontal_eigenvalues(case, 0.5 * KNOT)
    assert_all(ev.real < 0, "report's kinematics stable at 0.5 knot", eigenvalue=ev)


def test_steady_attitude_against_speed():
    case = scheme_a()  # 20 ft cable
    u = np.array([0.0, 0.5, 1.0, 2.0, 3.0]) * KNOT
    att = S.steady_attitude(case, u)
    assert np.isnan(att.equilibrium_heading[0]) and att.cable_deflection[0] == 0.0
    np.testing.assert_allclose(att.equilibrium_heading[1:], att.equilibrium_heading[1])
    assert att.equilibrium_heading[1] / DEG == pytest.approx(21.88, abs=0.01)
    np.testing.assert_array_equal(att.zero_heading_stable, [False, True, True, False, False])
    np.testing.assert_array_equal(att.equilibrium_pitch[:4], 0.0)
    assert att.equilibrium_pitch[4] > 0  # above 2.39 knots the stable pitch leaves zero
    with pytest.raises(Exception, match="speed"):
        S.steady_attitude(case, [INF])
