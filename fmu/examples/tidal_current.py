"""A small FMI 2.0 Co-Simulation FMU (pythonfmu): a tidal current source for the example system.

The current is a single harmonic tide on a mean flow (principal lunar semidiurnal constituent
M2, period 12.4206 h, by default)::

    u(t) = U_mean + U_amp cos(2 pi t / T + phi)

The outputs are the speed ``|u|`` (m/s) and the direction the current flows toward (rad): the
flood direction while ``u >= 0``, the opposite direction during the ebb.  It has no physics of
the body in it and imports nothing from moored_body, so it needs no bundled package.  Its module
name is unique (pythonfmu imports every slave by module name into the host's one interpreter).
"""

from __future__ import annotations

import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Initial, Fmi2Status
from pythonfmu.variables import Real

#: Period of the M2 tidal constituent, 12.4206012 h (s).
M2_PERIOD = 12.4206012 * 3600.0

PARAMETERS = {  # name -> (start, unit, display unit, description)
    "tide.mean_speed": (0.0, "m/s", "knot", "mean current U_mean (along the flood direction)"),
    "tide.amplitude": (0.4, "m/s", "knot", "tidal current amplitude U_amp"),
    "tide.period": (M2_PERIOD, "s", None, "tidal period T (M2: 12.4206 h)"),
    "tide.phase": (0.0, "rad", "deg", "phase phi at t = 0 (0: peak flood)"),
    "tide.flood_direction": (0.0, "rad", "deg", "direction the flood current flows toward, from body x at rest"),
}
OUTPUTS = {
    "current.speed": ("m/s", "knot", "current speed |u|"),
    "current.direction": ("rad", "deg", "direction the current flows toward"),
}
#: FMI name -> (unit, display unit), read by the FMU build for the UnitDefinitions
UNITS = {**{k: (v[1], v[2]) for k, v in PARAMETERS.items()}, **{k: (v[0], v[1]) for k, v in OUTPUTS.items()}}


def tidal_current(t: float, mean_speed: float, amplitude: float, period: float, phase: float,
                  flood_direction: float) -> tuple[float, float]:
    """Speed (m/s) and direction (rad, in (-pi, pi]) of the tidal current at time ``t`` (s)."""
    u = mean_speed + amplitude * math.cos(2.0 * math.pi * t / period + phase)
    direction = flood_direction if u >= 0.0 else flood_direction + math.pi
    direction = math.atan2(math.sin(direction), math.cos(direction))
    return abs(u), direction


class TidalCurrent(Fmi2Slave):
    """Tidal current source: speed and direction of a harmonic tide on a mean flow."""

    author = "moored-body"
    description = "Tidal current source (one harmonic constituent on a mean flow). SI units."
    license = "MIT"
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=3600.0, step_size=1.0)

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self._p = {k: v[0] for k, v in PARAMETERS.items()}
        self._y = {"current.speed": 0.0, "current.direction": 0.0}
        self._t = 0.0
        for name, (_s, unit, _d, desc) in PARAMETERS.items():
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                                        initial=Fmi2Initial.exact, description=f"{desc} [{unit}]",
                                        getter=self._getter(self._p, name), setter=self._setter(name)),
                                   nested=False)
        for name, (unit, _d, desc) in OUTPUTS.items():
            self.register_variable(Real(name, causality=Fmi2Causality.output, variability=Fmi2Variability.continuous,
                                        initial=Fmi2Initial.calculated, description=f"{desc} [{unit}]",
                                        getter=self._getter(self._y, name)), nested=False)

    @staticmethod
    def _getter(table: dict, name: str):
        return lambda: table[name]

    def _setter(self, name: str):
        def setter(value: float) -> None:
            self._p[name] = float(value)
        return setter

    def _update(self) -> bool:
        if not (self._p["tide.period"] > 0.0 and all(math.isfinite(v) for v in self._p.values())):
            self.log(f"tide.period: allowed (0, inf) s, all parameters finite. Got: {self._p}", Fmi2Status.error)
            return False
        p = self._p
        speed, direction = tidal_current(self._t, p["tide.mean_speed"], p["tide.amplitude"], p["tide.period"],
                                         p["tide.phase"], p["tide.flood_direction"])
        self._y["current.speed"], self._y["current.direction"] = speed, direction
        return True

    def setup_experiment(self, start_time: float, stop_time=None, tolerance=None) -> None:
        self._t = float(start_time)

    def exit_initialization_mode(self) -> None:
        self._update()

    def do_step(self, current_time: float, step_size: float) -> bool:
        self._t = current_time + step_size
        return self._update()
