"""Wave fields that drive the time-domain model: none, a regular wave or an irregular sea.

A wave field is a set of components ``(omega_k, A_k, phi_k)`` with directions ``theta_k`` relative to
the case's heading; the elevation at O is ``Re sum_k A_k exp(-i omega_k t + i phi_k)`` (time factor of
Eq. 4) and each component excites the body with the frequency-domain force of (A14) at the heading
``beta + theta_k``.  The irregular sea's spectrum is Pierson-Moskowitz (Eq. 13) or any of
:mod:`moored_body.model.spectra`; a short-crested sea repeats the components in every direction of its
spreading function with the direction's weight (issue 11).

Random numbers (issue 9, part 6): the irregular sea draws from a small portable generator
written out here and in the native model (``fmu/native/mb_rng.c``), so that the same seed gives
the same components in Python and in C, value for value, on every platform.  It is SplitMix64
(Steele, Lea & Flood, OOPSLA 2014; the finaliser of Java's ``SplittableRandom``), used as a
counter-based stream: draw ``i = 1, 2, ...`` of seed ``s`` is

    z = s + i * 0x9E3779B97F4A7C15            (mod 2^64)
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9  (mod 2^64)
    z = (z ^ (z >> 27)) * 0x94D049BB133111EB  (mod 2^64)
    x = z ^ (z >> 31)

and its double is ``(x >> 11) * 2^-53`` in [0, 1) (the top 53 bits).  Being a function of
``(s, i)`` only, a whole stream is one vectorised numpy expression in uint64 arithmetic.  The
draw order is fixed: the ``n`` frequency jitters (draws 1..n), then the ``n`` phases (draws
n+1..2n); a short-crested sea's direction ``d`` (0-based) takes the next ``2 n`` draws,
``2 n d + 1 .. 2 n (d + 1)``, in the same order (so a long-crested sea is unchanged).
:data:`WAVE_GENERATOR` names this algorithm and its version; the simulator records it in its state
(and archives/the FMU state with it); any change of the stream must change it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.errors import ParameterError, check_range
from ..model.spectra import KINDS as SPECTRUM_KINDS
from ..model.spectra import SPREADING_KINDS, Spreading, make_spectrum
from ..model.units import FT

KINDS = ("none", "regular", "irregular")
#: The portable generator of the irregular sea's components (name and version of the stream).
WAVE_GENERATOR = "splitmix64 v1"
#: Its version number, as recorded in ``Simulator.get_state()`` and the native model's state.
WAVE_GENERATOR_VERSION = 1
#: Largest seed (seeds are integers in [0, 2^63 - 1], the range of the FMU's int64 parameter).
SEED_MAX = 2**63 - 1
_GAMMA = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)


def uniform_stream(seed: int, first: int, count: int) -> np.ndarray:
    """Doubles in [0, 1) of draws ``first .. first + count - 1`` (1-based) of the SplitMix64 stream.

    Parameters
    ----------
    seed : int
        In ``[0, SEED_MAX]``.
    first : int
        Index of the first draw (>= 1).
    count : int

    See the module docstring for the algorithm (identical to ``mb_rng.c``).
    """
    i = np.arange(first, first + count, dtype=np.uint64)
    z = np.uint64(seed) + i * _GAMMA  # uint64 array arithmetic wraps modulo 2^64
    z = (z ^ (z >> np.uint64(30))) * _MIX1
    z = (z ^ (z >> np.uint64(27))) * _MIX2
    z = z ^ (z >> np.uint64(31))
    return (z >> np.uint64(11)).astype(np.float64) * (1.0 / 9007199254740992.0)  # top 53 bits, 2^-53


def uniform_draws(seed: int, n: int) -> np.ndarray:
    """Draws ``1 .. n`` of the stream of ``seed`` (:func:`uniform_stream`)."""
    return uniform_stream(seed, 1, n)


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
        Seed of the random phases (and of the frequency jitter), in ``[0, 2^63 - 1]``; the
        stream is :data:`WAVE_GENERATOR` (module docstring).
    omega_min, omega_max : float, rad/s
        Band of the irregular sea.
    spectrum : "pm" | "two-parameter" | "jonswap" | "tabulated"
        The irregular sea's spectrum (:mod:`moored_body.model.spectra`), at ``hs``.
    tp, tz : float or None, s
        Peak or zero-crossing period (two-parameter: one of them; JONSWAP: ``tp``).
    gamma : float
        JONSWAP peak enhancement, in [1, 10].
    spectrum_file : str or None
        CSV of the tabulated spectrum (scaled to ``hs``).
    spreading : "none" | "cos-2s" | "cos-n"
        Directional spreading about the case's heading; ``none`` is long-crested.
    spreading_exponent : float
        ``s`` of cos-2s or ``n`` of cos^n.
    n_directions : int
        Directions of a short-crested sea (each carries ``n_components`` components).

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
    spectrum: str = "pm"
    tp: float | None = None
    tz: float | None = None
    gamma: float = 3.3
    spectrum_file: str | None = None
    spreading: str = "none"
    spreading_exponent: float = 2.0
    n_directions: int = 9

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ParameterError("kind", self.kind, "one of " + ", ".join(KINDS))
        check_range("amplitude", self.amplitude, 0.0, None, "m")
        check_range("omega", self.omega, 0.0, None, "rad/s", lo_open=True)
        check_range("hs", self.hs, 0.0, None, "m", lo_open=True)
        if not isinstance(self.n_components, (int, np.integer)) or not 1 <= self.n_components <= 5000:
            raise ParameterError("n_components", self.n_components, "an integer in [1, 5000]")
        if (isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer))
                or not 0 <= self.seed <= SEED_MAX):
            raise ParameterError("seed", self.seed, f"an integer in [0, {SEED_MAX}]")
        check_range("omega_min", self.omega_min, 0.0, None, "rad/s", lo_open=True)
        check_range("omega_max", self.omega_max, self.omega_min, None, "rad/s", lo_open=True)
        if self.spectrum not in SPECTRUM_KINDS:
            raise ParameterError("spectrum", self.spectrum, "one of " + ", ".join(SPECTRUM_KINDS))
        if self.spreading not in SPREADING_KINDS:
            raise ParameterError("spreading", self.spreading, "one of " + ", ".join(SPREADING_KINDS))
        self.spectrum_model()  # validates the periods, gamma and the file now
        self.spreading_model()
        if int(self.n_components) * self.spreading_model().directions()[0].size > 20000:
            raise ParameterError("n_components", self.n_components,
                                 "n_components x n_directions <= 20000 for a short-crested sea")

    def spectrum_model(self):
        """The irregular sea's spectrum (:mod:`moored_body.model.spectra`)."""
        return make_spectrum(self.spectrum, tp=self.tp, tz=self.tz, gamma=self.gamma, file=self.spectrum_file)

    def spreading_model(self) -> Spreading:
        """The directional spreading (long-crested for ``spreading="none"``)."""
        return Spreading(kind=self.spreading, exponent=self.spreading_exponent, n_directions=self.n_directions)

    def _irregular(self):
        n = int(self.n_components)
        theta, weights = self.spreading_model().directions()
        nd = theta.size
        u = uniform_draws(int(self.seed), 2 * n * nd)  # WAVE_GENERATOR: per direction jitters, then phases
        dw = (self.omega_max - self.omega_min) / n
        spec = self.spectrum_model()
        ws, amps, phases, dirs = [], [], [], []
        for d in range(nd):  # direction d: jitter then phases, 2 n draws
            ud = u[2 * n * d: 2 * n * (d + 1)]
            w = self.omega_min + dw * (np.arange(n) + ud[:n])
            ws.append(w)
            amps.append(np.sqrt(2.0 * spec.density(w, self.hs) * dw * weights[d]))  # Eq. (13) by default
            phases.append(2 * np.pi * ud[n:])
            dirs.append(np.full(n, theta[d]))
        return (np.concatenate(ws), np.concatenate(amps), np.concatenate(phases), np.concatenate(dirs))

    def components(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Frequencies (rad/s), amplitudes (m) and phases (rad) of the wave components."""
        if self.kind == "none":
            return np.zeros(0), np.zeros(0), np.zeros(0)
        if self.kind == "regular":
            return np.array([self.omega]), np.array([self.amplitude]), np.zeros(1)
        return self._irregular()[:3]

    def directions(self) -> np.ndarray:
        """Direction of every component relative to the case's heading (rad), in the order of ``components``."""
        if self.kind == "none":
            return np.zeros(0)
        if self.kind == "regular":
            return np.zeros(1)
        return self._irregular()[3]


__all__ = ["WaveField", "KINDS", "WAVE_GENERATOR", "WAVE_GENERATOR_VERSION", "SEED_MAX", "uniform_stream",
           "uniform_draws"]
