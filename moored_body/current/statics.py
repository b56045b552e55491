"""Body attitude and cable in a steady current (report: "Body attitude in a steady current",
"Cable orientation"; Eqs. 14-15, Table 4).

Table 4 (:class:`StaticCoefficients`, moments about the CG) and Table 5
(:class:`StabilityDerivatives`, moments about O), nondimensional in Gertler-Hagen form with the
report's axes; the static pitch and yaw moments about O, Eqs. (14a)-(15b), with the corrected
``-x_G Z`` of (14a)/(15a); their equilibria; the lateral force, cable deflection and tension.
Table 4's and Table 5's ``Z'_w = Y'_v`` are different quantities: Table 4 is used in the statics
and the cable force, Table 5 in the stability equations of Appendix C.

Conventions and errata: docs/theory.md#statics.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..model.body import Case
from ..model.errors import ParameterError
from ..model.units import RHO_SEA, G

log = logging.getLogger(__name__)

__all__ = [
    "StaticCoefficients", "StabilityDerivatives", "TABLE_4", "TABLE_5",
    "restoring_moment", "pitch_moment", "pitch_moment_coefficient", "yaw_moment", "yaw_moment_coefficient",
    "hydrodynamic_moment_coefficient", "moment_slope", "lateral_force",
    "pitch_equilibria", "heading_equilibria", "bifurcation_speed",
    "CableState", "cable_state", "stable_heading",
]


@dataclass(frozen=True, kw_only=True)
class StaticCoefficients:
    """Table 4: nondimensional static hydrodynamic coefficients, moments about the CG.

    The static force and moment at an angle of attack ``alpha`` are fitted (report) by
    ``Z'(alpha) = Z'_w cos(alpha) sin(alpha) + Z'_w|w| sin(alpha) |sin(alpha)|`` (force over
    ``rho/2 L^2 U^2``) and ``M'(alpha) = M'_w cos sin + M'_w|w| sin |sin|`` (moment about the
    CG over ``rho/2 L^3 U^2``).  The horizontal-plane values follow by symmetry,
    ``Y'_v = Z'_w``, ``Y'_v|v| = Z'_w|w|``, ``N'_v = -M'_w``, ``N'_v|v| = -M'_w|w|``.

    Parameters
    ----------
    z_w : float, 1
        ``Z'_w = Y'_v`` (Table 4: -0.00676).
    z_ww : float, 1
        ``Z'_w|w| = Y'_v|v|`` (Table 4: -0.05771).
    m_w : float, 1
        ``M'_w = -N'_v`` about the CG (Table 4: 0.00571).
    m_ww : float, 1
        ``M'_w|w| = -N'_v|v|`` about the CG (Table 4: -0.00680).
    """

    z_w: float = -0.00676  # Table 4
    z_ww: float = -0.05771  # Table 4
    m_w: float = 0.00571  # Table 4
    m_ww: float = -0.00680  # Table 4

    # horizontal plane by the symmetry of a body of revolution (report, below Table 5)
    @property
    def y_v(self) -> float:
        """``Y'_v = Z'_w`` (1)."""
        return self.z_w

    @property
    def y_vv(self) -> float:
        """``Y'_v|v| = Z'_w|w|`` (1)."""
        return self.z_ww

    @property
    def n_v(self) -> float:
        """``N'_v = -M'_w`` about the CG (1)."""
        return -self.m_w

    @property
    def n_vv(self) -> float:
        """``N'_v|v| = -M'_w|w|`` about the CG (1)."""
        return -self.m_ww


@dataclass(frozen=True, kw_only=True)
class StabilityDerivatives:
    """Table 5: nondimensional stability derivatives at zero angle of attack, moments about O.

    Dimensional derivatives are ``Z_w = rho/2 L^2 U Z'_w``, ``Z_wdot = rho/2 L^3 Z'_wdot``,
    ``Z_q = rho/2 L^3 U Z'_q``, ``Z_qdot = rho/2 L^4 Z'_qdot`` and for moments one more ``L``
    (Gertler and Hagen).  Horizontal plane by symmetry (report, Table 5):
    ``Y'_v = Z'_w``, ``Y'_vdot = Z'_wdot``, ``Y'_r = -Z'_q``, ``Y'_rdot = -Z'_qdot``,
    ``N'_v = -M'_w``, ``N'_vdot = -M'_wdot``, ``N'_r = M'_q``, ``N'_rdot = M'_qdot``.

    Table 5 also tabulates the body's own nondimensional mass properties, ``m' = m/(rho/2 L^3)``,
    ``I'_y = I'_z = I/(rho/2 L^5)`` (about O) and ``x'_G = x_G/L``; :mod:`moored_body.current.stability`
    can use these or the case's own mass properties.

    Parameters
    ----------
    z_w, z_wdot, z_q, z_qdot : float, 1
        Heave-force derivatives (Table 5: -0.01090, -0.00899, -0.00377, -0.00068).
    m_w, m_wdot, m_q, m_qdot : float, 1
        Pitch-moment derivatives about O (Table 5: 0.00435, -0.00081, -0.00181, -0.00082).
    m_prime : float, 1
        ``m' = m / (rho/2 L^3)`` (Table 5: 0.01075).
    i_prime : float, 1
        ``I'_y = I'_z = I / (rho/2 L^5)`` about O (Table 5: 0.00086).
    x_g_prime : float, 1
        ``x'_G = x_G / L`` (Table 5: -0.09948, i.e. the CG 2 ft aft of O on a 20.104 ft hull).
    """

    z_w: float = -0.01090  # Table 5
    z_wdot: float = -0.00899  # Table 5
    z_q: float = -0.00377  # Table 5
    z_qdot: float = -0.00068  # Table 5
    m_w: float = 0.00435  # Table 5
    m_wdot: float = -0.00081  # Table 5
    m_q: float = -0.00181  # Table 5
    m_qdot: float = -0.00082  # Table 5
    m_prime: float = 0.01075  # Table 5
    i_prime: float = 0.00086  # Table 5
    x_g_prime: float = -0.09948  # Table 5

    # horizontal plane by symmetry (Table 5: Y'_v = Z'_w, Y'_r = -Z'_q, N'_v = -M'_w, N'_r = M'_q)
    @property
    def y_v(self) -> float:
        """``Y'_v = Z'_w`` (1)."""
        return self.z_w

    @property
    def y_vdot(self) -> float:
        """``Y'_vdot = Z'_wdot`` (1)."""
        return self.z_wdot

    @property
    def y_r(self) -> float:
        """``Y'_r = -Z'_q`` (1)."""
        return -self.z_q

    @property
    def y_rdot(self) -> float:
        """``Y'_rdot = -Z'_qdot`` (1)."""
        return -self.z_qdot

    @property
    def n_v(self) -> float:
        """``N'_v = -M'_w`` about O (1)."""
        return -self.m_w

    @property
    def n_vdot(self) -> float:
        """``N'_vdot = -M'_wdot`` about O (1)."""
        return -self.m_wdot

    @property
    def n_r(self) -> float:
        """``N'_r = M'_q`` about O (1)."""
        return self.m_q

    @property
    def n_rdot(self) -> float:
        """``N'_rdot = M'_qdot`` about O (1)."""
        return self.m_qdot


#: The report's Table 4 (moments about the CG).
TABLE_4 = StaticCoefficients()
#: The report's Table 5 (moments about O).
TABLE_5 = StabilityDerivatives()


# -- static moments (Eqs. 14-15) ------------------------------------------------------------
def _q(case: Case) -> tuple[float, float]:
    """``(rho/2, L)`` in SI."""
    return 0.5 * RHO_SEA, case.body.hull.length


def restoring_moment(case: Case) -> float:
    """Pitch restoring moment per unit ``sin(alpha)`` of the cable and the CG, N m.

    ``T_s R0 (1 + R0/h_B) - m g z_G`` (bracket of Eq. 14a); for an infinite cable the
    ``R0/h_B`` part vanishes.  ``m g`` is the case's weight ``W = B - T_s`` (Eq. 1).
    """
    b = case.body
    r0 = b.hull.radius
    inv_hb = 0.0 if math.isinf(case.mooring.cable_length) else 1.0 / case.mooring.cable_length
    return b.static_tension * r0 * (1.0 + r0 * inv_hb) - b.mass * G * b.zg  # Eq. (14a)


def _poly(lin: float, quad: float, angle) -> np.ndarray:
    """``lin cos a sin a + quad sin a |sin a|``: the report's static fit (Table 4 footnote text)."""
    a = np.asarray(angle, dtype=float)
    s = np.sin(a)
    return lin * np.cos(a) * s + quad * s * np.abs(s)


