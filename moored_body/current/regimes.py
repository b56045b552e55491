"""The report's wave-current conditions 1-5 ("Wave-current interactions") and the oscillation velocities
that decide between them (regular waves from the RAOs, irregular seas from the seaway statistics).

Readings of the report's words and the reversed condition 4: docs/theory.md#wave-current-conditions.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np

from ..frequency.rao import rao
from ..frequency.seaway import significant
from ..model.body import Case
from ..model.errors import ParameterError
from .statics import speed_array

log = logging.getLogger(__name__)

__all__ = ["REGIMES", "RegimeThresholds", "classify_regime", "oscillation_velocity", "oscillation_velocity_irregular"]


#: The report's five conditions: (what happens, which formulation is valid).
REGIMES: dict[int, tuple[str, str]] = {
    1: ("current without waves: the body takes the stable static attitude (pitch 0 below the vertical "
        "critical speed; heading +-23 deg, or 0 where stable)",
        "steady-current statics and Appendix C stability (Eqs. 14-17)"),
    2: ("very small waves on a current: small oscillations about the mean attitude set by the current; "
        "linear damping proportional to the current speed",
        "perturbation equations about the current equilibrium (Appendix C plus wave excitation); "
        "the zero-current RAOs do not apply"),
    3: ("oscillatory velocity below the current speed: steady second-order drag forces reduce the stable "
        "heading angle; lift damping and cross-flow drag damping both act",
        "second-order wave-current theory (outside the report); neither linear formulation is quantitative"),
    4: ("oscillatory velocity of the order of the current speed or larger: the body heads into the current "
        "and nonlinear cross-flow drag dominates the damping",
        "zero-current equations (5)-(8): the frequency-domain RAOs, current only aligning the mean attitude"),
    5: ("waves without current: no steady force, no preferred direction",
        "zero-current equations (5)-(8): the frequency-domain RAOs"),
}


@dataclass(frozen=True, kw_only=True)
class RegimeThresholds:
    """Ratio thresholds of oscillatory velocity to current speed, ``r = V / U_0``.

    The report gives words, not numbers: "very small" (condition 2), "less than current speed"
    (3), "of the same order or greater" (4).  We read "very small" as an order of magnitude
    below (``r < small``) and "same order" as within a factor of two (``r >= same_order``).

    Parameters
    ----------
    small : float, 1
        Below this ratio the oscillation is "very small" (default 0.1).
    same_order : float, 1
        At or above this ratio the oscillation is of the order of the current (default 0.5).
    """

    small: float = 0.1
    same_order: float = 0.5

    def __post_init__(self) -> None:
        if not (0.0 < self.small < self.same_order < math.inf):
            raise ParameterError("same_order", self.same_order, f"(small={self.small:g}, inf) with small > 0")


def classify_regime(speed, velocity_amplitude, thresholds: RegimeThresholds = RegimeThresholds()) -> np.ndarray:
    """Which of the report's wave-current conditions 1-5 applies (see :data:`REGIMES`).

    Condition 4 is printed "When current speed is of the same order or greater than oscillatory
    velocities"; its consequences (nonlinear drag dominant, Eqs. 5-8 valid) and the next paragraph
    ("for current speeds less than 1 knot, condition 4 is probably the most likely ... velocities
    ... > U_0") show the comparison is reversed in the transcript: condition 4 is oscillatory
    velocity of the order of the current speed or greater.

    Parameters
    ----------
    speed : array, m/s
        Current speed ``U_0 >= 0``.
    velocity_amplitude : array, m/s
        Oscillation velocity amplitude ``V >= 0`` (the largest of ``xi1dot``, ``xi2dot``,
        ``L/2 xi5dot``, ``L/2 xi6dot``, e.g. from :func:`oscillation_velocity`).

    Returns
    -------
    int array, broadcast shape: 1 (current only), 2 (``V/U < small``), 3 (``small <= V/U <
    same_order``), 4 (``V/U >= same_order``), 5 (no current).
    """
    u = speed_array(speed, allow_inf=False)
    v = speed_array(velocity_amplitude, "velocity_amplitude", allow_inf=False)
    u, v = np.broadcast_arrays(u, v)
    with np.errstate(divide="ignore", invalid="ignore"):
        r = np.where(u > 0, v / np.where(u > 0, u, 1.0), np.inf)
    out = np.where(r < thresholds.small, 2, np.where(r < thresholds.same_order, 3, 4))
    out = np.where((v == 0) & (u > 0), 1, out)
    return np.where(u == 0, 5, out).astype(int)


def oscillation_velocity(case: Case, *, omega, amplitude: float, cda: float | None = None) -> dict[str, np.ndarray]:
    """Oscillation velocity amplitudes in a regular wave from the zero-current RAOs, m/s.

    ``|xi_01| omega A``, ``|xi_02| omega A``, ``L/2 |xi_05| omega A``, ``L/2 |xi_06| omega A``
    (report, "Wave-current interactions") with the RAOs of
    :func:`moored_body.frequency.rao.rao`.

    Parameters
    ----------
    omega : array, rad/s
        Wave frequencies.
    amplitude : float, m
        Wave amplitude ``A >= 0``.
    cda : float, m, optional
        Damping factor ``C_D A``; default the case's ``C_D`` times ``amplitude``.

    Returns
    -------
    dict with ``surge``, ``sway``, ``pitch``, ``yaw`` and ``max`` arrays over ``omega`` (m/s).
    """
    a = float(amplitude)
    if not (a >= 0) or math.isinf(a):
        raise ParameterError("amplitude", amplitude, "[0, inf)", "m")
    w = np.atleast_1d(np.asarray(omega, dtype=float))
    if a == 0.0:
        z = np.zeros_like(w)
        return {"surge": z, "sway": z, "pitch": z, "yaw": z, "max": z}
    if cda is None:
        cda = case.body.drag_coefficient * a
    r = rao(case, omega=w, cda=cda)
    if not np.all(r.converged):
        log.warning("oscillation_velocity: damping fixed point not reached at some frequencies")
    half = 0.5 * case.body.hull.length
    out = {"surge": np.abs(r.surge[0]) * w * a, "sway": np.abs(r.sway[0]) * w * a,
           "pitch": half * np.abs(r.pitch[0]) * w * a, "yaw": half * np.abs(r.yaw[0]) * w * a}
    out["max"] = np.maximum.reduce([out["surge"], out["sway"], out["pitch"], out["yaw"]])
    return out


def oscillation_velocity_irregular(case: Case, hs, *, cda: float | None = None, damping: str = "equivalent",
                                   omega=None) -> dict[str, np.ndarray]:
    """Significant oscillation velocity amplitudes in Pierson-Moskowitz seas, m/s.

    The irregular-sea counterpart of :func:`oscillation_velocity`: Eq. (12) applied to the
    velocity response, whose operator is ``omega |R_s(omega)|``, so

    ``V_1/3 = 2 [integral omega^2 |R_s|^2 S d omega]^(1/2) = 2 sqrt(m2)``

    with ``m2`` the second spectral moment of the displacement response (St. Denis and Pierson,
    the report's Reference 3; e.g. Ochi, "Ocean Waves", 1998, sec. 3), and ``L/2`` times that of
    the angular rate for pitch and yaw, as the report's summary compares ``xi_1dot``, ``xi_2dot``,
    ``L/2 xi_5dot``, ``L/2 xi_6dot`` with ``U_0`` ("Wave-current interactions").  It is obtained
    from :func:`moored_body.seaway.significant`'s ``significant_velocity``; a mode the sea does
    not excite (e.g. sway in head seas) has velocity 0.

    Parameters
    ----------
    case : Case
    hs : float or 1-D array, m
        Significant wave heights ``h_1/3``.
    cda : float, m, optional
        Damping factor ``C_D A`` for ``damping="equivalent"`` (default the seaway module's
        1 ft); ignored for ``"stochastic"``.
    damping : "equivalent" | "stochastic"
        As in :func:`moored_body.frequency.seaway.significant`.
    omega : 1-D array, rad/s, optional
        Frequency grid (default the report's 0.25 to 1.4 rad/s).

    Returns
    -------
    dict with ``surge``, ``sway``, ``pitch``, ``yaw`` and ``max`` arrays over ``hs`` (m/s), and
    ``converged`` (bool array over ``hs``).
    """
    if cda is not None and not (math.isfinite(float(cda)) and float(cda) >= 0):
        raise ParameterError("cda", cda, "[0, inf)", "m")
    kw = {} if cda is None else {"cda": float(cda)}
    sea = significant(case, hs, damping=damping, omega=omega, **kw)
    half = 0.5 * case.body.hull.length
    out: dict[str, np.ndarray] = {}
    for mode in ("surge", "sway", "pitch", "yaw"):
        v = sea.significant_velocity[mode][0, 0]  # 2 sqrt(m2)
        out[mode] = half * v if mode in ("pitch", "yaw") else v  # L/2 xi_5dot, L/2 xi_6dot (report summary)
    out["max"] = np.maximum.reduce([out["surge"], out["sway"], out["pitch"], out["yaw"]])
    out["converged"] = np.asarray(sea.converged[0, 0], dtype=bool)
    if not np.all(out["converged"]):
        log.warning("oscillation_velocity_irregular: damping fixed point not reached for some sea states")
    return out
