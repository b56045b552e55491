"""An ESTIMATE of Table 4's static coefficients and Table 5's stability derivatives for any hull (issue 11).

Slender-body theory (Munk 1924; Jones, NACA Report 835, 1946; Newman, *Marine Hydrodynamics*, 1977,
chapter 7) with the potential flow ending where the flow separates from the afterbody (Hopkins, "A
semi-empirical method for calculating the pitching moment of bodies of revolution at low Mach numbers",
NACA RM A51C14, 1951), plus viscous crossflow (Allen and Perkins, NACA Report 1048, 1951).

Each section of the hull carries the 2-D added mass ``m(x) = rho pi R(x)^2`` (per unit length) and, in
the body's frame, the local normal velocity ``w(x) = w - x q`` (``x`` forward of O, ``q`` the pitch rate,
nose down positive, heave ``w`` positive up in body axes: docs/theory.md#statics).  The slender-body
force per unit length is ``f(x) = -(d/dt - U d/dx) [m(x) w(x)]`` (the water passes from the nose to the
tail at ``U``), integrated from the station ``x_0`` where potential flow ceases to the nose (whose added
mass is 0):

* ``Z = -integral m wdot dx - U m_0 w(x_0)``, ``M = -integral x f dx
  = integral x m wdot dx + U x_0 m_0 w(x_0) + U integral m w dx``;

so, made non-dimensional as Tables 4 and 5 (Gertler and Hagen; ``S = pi R^2``, ``S_0 = S(x_0)``):

* ``Z'_w = -2 S_0 / L^2``,  ``M'_w = 2 (V_0 + x_0 S_0) / L^3`` (``V_0`` the volume forward of ``x_0``);
* ``Z'_q = 2 x_0 S_0 / L^3``,  ``M'_q = -2 (x_0^2 S_0 + integral_{x_0} x S dx) / L^4``;
* the acceleration derivatives from the whole hull (added mass is no matter of separation):
  ``Z'_wdot = -2 V / L^3``, ``Z'_qdot = M'_wdot = 2 integral x S dx / L^4``,
  ``M'_qdot = -2 integral x^2 S dx / L^5``.

Hopkins' ``x_0``: ``x_0 / L = 0.378 + 0.527 x_1 / L`` measured from the nose, ``x_1`` the station where
``dS/ds`` is most negative (the afterbody's steepest taper; the base for a hull that never tapers), as
quoted by Jorgensen (NASA TR R-474, 1977) from Hopkins' correlation.  The quadratic (crossflow) terms of
Table 4 are Allen and Perkins' ``1/2 rho (U sin alpha)^2 eta C_dc 2R`` on every section:
``Z'_w|w| = -eta C_dc A_p / L^2`` (``A_p = integral 2R ds``), ``M'_w|w| = eta C_dc integral 2R (s_G - s) ds
/ L^3`` about the CG.  ``C_dc = 1.2`` (a circular cylinder, subcritical) and Allen and Perkins'
crossflow efficiency ``eta(L/D)`` (``ETA_TABLE``, read from their figure).

Table 4's moments are about the CG, Table 5's about O; the linear terms are the same slender-body
quantities (the report's Table 4 and Table 5 print different ``Z'_w``; the estimate has one).  Against
Tables 4 and 5 for Scheme A: docs/theory.md#case-files and :func:`comparison_rows`.  This is an estimate,
flagged as one (``estimate = True``); the report's coefficients come from model tests.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..model.body import Case
from ..model.units import RHO_SEA
from .statics import TABLE_4, TABLE_5, StabilityDerivatives, StaticCoefficients

#: Crossflow drag coefficient of a circular cylinder, subcritical Reynolds number (Allen and Perkins 1951).
C_DC = 1.2
#: Allen and Perkins (1951): crossflow efficiency eta against the fineness ratio L/D (read from their figure).
ETA_TABLE = ((2.0, 0.56), (4.0, 0.60), (8.0, 0.66), (12.0, 0.70), (16.0, 0.72), (20.0, 0.74), (30.0, 0.78))
#: Hopkins (NACA RM A51C14, 1951) as quoted by Jorgensen (NASA TR R-474, 1977): x_0/L = A + B x_1/L.
HOPKINS_A, HOPKINS_B = 0.378, 0.527
#: Panels of the composite Gauss-Legendre rule of the integrals over [0, s_0] and the grid that finds x_1.
_N_PANEL, _N_GAUSS, _N_GRID = 400, 4, 20001


@dataclass(frozen=True, kw_only=True)
class StaticEstimate:
    """Estimated Table 4 coefficients and what went into them.

    Attributes
    ----------
    coefficients : StaticCoefficients
        ``Z'_w, Z'_w|w|, M'_w, M'_w|w|`` (moments about the CG), 1.
    eta : float
        Crossflow efficiency used, 1.
    base_area, planform_area, volume : float
        ``S_0 = S(x_0)`` (m^2), ``A_p`` (m^2), ``V`` (m^3).
    separation_from_nose : float, m
        Hopkins' ``x_0``, the station (aft of the nose) where potential flow ceases.
    estimate : bool
        Always True: these are estimates, not measured coefficients.
    """

    coefficients: StaticCoefficients
    eta: float
    base_area: float
    planform_area: float
    volume: float
    separation_from_nose: float
    estimate: bool = True


def crossflow_efficiency(fineness: float) -> float:
    """Allen and Perkins' ``eta`` (1) at fineness ratio ``L/D`` (1); linear in the table, held at its ends."""
    f, e = zip(*ETA_TABLE)
    return float(np.interp(fineness, f, e))


