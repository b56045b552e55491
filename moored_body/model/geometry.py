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


class _Displacement:
    """Volume and centre of buoyancy from the quadrature nodes ``nodes() -> (s, w, R)`` of a hull."""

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


@dataclass(frozen=True, kw_only=True)
class HullProfile(_Displacement):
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


_MONOTONE = "R non-decreasing from the nose to the largest section and non-increasing from there to the tail"
#: The segment shapes of a :class:`ProfileHull`.
SEGMENT_SHAPES = ("ellipsoid", "cylinder", "cone", "points")


@dataclass(frozen=True, kw_only=True)
class Segment:
    """One piece of a :class:`ProfileHull`, from the nose aft.

    Parameters
    ----------
    shape : "ellipsoid" | "cylinder" | "cone" | "points"
        ``ellipsoid``: a semi-ellipsoidal end from radius 0 to ``r_end`` (nose) or from ``r_start`` to 0
        (tail) over ``length`` (a hemisphere when ``length`` equals the radius);
        ``cylinder``: constant ``r_start``; ``cone``: linear from ``r_start`` to ``r_end``;
        ``points``: linear between ``points`` ``(s, R)`` (s from the segment's start).
    length : float, m
    r_start, r_end : float, m
    points : tuple of (float, float), m
    """

    shape: str
    length: float
    r_start: float = 0.0
    r_end: float = 0.0
    points: tuple[tuple[float, float], ...] = ()

    def __post_init__(self) -> None:
        if self.shape not in SEGMENT_SHAPES:
            raise ParameterError("hull segment shape", self.shape, "one of " + ", ".join(SEGMENT_SHAPES))
        check_range("hull segment length", self.length, 0.0, None, "m", lo_open=True)
        check_range("hull segment radius", self.r_start, 0.0, None, "m")
        check_range("hull segment radius", self.r_end, 0.0, None, "m")
        if self.shape == "ellipsoid" and (self.r_start > 0) == (self.r_end > 0):
            raise ParameterError("ellipsoid segment radii", (self.r_start, self.r_end),
                                 "exactly one of r_start (a tail) and r_end (a nose) positive, the other 0", "m")

    def _pieces(self):
        """``(s0, s1, kind, a, b)`` pieces in segment coordinates: kind 'lin' (R = a + b s) or 'ell'."""
        if self.shape == "points":
            s = [p[0] for p in self.points]
            r = [p[1] for p in self.points]
            return [(s[i], s[i + 1], "lin", r[i], (r[i + 1] - r[i]) / (s[i + 1] - s[i])) for i in range(len(s) - 1)]
        if self.shape == "cylinder":
            return [(0.0, self.length, "lin", self.r_start, 0.0)]
        if self.shape == "cone":
            return [(0.0, self.length, "lin", self.r_start, (self.r_end - self.r_start) / self.length)]
        return [(0.0, self.length, "ell", self.r_start, self.r_end)]

    def radius_at(self, s):
        s = np.asarray(s, dtype=float)
        out = np.zeros_like(s)
        for s0, s1, kind, a, b in self._pieces():
            sel = (s >= s0) & (s <= s1)
            if kind == "lin":
                out = np.where(sel, a + b * (s - s0), out)
            else:
                big, L = max(a, b), self.length
                u = (L - s) / L if b > 0 else s / L  # 1 at the pointed end, 0 at the full section
                out = np.where(sel, big * np.sqrt(np.clip(1 - u * u, 0.0, None)), out)
        return out

    def nodes(self):
        """``(s, w, R)`` Gauss nodes over the segment (s from its start)."""
        t, w = np.polynomial.legendre.leggauss(_N_NODES)
        out = []
        for s0, s1, kind, a, b in self._pieces():
            if kind == "lin":
                s = (t + 1) * (s1 - s0) / 2 + s0
                out.append((s, w * (s1 - s0) / 2, a + b * (s - s0)))
            else:  # s = L (1 - cos phi) (nose) or L sin... : R = R_max sin phi, smooth in phi
                big, L = max(a, b), self.length
                phi = (t + 1) * np.pi / 4
                if b > 0:  # nose: pointed at s = 0
                    s = L * (1 - np.cos(phi))
                else:  # tail: full at s = 0, pointed at s = L
                    s = L * np.cos(phi)
                out.append((s, w * np.pi / 4 * L * np.sin(phi), big * np.sin(phi)))
        return tuple(np.concatenate(z) for z in zip(*out))


