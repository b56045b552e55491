"""moored-body: motions, stability and cable tension of a submerged body on a single taut cable.

Built on DTNSRDC's analysis of Moored Body Scheme A.  All computation is in SI units;
:mod:`moored_body.units` converts to and from the report's US customary units.
"""

from .body import Body, Case, Mooring, scheme_a
from .current import (
    TABLE_4,
    TABLE_5,
    StabilityDerivatives,
    StaticCoefficients,
    cable_state,
    classify_regime,
    heading_equilibria,
    oscillation_velocity_irregular,
    pitch_equilibria,
)
from .errors import ArchiveError, ConvergenceError, MooredBodyError, ParameterError
from .frequency_domain import RAO, NaturalFrequencies, natural_frequencies, rao
from .geometry import HullProfile, scheme_a_hull
from .hydrodynamics import Coefficients, coefficients, excitation
from .seaway import Seaway, significant
from .stability import horizontal_stability, steady_attitude, vertical_stability
from .study import Study, SweepAxis
from .time_domain import SimulationError, Simulator, TimeDomainSettings, TimeSeries, WaveField, simulate
from .waves import (
    omega_from_wavelength,
    pm_characteristics,
    pm_spectrum,
    wavelength_from_omega,
    wavenumber,
)

__version__ = "0.1.0"

__all__ = [
    "Body", "Case", "Mooring", "scheme_a", "HullProfile", "scheme_a_hull",
    "ArchiveError", "ConvergenceError", "MooredBodyError", "ParameterError",
    "RAO", "NaturalFrequencies", "natural_frequencies", "rao",
    "Coefficients", "coefficients", "excitation",
    "omega_from_wavelength", "wavelength_from_omega", "wavenumber", "pm_characteristics", "pm_spectrum",
    "StaticCoefficients", "StabilityDerivatives", "TABLE_4", "TABLE_5", "pitch_equilibria", "heading_equilibria",
    "cable_state", "classify_regime", "oscillation_velocity_irregular",
    "vertical_stability", "horizontal_stability", "steady_attitude",
    "Simulator", "WaveField", "TimeDomainSettings", "TimeSeries", "simulate", "SimulationError",
    "Seaway", "significant", "Study", "SweepAxis", "archive", "executors",
]

from . import archive, executors  # noqa: E402  (modules: archive.write/load/list_studies, executors.run)
