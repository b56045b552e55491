"""moored-body: motions, stability and cable tension of a submerged body on a single taut cable.

Built on DTNSRDC's analysis of Moored Body Scheme A.  All computation is in SI units;
:mod:`moored_body.model.units` converts to and from the report's US customary units.
"""

from .current.regimes import classify_regime, oscillation_velocity_irregular
from .current.stability import horizontal_stability, steady_attitude, vertical_stability
from .current.statics import (
    TABLE_4,
    TABLE_5,
    StabilityDerivatives,
    StaticCoefficients,
    cable_state,
    heading_equilibria,
    pitch_equilibria,
)
from .frequency.rao import RAO, NaturalFrequencies, natural_frequencies, rao
from .frequency.seaway import Seaway, significant
from .model.body import Body, Case, Mooring, scheme_a
from .model.errors import ArchiveError, ConvergenceError, MooredBodyError, ParameterError
from .model.geometry import HullProfile, scheme_a_hull
from .model.hydrodynamics import Coefficients, coefficients, excitation
from .model.waves import (
    omega_from_wavelength,
    pm_characteristics,
    pm_spectrum,
    wavelength_from_omega,
    wavenumber,
)
from .studies import archive
from .studies import runner as executors
from .studies.definition import Study, SweepAxis
from .time_domain import SimulationError, Simulator, TimeDomainSettings, TimeSeries, WaveField, simulate
from .version import __version__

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
    "Seaway", "significant", "Study", "SweepAxis", "archive", "executors", "__version__",
]
