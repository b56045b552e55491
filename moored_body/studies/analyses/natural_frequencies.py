"""The ``natural_frequencies`` analysis: Table 2's formulas and the coupled undamped eigenfrequencies
(:func:`moored_body.frequency.rao.natural_frequencies`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...frequency.rao import natural_frequencies
from ..archive import Dataset, Variable
from .base import Layout, batches

KIND = "natural_frequencies"
QUANTITIES: dict = {}
work_units = batches


@dataclass(frozen=True, kw_only=True)
class Spec:
    """Table 2's natural frequencies and the coupled eigenfrequencies (no settings)."""

    kind: str = field(default=KIND, init=False)


def compute(study, spec: Spec, start: int, stop: int) -> dict[str, np.ndarray]:
    nf = natural_frequencies(study.cases(start, stop))
    return {"pitch": nf.pitch, "surge": nf.surge, "sway_yaw": nf.sway_yaw, "coupled": nf.coupled}


def dataset(spec: Spec, d: dict[str, np.ndarray], layout: Layout) -> Dataset:
    cv = layout.variable
    coords = {"coupled_mode": Variable(np.arange(4), ("coupled_mode",), "1",
                                       "surge-pitch low, high; sway-yaw low, high")}
    dv = {"pitch": cv(d["pitch"], (), "rad/s", "pitch natural frequency, Table 2 formula"),
          "surge": cv(d["surge"], (), "rad/s", "surge natural frequency, Table 2 formula"),
          "sway_yaw": cv(d["sway_yaw"], (), "rad/s", "sway-yaw natural frequency, Table 2 formula"),
          "coupled": cv(d["coupled"], ("coupled_mode",), "rad/s", "coupled undamped eigenfrequencies")}
    return layout.dataset(KIND, coords, dv)
