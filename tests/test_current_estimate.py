"""The slender-body + viscous-crossflow ESTIMATE of Table 4 (issue 11, part 2), against its closed forms
and against Table 4 for Scheme A with the differences stated."""

from __future__ import annotations

import math

import pytest

from moored_body import scheme_a
from moored_body.current.estimate import crossflow_efficiency, estimate_static_coefficients
from moored_body.current.statics import TABLE_4
from moored_body.model.casefile import case_from_dict


def test_scheme_a_estimate_against_table4_differences_stated():
    """Measured (estimate / Table 4): Z'_w|w| 1.17 and M'_w 1.79 (the crossflow force and the Munk moment are
    the right size: slender-body theory overstates the destabilising moment, as the tail's viscous lift
    relieves it); Z'_w 0.13 and M'_w|w| 0.10 (the potential force of a 0.24 ft base and the moment of a
    crossflow centred near the CG are small in theory; the measured ones carry the viscous tail lift).
    Pinned at those ratios within 2 % (they are what the estimate gives, not targets)."""
    e = estimate_static_coefficients(scheme_a())
    assert e.estimate is True
    assert e.eta == pytest.approx(crossflow_efficiency(20.104 / 1.75))
    c = e.coefficients
    for key, ratio in (("z_ww", 1.17), ("m_w", 1.79), ("z_w", 0.133), ("m_ww", 0.104)):
        got = getattr(c, key) / getattr(TABLE_4, key)
        assert got == pytest.approx(ratio, rel=0.02), f"{key}: estimate/Table 4 = {got:.3f}"
        assert got > 0, f"{key}: the estimate has Table 4's sign"


def test_closed_tail_has_no_potential_force_and_munk_moment_2V_over_L3():
    """A cylinder with hemispherical ends (closed tail): Z'_w = 0, M'_w = 2 V / L^3 about any CG,
    Z'_w|w| = -eta C_dc A_p / L^2 with A_p = 2 R L_c + pi R^2."""
    r, lc = 0.3, 3.4
    d = {"units": "si", "hull": {"length": lc + 2 * r, "radius": r}, "body": {"static_tension": 500.0, "zg": -0.05,
         "attachment_offset": 0.2, "gyration_radius": 1.0}, "mooring": {"depth": 50.0, "cable_length": 10.0}}
    case = case_from_dict(d).case
    e = estimate_static_coefficients(case)
    L = lc + 2 * r
    vol = math.pi * r**2 * lc + 4 / 3 * math.pi * r**3
    assert e.coefficients.z_w == pytest.approx(0.0, abs=1e-15)
    assert e.coefficients.m_w == pytest.approx(2 * vol / L**3, rel=1e-12)
    assert e.coefficients.z_ww == pytest.approx(-e.eta * 1.2 * (2 * r * lc + math.pi * r**2) / L**2, rel=1e-12)