def moment_terms(case: Case, coefficients: StaticCoefficients) -> tuple[float, float]:
    """Linear and quadratic coefficients of the hydrodynamic moment about O, Eq. (15a) corrected.

    About O the moment of the force ``Z`` acting at the CG adds ``-x_G Z`` (z up:
    ``M_y = z F_x - x F_z``).  The transcript's Eq. (14a)/(15a) prints ``+x_G Z``; that sign
    contradicts the report's own statement that (15a) and (15b) coincide at infinite speed
    (docs/theory.md#statics).  With ``-x_G Z`` the pitch curve equals the yaw curve (15b), its zeros are
    near +-22 deg and the non-zero equilibria appear just above 2 knots, as the report says.
    """
    xg = case.body.x_g / case.body.hull.length
    lin = coefficients.m_w - xg * coefficients.z_w  # Eq. (15a), corrected sign of the x_G Z term
    quad = coefficients.m_ww - xg * coefficients.z_ww  # Eq. (15a), corrected
    return lin, quad


def hydrodynamic_moment_coefficient(case: Case, angle, coefficients: StaticCoefficients = TABLE_4) -> np.ndarray:
    """Hydrodynamic part of the static pitch moment about O over ``rho/2 L^3 U^2``, 1.

    This is Figure 34's infinite-speed curve; by the symmetry of the body it is also the
    static yaw moment (15b), see :func:`yaw_moment_coefficient`.

    Parameters
    ----------
    case : Case
    angle : array, rad
        Angle of attack ``alpha_0`` (pitch) or drift ``beta_0`` (heading).
    """
    lin, quad = moment_terms(case, coefficients)
    return _poly(lin, quad, angle)


