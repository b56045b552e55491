"""Regular-wave motions and tension (Eqs. 5-11): Table 2, Figure 3-4 statements, limits, fixed point."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import assert_all
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from moored_body import ParameterError, coefficients, excitation, natural_frequencies, rao, scheme_a
from moored_body.frequency.rao import EQ_LIN
from moored_body.model.units import FT, LBF, RHO_SEA


def _table2_case(row):
    ts, hb, zg = row[:3]
    if math.isinf(hb):
        return scheme_a(static_tension=ts * LBF, zg=zg * FT, depth=math.inf, cable_length=math.inf)
    return scheme_a(static_tension=ts * LBF, zg=zg * FT, depth=120 * FT, cable_length=hb * FT)


def test_table2_all_rows_within_3_percent(table2):
    """Table 2, 16 rows, report formulas.  Measured: worst 1.0 % (surge); pitch within 0.54 %; surge ~1 % low
    (A11 from the corrected, positive (B1-a); the table's surge column matches m alone, i.e. it looks
    computed with A11 ~ 0)."""
    cases = [_table2_case(r) for r in table2]
    nf = natural_frequencies(cases)
    ours = np.stack([nf.pitch, nf.surge, nf.sway_yaw], axis=1)
    ref = table2[:, 3:6]
    finite = ref > 0
    axes = ("row", "column")  # columns: pitch, surge, sway-yaw
    assert_all(~finite | (np.abs(ours / np.where(finite, ref, 1.0) - 1) < 0.03), "within 3 % of Table 2",
               axes=axes, ours=ours, table2=ref)
    assert_all(ours[~finite] == 0.0, "zero natural frequency where Table 2 has none",
               row=np.nonzero(~finite)[0], column=np.nonzero(~finite)[1], ours=ours[~finite])  # infinite cable


def test_table2_pitch_within_0p6_and_sway_yaw_within_1_percent(table2):
    """Issue 11: with I_G proportional to the mass (Table 1's uniform mass distribution) the pitch rows
    come within 0.6 % (measured: 0.29 % rms, max 0.54 %, no trend in T_s; with the former linear
    interpolation of I_G in T_s 0.90 % rms, max 1.5 %) and the sway-yaw rows within 1 % (max 0.41 %)."""
    cases = [_table2_case(r) for r in table2]
    nf = natural_frequencies(cases)
    for j, (mode, ours, bound) in enumerate((("pitch", nf.pitch, 0.006), ("sway_yaw", nf.sway_yaw, 0.01))):
        ref = table2[:, 3 + 2 * j]
        finite = ref > 0
        err = ours[finite] / ref[finite] - 1
        assert_all(np.abs(err) < bound, f"Table 2 {mode} within {bound:.1%}", row=np.nonzero(finite)[0],
                   ours=ours[finite], table2=ref[finite], rel_err=err)


def test_coupled_eigenfrequencies_near_uncoupled():
    nf = natural_frequencies(scheme_a())
    surge_c, pitch_c, zero, sway_c = nf.coupled[0]
    # weak surge-pitch coupling (report): within 1 %
    assert pitch_c == pytest.approx(nf.pitch[0], rel=0.01)
    assert surge_c == pytest.approx(nf.surge[0], rel=0.01)
    # yaw has no restoring, and strong sway-yaw inertial coupling raises the sway frequency
    assert zero == 0.0 and sway_c > nf.sway_yaw[0] * 1.03


LAM_PEAK_FT = np.linspace(900, 1400, 501)


def _peak(cda_ft, lam_ft=LAM_PEAK_FT):
    r = rao(scheme_a(), wavelength=lam_ft * FT, cda=cda_ft * FT)
    a = np.abs(r.pitch[0])
    i = int(np.argmax(a))
    return lam_ft[i], r.omega[0, i], a[i]


def test_figure3_pitch_resonance_location():
    """Figure 3: resonance at "about 1100 feet, which according to Eq. (3) corresponds to 0.325 rad/s".
    Under Eq. (3) at 120 ft depth 0.325 rad/s is 1122 ft and 1100 ft is 0.331 rad/s, so "about"
    carries 2 %.  Ours: 1118-1128 ft, 0.3260-0.3235 rad/s for C_D A = 0.2-2 ft (the damping moves the
    peak by 0.8 %).  Tolerance: 2 % on the frequency, 5 % on the wavelength ("about")."""
    for cda in (0.2, 1.0, 2.0):
        lam, w, _ = _peak(cda)
        assert lam == pytest.approx(1100.0, rel=0.05), f"C_D A = {cda} ft"
        assert w == pytest.approx(0.325, rel=0.02), f"C_D A = {cda} ft"


def test_figure3_damping_matters_only_near_resonance():
    lam = np.array([200.0, 300.0, 500.0, 700.0]) * FT
    lo = rao(scheme_a(), wavelength=lam, cda=0.2 * FT).amplitudes()
    hi = rao(scheme_a(), wavelength=lam, cda=2.0 * FT).amplitudes()
    for m in ("surge", "pitch", "tension"):
        np.testing.assert_allclose(lo[m], hi[m], rtol=0.01, atol=1e-8, equal_nan=False, err_msg=m)


def test_figure4_peak_scales_roughly_as_inverse_sqrt_of_cda():
    cda = np.array([0.5, 1.0, 2.0])
    peaks = np.array([_peak(c)[2] for c in cda])
    slope = np.polyfit(np.log(cda), np.log(peaks), 1)[0]
    # "roughly proportional to the inverse square root"; measured -0.50 (the non-resonant
    # background adds to the peak); tolerance: within 0.1 of -1/2
    assert slope == pytest.approx(-0.5, abs=0.1)


def test_tension_about_17_lbf_per_ft_at_400ft_depth_600ft_wavelength():
    """Report text on Figure 10: 'about 17 pounds/foot'. Ours 16.88 lbf/ft; tolerance 5 % (read off a plot)."""
    r = rao(scheme_a(depth=400 * FT, cable_length=300 * FT), wavelength=np.array([600.0]) * FT)
    assert abs(r.tension[0, 0]) / (LBF / FT) == pytest.approx(17.0, rel=0.05)


def test_depth_family_worst_cases():
    """'the 120-foot water depth is a worst case for surge, sway, and yaw motion, and the 400-foot
    depth ... for pitch and tension' (Figures 6-10, RAOs over 200-1000 ft wavelengths, C_D A = 1 ft)."""
    lam = np.linspace(200, 1000, 81) * FT
    amp = {}
    for d, hb in ((120, 20), (200, 100), (400, 300)):
        head = rao(scheme_a(depth=d * FT, cable_length=hb * FT), wavelength=lam).amplitudes()
        beam = rao(scheme_a(depth=d * FT, cable_length=hb * FT, heading=math.pi / 2), wavelength=lam).amplitudes()
        amp[d] = {"surge": head["surge"].max(), "pitch": head["pitch"].max(), "tension": head["tension"].max(),
                  "sway": beam["sway"].max(), "yaw": beam["yaw"].max()}
    for m in ("surge", "sway", "yaw"):
        assert amp[120][m] > amp[200][m] > amp[400][m], m
    for m in ("pitch", "tension"):
        assert amp[400][m] > amp[120][m], m


def _direct(case, omega, cda, r):
    """Re-solve Eqs. (5)-(8), (10) with numpy.linalg, the damping taken from the returned amplitudes."""
    c = coefficients(case)
    f = excitation(case, omega)[0]
    out = []
    for j, w in enumerate(omega):
        a1, a2, a5, a6 = (abs(getattr(r, m)[0, j]) for m in ("surge", "sway", "pitch", "yaw"))
        k = EQ_LIN * RHO_SEA * w * cda
        b55, b22, b26 = k * a5 * c.g55[0], k * a2 * c.g22[0], k * a6 * c.g26[0]
        b62, b66 = k * a2 * c.g62[0], k * a6 * c.g55[0]
        m, zg, xg = c.m[0], c.z_g[0], c.x_g[0]
        zsp = np.array([[-w**2 * (m + c.a11[0]) + c.c11[0], -w**2 * m * zg + c.c15[0]],
                        [-w**2 * m * zg + c.c15[0], -w**2 * (c.i_y[0] + c.a55[0]) - 1j * w * b55 + c.c55[0]]])
        x1, x5 = np.linalg.solve(zsp, f[j, [0, 3]])
        mx = m * xg + c.a26[0]
        zsy = np.array([[-w**2 * (m + c.a22[0]) - 1j * w * b22 + c.c11[0], -w**2 * mx - 1j * w * b26],
                        [-w**2 * mx - 1j * w * b62, -w**2 * (c.i_z[0] + c.a66[0]) - 1j * w * b66]])
        x2, x6 = np.linalg.solve(zsy, f[j, [1, 4]])
        b35 = k * abs(x5) * c.g35[0]
        t3 = f[j, 2] + (w**2 * (-m * xg + c.a35[0]) + 1j * w * b35) * x5  # Eq. (10)
        out.append((x1, x2, x5, x6, t3))
    return np.array(out).T


@pytest.mark.parametrize("method", ["auto", "iterate"])
@pytest.mark.parametrize("heading", [math.pi, math.pi / 2, math.radians(135)])
def test_fixed_point_verified_by_substitution(method, heading):
    case = scheme_a(heading=heading)
    omega = np.linspace(0.15, 1.2, 40)
    r = rao(case, omega=omega, cda=0.6 * FT, method=method)
    assert_all(r.converged, "RAO fixed point converged", axes=("case", "omega"), omega=r.omega)
    x = _direct(case, omega, 0.6 * FT, r)
    for i, m in enumerate(("surge", "sway", "pitch", "yaw", "tension")):
        got = getattr(r, m)[0]
        np.testing.assert_allclose(got, x[i], rtol=1e-8, atol=1e-12 * np.abs(x[i]).max(), equal_nan=False, err_msg=m)


def test_closed_form_and_iteration_agree():
    lam = np.linspace(300, 2000, 80) * FT
    a = rao(scheme_a(), wavelength=lam, method="auto")
    b = rao(scheme_a(), wavelength=lam, method="iterate")
    np.testing.assert_allclose(a.pitch, b.pitch, rtol=1e-8, atol=1e-8, equal_nan=False, err_msg="pitch")
    np.testing.assert_allclose(a.tension, b.tension, rtol=1e-8, atol=1e-8, equal_nan=False, err_msg="tension")


def test_surge_drag_reduces_surge_near_resonance():
    case = scheme_a()
    w = np.array([0.18, 0.19])
    free = rao(case, omega=w)
    damped = rao(case.replace(surge_drag=50.0), omega=w)
    assert_all(damped.converged, "RAO fixed point converged", axes=("case", "omega"), omega=damped.omega)
    assert_all(np.abs(damped.surge) < np.abs(free.surge), "surge drag reduces |surge|", axes=("case", "omega"),
               damped=np.abs(damped.surge), free=np.abs(free.surge))


def test_short_and_long_wave_limits():
    # short waves: excitation ~ exp(-K d) -> responses vanish
    r = rao(scheme_a(), wavelength=np.array([15.0, 300.0]) * FT)  # e^{-K d} = 8e-19 at 15 ft
    assert_all(np.abs(r.pitch[0, 0]) < 1e-15 * np.abs(r.pitch[0, 1]), "pitch at 15 ft below 1e-15 of 300 ft",
               short=np.abs(r.pitch[0, 0]), long=np.abs(r.pitch[0, 1]))
    assert_all(np.abs(r.tension[0, 0]) < 1e-15 * np.abs(r.tension[0, 1]), "tension at 15 ft below 1e-15 of 300 ft",
               short=np.abs(r.tension[0, 0]), long=np.abs(r.tension[0, 1]))
    # long waves in deep water: the body follows the water particles, |surge|/A -> gamma ~ 1 ... but
    # with the cable restoring it is quasi-static: xi_1 -> F1 / (T_s/h_B) as omega -> 0
    case = scheme_a()
    w = np.array([0.002])  # omega^2 (m + A11) / (T_s/h_B) = 1e-4
    r = rao(case, omega=w, cda=0.0)
    c = coefficients(case)
    f = excitation(case, w)[0, 0]
    det = c.c11[0] * c.c55[0] - c.c15[0] ** 2
    x1_static = (f[0] * c.c55[0] - c.c15[0] * f[3]) / det
    assert r.surge[0, 0] == pytest.approx(x1_static, rel=1e-3)


def test_heading_symmetry():
    lam = np.linspace(200, 1600, 30) * FT
    a = rao(scheme_a(heading=math.radians(40)), wavelength=lam).amplitudes()
    b = rao(scheme_a(heading=math.radians(-40)), wavelength=lam).amplitudes()
    for m in a:
        np.testing.assert_allclose(a[m], b[m], rtol=1e-9, atol=1e-8, equal_nan=False, err_msg=m)


def test_validity_flags():
    r = rao(scheme_a(depth=400 * FT, cable_length=300 * FT), wavelength=np.array([600.0]) * FT, cda=5.0 * FT)
    # C_D = 1, A = 5 ft: |T_03| = 17 lbf/ft * 5 ft = 85 lbf > 60 lbf: Eq. (11) violated
    assert r.flags["tension_limit"][0, 0]
    assert r.tension_limit_amplitude[0, 0] / FT == pytest.approx(60 / 16.88, rel=0.01)
    r = rao(scheme_a(), wavelength=np.array([300.0]) * FT, cda=0.1 * FT)
    assert not any(v[0, 0] for v in r.flags.values())


case_params = st.fixed_dictionaries({
    "depth_ft": st.floats(60.0, 2000.0),
    "sub_ft": st.floats(10.0, 400.0),
    "ts_lbf": st.floats(5.0, 500.0),
    "heading_deg": st.floats(-180.0, 180.0),
    "zg_ft": st.floats(-0.5, 0.0),
    "cda_ft": st.floats(0.0, 5.0),
})


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(p=case_params)
def test_property_finite_nonnegative_converged(p):
    d = p["depth_ft"]
    sub = min(p["sub_ft"], d - 3.0)
    case = scheme_a(depth=d * FT, cable_length=(d - sub) * FT, static_tension=p["ts_lbf"] * LBF,
                    heading=math.radians(p["heading_deg"]), zg=p["zg_ft"] * FT)
    r = rao(case, omega=np.linspace(0.1, 1.5, 15), cda=p["cda_ft"] * FT)
    for m, a in r.amplitudes().items():
        assert_all(np.isfinite(a), f"{m} amplitude finite", axes=("case", "omega"), amplitude=a)
        assert_all(a >= 0, f"{m} amplitude non-negative", axes=("case", "omega"), amplitude=a)
    assert_all(r.converged, "RAO fixed point converged", axes=("case", "omega"), omega=r.omega)


@pytest.mark.parametrize("kw", [
    {"cable_length": 130 * FT},  # longer than the 120 ft depth
    {"depth": 21 * FT},  # body not submerged (cable 20 ft + 1.75 ft diameter)
    {"static_tension": 0.0},
    {"heading": math.nan},
    {"cable_length": math.inf},  # infinite cable needs infinite depth
])
def test_invalid_cases_raise_clear_errors(kw):
    with pytest.raises(ParameterError) as e:
        scheme_a(**kw)
    assert "allowed" in str(e.value) and "Got:" in str(e.value)


def test_rao_rejects_bad_grids():
    with pytest.raises(ParameterError):
        rao(scheme_a(), omega=np.array([-1.0, 1.0]))
    with pytest.raises(ParameterError):
        rao(scheme_a(), wavelength=np.array([100.0]), omega=np.array([1.0]))
    with pytest.raises(ParameterError):
        rao(scheme_a(), omega=np.array([1.0]), cda=-1.0)