def separation_station(case: Case) -> tuple[float, float]:
    """``(x_1, x_0)``, m aft of the nose: the steepest afterbody taper and Hopkins' end of potential flow.

    ``x_1`` is where ``dS/ds`` is most negative on a grid of ``_N_GRID`` stations (the base ``L`` if the
    section area never decreases); ``x_0 = (0.378 + 0.527 x_1 / L) L`` (Hopkins 1951, via Jorgensen 1977).
    """
    hull = case.body.hull
    L = hull.length
    s = np.linspace(0.0, L, _N_GRID)
    area = math.pi * hull.radius_at(s) ** 2
    ds = np.diff(area) / np.diff(s)  # dS/ds on each grid interval
    i = int(np.argmin(ds))
    x1 = 0.5 * (s[i] + s[i + 1]) if ds[i] < 0 else L
    return x1, (HOPKINS_A + HOPKINS_B * x1 / L) * L  # Hopkins' correlation (Jorgensen 1977)


def _forward_integrals(case: Case, s0: float) -> tuple[float, float]:
    """``(V_0, integral_0^{s_0} x S ds)`` (m^3, m^4; ``x`` relative to O) by composite Gauss-Legendre."""
    b = case.body
    t, wt = np.polynomial.legendre.leggauss(_N_GAUSS)
    edges = np.linspace(0.0, s0, _N_PANEL + 1)
    h = 0.5 * np.diff(edges)
    s = (edges[:-1, None] + h[:, None] * (t[None, :] + 1.0)).ravel()
    w = (h[:, None] * wt[None, :]).ravel()
    area = math.pi * b.hull.radius_at(s) ** 2
    x = b.x_nose - s
    return float(np.sum(w * area)), float(np.sum(w * area * x))


