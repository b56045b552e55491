"""Irregular seas (Eqs. 12-13): the report's conclusions, the stochastic fixed point, extremes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import assert_all

from moored_body import ParameterError, rao, scheme_a
from moored_body.frequency.seaway import CDA_ENVELOPE, GAUSS_LIN, default_omega, significant
from moored_body.model.units import DEG, FT, LBF
from moored_body.model.waves import pm_spectrum

HORIZONTAL_WORST = dict(depth=120 * FT, cable_length=20 * FT)  # Conclusions 5: surge, sway, yaw
VERTICAL_WORST = dict(depth=400 * FT, cable_length=300 * FT)  # pitch, tension (100 ft submergence)
ENV = np.array(CDA_ENVELOPE)


def _env(case, hs_ft, mode):
    s = significant(case, np.atleast_1d(hs_ft) * FT, cda=ENV)
    return s.envelope(mode)[1][0]


def test_conclusion6_sea_state_5_small_motions():
    """Conclusions 6, 'Sea State <= 5 (h_1/3 < 13 feet)': pitch <= 10 deg, yaw <= 1 deg (worst cases,
    upper edge of the C_D A envelope).  Ours at 13 ft: pitch 9.0 deg (400 ft depth), yaw 0.77 deg
    (120 ft depth, beam seas)."""
    pitch = _env(scheme_a(**VERTICAL_WORST), 13.0, "pitch")[0]
    yaw = _env(scheme_a(**HORIZONTAL_WORST, heading=math.pi / 2), 13.0, "yaw")[0]
    assert pitch / DEG <= 10.0
    assert yaw / DEG <= 1.0


def test_conclusion6_surge_sway_two_feet_differs_and_is_pinned():
    """Conclusions 6 says surge and sway 'do not exceed two feet' for h_1/3 < 13 ft.  Our undamped-surge
    (as the report) significant surge reaches 2 ft at h_1/3 = 11.3 ft and sway at 11.5 ft (120 ft depth,
    20 ft cable, head and beam seas), i.e. 2.76 ft and 2.64 ft at 13 ft.  Read as 'the height at which
    2 ft is reached', the report's >= 13 ft and our 11.3-11.5 ft differ by 12-13 %; we pin ours within
    15 % of 13 ft, a tolerance for a bound read off Figures 22 and 24.  Nothing is tuned to close it;
    the surge/sway RAOs come from the Froude-Krylov + diffraction forces (A14-a, b with gamma), which the
    surface pressure integration in test_hydrodynamics confirms."""
    hs = np.linspace(8.0, 14.0, 121)
    surge = significant(scheme_a(**HORIZONTAL_WORST), hs * FT, cda=ENV).envelope("surge")[1][0]
    sway = significant(scheme_a(**HORIZONTAL_WORST, heading=math.pi / 2), hs * FT, cda=ENV).envelope("sway")[1][0]
    h_surge = np.interp(2 * FT, surge, hs)
    h_sway = np.interp(2 * FT, sway, hs)
    for mode, h in (("surge", h_surge), ("sway", h_sway)):
        assert h == pytest.approx(13.0, rel=0.15), f"{mode}: 2 ft reached at h_1/3 = {h} ft"
        assert h < 13.0, f"{mode}: 2 ft reached at h_1/3 = {h} ft"  # the difference is real and documented


def test_conclusion6_tension_exceeds_static_in_sea_state_5_and_170_lbf_at_25ft():
    """'the significant amplitude of T_3 is about 170 pounds at h_1/3 = 25 feet' (400 ft depth) and
    'can exceed the nominal 60 pound static cable tension at even moderate sea states (h_1/3 > 10 feet
    for the 400 foot [depth])'.  Ours: 174-177 lbf (envelope) at 25 ft; 60 lbf reached at 10.1 ft.
    Tolerances: 5 % on the 170 lbf; the 10 ft threshold within 10 %."""
    case = scheme_a(**VERTICAL_WORST)
    lo, hi = significant(case, np.array([25.0]) * FT, cda=ENV).envelope("tension")
    assert lo[0, 0] / LBF == pytest.approx(170.0, rel=0.05)
    assert hi[0, 0] / LBF == pytest.approx(170.0, rel=0.05)
    hs = np.linspace(6.0, 14.0, 161)
    t = significant(case, hs * FT, cda=ENV).envelope("tension")[1][0]
    assert np.interp(60 * LBF, t, hs) == pytest.approx(10.0, rel=0.10)
    assert_all(significant(case, np.array([12.0]) * FT).flags["tension_limit"], "tension limit flagged at 12 ft")


def test_conclusion6_pitch_near_30_degrees_at_20ft():
    """'the pitch motion may be in excess of 30 degrees at h_1/3 = 20 feet', and Conclusion 4: in excess
    of 30 deg in sea states 6 and 7.  Ours (400 ft depth, C_D A = 0.2 ft edge; I_G proportional to the
    mass): 30.1 deg at 20 ft, 30 deg at 20.0 ft, 69 deg at 26 ft.  Tolerance: the 30-degree crossing
    within 10 % of 20 ft."""
    hs = np.linspace(16.0, 26.0, 101)
    p = significant(scheme_a(**VERTICAL_WORST), hs * FT, cda=ENV).envelope("pitch")[1][0]
    assert np.interp(30 * DEG, p, hs) == pytest.approx(20.0, rel=0.10)
    assert p[-1] > 30 * DEG


def test_figure21_damping_envelope_opens_only_in_high_seas():
    """'For sea states with significant waveheight less than about 17 feet ... resonant motion is not
    excited': the envelope is narrow below and opens above."""
    s = significant(scheme_a(), np.array([8.0, 12.0, 25.0, 35.0]) * FT, cda=ENV)
    lo, hi = s.envelope("pitch")
    width = (hi - lo)[0] / hi[0]
    assert width[0] < 0.02 and width[1] < 0.02 and width[2] > 0.2 and width[3] > 0.3
    # surge is undamped (no X_uu): no envelope at all
    lo, hi = s.envelope("surge")  # only the weak pitch coupling feels the damping
    np.testing.assert_allclose(lo, hi, rtol=2e-3, atol=1e-8, equal_nan=False, err_msg="surge envelope lower/upper edge")


