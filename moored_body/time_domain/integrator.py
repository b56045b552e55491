"""Exponential integrator for ``y' = L y + Re(sum_k b_k c_k e^{-i omega_k t}) + N(y, t)``.

The linear part ``L`` and every harmonic forcing component are integrated exactly over a step ``h``
(Van Loan block exponentials, or the resolvent ``(L + i omega_k)^-1 (exp(L h) - exp(-i omega_k h)) b_k``
away from an undamped resonance); the remaining force ``N`` by the second-order exponential
Runge-Kutta scheme ETD2RK of Cox & Matthews (J. Comput. Phys. 176, 2002, Eqs. 20-22)::

    a  = E y + P1 N(y, t) + harmonic part
    y1 = a + (P2 / h) (N(a, t + h) - N(y, t))

with ``E = exp(L h)``, ``P1 = h phi1(L h)`` and ``P2 = h^2 phi2(L h)``.  Exact for any ``L``
(defective or singular included), so the step size is limited by the explicit force only.

Derivation: docs/theory.md#time-domain.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import expm

#: Relative distance of ``-i omega_k`` to an eigenvalue of ``L`` below which a component's
#: harmonic integral uses the Van Loan exponential rather than the resolvent solve.
NEAR = 1e-3


class ExponentialIntegrator:
    """Step matrices of one linear system (the caller caches them per step size).

    Parameters
    ----------
    lin : (n, n) array, 1/s
        State matrix ``L``.
    b : (n, K) complex array
        Forcing vectors per unit complex amplitude of each harmonic component.
    omega : (K,) array, rad/s
    """

    def __init__(self, lin: np.ndarray, b: np.ndarray, omega: np.ndarray) -> None:
        self.lin = np.asarray(lin, dtype=float)
        self.b = np.asarray(b, dtype=complex)
        self.omega = np.asarray(omega, dtype=float)
        self._eig = np.linalg.eigvals(self.lin)

    def phi(self, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``E, P1, P2 / h`` for step ``h`` (s)."""
        n = self.lin.shape[0]
        z = np.zeros((3 * n, 3 * n))
        z[:n, :n] = self.lin * h
        z[:n, n:2 * n] = np.eye(n) * h
        z[n:2 * n, 2 * n:] = np.eye(n) * h
        ez = expm(z)
        return ez[:n, :n].copy(), ez[:n, n:2 * n].copy(), ez[:n, 2 * n:] / h

    def harmonic(self, h: float, e: np.ndarray | None = None) -> np.ndarray:
        """``W`` of shape (n, K), complex, for step ``h`` (s).

        ``W_k = (L + i omega_k)^-1 (exp(L h) - exp(-i omega_k h)) b_k`` (``L`` and ``exp(L h)``
        commute), one batched solve; components within ``NEAR`` (relative) of an undamped
        eigenvalue ``-i omega_k`` of ``L``, where that solve loses accuracy, use the Van Loan
        block exponential instead (exact there too).  ``e`` is ``exp(L h)`` if known.
        """
        n, k = self.b.shape
        if k == 0:
            return np.zeros((n, 0), complex)
        if e is None:
            e = expm(self.lin * h)
        shift = self.lin[None, :, :] + 1j * self.omega[:, None, None] * np.eye(n)[None]
        rhs = (e[None, :, :] - np.exp(-1j * self.omega * h)[:, None, None] * np.eye(n)[None]) @ self.b.T[:, :, None]
        gap = np.min(np.abs(self._eig[None, :] + 1j * self.omega[:, None]), axis=1)
        near = gap <= NEAR * np.maximum(1.0, self.omega)
        w = np.empty((k, n), complex)
        far = ~near
        if far.any():
            w[far] = np.linalg.solve(shift[far], rhs[far])[:, :, 0]
        if near.any():
            w[near] = self._van_loan(h, np.flatnonzero(near))
        return np.ascontiguousarray(w.T)

    def _van_loan(self, h: float, idx: np.ndarray) -> np.ndarray:
        n = self.lin.shape[0]
        z = np.zeros((idx.size, n + 1, n + 1), complex)
        z[:, :n, :n] = self.lin * h
        z[:, :n, n] = self.b[:, idx].T * h
        z[:, n, n] = -1j * self.omega[idx] * h
        return expm(z)[:, :n, n]
