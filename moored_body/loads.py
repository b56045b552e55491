"""Nonlinear hydrodynamic loads of the time-domain model: strip cross-flow drag and current.

Degrees of freedom and axes as everywhere: surge, sway, heave, pitch, yaw at O, x forward,
y to port, z up; positive pitch turns the bow down, positive yaw turns it to port.

Strip cross-flow drag (App. B).  A section at ``x`` moving with the cross-flow velocity
``v = (v_y, v_z)`` relative to the water feels ``-1/2 rho C_D 2R |v| v`` per unit length
(the report's sectional law, ``F_D/L = 1/2 C_D rho D |v| v``), applied to the 2-D cross-flow
vector with ``|v| = sqrt(v_y^2 + v_z^2)``: the drag of a circular cylinder does not depend on
the direction of the cross-flow, and in a current the sway and heave velocities combine.  The
section velocity is ``(xi2' + x xi6', xi3' - x xi5')`` minus the water velocity (current,
wave orbital velocity).  The equivalent linearisation of this force for a single mode
reproduces (B3-b..i), with the corrections of REPORT-NOTES for (B3-g, h).

Current lift (App. C, Table 5).  With a current the body also feels the velocity-dependent
lift and Munk terms of the standard submarine equations (Gertler & Hagen, the report's
Reference 5) with the stability derivatives of Table 5 (moments about O):

    Z = rho/2 L^2 (Z'_w u w + Z'_q L |u| q),   M = rho/2 L^3 (M'_w u w + M'_q L |u| q)
    Y = rho/2 L^2 (Y'_v u v + Y'_r L |u| r),   N = rho/2 L^3 (N'_v u v + N'_r L |u| r)

where ``(u, v, w)`` is the velocity of O relative to the water in body axes and ``q, r`` the
pitch and yaw rates.  ``u w`` instead of ``U w`` keeps the ``cos sin`` dependence of the
static polynomials (Table 4's first term) at large angles; the quadratic ``sin |sin|`` part of
the static force is the strip cross-flow drag of the current, so nothing is counted twice:
the Table 5 derivatives are slopes at zero angle, where the quadratic drag has no slope,
and their acceleration derivatives (``Z'_wdot, M'_qdot, ...``) are not used because the strip
added inertia (B1) already carries them.  ``|u|`` in the rotary terms keeps them damping
when the current comes from astern.
"""

from __future__ import annotations

import math

import numpy as np

from .body import Case
from .current import TABLE_5, StabilityDerivatives
from .units import RHO_SEA


class StripDrag:
    """Quadratic cross-flow drag on the hull strips.

    Parameters
    ----------
    case : Case
        Hull strips (``body.body_x()``), ``C_D`` and the axial ``X_uu``.
    """

    def __init__(self, case: Case) -> None:
        x, w, r = case.body.body_x()
        n = x.size
        self.x = x
        self.n = n
        self.cn = RHO_SEA * case.body.drag_coefficient * r * w  # rho C_D R dx, N s^2/m^2
        self.xuu = case.body.surge_drag
        # section cross-flow velocities (vy; vz) = V @ q'
        vm = np.zeros((2 * n, 5))
        vm[:n, 1] = 1.0
        vm[:n, 4] = x
        vm[n:, 2] = 1.0
        vm[n:, 3] = -x
        self.vmat = vm
        # generalised force of the sectional forces (fy; fz): F2, F3, M5 = -int x fz, M6 = int x fy
        dm = np.zeros((5, 2 * n))
        dm[1, :n] = 1.0
        dm[4, :n] = x
        dm[2, n:] = 1.0
        dm[3, n:] = -x
        self.dmat = -dm * np.concatenate([self.cn, self.cn])

    def force(self, v: np.ndarray, water: np.ndarray | None = None, u_water: float = 0.0) -> np.ndarray:
        """Generalised drag (N, N m) for body velocities ``v`` (5,) and water cross-flow.

        Parameters
        ----------
        v : (5,) m/s, rad/s
        water : (2N,) m/s, optional
            Water cross-flow velocity at the sections, ``(v_y; v_z)``.
        u_water : float, m/s
            Axial water velocity (for ``X_uu``).
        """
        vel = self.vmat @ v
        if water is not None:
            vel -= water
        v2 = vel.reshape(2, self.n)
        f = self.dmat @ (v2 * np.hypot(v2[0], v2[1])).reshape(-1)
        if self.xuu:
            u = v[0] - u_water
            f[0] -= self.xuu * abs(u) * u
        return f


class CurrentLift:
    """Velocity-dependent current loads of Appendix C with Table 5's derivatives (about O)."""

    def __init__(self, case: Case, derivatives: StabilityDerivatives = TABLE_5) -> None:
        length = case.body.hull.length
        h = 0.5 * RHO_SEA
        d = derivatives
        self.zw, self.zq = h * length**2 * d.z_w, h * length**3 * d.z_q
        self.mw, self.mq = h * length**3 * d.m_w, h * length**4 * d.m_q
        self.yv, self.yr = h * length**2 * d.y_v, h * length**3 * d.y_r
        self.nv, self.nr = h * length**3 * d.n_v, h * length**4 * d.n_r

    @staticmethod
    def relative_velocity(q: np.ndarray, v: np.ndarray, current: tuple[float, float]) -> tuple[float, float, float]:
        """Velocity of O relative to the water in body axes, ``(u, v, w)`` (m/s).

        ``current = (U_x, U_y)``, the horizontal current in the axes at rest (m/s).
        """
        vx, vy, vz = v[0] - current[0], v[1] - current[1], v[2]
        c6, s6 = math.cos(q[4]), math.sin(q[4])
        c5, s5 = math.cos(q[3]), math.sin(q[3])
        u1 = vx * c6 + vy * s6
        v1 = -vx * s6 + vy * c6
        # body axes after pitch (bow down for q5 > 0): x_b = (c5, 0, -s5), z_b = (s5, 0, c5)
        return u1 * c5 - vz * s5, v1, u1 * s5 + vz * c5

    def force(self, q: np.ndarray, v: np.ndarray, current: tuple[float, float]) -> np.ndarray:
        """Generalised lift force (N, N m) at O in the axes at rest."""
        u, vb, w = self.relative_velocity(q, v, current)
        au = abs(u)
        z = self.zw * u * w + self.zq * au * v[3]  # Table 5, App. C (C2)
        m = self.mw * u * w + self.mq * au * v[3]
        y = self.yv * u * vb + self.yr * au * v[4]  # Table 5, App. C (C8)-(C9)
        n = self.nv * u * vb + self.nr * au * v[4]
        c6, s6 = math.cos(q[4]), math.sin(q[4])
        c5, s5 = math.cos(q[3]), math.sin(q[3])
        # body z_b force back to the axes at rest (pitch then yaw); y_b force by yaw
        fx1, fz = z * s5, z * c5
        return np.array([fx1 * c6 - y * s6, fx1 * s6 + y * c6, fz, m, n])
