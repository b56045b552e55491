"""An ESTIMATE of Table 4's static current-load coefficients for any hull (issue 11, part 2).

Slender-body theory plus viscous crossflow (Allen and Perkins, NACA Report 1048, 1951): at an angle of
attack ``alpha`` the normal force per unit length is the potential part ``rho U^2 sin(alpha) cos(alpha)
dS/ds`` (Munk; ``S`` the section area, ``s`` aft of the nose) plus the crossflow drag of the section
``1/2 rho (U sin alpha)^2 eta C_dc 2R``.  Integrated over the hull and made non-dimensional as Table 4:

* ``Z'_w = -2 S_base / L^2`` (the potential force is that of the base area ``S_base``; 0 for a closed tail);
* ``M'_w = 2 [V - (L - s_G) S_base] / L^3`` about the CG (the Munk moment, destabilising);
* ``Z'_w|w| = -eta C_dc A_p / L^2`` (``A_p = integral 2R ds``, the planform area);
* ``M'_w|w| = eta C_dc integral 2R (s_G - s) ds / L^3`` about the CG (x forward of the CG).

``C_dc = 1.2`` (a circular cylinder's subcritical crossflow drag) and Allen and Perkins' crossflow
efficiency ``eta`` against the fineness ratio ``L/D`` (``ETA_TABLE``, read from their figure; an estimate).
Against Table 4 for Scheme A (docs/theory.md#case-files): the crossflow terms within about 10 %, the
potential ones far off (the tail's viscous lift, which slender-body theory does not hold, dominates
Z'_w).  This is an estimate, flagged as one (``StaticEstimate.estimate``); the report's coefficients
are measured.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.body import Case
from .statics import StaticCoefficients

#: Crossflow drag coefficient of a circular cylinder, subcritical Reynolds number.
C_DC = 1.2
#: Allen and Perkins (1951): crossflow efficiency eta against the fineness ratio L/D (read from their figure).
ETA_TABLE = ((2.0, 0.56), (4.0, 0.60), (8.0, 0.66), (12.0, 0.70), (16.0, 0.72), (20.0, 0.74), (30.0, 0.78))


@dataclass(frozen=True, kw_only=True)
class StaticEstimate:
    """Estimated Table 4 coefficients and what went into them.

    Attributes
    ----------
    coefficients : StaticCoefficients
        ``Z'_w, Z'_w|w|, M'_w, M'_w|w|`` (moments about the CG), 1.
    eta : float
        Crossflow efficiency used.
    base_area, planform_area, volume : m^2, m^2, m^3
    estimate : bool
        Always True: these are estimates, not measured coefficients.
    """

    coefficients: StaticCoefficients
    eta: float
    base_area: float
    planform_area: float
    volume: float
    estimate: bool = True


def crossflow_efficiency(fineness: float) -> float:
    """Allen and Perkins' ``eta`` at fineness ratio ``L/D`` (linear in the table, held at its ends)."""
    f, e = zip(*ETA_TABLE)
    return float(np.interp(fineness, f, e))


def estimate_static_coefficients(case: Case, *, c_dc: float = C_DC) -> StaticEstimate:
    """Table 4's coefficients of ``case``'s hull by slender-body theory with viscous crossflow (an estimate)."""
    b = case.body
    hull = b.hull
    L = hull.length
    s, w, r = hull.nodes()
    s_g = b.x_nose - b.x_g  # CG aft of the nose, m
    r_base = float(hull.radius_at(np.array([L]))[0])
    s_base = math.pi * r_base**2
    vol = hull.volume
    a_p = float(np.sum(w * 2 * r))
    eta = crossflow_efficiency(L / (2 * hull.radius))
    k = eta * c_dc
    coeffs = StaticCoefficients(
        z_w=-2 * s_base / L**2,  # potential (Munk) normal force of the base area
        m_w=2 * (vol - (L - s_g) * s_base) / L**3,  # Munk moment about the CG
        z_ww=-k * a_p / L**2,  # viscous crossflow (Allen and Perkins)
        m_ww=k * float(np.sum(w * 2 * r * (s_g - s))) / L**3,
    )
    return StaticEstimate(coefficients=coeffs, eta=eta, base_area=s_base, planform_area=a_p, volume=vol)


__all__ = ["StaticEstimate", "estimate_static_coefficients", "crossflow_efficiency", "C_DC", "ETA_TABLE"]
