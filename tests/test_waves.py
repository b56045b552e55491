"""Dispersion, depth factors and the Pierson-Moskowitz sea (Eq. 3, A6, Eq. 13, Table 3)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from helpers import assert_all
from hypothesis import given, settings
from hypothesis import strategies as st

from moored_body import ParameterError
from moored_body.model.units import FT, G
from moored_body.model.waves import (
    depth_factors,
    omega_from_wavelength,
    pm_characteristics,
    pm_moment,
    pm_spectrum,
    wavelength_from_omega,
    wavenumber,
)


@settings(max_examples=200, deadline=None)
@given(omega=st.floats(1e-3, 20.0), depth=st.floats(0.1, 1e5))
def test_dispersion_solves_eq3(omega, depth):
    k = wavenumber(np.array([omega]), depth)[0]
    assert omega**2 == pytest.approx(G * k * math.tanh(k * depth), rel=1e-12)
    lam = 2 * math.pi / k
    assert omega_from_wavelength(lam, depth) == pytest.approx(omega, rel=1e-12)


def test_dispersion_limits():
    w = np.array([0.01, 0.02])
    h = 5.0
    # shallow: omega = K sqrt(g h) to O((Kh)^2)
    np.testing.assert_allclose(wavenumber(w, h), w / math.sqrt(G * h), rtol=1e-4, atol=1e-8, equal_nan=False,
                               err_msg="shallow-water wavenumber")
    # deep: omega^2 = g K
    w = np.array([2.0, 5.0])
    np.testing.assert_allclose(wavenumber(w, 1000.0), w**2 / G, rtol=1e-12, atol=1e-8, equal_nan=False,
                               err_msg="deep-water wavenumber, 1000 m")
    np.testing.assert_allclose(wavenumber(w, math.inf), w**2 / G, rtol=0, atol=1e-8, equal_nan=False,
                               err_msg="deep-water wavenumber, infinite depth")


def test_depth_factors_match_hyperbolic_definitions():
    k = np.array([1e-4, 0.01, 0.1, 0.3])
    h, hc = 36.0, 6.4
    g, d = depth_factors(k, h, hc, h - hc)
    np.testing.assert_allclose(g, np.cosh(k * hc) / np.cosh(k * h), rtol=1e-12, atol=1e-8, equal_nan=False,
                               err_msg="gamma = cosh K h_c / cosh K h")
    np.testing.assert_allclose(d, np.sinh(k * hc) / np.cosh(k * h), rtol=1e-12, atol=1e-8, equal_nan=False,
                               err_msg="delta = sinh K h_c / cosh K h")
    # no overflow for huge K h, and the deep-water limit exp(-K d)
    g, d = depth_factors(np.array([50.0]), 1e4, 100.0, 1e4 - 100.0)
    assert_all(np.isfinite(g), "gamma finite for huge K h", gamma=g)
    assert g[0] == 0.0
    g, d = depth_factors(k, math.inf, math.inf, 30.0)
    np.testing.assert_allclose(g, np.exp(-k * 30.0), rtol=1e-5, atol=1e-8, equal_nan=False,
                               err_msg="deep-water gamma = exp(-K d)")
    np.testing.assert_allclose(d, g, rtol=1e-5, atol=1e-8, equal_nan=False, err_msg="deep-water delta = gamma")


def test_pm_spectrum_area_and_moments():
    hs = 4.0
    w = np.linspace(0.05, 30.0, 200_001)
    m0 = np.trapezoid(pm_spectrum(w, hs), w)
    assert m0 == pytest.approx(pm_moment(0, hs), rel=1e-6)
    tail = 0.0081 * G**2 / (2 * w[-1] ** 2)  # integral of A0 omega^-3 beyond the grid
    assert np.trapezoid(w**2 * pm_spectrum(w, hs), w) + tail == pytest.approx(pm_moment(2, hs), rel=1e-5)
    # Eq. (13)'s B0 = 33.561/h^2 (ft) makes h_1/3 = 4 sqrt(m0) to 0.03 % (0.0324 g^2 would be exact)
    assert 4 * math.sqrt(m0) == pytest.approx(hs, rel=5e-4)


def test_table3_every_row(table3):
    hs = table3[:, 1] * FT
    c = pm_characteristics(hs)
    # period of maximum energy and average (zero-crossing) period: within 1 % (issue), in fact 0.35 %
    np.testing.assert_allclose(c["peak_period"], table3[:, 4], rtol=0.01, atol=0, equal_nan=False,
                               err_msg="peak period against Table 3")
    np.testing.assert_allclose(c["average_period"], table3[:, 5], rtol=0.01, atol=0, equal_nan=False,
                               err_msg="average period against Table 3")
    # significant range (3 % / 95 % co-cumulative energy): within the printed rounding, 0.005 s
    np.testing.assert_allclose(c["significant_period_range"], table3[:, 2:4], rtol=0, atol=0.0051, equal_nan=False,
                               err_msg="significant period range against Table 3")
    # average wavelength (2/3 of the deep-water wavelength of the average period): 0.2 %; the
    # table's values sit 0.08 % above ours throughout, as if computed with g = 32.2 ft/s^2
    np.testing.assert_allclose(c["average_wavelength"] / FT, table3[:, 6], rtol=0.002, atol=0.005, equal_nan=False,
                               err_msg="average wavelength (ft) against Table 3")


def test_bad_inputs():
    with pytest.raises(ParameterError):
        pm_spectrum(np.array([1.0]), -1.0)
    with pytest.raises(ParameterError):
        wavenumber(np.array([-1.0]), 10.0)
    with pytest.raises(ParameterError):
        wavelength_from_omega(np.array([np.nan]))
