"""The ``seaway`` analysis: significant amplitudes (Eq. 12), most probable maxima, zero-crossing periods and
slack events per hour in Pierson-Moskowitz seas (:func:`moored_body.frequency.seaway.significant`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...frequency.rao import MODES
from ...frequency.seaway import significant
from ...model.units import FREQUENCY, LENGTH, TIME
from ..archive import Dataset, Variable
from ..spec import StudyError, check_value, positive_tuple
from .base import Layout, batches
from .rao import FLAGS

KIND = "seaway"
#: units of seaway statistics
SEAWAY_UNITS = {"surge": "m", "sway": "m", "pitch": "rad", "yaw": "rad", "tension": "N"}
QUANTITIES = {"hs": LENGTH, "cda": LENGTH, "omega": FREQUENCY, "duration": TIME}
work_units = batches


@dataclass(frozen=True, kw_only=True)
class Spec:
    """Irregular-sea statistics, :func:`moored_body.frequency.seaway.significant` (Eqs. 12-13).

    Parameters
    ----------
    hs : tuple of float, m
        Significant wave heights.
    cda : tuple of float, m
        Damping factors (the report's envelope 0.2 and 2.0 ft); ignored for damping="stochastic".
    damping : "equivalent" | "stochastic"
    omega : tuple of float or None, rad/s
        RAO grid; None uses the seaway module's default (the report's 0.25..1.4 rad/s).
    duration : float, s
        Exposure for the most probable maxima.
    """

    kind: str = field(default=KIND, init=False)
    hs: tuple[float, ...] = tuple((np.arange(1, 41) * LENGTH.factor).tolist())
    cda: tuple[float, ...] = (0.2 * LENGTH.factor, 2.0 * LENGTH.factor)
    damping: str = "equivalent"
    omega: tuple[float, ...] | None = None
    duration: float = 3 * 3600.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "hs", positive_tuple("analyses.seaway.hs", self.hs, "m"))
        object.__setattr__(self, "cda", positive_tuple("analyses.seaway.cda", self.cda, "m", zero=True))
        if self.damping not in ("equivalent", "stochastic"):
            raise StudyError(f"analyses.seaway.damping: allowed 'equivalent' or 'stochastic'. Got: {self.damping!r}")
        if self.omega is not None:
            object.__setattr__(self, "omega", positive_tuple("analyses.seaway.omega", self.omega, "rad/s"))
        check_value("analyses.seaway.duration", self.duration, 0.0, None, "s", lo_open=True)


def compute(study, spec: Spec, start: int, stop: int) -> dict[str, np.ndarray]:
    kw = {"omega": np.asarray(spec.omega)} if spec.omega is not None else {}
    sw = significant(study.cases(start, stop), np.asarray(spec.hs), cda=np.asarray(spec.cda), damping=spec.damping,
                     duration=spec.duration, **kw)
    out = {}
    for m in MODES:
        out[f"significant_{m}"] = np.asarray(sw.significant[m], float)
        out[f"most_probable_max_{m}"] = np.asarray(sw.most_probable_max[m], float)
        out[f"zero_crossing_period_{m}"] = np.asarray(sw.zero_crossing_period[m], float)
    out["slack_rate"] = np.asarray(sw.slack_rate, float)
    out.update({f: np.asarray(sw.flags[f], bool) for f in FLAGS})
    out["converged"] = np.asarray(sw.converged, bool)
    return out


def dataset(spec: Spec, d: dict[str, np.ndarray], layout: Layout) -> Dataset:
    cv = layout.variable
    cda = np.asarray(spec.cda) if spec.damping == "equivalent" else np.array([np.nan])
    coords = {"hs": Variable(np.asarray(spec.hs), ("hs",), "m", "significant wave height"),
              "cda": Variable(cda, ("cda",), "m", "damping factor C_D A (NaN: stochastic)")}
    ex = ("cda", "hs")
    dv = {}
    for m in MODES:
        dv[f"significant_{m}"] = cv(d[f"significant_{m}"], ex, SEAWAY_UNITS[m], f"significant {m}, Eq. 12")
        dv[f"most_probable_max_{m}"] = cv(d[f"most_probable_max_{m}"], ex, SEAWAY_UNITS[m])
        dv[f"zero_crossing_period_{m}"] = cv(d[f"zero_crossing_period_{m}"], ex, "s")
    dv["slack_rate"] = cv(d["slack_rate"], ex, "h-1", "expected slack-cable events per hour")
    for f in FLAGS:
        dv[f] = cv(d[f], ex, "1")
    dv["converged"] = cv(d["converged"], ex, "1")
    return layout.dataset(KIND, coords, dv)
