"""Dynamic stability of the moored body in a steady current (Appendix C, Eqs. 16-17, Table 5).

Nondimensional in Gertler-Hagen form, Laplace variable ``sigma' = L s / U``; the cable and gravity
enter through ``kappa = T_s / (rho/2 L h_B U^2)`` and ``lambda = (T_s R0 - m g z_G) / (rho/2 L^3 U^2)``.

* vertical plane: the surge-pitch quartic of (C1)-(C4), re-derived with ``w = U psi_5``, and the
  simplified pitch criterion (C5)-(C7), Eq. (16);
* horizontal plane: the sway-yaw cubic (C12) of (C10)-(C11) with the Routh-Hurwitz test (C13),
  Eq. (17)'s coefficients derived from it (never hard-coded) and the eigenvalues as a cross-check;
  ``kinematics="report"`` (default) puts the cable force on ``psi_2`` as (C10) does, ``"earth"`` on
  the earth-fixed displacement;
* mass properties from Table 5 (``source="table"``, default) or from the case (``"case"``); the
  stability of every static equilibrium, the critical speeds and the steady attitude against speed.

Derivation and errata: docs/theory.md#stability.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from ..model.body import Case
from ..model.errors import ConvergenceError, ParameterError
from ..model.hydrodynamics import coefficients
from ..model.units import RHO_SEA, G
from .statics import (
    TABLE_4,
    TABLE_5,
    StabilityDerivatives,
    StaticCoefficients,
    heading_equilibria,
    moment_slope,
    pitch_equilibria,
)

log = logging.getLogger(__name__)

__all__ = [
    "MassProperties", "mass_properties", "stiffness_parameters",
    "vertical_matrices", "vertical_polynomial", "vertical_eigenvalues", "pitch_quadratic",
    "simplified_pitch_margin", "horizontal_cubic", "horizontal_eigenvalues", "eq17_coefficients",
    "routh_hurwitz", "hurwitz_stable", "strip_zero_roots", "critical_speed",
    "EquilibriumStability", "PlaneStability", "vertical_equilibria", "horizontal_equilibria",
    "vertical_critical_speeds", "horizontal_critical_speed", "vertical_stability", "horizontal_stability",
    "SteadyAttitude", "steady_attitude", "summary",
]

#: The report's estimate at a non-zero equilibrium, stated in every result that uses it.
SLOPE_ASSUMPTION = ("{name} at +-{angle:.2f} deg is the report's estimate: the slope of the infinite-speed static "
                    "moment curve (Figure 34, {statics} about O) at that angle; the other derivatives keep their "
                    "{derivatives}zero-angle values")


def _slope_note(name: str, angle: float, statics: StaticCoefficients, derivatives: StabilityDerivatives) -> str:
    """:data:`SLOPE_ASSUMPTION` naming Tables 4 and 5 when they are the coefficients used, else neutrally."""
    return SLOPE_ASSUMPTION.format(name=name, angle=abs(math.degrees(angle)),
                                   statics="Table 4" if statics == TABLE_4 else "the static coefficients",
                                   derivatives="Table 5 " if derivatives == TABLE_5 else "")


# -- parameters ---------------------------------------------------------------------------------
@dataclass(frozen=True)
class MassProperties:
    """Nondimensional mass properties used in the dynamic equations.

    Attributes
    ----------
    m : float, 1
        ``m' = m / (rho/2 L^3)``.
    i_y, i_z : float, 1
        ``I' / (rho/2 L^5)`` about O.
    x_g, z_g : float, 1
        ``x_G / L``, ``z_G / L``.
    """

    m: float
    i_y: float
    i_z: float
    x_g: float
    z_g: float


def mass_properties(case: Case, source: str = "table", derivatives: StabilityDerivatives = TABLE_5) -> MassProperties:
    """``m'``, ``I'``, ``x'_G`` from Table 5 (``source="table"``) or from the case (``"case"``).

    ``z'_G`` always comes from the case (Table 5 has none).
    """
    b = case.body
    q, length = 0.5 * RHO_SEA, b.hull.length
    zg = b.zg / length
    if source == "table":
        d = derivatives
        return MassProperties(d.m_prime, d.i_prime, d.i_prime, d.x_g_prime, zg)
    if source == "case":
        return MassProperties(b.mass / (q * length**3), b.i_y / (q * length**5), b.i_z / (q * length**5),
                              b.x_g / length, zg)
    raise ParameterError("mass_properties", source, "'table' or 'case'")


def _pitch_restoring(case: Case) -> float:
    """``T_s R0 - m g z_G``, N m/rad: the pitch restoring of cable and CG in Eqs. (C7), (16)."""
    b = case.body
    return b.static_tension * b.hull.radius - b.mass * G * b.zg  # Eqs. (C7), (16)


def stiffness_parameters(case: Case, speed) -> tuple[np.ndarray, np.ndarray]:
    """``(kappa, lambda)`` of the module docstring at the given speed(s), both 1.

    ``kappa = T_s / (rho/2 L h_B U^2)`` (0 for an infinite cable or speed), ``lambda =
    (T_s R0 - m g z_G) / (rho/2 L^3 U^2)`` (0 at infinite speed), Eqs. (C4), (C7), (C12).
    """
    u = np.asarray(speed, dtype=float)
    if np.any(~(u > 0)):
        raise ParameterError("speed", float(np.min(u)), "(0, inf]", "m/s")
    b = case.body
    q, length = 0.5 * RHO_SEA, b.hull.length
    hb = case.mooring.cable_length
    with np.errstate(divide="ignore"):
        inv_u2 = 1.0 / u**2
    kappa = np.zeros_like(u) if math.isinf(hb) else b.static_tension / (q * length * hb) * inv_u2  # Eq. (C12)
    lam = _pitch_restoring(case) / (q * length**3) * inv_u2  # Eq. (C7)
    return kappa, lam


def _surge_terms(case: Case, alpha0: float) -> tuple[float, float]:
    """``(-X'_udot, c_x)``: surge added mass (Eq. B1-a strip value) and linearised axial drag."""
    q, length = 0.5 * RHO_SEA, case.body.hull.length
    a11 = float(coefficients(case).a11[0])  # strip added mass, Eq. (B1-a)
    cx = 2.0 * case.body.surge_drag * math.cos(alpha0) / (q * length**2)  # d(X_uu u|u|)/du at U cos(alpha0)
    return a11 / (q * length**3), cx


# -- vertical plane -----------------------------------------------------------------------------
def vertical_matrices(case: Case, speed, *, alpha0: float = 0.0, m_w: float | None = None,
                      derivatives: StabilityDerivatives = TABLE_5, source: str = "table"):
    """Nondimensional ``(M, C, K)`` of the surge-pitch perturbation equations (C3)-(C4).

    Parameters
    ----------
    speed : array, m/s
        Current speed(s) ``> 0`` (``inf`` allowed).
    alpha0 : float, rad
        Equilibrium pitch angle.
    m_w : float, 1, optional
        ``M'_w`` at ``alpha0`` (default Table 5's zero-angle value).

    Returns
    -------
    M, C, K : arrays of shape ``speed.shape + (2, 2)``
    """
    d = derivatives
    mp = mass_properties(case, source, d)
    kappa, lam = stiffness_parameters(case, speed)
    xud, cx = _surge_terms(case, alpha0)
    mw = d.m_w if m_w is None else float(m_w)
    c, r = math.cos(alpha0), case.body.hull.radius / case.body.hull.length
    shape = kappa.shape + (2, 2)
    M = np.broadcast_to(np.array([[mp.m + xud, mp.m * mp.z_g], [mp.m * mp.z_g, mp.i_y - d.m_qdot]]), shape)  # (C3)-(C4)
    C = np.broadcast_to(np.array([[cx, 0.0], [0.0, -(d.m_q + d.m_wdot)]]), shape)  # (C4)
    K = np.empty(shape)
    K[..., 0, 0] = kappa * c  # (C3)
    K[..., 0, 1] = K[..., 1, 0] = -kappa * c * r  # (C3), (C4)
    K[..., 1, 1] = (lam + kappa * r * r) * c - mw  # (C4): [T_s R0 (1 + R0/h_B) - m g z_G] cos(alpha0) - M'_w
    return M, C, K


def vertical_polynomial(case: Case, speed, **kw) -> np.ndarray:
    """Coefficients (highest power first) of the quartic ``det(M s'^2 + C s' + K)`` in ``sigma'``.

    Shape ``speed.shape + (5,)``.  Same keywords as :func:`vertical_matrices`.
    """
    M, C, K = vertical_matrices(case, speed, **kw)
    m11, m12, m22 = M[..., 0, 0], M[..., 0, 1], M[..., 1, 1]
    c11, c22 = C[..., 0, 0], C[..., 1, 1]
    k11, k12, k22 = K[..., 0, 0], K[..., 0, 1], K[..., 1, 1]
    return np.stack([m11 * m22 - m12**2,
                     m11 * c22 + c11 * m22,
                     m11 * k22 + m22 * k11 + c11 * c22 - 2.0 * m12 * k12,
                     c11 * k22 + c22 * k11,
                     k11 * k22 - k12**2], axis=-1)


def _state_matrix(M, C, K) -> np.ndarray:
    """First-order form ``x' = A x`` of ``M x'' + C x' + K x = 0`` (stacked)."""
    n = M.shape[-1]
    Minv = np.linalg.inv(M)
    A = np.zeros(M.shape[:-2] + (2 * n, 2 * n))
    A[..., :n, n:] = np.eye(n)
    A[..., n:, :n] = -Minv @ K
    A[..., n:, n:] = -Minv @ C
    return A


def vertical_eigenvalues(case: Case, speed, **kw) -> np.ndarray:
    """Eigenvalues ``sigma'`` of the surge-pitch system itself, shape ``speed.shape + (4,)``."""
    return np.linalg.eigvals(_state_matrix(*vertical_matrices(case, speed, **kw)))


def pitch_quadratic(case: Case, speed, *, alpha0: float = 0.0, m_w: float | None = None,
                    derivatives: StabilityDerivatives = TABLE_5, source: str = "table") -> np.ndarray:
    """The decoupled pitch quadratic (C5) with the restoring of (C7), in ``sigma'``, shape ``(..., 3)``.

    ``(M'_qdot - I'_y) s'^2 + (M'_q + M'_wdot) s' + M'_w - lambda cos(alpha0)`` (C5 divided by
    ``rho/2 L^3 U^2``; the transcript's ``m'_g - I'_y`` is ``M'_qdot - I'_y`` and ``m'_w + m'_g`` is
    ``M'_wdot + M'_q``).
    """
    d = derivatives
    mp = mass_properties(case, source, d)
    _, lam = stiffness_parameters(case, speed)
    mw = d.m_w if m_w is None else float(m_w)
    a = np.full_like(lam, d.m_qdot - mp.i_y)  # (C5) a
    b = np.full_like(lam, d.m_q + d.m_wdot)  # (C5) b
    c = mw - lam * math.cos(alpha0)  # (C5) c with (C7)'s restoring
    return np.stack([a, b, c], axis=-1)


def simplified_pitch_margin(case: Case, speed, *, alpha0: float = 0.0, m_w: float | None = None,
                            derivatives: StabilityDerivatives = TABLE_5) -> np.ndarray:
    """Eq. (16)/(C7) margin ``(T_s R0 - m g z_G) cos(alpha0) - rho/2 L^3 U^2 M'_w``, N m.

    Positive: stable by the simplified criterion (for Table 5's negative ``a``, ``b`` of C5).
    """
    b = case.body
    u = np.asarray(speed, dtype=float)
    mw = derivatives.m_w if m_w is None else float(m_w)
    restoring = _pitch_restoring(case) * math.cos(alpha0)  # Eq. (16)
    with np.errstate(invalid="ignore"):
        hyd = np.where(mw == 0.0, 0.0, 0.5 * RHO_SEA * b.hull.length**3 * u**2 * mw)  # Eq. (16)
    return restoring - hyd


# -- horizontal plane ---------------------------------------------------------------------------
def _horizontal_terms(case: Case, derivatives: StabilityDerivatives, source: str, n_v: float | None):
    d = derivatives
    mp = mass_properties(case, source, d)
    nv = d.n_v if n_v is None else float(n_v)
    return d, mp, nv


def horizontal_cubic(case: Case, speed, *, n_v: float | None = None, derivatives: StabilityDerivatives = TABLE_5,
                     source: str = "table") -> np.ndarray:
    """Coefficients ``(a, b, c, d)`` of (C12) in ``sigma'``, shape ``speed.shape + (4,)``.

    ``a = (Y'_vdot - m')(N'_rdot - I'_z) - (Y'_rdot - m' x'_G)(N'_vdot - m' x'_G)``,
    ``b = Y'_v (N'_rdot - I'_z) + (Y'_vdot - m')(N'_r - m' x'_G) - (Y'_r - m')(N'_vdot - m' x'_G)
    - N'_v (Y'_rdot - m' x'_G)``, ``c = Y'_v (N'_r - m' x'_G) - N'_v (Y'_r - m') - kappa (N'_rdot -
    I'_z)``, ``d = -kappa (N'_r - m' x'_G)`` (C12 with ``s = U sigma' / L``).

    Parameters
    ----------
    speed : array, m/s
    n_v : float, 1, optional
        ``N'_v`` at the equilibrium heading (default Table 5's zero-angle value).
    """
    d, mp, nv = _horizontal_terms(case, derivatives, source, n_v)
    kappa, _ = stiffness_parameters(case, speed)
    xg = mp.m * mp.x_g
    a = (d.y_vdot - mp.m) * (d.n_rdot - mp.i_z) - (d.y_rdot - xg) * (d.n_vdot - xg)  # (C12) a
    b = (d.y_v * (d.n_rdot - mp.i_z) + (d.y_vdot - mp.m) * (d.n_r - xg)
         - (d.y_r - mp.m) * (d.n_vdot - xg) - nv * (d.y_rdot - xg))  # (C12) b
    c0 = d.y_v * (d.n_r - xg) - nv * (d.y_r - mp.m)  # (C12) c, speed-independent part
    c = c0 - kappa * (d.n_rdot - mp.i_z)  # (C12) c
    dd = -kappa * (d.n_r - xg)  # (C12) d
    return np.stack(np.broadcast_arrays(a, b, c, dd), axis=-1)


def eq17_coefficients(case: Case, **kw) -> dict[str, float]:
    """Eq. (17) derived from (C12): ``s'^3 + b2 s'^2 + (c0 + c1 tau) s' + d1 tau``, 1.

    ``tau = T_s / (rho/2 L h_B U^2)`` (the printed Eq. 17 drops ``rho``).  The report prints
    ``b2 = 1.80``, ``c0 = -0.73``, ``c1 = 26.30``, ``d1 = 24.60``.  Same keywords as
    :func:`horizontal_cubic` (except ``speed``).
    """
    d, mp, nv = _horizontal_terms(case, kw.get("derivatives", TABLE_5), kw.get("source", "table"), kw.get("n_v"))
    xg = mp.m * mp.x_g
    a, b, c0, _ = horizontal_cubic(case.replace(cable_length=math.inf, depth=math.inf), 1.0, **kw)
    return {"b2": float(b / a), "c0": float(c0 / a), "c1": float(-(d.n_rdot - mp.i_z) / a),
            "d1": float(-(d.n_r - xg) / a)}


def _horizontal_system(case: Case, speed, *, n_v: float | None = None, derivatives: StabilityDerivatives = TABLE_5,
                       source: str = "table", kinematics: str = "report", beta0: float = 0.0) -> np.ndarray:
    """State matrix of (C10)-(C11) as first-order equations in ``tau = U t / L``.

    ``kinematics="report"``: states ``(psi_2, v, r)`` with ``psi_2' = v`` (C10).
    ``kinematics="earth"``: states ``(y, psi_6, v, r)`` with ``y' = v + cos(beta0) psi_6`` (the
    earth-fixed displacement of O carries the cable force; see the module docstring).
    """
    d, mp, nv = _horizontal_terms(case, derivatives, source, n_v)
    kappa, _ = stiffness_parameters(case, speed)
    xg = mp.m * mp.x_g
    E = np.array([[mp.m - d.y_vdot, xg - d.y_rdot], [xg - d.n_vdot, mp.i_z - d.n_rdot]])  # (C10)-(C11)
    Einv = np.linalg.inv(E)
    F_v = np.array([d.y_v, nv])  # (C10)-(C11) terms in v
    F_r = np.array([-(mp.m - d.y_r), d.n_r - xg])  # (C10)-(C11) terms in r
    if kinematics == "report":
        A = np.zeros(kappa.shape + (3, 3))
        A[..., 0, 1] = 1.0
        A[..., 1:, 0] = -kappa[..., None] * Einv[:, 0]
        A[..., 1:, 1] = Einv @ F_v
        A[..., 1:, 2] = Einv @ F_r
        return A
    if kinematics == "earth":
        A = np.zeros(kappa.shape + (4, 4))
        A[..., 0, 1] = math.cos(beta0)
        A[..., 0, 2] = 1.0
        A[..., 1, 3] = 1.0
        A[..., 2:, 0] = -kappa[..., None] * Einv[:, 0]
        A[..., 2:, 2] = Einv @ F_v
        A[..., 2:, 3] = Einv @ F_r
        return A
    raise ParameterError("kinematics", kinematics, "'report' or 'earth'")


def horizontal_eigenvalues(case: Case, speed, **kw) -> np.ndarray:
    """Eigenvalues ``sigma'`` of the sway-yaw system (C10)-(C11) itself.

    Shape ``speed.shape + (3,)`` (``kinematics="report"``) or ``(4,)`` (``"earth"``).
    """
    return np.linalg.eigvals(_horizontal_system(case, speed, **kw))


# -- Routh-Hurwitz ------------------------------------------------------------------------------
def strip_zero_roots(coeffs: np.ndarray) -> tuple[np.ndarray, int]:
    """Remove exactly-zero trailing coefficients (structural zero roots), return ``(p, k)``.

    They arise only from an exactly zero stiffness: an infinite cable (free surge or sway drift)
    and, in the vertical plane, zero surge damping too.  Such neutral drift is not counted as
    instability, as in the report ("Equation (17) reduces to a quadratic").
    """
    p = np.asarray(coeffs, dtype=float)
    k = 0
    while p.size > 1 and p[-1] == 0.0:
        p, k = p[:-1], k + 1
    return p, k


def routh_hurwitz(coeffs) -> np.ndarray:
    """Hurwitz determinants ``Delta_1 .. Delta_n`` of ``a_0 s^n + ... + a_n`` with ``a_0 > 0``.

    All roots have negative real parts iff every ``Delta_k > 0`` (for the cubic this is C13:
    all coefficients of one sign and ``b c - a d > 0``).
    """
    p = np.asarray(coeffs, dtype=float)
    if p[0] < 0:
        p = -p
    n = p.size - 1
    a = np.concatenate([p, np.zeros(n + 1)])
    H = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            k = 2 * j - i + 1
            H[i, j] = a[k] if 0 <= k <= n else 0.0
    return np.array([np.linalg.det(H[:k, :k]) for k in range(1, n + 1)])


def hurwitz_stable(coeffs) -> bool:
    """True if all roots of the polynomial have negative real parts (Routh-Hurwitz, C13).

    Exactly-zero trailing coefficients are stripped first (:func:`strip_zero_roots`).
    """
    p, _ = strip_zero_roots(coeffs)
    if p.size == 1:
        return True
    p = p if p[0] > 0 else -p
    if np.any(p <= 0):  # necessary condition (C13 a)
        return False
    return bool(np.all(routh_hurwitz(p) > 0))


def _drop_near_zero(roots: np.ndarray, n_zero) -> np.ndarray:
    """Largest real part per row after removing the ``n_zero`` roots nearest 0 (structural zeros)."""
    r = np.atleast_2d(roots)
    k = np.broadcast_to(np.asarray(n_zero), r.shape[:1])
    order = np.argsort(np.abs(r), axis=-1)
    ranks = np.empty_like(order)
    np.put_along_axis(ranks, order, np.arange(r.shape[-1])[None, :].repeat(r.shape[0], 0), axis=-1)
    return np.where(ranks < k[:, None], -np.inf, r.real).max(axis=-1)


def _poly_max_real(p: np.ndarray) -> np.ndarray:
    """Largest real root part of each polynomial row (highest power first), structural zeros removed.

    Batched companion matrices and :func:`numpy.linalg.eigvals` (the same as :func:`numpy.roots`).
    """
    p = np.atleast_2d(np.asarray(p, dtype=float))
    n = p.shape[-1] - 1
    trailing = np.cumprod(p[:, ::-1] == 0.0, axis=-1).sum(axis=-1)  # exactly-zero trailing coefficients
    comp = np.zeros((p.shape[0], n, n))
    comp[:, 0, :] = -p[:, 1:] / p[:, :1]
    comp[:, np.arange(1, n), np.arange(n - 1)] = 1.0
    return _drop_near_zero(np.linalg.eigvals(comp), trailing)


# -- critical speeds ----------------------------------------------------------------------------
#: Speed scale of the bracket grid ``U = U_REF t / (1 - t)``, ``t`` in (0, 1]; t = 1 is infinite speed.
U_REF = 1.0
N_SPEED_GRID = 1201
T_MIN = 1e-3


def speed_from_grid(t):
    """Current speed U (m/s) of the grid variable t = U / (U_REF + U) in [0, 1] (t = 1: infinite speed)."""
    t = np.asarray(t, dtype=float)
    with np.errstate(divide="ignore"):
        return np.where(t >= 1.0, np.inf, U_REF * t / np.where(t >= 1.0, 1.0, 1.0 - t))


def critical_speed(margin: Callable[[np.ndarray], np.ndarray], *, n_grid: int = N_SPEED_GRID) -> float | None:
    """Largest current speed at which ``margin(U) < 0`` (stable), m/s.

    ``margin`` maps an array of speeds to the largest real part of the roots (continuous in
    ``U``).  It is sampled (vectorised) on a fine grid in ``t = U / (U_REF + U)`` covering
    ``(~1 mm/s, inf]``, and the last stable-to-unstable crossing is refined by
    :func:`scipy.optimize.brentq`.  Returns ``inf`` if stable at infinite speed, ``None`` if
    unstable everywhere on the grid.
    """
    ts = np.linspace(T_MIN, 1.0, n_grid)
    v = np.asarray(margin(speed_from_grid(ts)), dtype=float)
    stable = v < 0
    if stable[-1]:
        return math.inf
    if not np.any(stable):
        return None
    i = int(np.nonzero(stable)[0][-1])  # last stable node; the next one is unstable
    if v[i + 1] == 0.0:
        return float(speed_from_grid(ts[i + 1]))

    def f(t: float) -> float:
        return float(margin(np.array([float(speed_from_grid(t))]))[0])

    try:
        t_c = brentq(f, ts[i], ts[i + 1], xtol=1e-13, rtol=1e-13)
    except ValueError as exc:  # pragma: no cover - guarded by the sign test above
        raise ConvergenceError(f"critical speed: bracket [{ts[i]}, {ts[i + 1]}] lost its sign change") from exc
    return float(speed_from_grid(t_c))


def _vertical_margin(case: Case, kw) -> Callable[[np.ndarray], np.ndarray]:
    def margin(u: np.ndarray) -> np.ndarray:
        return _poly_max_real(vertical_polynomial(case, u, **kw))
    return margin


def _simplified_margin(case: Case, kw) -> Callable[[np.ndarray], np.ndarray]:
    def margin(u: np.ndarray) -> np.ndarray:
        return _poly_max_real(pitch_quadratic(case, u, **kw))
    return margin


def horizontal_margin(case: Case, kw) -> Callable[[np.ndarray], np.ndarray]:
    """The zero-heading stability margin U -> largest real part of the roots of (C12) (or of the eigenvalues)."""
    kinematics = kw.get("kinematics", "report")
    base = {k: v for k, v in kw.items() if k not in ("kinematics", "beta0")}

    def margin(u: np.ndarray) -> np.ndarray:
        if kinematics == "report":
            return _poly_max_real(horizontal_cubic(case, u, **base))
        kappa, _ = stiffness_parameters(case, u)
        return _drop_near_zero(horizontal_eigenvalues(case, u, **kw), (kappa == 0.0).astype(int))
    return margin


# -- results ------------------------------------------------------------------------------------
@dataclass(frozen=True)
class EquilibriumStability:
    """Stability of one static equilibrium.

    Attributes
    ----------
    angle : float, rad
    stable : bool
        From the full system (quartic C3-C4, or cubic C12 with C13).
    stable_simplified : bool or None
        Vertical plane only: the decoupled criterion (C5-C7, Eq. 16).
    derivative : float, 1
        ``M'_w`` or ``N'_v`` used.
    assumption : str or None
        Stated when the derivative is the report's slope estimate (non-zero angle).
    roots : complex array
        The roots ``sigma'`` of the characteristic polynomial (structural zeros removed).
    """

    angle: float
    stable: bool
    stable_simplified: bool | None
    derivative: float
    assumption: str | None
    roots: np.ndarray = field(repr=False)


@dataclass(frozen=True)
class PlaneStability:
    """Critical speed of the zero-angle equilibrium and the equilibria at one speed.

    Attributes
    ----------
    critical_speed : float or None, m/s
        Largest speed at which zero angle is stable (``inf``: always; None: never).
    critical_speed_simplified : float or None, m/s
        Vertical plane: by Eq. (16) (C5-C7).  Horizontal plane: None.
    speed : float, m/s
        Speed of ``equilibria``.
    equilibria : list of EquilibriumStability
    """

    critical_speed: float | None
    critical_speed_simplified: float | None
    speed: float
    equilibria: list


def vertical_equilibria(case: Case, speed: float, *, statics: StaticCoefficients = TABLE_4,
                        derivatives: StabilityDerivatives = TABLE_5, source: str = "table") -> list:
    """Every static pitch equilibrium at ``speed`` with its dynamic stability (quartic and Eq. 16).

    At ``alpha_0 = 0`` Table 5's ``M'_w`` is used; at a non-zero equilibrium the report's estimate,
    the slope of the infinite-speed static moment (:func:`~moored_body.current.moment_slope`), with
    the other derivatives at their zero-angle values (stated in ``assumption``).

    Parameters
    ----------
    speed : float, m/s
        Current speed ``> 0`` (``inf``: the report's infinite-speed case).

    Returns
    -------
    list of EquilibriumStability, sorted by angle
    """
    u = float(speed)
    if not (u > 0):
        raise ParameterError("speed", speed, "(0, inf]", "m/s")
    kw = {"derivatives": derivatives, "source": source}
    eqs = []
    for a in pitch_equilibria(case, u, statics):
        if a == 0.0:
            mw, note = derivatives.m_w, None
        else:
            mw = float(moment_slope(case, a, statics))
            note = _slope_note("M'_w", a, statics, derivatives)
        p = vertical_polynomial(case, u, alpha0=a, m_w=mw, **kw)
        roots = np.roots(strip_zero_roots(p)[0])
        simple = hurwitz_stable(pitch_quadratic(case, u, alpha0=a, m_w=mw, **kw))
        eqs.append(EquilibriumStability(float(a), hurwitz_stable(p), simple, mw, note, roots))
    return eqs


def horizontal_equilibria(case: Case, speed: float, *, statics: StaticCoefficients = TABLE_4,
                          derivatives: StabilityDerivatives = TABLE_5, source: str = "table",
                          kinematics: str = "report") -> list:
    """Every static heading equilibrium (Eq. 15b) with its stability at ``speed`` (C12-C13).

    At ``beta_0 = 0`` Table 5's ``N'_v``; at the +-23 deg equilibria the report's estimate
    ``N'_v = -slope`` of the static yaw moment (15b) (``N'_v = -M'_w`` by symmetry), the other
    derivatives at their zero-angle values.  With ``kinematics="earth"`` the verdicts come from
    the eigenvalues of the earth-kinematics variant (module docstring).
    """
    u = float(speed)
    if not (u > 0):
        raise ParameterError("speed", speed, "(0, inf]", "m/s")
    kw = {"derivatives": derivatives, "source": source}
    eqs = []
    for b in heading_equilibria(case, statics):
        if b == 0.0:
            nv, note = derivatives.n_v, None
        else:
            nv = -float(moment_slope(case, b, statics))
            note = _slope_note("N'_v", b, statics, derivatives)
        if kinematics == "report":
            p = horizontal_cubic(case, u, n_v=nv, **kw)
            roots = np.roots(strip_zero_roots(p)[0])
            stable = hurwitz_stable(p)
        else:
            ev = horizontal_eigenvalues(case, u, n_v=nv, kinematics=kinematics, beta0=float(b), **kw)
            n0 = int(math.isinf(case.mooring.cable_length))
            roots = ev[np.argsort(np.abs(ev))[n0:]]
            stable = bool(np.all(roots.real < 0))
        eqs.append(EquilibriumStability(float(b), stable, None, nv, note, roots))
    return eqs


def vertical_critical_speeds(case: Case, *, derivatives: StabilityDerivatives = TABLE_5,
                             source: str = "table") -> tuple[float | None, float | None]:
    """Critical speeds at zero pitch, m/s: ``(quartic C3-C4, simplified C5-C7 / Eq. 16)``."""
    kw = {"derivatives": derivatives, "source": source}
    return critical_speed(_vertical_margin(case, kw)), critical_speed(_simplified_margin(case, kw))


def horizontal_critical_speed(case: Case, *, derivatives: StabilityDerivatives = TABLE_5, source: str = "table",
                              kinematics: str = "report") -> float | None:
    """Critical speed at zero heading from (C12)-(C13) (or the earth-kinematics variant), m/s."""
    return critical_speed(horizontal_margin(case, {"derivatives": derivatives, "source": source,
                                                    "kinematics": kinematics}))


def vertical_stability(case: Case, speed: float = math.inf, *, statics: StaticCoefficients = TABLE_4,
                       derivatives: StabilityDerivatives = TABLE_5, source: str = "table") -> PlaneStability:
    """Vertical plane: critical speeds at zero pitch and every equilibrium at ``speed`` (m/s)."""
    crit, crit_s = vertical_critical_speeds(case, derivatives=derivatives, source=source)
    eqs = vertical_equilibria(case, speed, statics=statics, derivatives=derivatives, source=source)
    return PlaneStability(crit, crit_s, float(speed), eqs)


def horizontal_stability(case: Case, speed: float = math.inf, *, statics: StaticCoefficients = TABLE_4,
                         derivatives: StabilityDerivatives = TABLE_5, source: str = "table",
                         kinematics: str = "report") -> PlaneStability:
    """Horizontal plane: critical speed at zero heading and every equilibrium at ``speed`` (m/s)."""
    crit = horizontal_critical_speed(case, derivatives=derivatives, source=source, kinematics=kinematics)
    eqs = horizontal_equilibria(case, speed, statics=statics, derivatives=derivatives, source=source,
                                kinematics=kinematics)
    return PlaneStability(crit, None, float(speed), eqs)


# -- attitude and cable against speed ----------------------------------------------------------
@dataclass(frozen=True)
class SteadyAttitude:
    """Stable attitude and static cable state against current speed (Figures 34-36).

    Arrays over ``speed``.  ``equilibrium_pitch`` is the stable pitch equilibrium nearest zero
    (its mirror image is equally stable), ``equilibrium_heading`` the stable non-zero heading
    (the report's +-23 deg, "stronger" than zero heading) or 0 where only zero heading is stable;
    nan where no equilibrium is stable or (heading at zero speed) none is preferred.

    Attributes
    ----------
    speed : m/s
    equilibrium_pitch, equilibrium_heading : rad
    zero_heading_stable : bool
    cable_deflection : rad
    static_tension : N
    lateral_force : N
    """

    speed: np.ndarray
    equilibrium_pitch: np.ndarray
    equilibrium_heading: np.ndarray
    zero_heading_stable: np.ndarray
    cable_deflection: np.ndarray
    static_tension: np.ndarray
    lateral_force: np.ndarray


def steady_attitude(case: Case, speeds, *, statics: StaticCoefficients = TABLE_4,
                    derivatives: StabilityDerivatives = TABLE_5, source: str = "table") -> SteadyAttitude:
    """Stable pitch and heading, cable deflection and tension at each current speed.

    Parameters
    ----------
    speeds : array, m/s
        Current speeds ``>= 0``, finite.
    """
    from .statics import cable_state

    u = np.atleast_1d(np.asarray(speeds, dtype=float))
    if np.any(~(u >= 0)) or np.any(np.isinf(u)):
        bad = u[~(u >= 0) | np.isinf(u)][0]
        raise ParameterError("speed", float(bad), "[0, inf)", "m/s")
    kw = {"statics": statics, "derivatives": derivatives, "source": source}
    pitch = np.zeros(u.shape)
    heading = np.full(u.shape, np.nan)
    zero_ok = np.zeros(u.shape, bool)
    for i, ui in enumerate(u):
        if ui == 0.0:
            continue  # at rest: zero pitch (statically restored), no preferred heading
        stable_p = [e.angle for e in vertical_equilibria(case, ui, **kw) if e.stable]
        pitch[i] = min((abs(a) for a in stable_p), default=np.nan)
        hs = horizontal_equilibria(case, ui, **kw)
        zero_ok[i] = any(e.stable and e.angle == 0.0 for e in hs)
        nonzero = [e.angle for e in hs if e.stable and e.angle > 0.0]
        heading[i] = nonzero[0] if nonzero else (0.0 if zero_ok[i] else np.nan)
    cs = cable_state(case, u, heading=np.nan_to_num(heading), coefficients=statics)
    return SteadyAttitude(u, pitch, heading, zero_ok, cs.deflection, cs.tension, cs.lateral_force)


@dataclass(frozen=True, kw_only=True)
class StabilitySummary:
    """The stability figures of a case (SI) for displays such as the TUI.

    Critical speeds (m/s) are the largest current speed at which the zero angle is stable: a number,
    ``inf`` (stable at every speed) or ``None`` (unstable at every speed).
    """

    vertical_critical_speed: float | None  #: m/s, quartic (C3)-(C4)
    vertical_critical_speed_eq16: float | None  #: m/s, the simplified criterion, Eq. (16)
    horizontal_critical_speed: float | None  #: m/s, zero heading, (C12)-(C13)
    stable_pitch_infinite_speed: tuple[float, ...]  #: rad, the stable pitch equilibria at infinite speed


def summary(case: Case, *, statics: StaticCoefficients = TABLE_4, derivatives: StabilityDerivatives = TABLE_5,
            source: str = "table") -> StabilitySummary:
    """The stability figures of a case (SI), for displays such as the TUI.

    ``statics``, ``derivatives``, ``source``: another hull's coefficients (Tables 4 and 5 by default; with
    others pass ``source="case"``, e.g. from :func:`moored_body.current.estimate.current_coefficients`).
    """
    kw = {"derivatives": derivatives, "source": source}
    crit, crit_s = vertical_critical_speeds(case, **kw)
    eq = vertical_equilibria(case, math.inf, statics=statics, **kw)
    return StabilitySummary(vertical_critical_speed=crit, vertical_critical_speed_eq16=crit_s,
                            horizontal_critical_speed=horizontal_critical_speed(case, **kw),
                            stable_pitch_infinite_speed=tuple(float(e.angle) for e in eq if e.stable))