def moment_slope(case: Case, angle, coefficients: StaticCoefficients = TABLE_4) -> np.ndarray:
    """``d/d(alpha)`` of :func:`hydrodynamic_moment_coefficient`, 1/rad.

    The report's estimate of ``M'_w`` (and ``-N'_v``) away from zero angle: "the slope ... of the
    nondimensional total moment curve for infinite current speed ... represents the stability
    derivative M_w'" (Dynamic stability, vertical plane).  For the fit
    ``A cos a sin a + B sin a |sin a|`` the slope is ``A cos 2a + 2 B |sin a| cos a``.
    """
    lin, quad = moment_terms(case, coefficients)
    a = np.asarray(angle, dtype=float)
    return lin * np.cos(2 * a) + 2.0 * quad * np.abs(np.sin(a)) * np.cos(a)


def speed_array(speed, name: str = "speed", allow_inf: bool = True) -> np.ndarray:
    u = np.asarray(speed, dtype=float)
    bad = ~(u >= 0) | (np.isinf(u) & (not allow_inf))
    if np.any(bad):
        v = u[bad].flat[0]
        raise ParameterError(name, float(v), "[0, inf]" if allow_inf else "[0, inf)", "m/s")
    return u


def pitch_moment_coefficient(case: Case, alpha, speed, coefficients: StaticCoefficients = TABLE_4) -> np.ndarray:
    """Total static pitch moment about O over ``rho/2 L^3 U^2``, Eq. (15a) corrected, 1.

    ``(M'_w cos sin + M'_w|w| sin|sin|) - x_G/L (Z'_w cos sin + Z'_w|w| sin|sin|)
    - [T_s R0 (1 + R0/h_B) - m g z_G] sin(alpha) / (rho/2 L^3 U^2)``.

    Parameters
    ----------
    case : Case
    alpha : array, rad
        Pitch angle relative to the current (positive nose down, a positive rotation about y).
    speed : array, m/s
        Current speed ``U_0``, ``> 0``; ``inf`` gives the infinite-speed curve.
    """
    u = speed_array(speed)
    if np.any(u == 0):
        raise ParameterError("speed", 0.0, "(0, inf] for a moment coefficient (use pitch_moment)", "m/s")
    q, length = _q(case)
    with np.errstate(divide="ignore"):
        lam = restoring_moment(case) / (q * length**3 * u**2)  # 0 at infinite speed
    a = np.asarray(alpha, dtype=float)
    return hydrodynamic_moment_coefficient(case, a, coefficients) - lam * np.sin(a)  # Eq. (15a)


