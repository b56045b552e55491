"""Linear surface waves in water of finite depth, and the Pierson-Moskowitz sea.

* Dispersion, Eq. (3): ``omega^2 = g K tanh(K h)``, solved for ``K`` by Newton's method
  from a uniformly valid start (vectorised; deep and shallow limits included).
* Depth attenuation of the incident potential at the body axis, Eq. (A6):
  ``gamma = cosh(K h_c)/cosh(K h)``, ``delta = sinh(K h_c)/cosh(K h)``, evaluated
  without overflow for any ``K h`` (deep water: both ``exp(-K d)``).
* Pierson-Moskowitz spectrum, Eq. (13), and the characteristics of Table 3.

Derivation: docs/theory.md#waves.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import special

from .errors import ConvergenceError, ParameterError
from .units import FT, G

#: Eq. (13): A0 = 0.0081 g^2.
PM_ALPHA = 0.0081
#: Eq. (13): B0 = 33.561 / h_1/3^2 with h_1/3 in feet, i.e. B0 h_1/3^2 = 33.561 ft^2 s^-4.
PM_B0_COEFF = 33.561 * FT**2


def wavenumber(omega, depth: float = math.inf, g: float = G):
    """Wave number ``K`` (rad/m) of frequency ``omega`` (rad/s) in water of depth ``depth`` (m).

    Solves Eq. (3), ``omega^2 = g K tanh(K h)``, to machine precision.
    """
    omega = np.asarray(omega, dtype=float)
    if np.any(~np.isfinite(omega)) or np.any(omega < 0):
        raise ParameterError("omega", omega.min() if omega.size else omega, "[0, inf)", "rad/s")
    k0 = omega**2 / g
    if math.isinf(depth):
        return k0
    h = float(depth)
    x0 = k0 * h
    # start: Guo (2002) explicit approximation, accurate to 0.75 % for all depths, written with expm1 so that
    # it does not overflow for small K0 h; below 1e-6 the shallow-water limit K h = sqrt(K0 h) (its limit) starts
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        guo = x0 * (-np.expm1(-np.power(np.maximum(x0, 1e-6), 1.25))) ** (-0.4)
    y = np.where(x0 >= 1e-6, guo, np.sqrt(np.maximum(x0, 0.0)))
    for _ in range(50):
        t = np.tanh(y)
        f = y * t - x0
        df = t + y * (1.0 - t * t)
        dy = np.where(df > 0, f / np.where(df > 0, df, 1.0), 0.0)
        y = y - dy
        if np.all(np.abs(dy) <= 1e-14 * np.maximum(y, 1e-300)):
            break
    else:  # pragma: no cover - Newton from this start converges in a few steps
        raise ConvergenceError("dispersion relation: Newton iteration did not converge")
    return y / h


def omega_from_wavelength(wavelength, depth: float = math.inf, g: float = G):
    """Angular frequency (rad/s) of a wave of length ``wavelength`` (m), Eq. (3)."""
    lam = np.asarray(wavelength, dtype=float)
    if np.any(~(lam > 0)):
        raise ParameterError("wavelength", lam.min(), "(0, inf)", "m")
    k = 2 * np.pi / lam
    th = 1.0 if math.isinf(depth) else np.tanh(k * depth)
    return np.sqrt(g * k * th)


def wavelength_from_omega(omega, depth: float = math.inf, g: float = G):
    """Wavelength (m) of frequency ``omega`` (rad/s), the inverse of Eq. (3)."""
    return 2 * np.pi / wavenumber(omega, depth, g)


def depth_factors(k, depth, h_c, axis_depth):
    """``gamma`` and ``delta`` of Eq. (A6) at the body axis (arguments broadcast together).

    Parameters
    ----------
    k : array, rad/m
        Wave number.
    depth : float or array, m
        Water depth ``h`` (``inf`` allowed: deep water).
    h_c : float or array, m
        Axis height above the bottom (ignored in deep water).
    axis_depth : float or array, m
        Axis depth below the calm surface, ``h - h_c``.

    Returns
    -------
    gamma, delta : arrays
        ``cosh(K h_c)/cosh(K h)`` and ``sinh(K h_c)/cosh(K h)``, written with
        ``exp(-K axis_depth)`` factored out so that no term overflows; both are
        ``exp(-K axis_depth)`` in deep water.
    """
    k = np.asarray(k, dtype=float)
    deep = np.isinf(depth)
    att = np.exp(-k * axis_depth)
    e_c = np.exp(-2 * k * np.where(deep, 1.0, h_c))
    e_h = np.exp(-2 * k * np.where(deep, 1.0, depth))
    gamma = np.where(deep, att, att * (1 + e_c) / (1 + e_h))
    delta = np.where(deep, att, att * (1 - e_c) / (1 + e_h))
    return gamma, delta


# -- Pierson-Moskowitz ------------------------------------------------------------
def _check_hs(hs):
    hs = np.asarray(hs, dtype=float)
    if np.any(~(hs > 0)) or np.any(~np.isfinite(hs)):
        raise ParameterError("hs", hs, "(0, inf)", "m")
    return hs


def pm_b0(hs):
    """``B0`` of Eq. (13) (s^-4) for significant wave height ``hs`` (m)."""
    return PM_B0_COEFF / _check_hs(hs) ** 2


def pm_spectrum(omega, hs, g: float = G):
    """Pierson-Moskowitz spectrum, Eq. (13): ``S = A0/omega^5 exp(-B0/omega^4)`` (m^2 s/rad).

    Parameters
    ----------
    omega : array, rad/s
    hs : float or array, m
        Significant wave height ``h_1/3`` (broadcast against ``omega``).
    """
    omega = np.asarray(omega, dtype=float)
    b0 = pm_b0(hs)
    a0 = PM_ALPHA * g**2
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        s = a0 / omega**5 * np.exp(-b0 / omega**4)
    return np.where(omega > 0, s, 0.0)


def pm_moment(n: int, hs, g: float = G):
    """Spectral moment ``m_n = integral omega^n S d omega`` of Eq. (13), in closed form (n < 4).

    ``m_n = A0/4 * B0^((n-4)/4) * Gamma((4-n)/4)``.
    """
    if n >= 4:
        raise ParameterError("n", n, "n < 4 (the P-M moments m_4 and above diverge)")
    b0 = pm_b0(hs)
    return PM_ALPHA * g**2 / 4 * b0 ** ((n - 4) / 4) * special.gamma((4 - n) / 4)


def pm_characteristics(hs, g: float = G) -> dict[str, np.ndarray]:
    """The characteristics of Table 3 for significant wave height ``hs`` (m).

    Returns a dict of arrays:

    ``peak_period`` (s)
        Period of maximum energy, ``2 pi / omega_p`` with ``omega_p = (4 B0 / 5)^(1/4)``
        (``dS/d omega = 0``).
    ``average_period`` (s)
        Zero-crossing period ``2 pi sqrt(m0/m2)``; this is Table 3's "average period"
        (the mean period ``2 pi m0/m1`` would give 6.74 s, not 6.20 s, at 10 ft).
    ``significant_period_range`` (s, s)
        The periods between which the spectrum holds all but the highest-frequency 3 %
        and the lowest-frequency 5 % of the energy.  The P-M cumulative energy below
        ``omega`` is ``exp(-B0/omega^4)``, so the limits are ``omega = (B0/-ln 0.97)^(1/4)``
        and ``(B0/ln 20)^(1/4)``.  This is the 3 %/95 % co-cumulative-spectrum range of
        Pierson, Neumann and James (1955), from which Table 3's column is taken; it
        reproduces every row of Table 3 to its printed two decimals.
    ``average_wavelength`` (m)
        Two thirds of the deep-water wavelength of the average period,
        ``(2/3) g T^2 / (2 pi)`` (the same source's average wavelength).
    """
    hs = _check_hs(hs)
    b0 = pm_b0(hs)
    omega_p = (0.8 * b0) ** 0.25
    t_z = 2 * np.pi * np.sqrt(pm_moment(0, hs, g) / pm_moment(2, hs, g))
    w_hi = (b0 / -np.log(0.97)) ** 0.25
    w_lo = (b0 / np.log(20.0)) ** 0.25
    return {
        "peak_period": 2 * np.pi / omega_p,
        "average_period": t_z,
        "significant_period_range": np.stack([2 * np.pi / w_hi, 2 * np.pi / w_lo], axis=-1),
        "average_wavelength": (2.0 / 3.0) * g * t_z**2 / (2 * np.pi),
    }
