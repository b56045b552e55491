"""Nonlinear hydrodynamic loads of the time-domain model: strip cross-flow drag and current.

* :class:`StripDrag`: the sectional drag ``-1/2 rho C_D 2R |v| v`` (App. B) on the 2-D cross-flow
  velocity of each strip relative to the water; its single-mode equivalent linearisation is
  (B3-b..i) with the corrected (B3-g, h);
* :class:`CurrentLoads`: Table 4's static force and moment moved to O with the corrected ``-x_G Z``
  of Eq. (15a) and the ``+x_G Y`` of (14b), in velocity-component form, and Table 5's velocity
  derivatives for the body's own motion (C1-C2, C8-C9), counting neither the added mass nor the
  static drag twice.

Degrees of freedom and axes as everywhere: surge, sway, heave, pitch, yaw at O, x forward, y to
port, z up.  Derivation: docs/theory.md#time-domain.
"""

from __future__ import annotations

import math

import numpy as np

from ..current.statics import TABLE_4, TABLE_5, StabilityDerivatives, StaticCoefficients, moment_terms
from ..model.body import Case
from ..model.units import RHO_SEA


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


class CurrentLoads:
    """Current loads of Appendix C: Table 4 static polynomials and Table 5 velocity derivatives.

    Parameters
    ----------
    case : Case
    static : StaticCoefficients
        Table 4 style (moments about the CG), 1: Scheme A's Table 4 by default; for another hull the case's own
        (``current.estimate.current_coefficients``: given in the case file or estimated).
    derivatives : StabilityDerivatives
        Table 5 style (moments about O), 1: likewise.
    """

    def __init__(self, case: Case, static: StaticCoefficients = TABLE_4,
                 derivatives: StabilityDerivatives = TABLE_5) -> None:
        length = case.body.hull.length
        h = 0.5 * RHO_SEA
        f2, f3, f4 = h * length**2, h * length**3, h * length**4
        s, d = static, derivatives
        # Table 4, forces and moments about O: M_O = M_G - x_G Z (Eq. 15a corrected), the terms of
        # current.moment_terms; N_O = N_G + x_G Y (14b) is -M_O since N'_v = -M'_w, Y'_v = Z'_w
        lin, quad = moment_terms(case, s)
        self.z4, self.zz4 = f2 * s.z_w, f2 * s.z_ww
        self.m4, self.mm4 = f3 * lin, f3 * quad
        self.y4, self.yy4 = f2 * s.y_v, f2 * s.y_vv
        self.n4, self.nn4 = -self.m4, -self.mm4
        # Table 5 (about O)
        self.zw, self.zq = f2 * d.z_w, f3 * d.z_q
        self.mw, self.mq = f3 * d.m_w, f4 * d.m_q
        self.yv, self.yr = f2 * d.y_v, f3 * d.y_r
        self.nv, self.nr = f3 * d.n_v, f4 * d.n_r

    @staticmethod
    def to_body(q: np.ndarray, vec: tuple[float, float, float]) -> tuple[float, float, float]:
        """Components of an earth vector in body axes (yaw ``q[4]``, then pitch ``q[3]``, bow down)."""
        c6, s6 = math.cos(q[4]), math.sin(q[4])
        c5, s5 = math.cos(q[3]), math.sin(q[3])
        u1 = vec[0] * c6 + vec[1] * s6
        v1 = -vec[0] * s6 + vec[1] * c6
        return u1 * c5 - vec[2] * s5, v1, u1 * s5 + vec[2] * c5

    @staticmethod
    def to_earth(q: np.ndarray, fx: float, fy: float, fz: float) -> tuple[float, float, float]:
        """Earth components of a body-axes vector (inverse of :meth:`to_body`)."""
        c6, s6 = math.cos(q[4]), math.sin(q[4])
        c5, s5 = math.cos(q[3]), math.sin(q[3])
        x1, z = fx * c5 + fz * s5, -fx * s5 + fz * c5
        return x1 * c6 - fy * s6, x1 * s6 + fy * c6, z

    def static(self, q: np.ndarray, current: tuple[float, float]) -> np.ndarray:
        """Table 4 force and moment (N, N m) at O of the current on the body at attitude ``q``."""
        u, v, w = self.to_body(q, (-current[0], -current[1], 0.0))  # body relative to the water
        c = math.hypot(v, w)
        z = self.z4 * u * w + self.zz4 * w * c  # Table 4, Eq. (15a)
        m = self.m4 * u * w + self.mm4 * w * c
        y = self.y4 * u * v + self.yy4 * v * c  # Table 4, Eq. (15b)
        n = self.n4 * u * v + self.nn4 * v * c
        fx, fy, fz = self.to_earth(q, 0.0, y, z)
        return np.array([fx, fy, fz, m, n])

    def dynamic(self, q: np.ndarray, v: np.ndarray, current: tuple[float, float]) -> np.ndarray:
        """Table 5 velocity-derivative force and moment (N, N m) at O for the body's motion."""
        u = self.to_body(q, (-current[0], -current[1], 0.0))[0]
        _, vm, wm = self.to_body(q, (v[0], v[1], v[2]))
        au = abs(u)
        z = self.zw * u * wm + self.zq * au * v[3]  # Table 5, (C1)-(C2)
        m = self.mw * u * wm + self.mq * au * v[3]
        y = self.yv * u * vm + self.yr * au * v[4]  # Table 5, (C8)-(C9)
        n = self.nv * u * vm + self.nr * au * v[4]
        fx, fy, fz = self.to_earth(q, 0.0, y, z)
        return np.array([fx, fy, fz, m, n])

    @staticmethod
    def water_crossflow(q: np.ndarray, current: tuple[float, float], n: int) -> tuple[np.ndarray, float]:
        """The current at the strips in body axes: cross-flow ``(v; w)`` (2n,) and axial (m/s)."""
        uc, vc, wc = CurrentLoads.to_body(q, (current[0], current[1], 0.0))
        water = np.empty(2 * n)
        water[:n] = vc
        water[n:] = wc
        return water, uc