def pitch_moment(case: Case, alpha, speed, coefficients: StaticCoefficients = TABLE_4) -> np.ndarray:
    """Total static pitch moment about O, Eq. (14a) with the corrected ``-x_G Z``, N m.

    ``M_T = M(alpha) - x_G Z(alpha) - [T_s R0 (1 + R0/h_B) - m g z_G] sin(alpha)``, with
    ``M``, ``Z`` from the Table 4 fit.  Positive ``M_T`` turns the nose down (increases alpha).

    Parameters
    ----------
    alpha : array, rad
    speed : array, m/s
        Finite current speed(s) ``>= 0``.
    """
    u = speed_array(speed, allow_inf=False)
    q, length = _q(case)
    a = np.asarray(alpha, dtype=float)
    hyd = q * length**3 * u**2 * hydrodynamic_moment_coefficient(case, a, coefficients)  # Eq. (14a)
    return hyd - restoring_moment(case) * np.sin(a)  # Eq. (14a)


def yaw_moment_coefficient(case: Case, beta, coefficients: StaticCoefficients = TABLE_4) -> np.ndarray:
    """Static yaw moment about O over ``rho/2 L^3 U^2``, Eq. (15b), 1 (independent of speed).

    ``-(N'_v cos sin + N'_v|v| sin|sin|) - x_G/L (Y'_v cos sin + Y'_v|v| sin|sin|)``, printed
    consistently in the transcript.  With ``N'_v = -M'_w``, ``Y'_v = Z'_w`` it equals the
    hydrodynamic part of (15a).  There is no restoring term: the vertical cable, attached below
    O, gives no yaw moment.

    Parameters
    ----------
    beta : array, rad
        Heading relative to the current (``v_0 = -U_0 sin beta``; positive is a rotation about z).
    """
    xg = case.body.x_g / case.body.hull.length
    c = coefficients
    return -_poly(c.n_v, c.n_vv, beta) - xg * _poly(c.y_v, c.y_vv, beta)  # Eq. (15b)


def yaw_moment(case: Case, beta, speed, coefficients: StaticCoefficients = TABLE_4) -> np.ndarray:
    """Static yaw moment about O, Eq. (14b) ``N_T = N + x_G Y``, N m."""
    u = speed_array(speed, allow_inf=False)
    q, length = _q(case)
    return q * length**3 * u**2 * yaw_moment_coefficient(case, beta, coefficients)  # Eq. (14b)


def lateral_force(case: Case, beta, speed, coefficients: StaticCoefficients = TABLE_4) -> np.ndarray:
    """Static lateral hydrodynamic force, N ("Cable orientation").

    ``Y(beta) = rho/2 L^2 U^2 (-Y'_v cos beta sin beta - Y'_v|v| sin beta |sin beta|)``; the
    transcript prints ``sin beta sin beta`` for the quadratic term, which would make ``Y`` even in
    ``beta``; the fit of the report (and Eq. 15b) has ``sin |sin|``, which we follow.
    """
    u = speed_array(speed, allow_inf=False)
    q, length = _q(case)
    c = coefficients
    return q * length**2 * u**2 * -_poly(c.y_v, c.y_vv, beta)


# -- equilibria ------------------------------------------------------------------------------
#: Bracketing grid on (0, pi/2] for the reduced moment M_T / sin(alpha).
N_BRACKET = 2049
#: Largest equilibrium angle searched: the fit is for an angle of attack, |alpha| <= 90 deg.
MAX_ANGLE = 0.5 * math.pi


