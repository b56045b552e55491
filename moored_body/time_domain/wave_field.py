"""Wave fields that drive the time-domain model: none, a regular wave or a Pierson-Moskowitz sea.

A wave field is a set of components ``(omega_k, A_k, phi_k)``; the elevation at O is
``Re sum_k A_k exp(-i omega_k t + i phi_k)`` (time factor of Eq. 4) and each component excites
the body with the frequency-domain force of (A14).  The heading is the case's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.errors import ParameterError, check_range
from ..model.units import FT
from ..model.waves import pm_spectrum

KINDS = ("none", "regular", "irregular")


@dataclass(frozen=True, kw_only=True)
class WaveField:
    """What drives the body; the heading comes from ``Case.heading``.

    Parameters
    ----------
    kind : "none" | "regular" | "irregular"
    amplitude : float, m
        Regular wave amplitude ``A``.
    omega : float, rad/s
        Regular wave frequency.
    hs : float, m
        Significant wave height ``h_1/3`` of the Pierson-Moskowitz sea, Eq. (13).
    n_components : int
        Number of components of the irregular sea.
    seed : int
        Seed of the random phases (and of the frequency jitter).
    omega_min, omega_max : float, rad/s
        Band of the irregular sea.

    The irregular sea is a sum of ``n`` components in ``n`` equal bands of width
    ``d omega``; each frequency is drawn uniformly inside its band (so the frequencies are
    incommensurate and the record does not repeat: a grid of equal spacing would repeat
    after ``2 pi / d omega``, 8.4 min for 200 components over 0.2-1.6 rad/s), and each
    amplitude is ``sqrt(2 S(omega_k) d omega)`` so the variance of the band is kept.
    """

    kind: str = "regular"
    amplitude: float = 1.0 * FT
    omega: float = 0.40
    hs: float = 10.0 * FT
    n_components: int = 200
    seed: int = 1
    omega_min: float = 0.2
    omega_max: float = 1.6

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ParameterError("kind", self.kind, "one of " + ", ".join(KINDS))
        check_range("amplitude", self.amplitude, 0.0, None, "m")
        check_range("omega", self.omega, 0.0, None, "rad/s", lo_open=True)
        check_range("hs", self.hs, 0.0, None, "m", lo_open=True)
        if not isinstance(self.n_components, (int, np.integer)) or not 1 <= self.n_components <= 5000:
            raise ParameterError("n_components", self.n_components, "an integer in [1, 5000]")
        check_range("omega_min", self.omega_min, 0.0, None, "rad/s", lo_open=True)
        check_range("omega_max", self.omega_max, self.omega_min, None, "rad/s", lo_open=True)

    def components(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Frequencies (rad/s), amplitudes (m) and phases (rad) of the wave components."""
        if self.kind == "none":
            return np.zeros(0), np.zeros(0), np.zeros(0)
        if self.kind == "regular":
            return np.array([self.omega]), np.array([self.amplitude]), np.zeros(1)
        rng = np.random.default_rng(self.seed)
        n = int(self.n_components)
        dw = (self.omega_max - self.omega_min) / n
        w = self.omega_min + dw * (np.arange(n) + rng.uniform(0.0, 1.0, n))
        amp = np.sqrt(2.0 * pm_spectrum(w, self.hs) * dw)  # Eq. (13)
        phase = rng.uniform(0.0, 2 * np.pi, n)
        return w, amp, phase


__all__ = ["WaveField", "KINDS"]