def estimate_static_coefficients(case: Case, *, c_dc: float = C_DC) -> StaticEstimate:
    """Table 4's coefficients of ``case``'s hull (moments about the CG) by slender-body theory to Hopkins'
    ``x_0`` plus Allen and Perkins' viscous crossflow (an estimate; module docstring)."""
    b = case.body
    hull = b.hull
    L = hull.length
    s, w, r = hull.nodes()
    s_g = b.x_nose - b.x_g  # CG aft of the nose, m
    _, s0 = separation_station(case)
    s_area0 = math.pi * float(hull.radius_at(np.array([s0]))[0]) ** 2
    vol0, _ = _forward_integrals(case, s0)
    x0_g = s_g - s0  # x_0 relative to the CG (forward positive), m
    a_p = float(np.sum(w * 2 * r))
    eta = crossflow_efficiency(L / (2 * hull.radius))
    k = eta * c_dc
    coeffs = StaticCoefficients(
        z_w=-2 * s_area0 / L**2,  # slender body to x_0: Z'_w = -2 S_0 / L^2 (Hopkins 1951)
        m_w=2 * (vol0 + x0_g * s_area0) / L**3,  # Munk moment to x_0 about the CG: 2 (V_0 + x_0 S_0) / L^3
        z_ww=-k * a_p / L**2,  # viscous crossflow (Allen and Perkins 1951): -eta C_dc A_p / L^2
        m_ww=k * float(np.sum(w * 2 * r * (s_g - s))) / L**3,  # its moment about the CG (Allen and Perkins)
    )
    return StaticEstimate(coefficients=coeffs, eta=eta, base_area=s_area0, planform_area=a_p, volume=hull.volume,
                          separation_from_nose=s0)


def estimate_derivatives(case: Case) -> StabilityDerivatives:
    """Table 5's derivatives of ``case``'s hull about O (an estimate; module docstring), all 1.

    The mass properties ``m'``, ``I'`` (pitch, about O) and ``x'_G`` are the case's own.
    """
    b = case.body
    L = b.hull.length
    q = 0.5 * RHO_SEA
    x, w, r = b.body_x()
    area = math.pi * r**2
    _, s0 = separation_station(case)
    x0 = b.x_nose - s0  # x_0 relative to O, m
    s_area0 = math.pi * float(b.hull.radius_at(np.array([s0]))[0]) ** 2
    vol0, xs0 = _forward_integrals(case, s0)
    return StabilityDerivatives(
        z_w=-2 * s_area0 / L**2,  # Z_w = -U m_0 (slender body to x_0)
        m_w=2 * (vol0 + x0 * s_area0) / L**3,  # M_w = U (integral m dx + x_0 m_0)
        z_q=2 * x0 * s_area0 / L**3,  # Z_q = U x_0 m_0
        m_q=-2 * (x0**2 * s_area0 + xs0) / L**4,  # M_q = -U (x_0^2 m_0 + integral m x dx)
        z_wdot=-2 * float(np.sum(w * area)) / L**3,  # Z_wdot = -integral m dx (whole hull)
        z_qdot=2 * float(np.sum(w * area * x)) / L**4,  # Z_qdot = integral m x dx
        m_wdot=2 * float(np.sum(w * area * x)) / L**4,  # M_wdot = integral m x dx
        m_qdot=-2 * float(np.sum(w * area * x * x)) / L**5,  # M_qdot = -integral m x^2 dx
        m_prime=b.mass / (q * L**3),  # m' = m / (rho/2 L^3)
        i_prime=b.i_y / (q * L**5),  # I' = I_y / (rho/2 L^5) about O
        x_g_prime=b.x_g / L,  # x'_G = x_G / L
    )


#: Table 4 keys and Table 5 keys (the hydrodynamic ones) in the report's order.
STATIC_KEYS = ("z_w", "z_ww", "m_w", "m_ww")
DERIVATIVE_KEYS = ("z_w", "z_wdot", "z_q", "z_qdot", "m_w", "m_wdot", "m_q", "m_qdot")


