"""The report's case set as :class:`~moored_body.studies.definition.Study` objects (:func:`report_studies`).

Case set and the choices made where the report is silent:

* ``table2``: the 16 rows of Table 2 (T_s in {60, 120, 20} lbf x h_B in {10, 20, 50, inf} ft
  at z_G = -0.1917 ft, and z_G in {-0.20, -0.15, -0.25} ft at 60 lbf, 20 ft).  The report
  does not give the water depth of the rows; the natural frequencies do not depend on it
  (only on h_B through the wall effect), and we use 120 ft (infinite with the infinite cable).
* ``fig03_damping``: Figures 3-5, the nominal case (120 ft depth, 20 ft cable, 60 lbf, head
  seas) for C_D A from 0.1 to 3 ft; Figure 5's pitch against wave amplitude for a given C_D is
  the same data (A = C_D A / C_D).
* ``fig06_depth``: Figures 6-10 and 22-26, depth 120, 200, 400 ft at 100 ft submergence
  (cable 20, 100, 300 ft), head and beam seas.  RAOs for C_D A = 0 (the report's surge) and
  1 ft; seaway envelope C_D A = 0.2 and 2 ft plus 0 (surge).
* ``fig11_cable``: Figures 11-15 and 27-31, "a constant water depth of 120 feet" with the
  lengths of Table 2, 10, 20 and 50 ft (the figures' lengths are not in the text).  The 50 ft
  cable puts the baseline 70 ft below the surface, shallower than the report's 100 ft
  minimum; we keep the report's stated constant depth and note it here rather than change
  the depth.
* ``fig16_tension``: Figures 16-19, T_s = 20, 60, 120 lbf at 120 ft depth and 20 ft cable.
* ``fig21_damping``: Figure 21, significant pitch of the nominal case for C_D A = 0.2, 0.5,
  1, 2 ft.
* ``fig32_heading``: Figure 32, headings 0 to 180 deg at h_1/3 = 25 ft.
* ``table3``: the Pierson-Moskowitz characteristics of Table 3.
* ``fig34_current``: Figures 34-36 and the critical speeds (:mod:`moored_body.current`).

Wavelength grid of the regular-wave families: 100 to 2000 ft in 5 ft steps (the report's
figure range is not in the text; Figure 7's deep-water pitch peaks lie "beyond the
wavelength range shown", i.e. beyond ~1900 ft at 0.325 rad/s).  Significant heights: 1 to
40 ft in 1 ft steps (Figures 21-31 run to about 40 ft).
"""

from __future__ import annotations

import math

import numpy as np

from ..model.units import DEG as _DEG
from ..model.units import FT as _FT
from ..model.units import LBF as _LBF
from ..model.units import SPEED
from ..studies.definition import (
    CurrentAnalysis,
    NaturalFrequencyAnalysis,
    RAOAnalysis,
    SeawayAnalysis,
    SpectrumAnalysis,
    Study,
    SweepAxis,
)
from .tables import table2

WAVELENGTH_FT = np.arange(100.0, 2000.0 + 1e-9, 5.0)
HS_FT = np.arange(1.0, 40.0 + 1e-9, 1.0)
#: the Table 3 rows (h_1/3, ft) the summary compares
SUMMARY_HS_FT = (1.0, 10.0, 25.0, 40.0)


def _ft(x) -> tuple[float, ...]:
    return tuple((np.atleast_1d(np.asarray(x, float)) * _FT).tolist())


def report_studies(*, current: bool = True) -> list[Study]:
    """The report's case set as studies (SI).  ``current=False`` leaves out Figures 34-36."""
    lam = RAOAnalysis(grid="wavelength", values=_ft(WAVELENGTH_FT), cda=_ft([0.0, 1.0]))
    sea = SeawayAnalysis(hs=_ft(HS_FT), cda=_ft([0.0, 0.2, 2.0]))
    heads = SweepAxis(name="heading", values=(90 * _DEG, 180 * _DEG))
    t2 = table2()
    out = [
        Study(name="table2", title="Table 2: resonant frequencies", mode="zip", axes=(
            SweepAxis(name="static_tension", values=tuple(t2[:, 0] * _LBF)),
            SweepAxis(name="cable_length", values=tuple(t2[:, 1] * _FT)),
            SweepAxis(name="depth", values=tuple(np.where(np.isinf(t2[:, 1]), math.inf, 120.0 * _FT))),
            SweepAxis(name="zg", values=tuple(t2[:, 2] * _FT))),
            analyses=(NaturalFrequencyAnalysis(),)),
        Study(name="fig03_damping", title="Figures 3-5: pitch RAO against the damping factor C_D A",
              analyses=(RAOAnalysis(grid="wavelength", values=_ft(np.arange(100.0, 2000.0 + 1e-9, 2.0)),
                                    cda=_ft([0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0])),)),
        Study(name="fig06_depth", title="Figures 6-10, 22-26: water depth at 100 ft submergence",
              base={"submergence": 100 * _FT},
              axes=(SweepAxis(name="depth", values=_ft([120.0, 200.0, 400.0])), heads),
              analyses=(NaturalFrequencyAnalysis(), lam, sea)),
        Study(name="fig11_cable", title="Figures 11-15, 27-31: cable length at 120 ft depth",
              base={"depth": 120 * _FT},
              axes=(SweepAxis(name="cable_length", values=_ft([10.0, 20.0, 50.0])), heads),
              analyses=(NaturalFrequencyAnalysis(), lam, sea)),
        Study(name="fig16_tension", title="Figures 16-19: static cable tension at 120 ft depth, 20 ft cable",
              axes=(SweepAxis(name="static_tension", values=tuple(np.array([20.0, 60.0, 120.0]) * _LBF)), heads),
              analyses=(NaturalFrequencyAnalysis(), lam)),
        Study(name="fig21_damping", title="Figure 21: significant pitch against the damping factor",
              analyses=(SeawayAnalysis(hs=_ft(HS_FT), cda=_ft([0.2, 0.5, 1.0, 2.0])),)),
        Study(name="fig32_heading", title="Figure 32: heading at h_1/3 = 25 ft",
              axes=(SweepAxis(name="heading", values=tuple(np.arange(0.0, 181.0, 10.0) * _DEG)),),
              analyses=(SeawayAnalysis(hs=_ft([25.0]), cda=_ft([0.0, 0.2, 2.0])),)),
        Study(name="table3", title="Table 3: Pierson-Moskowitz characteristics",
              analyses=(SpectrumAnalysis(hs=_ft(SUMMARY_HS_FT)),)),
    ]
    if current:
        out.append(current_study())
    return out


def current_study() -> Study:
    """Figures 34-36: T_s = 60 lbf; cable 20, 50 ft and infinite (Appendix C's critical speeds)."""
    return Study(name="fig34_current", title="Figures 34-36: steady current", mode="zip", axes=(
        SweepAxis(name="cable_length", values=_ft([20.0, 50.0, math.inf])),
        SweepAxis(name="depth", values=(120 * _FT, 120 * _FT, math.inf))),
        analyses=(CurrentAnalysis(speeds=tuple((np.linspace(0.0, 3.0, 31) * SPEED.factor).tolist())),))


__all__ = ["report_studies", "current_study", "WAVELENGTH_FT", "HS_FT", "SUMMARY_HS_FT"]
