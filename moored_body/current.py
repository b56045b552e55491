"""Body attitude and cable in a steady current (report: "Body attitude in a steady current",
"Cable orientation", wave-current summary; Eqs. 14-15, Table 4).

Coefficient conventions
-----------------------
Nondimensional coefficients follow Gertler and Hagen (the report's Reference 5) with the
report's axes, x forward, y to port, z up.  Forces are made nondimensional with
``rho/2 L^2 U^2`` (or ``rho/2 L^3`` for an acceleration derivative ...), moments with one more
power of ``L``.  Because the body is one of revolution the horizontal-plane coefficients follow
from the vertical-plane ones: ``Y'_v = Z'_w``, ``N'_v = -M'_w``, ``Y'_r = -Z'_q``,
``N'_r = M'_q`` (and the same for the acceleration and quadratic derivatives).

* Table 4 (:class:`StaticCoefficients`): static force and moment polynomials, moments about
  the **centre of gravity**.
* Table 5 (:class:`StabilityDerivatives`): linear stability derivatives at zero angle of
  attack, moments about **O** (the point on the axis above the cable attachment).

Table 4 and Table 5 both print a ``Z'_w = Y'_v``; they are different quantities (REPORT-NOTES)
and each is used where the report uses it: Table 4 in the static moments (15a)-(15b) and the
cable force, Table 5 in the dynamic stability equations of Appendix C.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["StaticCoefficients", "StabilityDerivatives", "TABLE_4", "TABLE_5"]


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
    ``I'_y = I'_z = I/(rho/2 L^5)`` (about O) and ``x'_G = x_G/L``; :mod:`moored_body.stability`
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