def test_eq12_against_direct_quadrature():
    case = scheme_a()
    omega = default_omega(300)
    r = rao(case, omega=omega, cda=1.0 * FT)
    s = significant(case, np.array([5.0, 20.0]) * FT, cda=1.0 * FT, omega=omega)
    for j, h in enumerate((5.0, 20.0)):
        spec = pm_spectrum(omega, h * FT)
        m0 = np.sum(0.5 * (np.abs(r.pitch[0, 1:]) ** 2 * spec[1:] + np.abs(r.pitch[0, :-1]) ** 2 * spec[:-1])
                    * np.diff(omega))
        assert s.significant["pitch"][0, 0, j] == pytest.approx(2 * math.sqrt(m0), rel=1e-12), f"h_1/3 = {h} ft"


def test_stochastic_linearisation_is_a_fixed_point():
    case = scheme_a(heading=math.radians(150))
    hs = np.array([10.0, 25.0]) * FT
    s = significant(case, hs, damping="stochastic")
    assert_all(s.converged, "stochastic linearisation converged", axes=("case", "cda", "hs"), hs_ft=hs / FT)
    # at the fixed point the velocity sigma each mode's drag was linearised with equals the
    # response's own sqrt(m2) = sqrt(m0) 2 pi / T_z (computed independently from the outputs)
    for m in ("sway", "pitch", "yaw"):
        m0 = (s.significant[m] / 2) ** 2
        sigma_v = np.sqrt(m0) * 2 * np.pi / s.zero_crossing_period[m]
        np.testing.assert_allclose(s.damping_velocity_std[m], sigma_v, rtol=1e-7, atol=1e-8, equal_nan=False, err_msg=m)
    # and the answer is more damped than the report's lower envelope edge in high seas, because the
    # Gaussian velocity includes the whole wave-frequency response
    lo, hi = significant(case, hs, cda=ENV).envelope("pitch")
    assert s.significant["pitch"][0, 0, 1] < hi[0, 1]
    assert GAUSS_LIN == pytest.approx(math.sqrt(8 / math.pi))


def test_slack_rate_and_maxima_properties():
    lo = significant(scheme_a(static_tension=20 * LBF), np.array([10.0]) * FT)
    hi = significant(scheme_a(static_tension=120 * LBF), np.array([10.0]) * FT)
    assert lo.slack_rate[0, 0, 0] > hi.slack_rate[0, 0, 0] >= 0
    s = significant(scheme_a(), np.array([10.0]) * FT, duration=3 * 3600.0)
    t = s.zero_crossing_period["tension"][0, 0, 0]
    # with T_s -> 0 Rice's rate tends to the zero up-crossing rate 1/T_z
    tiny = significant(scheme_a(static_tension=1e-6), np.array([10.0]) * FT)
    assert tiny.slack_rate[0, 0, 0] == pytest.approx(3600.0 / tiny.zero_crossing_period["tension"][0, 0, 0],
                                                     rel=1e-6)
    # most probable maximum of N = 3h/T_z Rayleigh peaks: sqrt(2 ln N) sigma
    sig = s.significant["tension"][0, 0, 0] / 2
    assert s.most_probable_max["tension"][0, 0, 0] == pytest.approx(sig * math.sqrt(2 * math.log(3 * 3600 / t)))


def test_bad_seaway_inputs():
    with pytest.raises(ParameterError):
        significant(scheme_a(), np.array([-1.0]))
    with pytest.raises(ParameterError):
        significant(scheme_a(), np.array([1.0]), damping="magic")
    with pytest.raises(ParameterError):
        significant(scheme_a(), np.array([1.0]), omega=np.array([1.0, 0.5]))


def test_stochastic_unexcited_modes_have_zero_sigma_not_a_placeholder():
    # head seas excite no sway or yaw: their linearised drag velocity must be exactly 0
    s = significant(scheme_a(), np.array([10.0]) * FT, damping="stochastic")
    assert_all(s.converged, "stochastic linearisation converged", axes=("case", "cda", "hs"))
    assert s.damping_velocity_std["sway"][0, 0, 0] == 0.0 and s.damping_velocity_std["yaw"][0, 0, 0] == 0.0
    assert s.damping_velocity_std["pitch"][0, 0, 0] > 0
