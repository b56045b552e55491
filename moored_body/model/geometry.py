"""Hull geometry of Moored Body Scheme A (Table 1, Figure 1) and strip quadrature.

The hull is a body of revolution: hemispherical nose of radius ``R0``, parallel middle body and a
tapered afterbody, appendages neglected.  The report does not give the tail shape, so
:meth:`HullProfile.fit` fits a straight (conical) taper whose length and end radius make the
displaced volume and the longitudinal centre of buoyancy match Table 1.  The profile is a
replaceable object: anything with ``radius_at`` and ``nodes`` works.

Coordinates here are ``s``, the distance aft of the nose (m); body coordinates are
``x = x_nose - s``.  Choices: docs/theory.md#geometry.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from functools import cache, cached_property

import numpy as np
from scipy import optimize

from .errors import ConvergenceError, ParameterError, check_range
from .units import FT, RHO_SEA, SLUG

log = logging.getLogger(__name__)

#: Table 1: overall length, 20.104 ft.
LENGTH_A = 20.104 * FT
#: Table 1: maximum diameter 1.750 ft, so R0 = 0.875 ft.
RADIUS_A = 0.875 * FT
#: Table 1: nose to centre of buoyancy, 9.340 ft.
LCB_A = 9.340 * FT
#: Table 1: neutral-buoyancy mass 86.397 slug; its displaced volume is m / rho (Eq. 1 with T_s = 0).
MASS_NEUTRAL_A = 86.397 * SLUG
VOLUME_A = MASS_NEUTRAL_A / RHO_SEA

_N_NODES = 24  # Gauss points per segment; S_A is piecewise polynomial, so this is exact for it


@dataclass(frozen=True, kw_only=True)
class HullProfile:
    """Hemispherical nose, cylinder, conical tail.

    Parameters
    ----------
    length : float, m
        Overall length ``L``.
    radius : float, m
        Maximum radius ``R0`` (nose hemisphere and parallel middle body).
    tail_length : float, m
        Length of the conical taper at the stern.
    tail_radius : float, m
        Radius at the stern end of the taper (a flat transom).
    """

    length: float = LENGTH_A
    radius: float = RADIUS_A
    tail_length: float  # no default: Scheme A's taper is fitted, see scheme_a_hull()
    tail_radius: float

    def __post_init__(self) -> None:
        check_range("length", self.length, 0.0, None, "m", lo_open=True)
        check_range("radius", self.radius, 0.0, self.length / 2, "m", lo_open=True)
        check_range("tail_length", self.tail_length, 0.0, self.length - self.radius, "m")
        check_range("tail_radius", self.tail_radius, 0.0, self.radius, "m")

    # -- profile -------------------------------------------------------------------
    def radius_at(self, s):
        """Radius ``R`` (m) at distance ``s`` (m) aft of the nose; 0 outside the hull."""
        s = np.asarray(s, dtype=float)
        L, R0, Lt, rt = self.length, self.radius, self.tail_length, self.tail_radius
        s2 = L - Lt
        nose = np.sqrt(np.clip(R0**2 - (R0 - s) ** 2, 0.0, None))
        tail = R0 + (rt - R0) * (s - s2) / Lt if Lt > 0 else np.full_like(s, R0)
        r = np.where(s < R0, nose, np.where(s <= s2, R0, tail))
        return np.where((s < 0) | (s > L), 0.0, r)

    @cached_property
    def _quadrature(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        L, R0, Lt = self.length, self.radius, self.tail_length
        t, w = np.polynomial.legendre.leggauss(_N_NODES)
        # nose: s = R0 (1 - cos phi), phi in [0, pi/2]; R = R0 sin phi is smooth in phi
        phi = (t + 1) * np.pi / 4
        s_n = R0 * (1 - np.cos(phi))
        w_n = w * np.pi / 4 * R0 * np.sin(phi)
        r_n = R0 * np.sin(phi)
        segs = [(s_n, w_n, r_n)]
        for a, b in ((R0, L - Lt), (L - Lt, L)):
            if b > a:
                s = (t + 1) * (b - a) / 2 + a
                segs.append((s, w * (b - a) / 2, self.radius_at(s)))
        s, w, r = (np.concatenate(z) for z in zip(*segs))
        return s, w, r

    def nodes(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Quadrature nodes for lengthwise strip integrals.

        Returns
        -------
        s : array, m
            Distance aft of the nose.
        w : array, m
            Weights: ``integral f(s) ds ~= sum(w * f(s))``.
        r : array, m
            Radius ``R(s)`` at the nodes.
        """
        return self._quadrature

    @cached_property
    def volume(self) -> float:
        """Displaced volume ``integral S_A ds`` (m^3)."""
        s, w, r = self.nodes()
        return float(np.sum(w * np.pi * r**2))

    @cached_property
    def lcb_from_nose(self) -> float:
        """Longitudinal centre of buoyancy aft of the nose (m)."""
        s, w, r = self.nodes()
        return float(np.sum(w * np.pi * r**2 * s)) / self.volume

    # -- fit ----------------------------------------------------------------------
    @classmethod
    def fit(cls, *, length: float = LENGTH_A, radius: float = RADIUS_A,
            volume: float = VOLUME_A, lcb_from_nose: float = LCB_A) -> HullProfile:
        """Fit the conical tail to a displaced volume and LCB (Table 1).

        Parameters
        ----------
        length, radius : float, m
            Overall length and maximum radius.
        volume : float, m^3
            Displaced volume to match.
        lcb_from_nose : float, m
            Centre of buoyancy aft of the nose to match.

        Raises
        ------
        ParameterError
            If no conical taper inside the hull envelope matches both.
        """
        L, R0 = length, radius
        v_max = cls(length=L, radius=R0, tail_length=0.0, tail_radius=R0).volume
        check_range("volume", volume, 0.0, v_max, "m^3", lo_open=True)

        def resid(p):
            lt, rt = p
            lt = float(np.clip(lt, 1e-6, L - R0))
            rt = float(np.clip(rt, 0.0, R0))
            h = cls(length=L, radius=R0, tail_length=lt, tail_radius=rt)
            return [h.volume / volume - 1.0, (h.lcb_from_nose - lcb_from_nose) / L]

        sol = optimize.root(resid, x0=[0.16 * L, 0.27 * R0], method="hybr", options={"xtol": 1e-13})
        lt, rt = sol.x
        if not sol.success or not (0 < lt <= L - R0 and 0 <= rt <= R0) or max(map(abs, resid(sol.x))) > 1e-9:
            raise ParameterError("volume/lcb_from_nose", (volume, lcb_from_nose),
                                 "a pair a conical tail inside the hull envelope can match", "m^3, m")
        hull = cls(length=L, radius=R0, tail_length=float(lt), tail_radius=float(rt))
        log.debug("fitted tail: length %.4f m, end radius %.4f m", lt, rt)
        return hull


@cache
def scheme_a_hull() -> HullProfile:
    """The Scheme A hull: Table 1 length and radius, conical tail fitted to V and LCB."""
    try:
        return HullProfile.fit()
    except ParameterError as exc:  # pragma: no cover - the defaults are a valid fit
        raise ConvergenceError(f"Scheme A tail fit failed: {exc}") from exc