@dataclass(frozen=True, kw_only=True)
class ProfileHull(_Displacement):
    """Any body of revolution: segments from the nose aft (issue 11 case files).

    Same interface as :class:`HullProfile`: ``length``, ``radius`` (the largest section radius, also the
    keel depth of the cable attachment, as ``R0`` in the report), ``radius_at``, ``nodes``, ``volume``,
    ``lcb_from_nose``.

    Raises
    ------
    ParameterError
        if a radius is negative, the ends are not closed or blunt by a monotone profile (the radius must
        not decrease from the nose to the largest section, nor increase from the last largest section to
        the tail), or the hull has no volume.
    """

    segments: tuple[Segment, ...]

    def __post_init__(self) -> None:
        if not self.segments:
            raise ParameterError("hull segments", 0, "one or more segments")
        s = np.linspace(0.0, self.length, 2001)
        r = self.radius_at(s)
        k = int(np.argmax(r))
        k2 = len(r) - 1 - int(np.argmax(r[::-1]))
        tol = 1e-9 * float(r.max())
        bad_nose = np.nonzero(np.diff(r[: k + 1]) < -tol)[0]
        bad_tail = np.nonzero(np.diff(r[k2:]) > tol)[0]
        if bad_nose.size:
            raise ParameterError("hull profile", f"R decreases ahead of the largest section at s = "
                                 f"{s[bad_nose[0]]:.4g} m", _MONOTONE)
        if bad_tail.size:
            raise ParameterError("hull profile", f"R increases aft of the largest section at s = "
                                 f"{s[k2 + bad_tail[0]]:.4g} m", _MONOTONE)
        if not self.volume > 0:
            raise ParameterError("hull volume", self.volume, "(0, inf)", "m^3")

    @property
    def length(self) -> float:
        """Overall length (m)."""
        return float(sum(g.length for g in self.segments))

    @cached_property
    def _starts(self) -> np.ndarray:
        return np.concatenate([[0.0], np.cumsum([g.length for g in self.segments])[:-1]])

    @cached_property
    def radius(self) -> float:
        """Largest section radius ``R0`` (m)."""
        return float(max(self._quadrature[2].max(), max(max(g.r_start, g.r_end) for g in self.segments),
                         max((p[1] for g in self.segments for p in g.points), default=0.0)))

    def radius_at(self, s):
        """Radius (m) at distance ``s`` (m) aft of the nose; 0 outside."""
        s = np.asarray(s, dtype=float)
        out = np.zeros_like(s)
        for s0, g in zip(self._starts, self.segments):
            sel = (s >= s0) & (s <= s0 + g.length)
            out = np.where(sel, g.radius_at(s - s0), out)
        return out

    @cached_property
    def _quadrature(self):
        parts = []
        for s0, g in zip(self._starts, self.segments):
            s, w, r = g.nodes()
            parts.append((s + s0, w, r))
        return tuple(np.concatenate(z) for z in zip(*parts))

    def nodes(self):
        """Quadrature nodes ``(s, w, R)`` (m), as :meth:`HullProfile.nodes`."""
        return self._quadrature



def points_hull(points) -> ProfileHull:
    """A :class:`ProfileHull` from a table of ``(s, R)`` points (m), s from the nose, strictly increasing."""
    pts = np.asarray(points, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 2:
        raise ParameterError("hull points", np.shape(points), "two or more (s, R) pairs", "m")
    if np.any(~np.isfinite(pts)):
        raise ParameterError("hull points", pts.tolist(), "finite numbers", "m")
    bad = np.nonzero(np.diff(pts[:, 0]) <= 0)[0]
    if bad.size:
        raise ParameterError(f"hull points s (row {bad[0] + 2})", float(pts[bad[0] + 1, 0]),
                             f"> {pts[bad[0], 0]:g}, the previous row (strictly increasing from the nose)", "m")
    neg = np.nonzero(pts[:, 1] < 0)[0]
    if neg.size:
        raise ParameterError(f"hull points R (row {neg[0] + 1})", float(pts[neg[0], 1]), "[0, inf)", "m")
    s0 = pts[0, 0]
    seg = Segment(shape="points", length=float(pts[-1, 0] - s0),
                  points=tuple((float(a - s0), float(b)) for a, b in pts))
    return ProfileHull(segments=(seg,))
