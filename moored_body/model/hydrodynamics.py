"""Strip-theory hydrodynamics of the submerged body (Appendices A and B), per unit wave amplitude, SI.

* :func:`excitation`: the wave exciting forces and moments, Eq. (A14), with the depth factors (A6);
* :func:`coefficients`: mass and inertia about O, the strip added inertia (B1-a..g) with the
  sectional added mass near the bottom (B2), the drag integrals ``G_ij`` of (B3) and the cable
  restoring of Eqs. (5)-(8).

Functions take a sequence of :class:`~moored_body.model.body.Case` and return arrays over cases,
so studies evaluate many cases in one vectorised pass.  Degrees of freedom are in the report's
order, surge, sway, heave, pitch, yaw (``DOF``); matrices are 5 x 5 in that order.  The code follows
corrected forms of (A14-a, b) (``gamma``), the (A14) bracket, (B1-a), (B2) and (B3-g, h).

Derivation and errata: docs/theory.md#excitation, docs/theory.md#added-mass-and-damping.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .body import Case
from .numerics import single_threaded_blas
from .units import RHO_SEA, G
from .waves import depth_factors, wavenumber

DOF = ("surge", "sway", "heave", "pitch", "yaw")
#: The equivalent-linearisation factor 8/(3 pi) of |v| v for harmonic v (App. B).
EQ_LIN = 8.0 / (3.0 * math.pi)


def as_cases(cases) -> list[Case]:
    return [cases] if isinstance(cases, Case) else list(cases)


def spheroid_added_mass_coefficient(length: float, radius: float) -> float:
    """``k1 = alpha0 / (2 - alpha0)`` of the equivalent prolate spheroid, Eq. (B1-a), Lamb.

    ``alpha0 = 2 (1 - e^2)/e^3 (1/2 ln((1+e)/(1-e)) - e)``, ``e^2 = 1 - (2 R0/L)^2``.
    """
    e = math.sqrt(1.0 - (2.0 * radius / length) ** 2)
    alpha0 = 2.0 * (1.0 - e * e) / e**3 * (0.5 * math.log((1 + e) / (1 - e)) - e)
    return alpha0 / (2.0 - alpha0)


@dataclass(frozen=True)
class Coefficients:
    """Case-level coefficients, each an array of shape ``(n_cases,)`` (SI).

    Mass and inertia about O (kg, kg m^2), strip added inertia (B1), drag geometry
    integrals ``G_ij`` for (B3) in m^2 .. m^4, restoring terms, and what the excitation
    needs.  ``inv_hb`` is ``1/h_B`` (0 for an infinite cable).
    """

    m: np.ndarray
    i_y: np.ndarray
    i_z: np.ndarray
    x_g: np.ndarray
    z_g: np.ndarray
    t_s: np.ndarray
    inv_hb: np.ndarray
    r0: np.ndarray
    cd: np.ndarray
    x_uu: np.ndarray
    a11: np.ndarray
    a22: np.ndarray
    a33: np.ndarray
    a26: np.ndarray
    a35: np.ndarray
    a55: np.ndarray
    a66: np.ndarray
    g22: np.ndarray  # integral R dx                 (B3-b), also B33 (B3-f)
    g62: np.ndarray  # integral x R dx               (B3-c)
    g26: np.ndarray  # integral |x| x R dx           (B3-g, corrected)
    g35: np.ndarray  # -integral |x| x R dx          (B3-h, corrected)
    g55: np.ndarray  # integral |x| x^2 R dx         (B3-e), also B66 (B3-i)
    heading: np.ndarray
    depth: np.ndarray
    h_c: np.ndarray
    axis_depth: np.ndarray
    x_nose: np.ndarray  # nose position relative to O, m (places the hull's strip nodes)

    @property
    def n(self) -> int:
        return self.m.shape[0]

    @property
    def c11(self):
        """Surge cable stiffness ``T_s/h_B`` (N/m), Eq. (5)."""
        return self.t_s * self.inv_hb

    @property
    def c15(self):
        """Surge-pitch cable coupling ``-T_s R0/h_B`` (N/rad), Eqs. (5)-(6)."""
        return -self.t_s * self.r0 * self.inv_hb

    @property
    def c55(self):
        """Pitch restoring ``T_s R0 (1 + R0/h_B) - m g z_G`` (N m/rad), Eq. (6)."""
        return self.t_s * self.r0 * (1 + self.r0 * self.inv_hb) - self.m * G * self.z_g

    def restoring_matrix(self) -> np.ndarray:
        """5 x 5 restoring matrix per case, shape ``(n, 5, 5)``; heave is restrained (0 here)."""
        c = np.zeros((self.n, 5, 5))
        c[:, 0, 0] = self.c11
        c[:, 0, 3] = c[:, 3, 0] = self.c15
        c[:, 1, 1] = self.c11
        c[:, 3, 3] = self.c55
        return c

    def mass_matrix(self) -> np.ndarray:
        """Rigid-body mass matrix about O, shape ``(n, 5, 5)`` (surge, sway, heave, pitch, yaw)."""
        mm = np.zeros((self.n, 5, 5))
        mm[:, 0, 0] = mm[:, 1, 1] = mm[:, 2, 2] = self.m
        mm[:, 0, 3] = mm[:, 3, 0] = self.m * self.z_g
        mm[:, 1, 4] = mm[:, 4, 1] = self.m * self.x_g
        mm[:, 2, 3] = mm[:, 3, 2] = -self.m * self.x_g
        mm[:, 3, 3] = self.i_y
        mm[:, 4, 4] = self.i_z
        return mm

    def added_mass_matrix(self) -> np.ndarray:
        """Added inertia ``A_ij`` (B1-a..g), shape ``(n, 5, 5)``."""
        a = np.zeros((self.n, 5, 5))
        a[:, 0, 0] = self.a11
        a[:, 1, 1] = self.a22
        a[:, 2, 2] = self.a33
        a[:, 1, 4] = a[:, 4, 1] = self.a26
        a[:, 2, 3] = a[:, 3, 2] = self.a35
        a[:, 3, 3] = self.a55
        a[:, 4, 4] = self.a66
        return a


@lru_cache(maxsize=4096)
def _body_scalars(b) -> tuple:
    """Body-level scalars, cached: studies hold many cases that share a few bodies."""
    return (b.mass, b.i_y, b.i_z, b.x_g, b.zg, b.static_tension, b.hull.radius, b.drag_coefficient, b.surge_drag,
            spheroid_added_mass_coefficient(b.hull.length, b.hull.radius) * RHO_SEA * b.hull.volume,  # (B1-a)
            b.x_nose)


def _case_scalars(c: Case) -> tuple:
    m, iy, iz, xg, zg, ts, r0, cd, xuu, a11, xn = _body_scalars(c.body)
    mo = c.mooring
    return (m, iy, iz, xg, zg, ts, 0.0 if math.isinf(mo.cable_length) else 1.0 / mo.cable_length,
            r0, cd, xuu, a11, c.heading, mo.depth, c.h_c, c.axis_depth, xn)


_SCALARS = ("m", "i_y", "i_z", "x_g", "z_g", "t_s", "inv_hb", "r0", "cd", "x_uu", "a11",
            "heading", "depth", "h_c", "axis_depth", "x_nose")


def coefficients(cases) -> Coefficients:
    """Build :class:`Coefficients` for one case or a sequence of cases (vectorised per hull)."""
    cases = as_cases(cases)
    sc = np.array([_case_scalars(c) for c in cases], dtype=float).reshape(len(cases), len(_SCALARS))
    col = {k: sc[:, i] for i, k in enumerate(_SCALARS)}
    strip = {k: np.empty(len(cases)) for k in ("a22", "a26", "a55", "g22", "g62", "g26", "g55")}
    for hull, idx in _by_hull(cases).items():
        s, w, r = hull.nodes()
        x = col["x_nose"][idx, None] - s[None, :]  # body x of the nodes, m
        hc = col["h_c"][idx, None]
        with np.errstate(divide="ignore"):
            wall = np.where(np.isinf(hc), 0.0, r**2 / (2 * hc**2))
        a_sec = RHO_SEA * np.pi * r**2 * (1 + wall) * w  # (B2) a22 = a33 (wall distance h_c), times weight
        wr = w * r
        strip["a22"][idx] = a_sec.sum(1)  # (B1-b), (B1-c)
        strip["a26"][idx] = (x * a_sec).sum(1)  # (B1-f); A35 = -A26 (B1-g)
        strip["a55"][idx] = (x**2 * a_sec).sum(1)  # (B1-e), (B1-d)
        strip["g22"][idx] = np.full(len(idx), wr.sum())  # (B3-b)
        strip["g62"][idx] = (x * wr).sum(1)  # (B3-c)
        strip["g26"][idx] = (np.abs(x) * x * wr).sum(1)  # (B3-g), corrected
        strip["g55"][idx] = (np.abs(x) * x**2 * wr).sum(1)  # (B3-e), (B3-i)
    return Coefficients(**col, a22=strip["a22"], a33=strip["a22"], a26=strip["a26"], a35=-strip["a26"],
                        a55=strip["a55"], a66=strip["a55"], g22=strip["g22"], g62=strip["g62"],
                        g26=strip["g26"], g35=-strip["g26"], g55=strip["g55"])


def _by_hull(cases) -> dict:
    groups: dict = {}
    for i, c in enumerate(cases):
        groups.setdefault(c.body.hull, []).append(i)
    return {h: np.asarray(v) for h, v in groups.items()}


def _wavenumbers(coef: Coefficients, omega: np.ndarray) -> np.ndarray:
    """K per case and frequency (Eq. 3), solved once per distinct depth (and once per
    frequency row when all rows share one grid)."""
    k = np.empty_like(omega)
    shared = omega.shape[0] > 1 and np.all(omega == omega[:1])
    for d in np.unique(coef.depth):
        sel = coef.depth == d
        k[sel] = wavenumber(omega[:1], float(d)) if shared else wavenumber(omega[sel], float(d))
    return k


def excitation(cases, omega) -> np.ndarray:
    """Complex wave exciting forces and moments per unit wave amplitude, Eq. (A14).

    Parameters
    ----------
    cases : Case or sequence of Case
    omega : array, rad/s
        Shape ``(n_omega,)`` (shared) or ``(n_cases, n_omega)``.

    Returns
    -------
    array, complex, shape ``(n_cases, n_omega, 5)``
        ``F_0i`` in the order surge, sway, heave, pitch, yaw: N/m for forces and
        N m/m for moments (time factor ``exp(-i omega t)``, phase at O).
    """
    cases = as_cases(cases)
    coef = coefficients(cases)
    omega = np.broadcast_to(np.asarray(omega, dtype=float), (coef.n, np.shape(omega)[-1]))
    return excitation_from_coefficients(cases, coef, omega)


def excitation_from_coefficients(cases: Sequence[Case], coef: Coefficients, omega: np.ndarray) -> np.ndarray:
    k = _wavenumbers(coef, omega)
    gam, dlt = depth_factors(k, coef.depth[:, None], coef.h_c[:, None], coef.axis_depth[:, None])  # (A6)
    # cos/sin of the heading, with the round-off of sin(pi), cos(pi/2) set to exactly 0
    cb, sb = (np.where(np.abs(v) < 1e-15, 0.0, v)[:, None] for v in (np.cos(coef.heading), np.sin(coef.heading)))
    q = k * cb  # longitudinal wave number, rad/m
    # e^{i q x} = e^{i q x_nose} e^{-i q s}: the lengthwise integrals over s depend on the hull
    # and q only, computed once per distinct q; the wall term enters as 1/(2 h_c^2).
    ia, ib, ias, ibs = (np.empty(k.shape, complex) for _ in range(4))
    for hull, idx in _by_hull(cases).items():
        s, w, r = hull.nodes()
        sa = np.pi * r**2 * w
        qs = q[idx]
        uq, inv = np.unique(qs, return_inverse=True)
        ph = np.exp(-1j * np.multiply.outer(uq, s))
        with single_threaded_blas():  # a tiny product: idle BLAS threads would spin after it (issue 12)
            basis = ph @ np.stack([sa, sa * r**2, sa * s, sa * r**2 * s], axis=1)
        inv = inv.reshape(qs.shape)
        ia[idx], ib[idx], ias[idx], ibs[idx] = (basis[:, j][inv] for j in range(4))
    xn = coef.x_nose[:, None]
    with np.errstate(divide="ignore"):
        wall = np.where(np.isinf(coef.h_c), 0.0, 1.0 / (2 * coef.h_c**2))[:, None]
    shift = np.exp(1j * q * xn)
    i0 = shift * ia  # integral S_A e^{iKx cos beta} dx
    i_b = shift * (2 * ia + wall * ib)  # integral S_A [2 + R^2/(2 h_c^2)] e^{...} dx
    i_bx = shift * (xn * (2 * ia + wall * ib) - (2 * ias + wall * ibs))  # ... times x
    rg = RHO_SEA * G * k
    f = np.empty(k.shape + (5,), complex)
    f[..., 0] = rg * gam * cb * i0  # (A14-a), gamma (corrected)
    f[..., 1] = rg * gam * sb * i_b  # (A14-b), gamma (corrected)
    f[..., 2] = -1j * rg * dlt * i_b  # (A14-c)
    f[..., 3] = 1j * rg * dlt * i_bx  # (A14-d)
    f[..., 4] = rg * gam * sb * i_bx  # (A14-e)
    return f