@dataclass(frozen=True, kw_only=True)
class CurrentCoefficients:
    """The current-load coefficients an analysis uses, and where they come from.

    Attributes
    ----------
    static : StaticCoefficients
        Table 4 style, moments about the CG, 1.
    derivatives : StabilityDerivatives
        Table 5 style, moments about O, 1.
    static_source, derivatives_source : str
        ``"report"`` (Tables 4 and 5), ``"given"`` (the case file's numbers) or ``"estimate"``.
    """

    static: StaticCoefficients
    derivatives: StabilityDerivatives
    static_source: str
    derivatives_source: str

    @property
    def estimate(self) -> bool:
        """True when any of the coefficients is an estimate."""
        return "estimate" in (self.static_source, self.derivatives_source)

    @property
    def source(self) -> str:
        """One word when both come from one source, else ``"static: ..., derivatives: ..."``."""
        if self.static_source == self.derivatives_source:
            return self.static_source
        return f"static: {self.static_source}, derivatives: {self.derivatives_source}"

    def as_dict(self) -> dict:
        """For JSON: sources, the estimate flag and the numbers (1)."""
        return {"source": self.source, "estimate": self.estimate, "static_source": self.static_source,
                "derivatives_source": self.derivatives_source,
                "static": {k: getattr(self.static, k) for k in STATIC_KEYS},
                "derivatives": {k: getattr(self.derivatives, k) for k in DERIVATIVE_KEYS}}


def current_coefficients(case: Case, source: str, *, static: dict | None = None,
                         derivatives: dict | None = None) -> CurrentCoefficients:
    """Resolve the coefficients of ``case``: ``source`` ``"report"`` (Tables 4 and 5), ``"estimate"`` (this
    module; a given ``static`` or ``derivatives`` table replaces its estimate) or ``"given"`` (both tables
    given).  The given tables are ``{key: value}`` of :data:`STATIC_KEYS` / :data:`DERIVATIVE_KEYS` (1)."""
    if source == "report":
        return CurrentCoefficients(static=TABLE_4, derivatives=TABLE_5, static_source="report",
                                   derivatives_source="report")
    if static is not None:
        st, st_src = StaticCoefficients(**{k: float(static[k]) for k in STATIC_KEYS}), "given"
    elif source == "estimate":
        st, st_src = estimate_static_coefficients(case).coefficients, "estimate"
    else:
        raise ValueError(f"current_coefficients: no static coefficients for source {source!r}")
    own = estimate_derivatives(case)  # the case's own mass properties in every non-report set
    if derivatives is not None:
        mass = {k: getattr(own, k) for k in ("m_prime", "i_prime", "x_g_prime")}
        dv, dv_src = StabilityDerivatives(**{k: float(derivatives[k]) for k in DERIVATIVE_KEYS}, **mass), "given"
    elif source == "estimate":
        dv, dv_src = own, "estimate"
    else:
        raise ValueError(f"current_coefficients: no stability derivatives for source {source!r}")
    return CurrentCoefficients(static=st, derivatives=dv, static_source=st_src, derivatives_source=dv_src)


def comparison_rows(case: Case) -> list[tuple[str, str, float, float, float]]:
    """The estimate of ``case`` against Tables 4 and 5: rows ``(table, key, report, estimate, ratio)`` (1).

    Meaningful for the Scheme A hull (the tables are its); the ratio is estimate over report.
    """
    st = estimate_static_coefficients(case).coefficients
    dv = estimate_derivatives(case)
    rows = [("Table 4", k, getattr(TABLE_4, k), getattr(st, k)) for k in STATIC_KEYS]
    rows += [("Table 5", k, getattr(TABLE_5, k), getattr(dv, k)) for k in DERIVATIVE_KEYS]
    return [(t, k, ref, est, est / ref) for t, k, ref, est in rows]


__all__ = ["StaticEstimate", "CurrentCoefficients", "estimate_static_coefficients", "estimate_derivatives",
           "current_coefficients", "comparison_rows", "separation_station", "crossflow_efficiency", "C_DC",
           "ETA_TABLE", "STATIC_KEYS", "DERIVATIVE_KEYS"]
