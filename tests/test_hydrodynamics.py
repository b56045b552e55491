"""Strip hydrodynamics (App. A, B): analytic limits and an independent pressure integration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import assert_all

from moored_body import coefficients, excitation, scheme_a
from moored_body.model.hydrodynamics import spheroid_added_mass_coefficient
from moored_body.model.units import FT, RHO_SEA, G
from moored_body.model.waves import depth_factors, wavenumber


def test_spheroid_added_mass_limits():
    # sphere: k1 = 1/2 (Lamb); a long slender spheroid tends to 0
    assert spheroid_added_mass_coefficient(1.0, 0.4999999) == pytest.approx(0.5, rel=1e-4)
    # Lamb's table: L/D = 10 gives k1 = 0.021
    assert spheroid_added_mass_coefficient(10.0, 0.5) == pytest.approx(0.021, abs=0.0005)
    k = spheroid_added_mass_coefficient(20.104, 0.875)
    assert 0 < k < 0.021  # (B1-a) corrected to positive: Scheme A is L/D = 11.5


def test_added_mass_matrix_symmetric_and_strip_values():
    case = scheme_a()
    c = coefficients(case)
    a = c.added_mass_matrix()[0]
    np.testing.assert_allclose(a, a.T, rtol=1e-5, atol=1e-8, equal_nan=False, err_msg="added mass matrix symmetric")
    vol = case.body.hull.volume
    # a22 = rho pi R^2 (1 + R^2 / 2 h_c^2): within R0^2/2h_c^2 = 0.09 % of rho V
    assert c.a22[0] == pytest.approx(RHO_SEA * vol, rel=1e-3) and c.a22[0] > RHO_SEA * vol
    # A26 = integral x a22 = rho V x_B (1 + small), x_B = W x_G / B
    assert c.a26[0] == pytest.approx(RHO_SEA * vol * case.body.x_b, rel=2e-3)
    # eigenvalues of the total inertia are positive
    m = c.mass_matrix()[0] + a
    ev = np.linalg.eigvalsh(m)
    assert_all(ev > 0, "eigenvalues of the total inertia positive", eigenvalue=ev)


def _surface_froude_krylov(case, omega):
    """Froude-Krylov force (x, z) by integrating the incident pressure over the actual surface.

    Independent of (A14): exact cosh K(z+h) variation over each section, the hull's own
    normal, and the stern transom; no expansion in K R.
    """
    b, hull = case.body, case.body.hull
    h, hc = case.mooring.depth, case.h_c
    k = float(wavenumber(np.array([omega]), h)[0])
    beta = case.heading
    t, wt = np.polynomial.legendre.leggauss(200)
    r0, lt, rt0 = hull.radius, hull.tail_length, hull.tail_radius
    edges = [0.0, r0, hull.length - lt, hull.length]
    s = np.concatenate([(t + 1) / 2 * (b_ - a_) + a_ for a_, b_ in zip(edges[:-1], edges[1:])])
    ws = np.concatenate([wt * (b_ - a_) / 2 for a_, b_ in zip(edges[:-1], edges[1:])])
    th = np.linspace(0, 2 * np.pi, 129)[:-1]
    wth = 2 * np.pi / th.size
    r = hull.radius_at(s)
    # R dR/ds, exact per segment: nose R^2 = 2 r0 s - s^2, cylinder 0, straight taper
    rdr = np.where(s < r0, r0 - s, np.where(s <= edges[2], 0.0, r * (rt0 - r0) / lt))
    dr = rdr / np.where(r > 0, r, 1.0)
    x = b.x_nose - s
    S, TH = np.meshgrid(s, th, indexing="ij")
    R, DR, X = r[:, None], dr[:, None], x[:, None]
    y, zz = R * np.cos(TH), R * np.sin(TH)
    phase = np.exp(1j * k * (X * math.cos(beta) + y * math.sin(beta)))
    p = 1j * RHO_SEA * G * np.cosh(k * (hc + zz)) / np.cosh(k * h) * phase
    # outward area vector of the surface of revolution x = x_nose - s: (R R', R cos, R sin) ds dth
    w2 = ws[:, None] * wth
    fx = -np.sum(p * R * DR * w2)
    fz = -np.sum(p * R * np.sin(TH) * w2)
    # stern transom (outward normal -x), radius r_t at x_tail
    rt, xt = hull.tail_radius, b.x_nose - hull.length
    rr, wr = np.polynomial.legendre.leggauss(40)
    rho_ = (rr + 1) / 2 * rt
    wrho = wr * rt / 2
    RR, TT = np.meshgrid(rho_, th, indexing="ij")
    pt = 1j * RHO_SEA * G * np.cosh(k * (hc + RR * np.sin(TT))) / np.cosh(k * h) * np.exp(
        1j * k * (xt * math.cos(beta) + RR * np.cos(TT) * math.sin(beta)))
    fx += np.sum(pt * RR * wrho[:, None] * wth)  # -p * (-1)
    return fx, fz


@pytest.mark.parametrize("lam_ft, beta_deg", [(300.0, 180.0), (800.0, 135.0), (1500.0, 180.0)])
def test_froude_krylov_part_against_surface_pressure_integration(lam_ft, beta_deg):
    case = scheme_a(heading=math.radians(beta_deg))
    k = 2 * math.pi / (lam_ft * FT)
    omega = math.sqrt(G * k * math.tanh(k * case.mooring.depth))
    fx, fz = _surface_froude_krylov(case, omega)
    f = excitation(case, np.array([omega]))[0, 0]
    # (A14-a) is Froude-Krylov only; the heave FK part is F3 / [2 + R^2/(2 h_c^2)] by section
    s, w, r = case.body.hull.nodes()
    x = case.body.x_nose - s
    gam, dlt = depth_factors(np.array([k]), case.mooring.depth, case.h_c, case.axis_depth)
    fk3 = -1j * RHO_SEA * G * k * dlt[0] * np.sum(w * np.pi * r**2 * np.exp(1j * k * x * math.cos(case.heading)))
    kr2 = (k * case.body.hull.radius) ** 2  # the strip formulas are leading order in K R
    assert abs(f[0] - fx) <= (3 * kr2 + 1e-5) * abs(fx)  # measured: 4e-5 at 300 ft, 2e-6 beyond
    assert abs(fk3 - fz) <= (3 * kr2 + 1e-5) * abs(fz)


def test_long_wave_limit_of_vertical_force():
    case = scheme_a()
    omega = np.array([0.02])
    f = excitation(case, omega)[0, 0]
    k = float(wavenumber(omega, case.mooring.depth)[0])
    g, d = depth_factors(np.array([k]), case.mooring.depth, case.h_c, case.axis_depth)
    s, w, r = case.body.hull.nodes()
    b = 2 + r**2 / (2 * case.h_c**2)
    expect = -1j * RHO_SEA * G * k * d[0] * np.sum(w * np.pi * r**2 * b)
    assert f[2] == pytest.approx(expect, rel=1e-3)


def test_heading_symmetry_of_excitation():
    w = np.linspace(0.25, 1.4, 20)
    a = excitation(scheme_a(heading=math.radians(60)), w)[0]
    b = excitation(scheme_a(heading=math.radians(-60)), w)[0]
    np.testing.assert_allclose(a[:, [0, 2, 3]], b[:, [0, 2, 3]], rtol=1e-12, atol=1e-8, equal_nan=False,
                               err_msg="surge, heave, pitch excitation (columns 0, 2, 3) even in heading")
    np.testing.assert_allclose(a[:, [1, 4]], -b[:, [1, 4]], rtol=1e-12, atol=1e-8, equal_nan=False,
                               err_msg="sway, yaw excitation (columns 1, 4) odd in heading")


def test_deep_water_limit_matches_infinite_depth():
    w = np.linspace(0.3, 1.4, 12)
    deep = scheme_a(depth=math.inf, cable_length=math.inf, submergence=100 * FT)
    fin = scheme_a(depth=20000 * FT, cable_length=19900 * FT)
    fd, ff = excitation(deep, w)[0], excitation(fin, w)[0]
    np.testing.assert_allclose(fd, ff, rtol=1e-6, atol=1e-12 * np.abs(fd).max(), equal_nan=False,
                               err_msg="excitation, infinite depth against 20000 ft")


def test_short_waves_die_out():
    f = excitation(scheme_a(), np.array([6.0]))[0, 0]  # lambda ~ 1.7 m at 30 m depth: e^-110
    assert_all(np.abs(f) < 1e-30, "excitation at omega = 6 rad/s below 1e-30", force=f)
