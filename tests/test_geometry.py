"""Hull profile and mass properties against Table 1 (tier: the report's values, analytic limits)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from moored_body import Body, HullProfile, ParameterError, scheme_a_hull
from moored_body.model.geometry import LCB_A, VOLUME_A
from moored_body.model.units import FT, LBF, RHO_SEA, SLUG, G


def test_fitted_hull_matches_table1_volume_and_lcb():
    h = scheme_a_hull()
    # the fit is solved to 1e-9; Table 1's 86.397 slug at rho = 1.9905 slug/ft^3 gives 43.40 ft^3
    assert h.volume == pytest.approx(VOLUME_A, rel=1e-8)
    assert h.volume / FT**3 == pytest.approx(43.40, abs=0.01)
    assert h.lcb_from_nose == pytest.approx(LCB_A, abs=1e-6)
    # docs/theory.md#geometry: a straight taper of about 3.2 ft down to about 0.24 ft satisfies both
    assert h.tail_length / FT == pytest.approx(3.2, rel=0.05)
    assert h.tail_radius / FT == pytest.approx(0.24, rel=0.05)


def test_quadrature_is_exact_for_analytic_shapes():
    r0, L = 0.3, 4.0
    cyl = HullProfile(length=L, radius=r0, tail_length=0.0, tail_radius=r0)
    # hemisphere + cylinder: 2/3 pi r^3 + pi r^2 (L - r)
    assert cyl.volume == pytest.approx(2 / 3 * math.pi * r0**3 + math.pi * r0**2 * (L - r0), rel=1e-12)
    cone = HullProfile(length=L, radius=r0, tail_length=L - r0, tail_radius=0.0)
    assert cone.volume == pytest.approx(2 / 3 * math.pi * r0**3 + math.pi * r0**2 * (L - r0) / 3, rel=1e-12)
    s, w, r = cyl.nodes()
    # integral of R over the hemispherical nose (the drag integrals' weight): pi r0^2 / 4
    nose = s <= r0
    assert np.sum(w[nose] * r[nose]) == pytest.approx(math.pi * r0**2 / 4, rel=1e-10)


def test_table1_60lbf_variant():
    b = Body()
    assert b.static_tension / LBF == pytest.approx(60.0)
    assert b.mass / SLUG == pytest.approx(84.531, abs=0.002)  # Table 1: 84.531 slug
    assert (b.x_nose - b.x_g) / FT == pytest.approx(9.383, abs=0.001)  # nose to CG, Table 1: 9.383 ft
    assert b.zg / FT == pytest.approx(0.6833 - 0.875)
    # Eq. (2): zero-trim balance about the attachment
    assert b.buoyancy * b.x_b == pytest.approx(b.weight * b.x_g, rel=1e-12)


def test_neutral_variant_reproduces_table1():
    # T_s -> 0 is outside the domain (slack cable); just above it the Table 1 neutral values hold
    b = Body(static_tension=1e-9)
    assert b.mass / SLUG == pytest.approx(86.397, abs=0.003)
    assert (b.x_nose - b.x_g) / FT == pytest.approx(9.340, abs=1e-6)  # CG at the CB
    assert (b.i_cg + b.mass * b.x_g**2) / (SLUG * FT**2) == pytest.approx(2751.0, rel=1e-3)
    assert b.i_cg / (SLUG * FT**2) == pytest.approx(2405.4, rel=1e-6)


def test_60lbf_inertia_about_o_is_table1s_under_uniform_mass_distribution():
    """Table 1's footnote ("assume uniform mass distribution"): I_G proportional to the mass gives the 60 lbf
    body's I_G = 2405.4 x 84.531 / 86.397 = 2353.5 slug ft^2 and I_G + m x_G^2 = 2691.6 slug ft^2, Table 1's
    "about y or z axis" value (its printed I_G of 2457.3 is the outlier, REPORT-NOTES)."""
    b = Body()  # 60 lbf
    assert b.mass / SLUG == pytest.approx(84.531, abs=0.003)
    assert b.i_cg / (SLUG * FT**2) == pytest.approx(2353.5, abs=0.2)
    assert (b.i_cg + b.mass * b.x_g**2) / (SLUG * FT**2) == pytest.approx(2691.6, abs=0.2)


def test_explicit_inertia_and_gyration_radius_override_the_default():
    assert Body(inertia_cg=1000.0).i_cg == 1000.0
    b = Body(gyration_radius=1.5)
    assert b.i_cg == pytest.approx(b.mass * 1.5**2, rel=1e-15)
    with pytest.raises(ParameterError, match="gyration_radius"):
        Body(gyration_radius=-1.0)


@settings(max_examples=50, deadline=None)
@given(ts=st.floats(1.0, 1000.0), off=st.floats(0.0, 1.0))
def test_zero_trim_for_any_tension(ts, off):
    b = Body(static_tension=ts * LBF, attachment_offset=off)
    assert b.buoyancy * b.x_b == pytest.approx(b.weight * b.x_g, rel=1e-9, abs=1e-9)
    assert b.mass == pytest.approx((RHO_SEA * G * b.hull.volume - ts * LBF) / G)


@pytest.mark.parametrize("kw, name", [
    ({"static_tension": -1.0}, "static_tension"),
    ({"static_tension": 1e9}, "static_tension"),
    ({"zg": 1.0}, "zg"),
    ({"drag_coefficient": float("nan")}, "drag_coefficient"),
])
def test_body_validation_names_parameter_and_range(kw, name):
    with pytest.raises(ParameterError) as e:
        Body(**kw)
    msg = str(e.value)
    assert msg.startswith(name) and "allowed" in msg and "Got:" in msg
