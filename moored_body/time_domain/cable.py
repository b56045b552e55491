"""Unilateral elastic mooring cable for the time-domain model (``cable="elastic"``).

A massless straight cable from the anchor, below O at rest, to the keel attachment ``R0`` below the
axis: ``T = EA (l - l0)/l0`` when stretched and 0 when slack, with ``l0 = h_B / (1 + T_s/EA)`` so
that the rest tension is the static tension ``T_s`` of Eq. (1).  Linearised about rest it gives the
report's cable terms of Eqs. (5)-(8), which the simulator takes from
:meth:`moored_body.model.hydrodynamics.Coefficients.restoring_matrix`, plus ``k_axial = EA/l0`` in
heave.

Derivation: docs/theory.md#time-domain.
"""

from __future__ import annotations

import math

import numpy as np

from ..model.errors import ParameterError


class ElasticCable:
    """Elastic cable of axial stiffness ``ea`` (N) between anchor and keel.

    Parameters
    ----------
    r0 : float, m
        Body radius (attachment below the axis).
    cable_length : float, m
        ``h_B`` at the static tension.
    ea : float, N
        Axial stiffness ``EA``.
    static_tension : float, N
    """

    def __init__(self, r0: float, cable_length: float, ea: float, static_tension: float) -> None:
        if not math.isfinite(cable_length):
            raise ParameterError("cable_length", cable_length, "finite for cable='elastic'", "m")
        self.r0, self.hb, self.ea, self.ts = float(r0), float(cable_length), float(ea), float(static_tension)
        self.l0 = self.hb / (1.0 + self.ts / self.ea)  # unstretched length, m
        self.k_axial = self.ea / self.l0  # N/m

    def vector(self, q: np.ndarray) -> np.ndarray:
        """Anchor-to-attachment vector (m) for displacements ``q`` (5,)."""
        s5, c5 = math.sin(q[3]), math.cos(q[3])
        return np.array([q[0] - self.r0 * s5, q[1], self.hb + q[2] + self.r0 * (1.0 - c5)])

    def stretch(self, q: np.ndarray) -> float:
        """``l - l0`` (m): positive when the cable is taut."""
        r = self.vector(q)
        return math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) - self.l0

    def force(self, q: np.ndarray) -> tuple[np.ndarray, float, np.ndarray]:
        """Generalised cable force at O (N, N m), tension (N) and the cable vector (m)."""
        r = self.vector(q)
        length = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
        t = self.ea * (length - self.l0) / self.l0
        if t <= 0.0:
            return np.zeros(5), 0.0, r
        f = -t * r / length
        ax, az = -self.r0 * math.sin(q[3]), -self.r0 * math.cos(q[3])  # arm from O
        return np.array([f[0], f[1], f[2], az * f[0] - ax * f[2], ax * f[1]]), t, r

    def angle(self, r: np.ndarray) -> float:
        """Cable angle from the vertical (rad)."""
        return math.atan2(math.hypot(r[0], r[1]), r[2])