def _reduced_roots(h, n: int = N_BRACKET) -> np.ndarray:
    """Roots in (0, MAX_ANGLE] of ``h``, bracketed on a fine grid and refined by brentq."""
    grid = np.linspace(0.0, MAX_ANGLE, n)[1:]
    v = h(grid)
    roots = list(grid[v == 0.0])
    idx = np.nonzero(np.sign(v[:-1]) * np.sign(v[1:]) < 0)[0]
    for i in idx:
        roots.append(brentq(h, grid[i], grid[i + 1], xtol=1e-14, rtol=4 * np.finfo(float).eps))
    # a root between 0 and the first node (h changes sign there)
    h0 = h(np.array([1e-12]))[0]
    if h0 * v[0] < 0:
        roots.append(brentq(h, 1e-12, grid[0], xtol=1e-15))
    roots = np.sort(np.asarray(roots, dtype=float))
    if roots.size > 1:
        roots = roots[np.concatenate([[True], np.diff(roots) > 1e-9])]
    return roots


def _symmetric(pos: np.ndarray) -> np.ndarray:
    """0 and the mirror images (the moments are odd in the angle)."""
    return np.concatenate([-pos[::-1], [0.0], pos])


def pitch_equilibria(case: Case, speed: float, coefficients: StaticCoefficients = TABLE_4) -> np.ndarray:
    """All static pitch equilibria ``M_T(alpha) = 0`` at one current speed, sorted, rad.

    ``alpha = 0`` is always a root (the moment is odd).  The others are the roots of
    ``M_T / sin(alpha)`` in ``(0, 90 deg]``, bracketed on a fine grid (:data:`N_BRACKET` nodes),
    refined by :func:`scipy.optimize.brentq`, de-duplicated and mirrored.  A double root (a
    tangency, exactly at :func:`bifurcation_speed`) may be missed; it is a single speed.

    Parameters
    ----------
    speed : float, m/s
        ``>= 0``; ``inf`` for the infinite-speed case.  At zero speed only 0 is an equilibrium.
    """
    u = float(speed_array(speed))
    if u == 0.0:
        return np.zeros(1)
    q, length = _q(case)
    lam = 0.0 if math.isinf(u) else restoring_moment(case) / (q * length**3 * u**2)

    def h(a):
        return hydrodynamic_moment_coefficient(case, a, coefficients) / np.sin(a) - lam  # Eq. (15a) / sin

    return _symmetric(_reduced_roots(h))


def heading_equilibria(case: Case, coefficients: StaticCoefficients = TABLE_4) -> np.ndarray:
    """All static heading equilibria ``N_T(beta) = 0``, Eq. (15b), sorted, rad.

    Independent of the current speed (for any ``U_0 > 0``): the yaw moment has no restoring part.
    """

    def h(b):
        return yaw_moment_coefficient(case, b, coefficients) / np.sin(b)

    return _symmetric(_reduced_roots(h))


def bifurcation_speed(case: Case, coefficients: StaticCoefficients = TABLE_4) -> float:
    """The current speed above which non-zero pitch equilibria exist, m/s (``inf`` if never).

    With the fit ``A cos a sin a + B sin a |sin a|`` about O, a root ``a`` in ``(0, 90 deg]``
    solves ``h(a) = A cos a + B sin a = K / (rho/2 L^3 U^2)``, ``K`` = :func:`restoring_moment`.
    On ``(0, 90 deg]`` ``h = R cos(a - phi)`` takes values between its endpoint minimum
    ``min(A, B)`` and its supremum ``S`` (``R = sqrt(A^2 + B^2)`` if ``phi = atan2(B, A)`` is inside,
    else ``max(A, B)``).  For ``K > 0`` roots exist once ``K / (rho/2 L^3 U^2) < S``; for a
    top-heavy body (``K < 0``) once it exceeds ``min(A, B)``.  (If the range of ``h`` lay entirely
    above zero the roots would disappear again at high speed; this is the speed where they first
    appear.)
    """
    a_lin, b_quad = moment_terms(case, coefficients)
    phi = math.atan2(b_quad, a_lin)  # maximiser of A cos + B sin
    sup = math.hypot(a_lin, b_quad) if 0.0 < phi < MAX_ANGLE else max(a_lin, b_quad)
    low = min(a_lin, b_quad)
    k = restoring_moment(case)
    q, length = _q(case)
    if k > 0.0:
        return math.sqrt(k / (q * length**3 * sup)) if sup > 0.0 else math.inf
    if k < 0.0:
        return math.sqrt(k / (q * length**3 * low)) if low < 0.0 else math.inf
    return 0.0 if low < 0.0 < sup else math.inf


