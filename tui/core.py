"""The one place where the TUI imports the physics core (``moored_body``).

Every other module of ``tui/`` takes core names from here, so that moving the core's modules
(the layered subpackages of issue 10) changes this file only.  Names that ``moored_body``
exports itself are taken from it; the few it does not export (the unit quantities, the
study layer's parameter table and analysis classes, a handful of constants) come from the
first module that exists of the layered path and the flat one.
"""

from __future__ import annotations

import importlib
from types import ModuleType

from moored_body import (
    RAO,
    TABLE_4,
    TABLE_5,
    ArchiveError,
    Case,
    MooredBodyError,
    NaturalFrequencies,
    ParameterError,
    Study,
    SweepAxis,
    TimeDomainSettings,
    WaveField,
    archive,
    executors,
    natural_frequencies,
    rao,
    scheme_a,
    significant,
    simulate,
    steady_attitude,
    wavelength_from_omega,
)


def _module(*names: str) -> ModuleType:
    """The first of the modules ``names`` that exists (layered path first, then flat)."""
    for name in names:
        try:
            return importlib.import_module(name)
        except ModuleNotFoundError:
            continue
    raise ImportError(f"moored_body.tui: none of the core modules {', '.join(names)} exists")


units = _module("moored_body.model.units", "moored_body.units")
_freq = _module("moored_body.frequency.rao", "moored_body.frequency_domain")
_seaway = _module("moored_body.frequency.seaway", "moored_body.seaway")
_stability = _module("moored_body.current.stability", "moored_body.stability")
_current = _module("moored_body.current.regimes", "moored_body.current")
_current_statics = _module("moored_body.current.statics", "moored_body.current")
study_layer = _module("moored_body.studies.definition", "moored_body.study")

#: physical quantities (SI <-> US customary), :mod:`moored_body.units`
Quantity = units.Quantity
FT, LBF, SLUG, KNOT = units.FT, units.LBF, units.SLUG, units.KNOT
LENGTH, FORCE, FORCE_PER_LENGTH, INERTIA, SPEED = units.LENGTH, units.FORCE, units.FORCE_PER_LENGTH, \
    units.INERTIA, units.SPEED
ANGLE, ANGLE_PER_LENGTH, FREQUENCY, TIME, DIMENSIONLESS = units.ANGLE, units.ANGLE_PER_LENGTH, \
    units.FREQUENCY, units.TIME, units.DIMENSIONLESS

#: response modes of the frequency-domain solver, the report's nominal C_D A (m), 30 deg (rad)
MODES: tuple[str, ...] = _freq.MODES
CDA_A: float = _freq.CDA_A
ANGLE_LIMIT: float = _freq.ANGLE_LIMIT
#: the seaway envelope's damping factors (m)
CDA_ENVELOPE = _seaway.CDA_ENVELOPE
#: the study layer's case parameters and their quantities
CASE_PARAMETERS = study_layer.CASE_PARAMETERS
stability_summary = _stability.summary
bifurcation_speed = getattr(_current, "bifurcation_speed", None) or _current_statics.bifurcation_speed

__all__ = [
    "RAO", "ArchiveError", "Case", "MooredBodyError", "NaturalFrequencies", "ParameterError", "Study", "SweepAxis",
    "TimeDomainSettings", "WaveField", "archive", "executors", "natural_frequencies", "rao", "scheme_a",
    "significant", "simulate", "steady_attitude", "wavelength_from_omega", "units", "study_layer", "Quantity",
    "FT", "LBF", "SLUG", "KNOT", "LENGTH", "FORCE", "FORCE_PER_LENGTH", "INERTIA", "SPEED", "ANGLE",
    "ANGLE_PER_LENGTH", "FREQUENCY", "TIME", "DIMENSIONLESS", "MODES", "CDA_A", "ANGLE_LIMIT", "CDA_ENVELOPE",
    "CASE_PARAMETERS", "stability_summary", "TABLE_4", "TABLE_5", "bifurcation_speed",
]