# -- cable deflection and tension (Figures 35-36) --------------------------------------------
@dataclass(frozen=True)
class CableState:
    """Static cable state in a current; arrays broadcast over speed and net buoyancy.

    Attributes
    ----------
    speed : m/s
    net_buoyancy : N
        ``B - W``.
    heading : rad
        Heading ``beta_0`` relative to the current used for the lateral force.
    lateral_force : N
        ``Y(beta_0)`` ("Cable orientation").
    deflection : rad
        ``theta_0 = atan(Y / (B - W))`` from the vertical.
    tension : N
        ``T_s = [(B - W)^2 + Y^2]^(1/2)``.
    """

    speed: np.ndarray
    net_buoyancy: np.ndarray
    heading: np.ndarray
    lateral_force: np.ndarray
    deflection: np.ndarray
    tension: np.ndarray


def stable_heading(case: Case, coefficients: StaticCoefficients = TABLE_4) -> float:
    """The report's stable heading: the positive non-zero root of Eq. (15b), rad (nan if none).

    The report finds the +-23 deg headings stable at every speed, cable length and tension (and
    more strongly so than zero heading) and uses ``beta_0 = 23 deg`` for Figures 35-36.  We take
    the computed root (21.9 deg with Table 4 and the corrected ``-x_G`` term), not the printed
    23 deg.  Symmetry: ``-beta_0`` gives the mirror-image cable state.
    """
    eq = heading_equilibria(case, coefficients)
    pos = eq[eq > 0]
    return float(pos[0]) if pos.size else math.nan


def cable_state(case: Case, speed, *, heading=None, net_buoyancy=None,
                coefficients: StaticCoefficients = TABLE_4) -> CableState:
    """Static cable deflection and tension in a steady current (report, "Cable orientation").

    Force balance of Figure 33, with a massless cable free of hydrodynamic load and the axial
    drag of the body neglected (as in the report): ``theta_0 = atan(Y(beta_0) / (B - W))``,
    ``T_s = [(B - W)^2 + Y(beta_0)^2]^(1/2)``.

    Parameters
    ----------
    case : Case
    speed : array, m/s
        Current speeds ``>= 0``, finite.
    heading : float or array, rad, optional
        ``beta_0``; default :func:`stable_heading` (the report uses the +-23 deg heading).
    net_buoyancy : float or array, N, optional
        ``B - W`` (default the case's ``static_tension``), broadcast against ``speed`` (e.g.
        ``speed[:, None]`` and ``net_buoyancy[None, :]`` for the families of Figures 35-36).
    """
    u = speed_array(speed, allow_inf=False)
    nb = np.asarray(case.body.static_tension if net_buoyancy is None else net_buoyancy, dtype=float)
    if np.any(~(nb > 0)) or np.any(~np.isfinite(nb)):
        raise ParameterError("net_buoyancy", float(np.min(nb)), "(0, inf)", "N")
    beta = np.asarray(stable_heading(case, coefficients) if heading is None else heading, dtype=float)
    y = lateral_force(case, beta, u, coefficients)
    y, nb_b = np.broadcast_arrays(y, nb)
    deflection = np.arctan2(y, nb_b)  # "Cable orientation": theta_0 = atan(Y / (B - W))
    tension = np.hypot(nb_b, y)  # "Cable orientation": T_s = [(B - W)^2 + Y^2]^(1/2)
    return CableState(speed=np.broadcast_to(u, y.shape), net_buoyancy=nb_b, heading=np.broadcast_to(beta, y.shape),
                      lateral_force=y, deflection=deflection, tension=tension)
