"""The FMI 2.0 Co-Simulation slave of the moored body (pythonfmu), a thin adapter.

All physics comes from :mod:`moored_body.time_domain` (``Simulator``, ``WaveField``,
``TimeDomainSettings``); this module only maps FMI variables onto the stepping contract.

Packaging (see :mod:`moored_body.fmu.build`): ``moored-body fmu build`` copies this file into
the FMU under a module name that carries a hash of the bundle, and rewrites ``_PACKAGE`` to the
name of the bundled copy of the ``moored_body`` sources (``moored_body_<hash>``).  pythonfmu
imports the slave by module name into the host's one Python interpreter, so two different
builds (or another Python FMU with a module of the same name) would otherwise share the first
one imported; the hashed names keep every build apart, and guarantee the FMU runs the sources it
bundles, never a ``moored_body`` the host happens to have installed.

FMI behaviour on top of pythonfmu:

* every Python exception inside an FMI call would become ``fmi2Fatal`` (pythonfmu's C++ layer
  turns any exception into a fatal error; libcosim then crashes on teardown).  This adapter never
  raises: bad parameters are reported when the simulator is built in
  ``exit_initialization_mode`` (a log message with status ``fmi2Error`` naming the parameter,
  its value, the allowed range and the unit) and every later ``do_step`` returns ``False``,
  which pythonfmu returns as ``fmi2Discard``; a failed step does the same.
* ``_get_fmu_state``/``_set_fmu_state`` capture the simulator's complete internal state
  (``Simulator.get_state``), the parameters and the inputs (pythonfmu's default only stores the
  variable values, which does not restore a simulation); serialization is JSON, exact for
  float64 (Python writes the shortest repr that reads back bit-identical).
* fixed parameters changed after initialization are refused with a warning (the simulator is
  not rebuilt behind the host's back).
"""

from __future__ import annotations

import importlib
import json
import logging
import math
import traceback
from typing import Any

import numpy as np
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability
from pythonfmu.default_experiment import DefaultExperiment
from pythonfmu.enums import Fmi2Initial, Fmi2Status
from pythonfmu.variables import Boolean, Integer, Real, String

#: Name of the package that provides the physics; rewritten by the FMU build to the bundled copy.
_PACKAGE = "moored_body"

_pkg = importlib.import_module(_PACKAGE)
_td = importlib.import_module(_PACKAGE + ".time_domain")
_body = importlib.import_module(_PACKAGE + ".model.body")
_errors = importlib.import_module(_PACKAGE + ".model.errors")

logger = logging.getLogger(__name__)

STATE_FORMAT = "moored-body-fmu-state/1"

# ---------------------------------------------------------------------------------------------
# Variable table: (FMI name, type, unit, display unit, description).  The build reads UNITS to
# write the UnitDefinitions and the unit/displayUnit attributes pythonfmu does not write.
# ---------------------------------------------------------------------------------------------

#: case parameters -> (Case.replace field, unit, display unit, description)
CASE_PARAMETERS = {
    "case.depth": ("depth", "m", "ft", "water depth h; INF for deep water (then case.submergence is used)"),
    "case.cable_length": ("cable_length", "m", "ft", "cable length h_B, bottom to baseline; INF with depth INF"),
    "case.submergence": ("submergence", "m", "ft", "baseline depth below the calm surface (used only with depth INF)"),
    "case.static_tension": ("static_tension", "N", "lbf", "static cable tension T_s = B - W (Eq. 1)"),
    "case.snap_tension": ("snap_tension", "N", "lbf", "cable breaking tension (Eq. 9); INF if not a limit"),
    "case.heading": ("heading", "rad", "deg", "wave heading beta relative to body x; pi = head seas"),
    "case.zg": ("zg", "m", "ft", "vertical CG relative to the axis (Table 1: -0.1917 ft)"),
    "case.attachment_offset": ("attachment_offset", "m", "ft", "cable attachment ahead of the CG (report: 2 ft)"),
    "case.drag_coefficient": ("drag_coefficient", "1", None, "cross-flow drag coefficient C_D"),
    "case.surge_drag": ("surge_drag", "kg/m", None, "axial quadratic drag X_uu (report: 0)"),
    "case.inertia_cg": ("inertia_cg", "kg.m2", "slug.ft2",
                        "pitch/yaw moment of inertia about the CG; 0 = proportional to the mass "
                        "(Table 1, uniform mass distribution)"),
}

#: wave parameters -> (WaveField field, FMI type, unit, display unit, description)
WAVE_PARAMETERS = {
    "waves.kind": ("kind", String, None, None, "none | regular | irregular"),
    "waves.amplitude": ("amplitude", Real, "m", "ft", "regular wave amplitude"),
    "waves.omega": ("omega", Real, "rad/s", None, "regular wave frequency"),
    "waves.hs": ("hs", Real, "m", "ft", "significant wave height of the Pierson-Moskowitz sea (Eq. 13)"),
    "waves.n_components": ("n_components", Integer, None, None, "number of irregular-sea components"),
    "waves.seed": ("seed", Integer, None, None, "seed of the random phases of the irregular sea"),
    "waves.omega_min": ("omega_min", Real, "rad/s", None, "lower end of the irregular-sea band"),
    "waves.omega_max": ("omega_max", Real, "rad/s", None, "upper end of the irregular-sea band"),
}

#: time-domain settings -> (TimeDomainSettings field, FMI type, unit, display unit, description)
SETTING_PARAMETERS = {
    "settings.damping": ("damping", String, None, None,
                         "linear (frequency-domain equivalent) | quadratic (strip-wise cross-flow drag)"),
    "settings.cda": ("cda", Real, "m", "ft", "damping factor C_D A for damping = linear"),
    "settings.cable": ("cable", String, None, None, "taut (the report) | elastic (unilateral, stiffness EA)"),
    "settings.axial_stiffness": ("axial_stiffness", Real, "N", "lbf", "axial stiffness EA of the elastic cable"),
    "settings.orbital_velocity": ("orbital_velocity", Boolean, None, None,
                                  "include the wave orbital velocity in the quadratic drag"),
    "settings.ramp_time": ("ramp_time", Real, "s", None, "smooth start of the excitation"),
    "settings.max_step": ("max_step", Real, "s", None,
                          "largest internal sub-step (a communication step is split into equal sub-steps)"),
}

#: inputs -> (unit, display unit, description)
INPUTS = {
    "current.speed": ("m/s", "knot", "current speed (held over the communication step)"),
    "current.direction": ("rad", "deg", "direction the current flows toward, from body x at rest"),
    "external.force.surge": ("N", "lbf", "external force on the body at O, x"),
    "external.force.sway": ("N", "lbf", "external force on the body at O, y"),
    "external.force.heave": ("N", "lbf", "external force on the body at O, z"),
    "external.moment.pitch": ("N.m", "lbf.ft", "external moment on the body about O, y"),
    "external.moment.yaw": ("N.m", "lbf.ft", "external moment on the body about O, z"),
}
#: Simulator.step keyword -> FMI input (to name the input in an error message)
_INPUT_FIELDS = {"current_speed": "current.speed", "current_direction": "current.direction",
                 "external_force": "external.force / external.moment"}
_FORCE_INPUTS = ("external.force.surge", "external.force.sway", "external.force.heave",
                 "external.moment.pitch", "external.moment.yaw")

#: outputs -> (Simulator.outputs key, FMI type, unit, display unit, description)
OUTPUTS = {
    "motion.surge": ("surge", Real, "m", "ft", "surge of O"),
    "motion.sway": ("sway", Real, "m", "ft", "sway of O"),
    "motion.heave": ("heave", Real, "m", "ft", "heave of O"),
    "motion.pitch": ("pitch", Real, "rad", "deg", "pitch angle (about y)"),
    "motion.yaw": ("yaw", Real, "rad", "deg", "yaw angle (about z)"),
    "velocity.surge": ("surge_velocity", Real, "m/s", "ft/s", "surge velocity"),
    "velocity.sway": ("sway_velocity", Real, "m/s", "ft/s", "sway velocity"),
    "velocity.heave": ("heave_velocity", Real, "m/s", "ft/s", "heave velocity"),
    "velocity.pitch": ("pitch_rate", Real, "rad/s", "deg/s", "pitch rate"),
    "velocity.yaw": ("yaw_rate", Real, "rad/s", "deg/s", "yaw rate"),
    "cable.tension": ("tension", Real, "N", "lbf", "total cable tension"),
    "cable.tension_oscillatory": ("tension_oscillatory", Real, "N", "lbf", "cable tension minus T_s"),
    "cable.angle": ("cable_angle", Real, "rad", "deg", "cable angle from the vertical"),
    "cable.slack": ("slack", Boolean, None, None, "the cable is slack (tension would fall to zero)"),
    "cable.slack_count": ("slack_count", Integer, None, None, "number of slack events so far"),
    "cable.snap_count": ("snap_count", Integer, None, None, "number of snap loads (re-tautening) so far"),
    "cable.overload_count": ("overload_count", Integer, None, None,
                             "number of times the tension reached the snap tension case.snap_tension"),
    "wave.elevation": ("wave_elevation", Real, "m", "ft", "wave elevation at O"),
    "validity.tension_limit": ("tension_limit", Boolean, None, None,
                               "Eq. (11) violated: |T_osc| >= T_s or >= T_snap - T_s"),
    "validity.angle_limit": ("angle_limit", Boolean, None, None, "a cable, pitch or yaw angle exceeds 30 deg"),
}

#: FMI name -> (unit, display unit) for every Real variable (read by the build)
UNITS: dict[str, tuple[str, str | None]] = {
    **{k: (v[1], v[2]) for k, v in CASE_PARAMETERS.items()},
    **{k: (v[2], v[3]) for k, v in WAVE_PARAMETERS.items() if v[1] is Real},
    **{k: (v[2], v[3]) for k, v in SETTING_PARAMETERS.items() if v[1] is Real},
    **{k: (v[0], v[1]) for k, v in INPUTS.items()},
    **{k: (v[2], v[3]) for k, v in OUTPUTS.items() if v[1] is Real},
}


def _case_defaults() -> dict[str, float]:
    """Start values of the case parameters: the report's nominal case (body.py is the one source)."""
    case = _body.scheme_a()
    flat = {f: getattr(o, f) for o in (case, case.mooring, case.body) for f in o.__dataclass_fields__}
    p = {k: flat[f] for k, (f, *_r) in CASE_PARAMETERS.items()}  # Case.replace's flat field names
    if p["case.inertia_cg"] is None:
        p["case.inertia_cg"] = 0.0  # I_G proportional to the mass (body.py)
    return p


def build_case(p: dict[str, Any]):
    """The :class:`Case` of the parameter values ``p`` (FMI names, SI)."""
    changes = {CASE_PARAMETERS[k][0]: float(p[k]) for k in CASE_PARAMETERS}
    if not math.isinf(changes["depth"]):
        changes["submergence"] = None  # derived as depth - cable_length
    if changes["inertia_cg"] == 0.0:
        changes["inertia_cg"] = None  # I_G proportional to the mass (body.py)
    return _body.scheme_a(**changes)


def build_simulator(p: dict[str, Any]):
    """The :class:`Simulator` of the parameter values ``p``; raises MooredBodyError on bad input.

    A :class:`ParameterError` of the case, the waves or the settings is restated with the FMI
    name of the variable (``case.static_tension``, ``waves.omega``...).
    """
    fields = {}
    for prefix, table in (("case.", CASE_PARAMETERS), ("waves.", WAVE_PARAMETERS), ("settings.", SETTING_PARAMETERS)):
        fields[prefix] = {v[0]: k for k, v in table.items()}
    try:
        stage = "case."
        case = build_case(p)
        stage = "waves."
        waves = _td.WaveField(**{f: _convert(t, p[k]) for k, (f, t, *_rest) in WAVE_PARAMETERS.items()})
        stage = "settings."
        settings = _td.TimeDomainSettings(**{f: _convert(t, p[k])
                                             for k, (f, t, *_rest) in SETTING_PARAMETERS.items()})
    except _errors.ParameterError as exc:
        name = fields[stage].get(exc.name, exc.name)
        raise _errors.ParameterError(name, exc.value, exc.allowed, exc.unit) from None
    return _td.Simulator(case, waves, settings)


def _convert(fmi_type, value):
    if fmi_type is Real:
        return float(value)
    if fmi_type is Integer:
        return int(value)
    if fmi_type is Boolean:
        return bool(value)
    return str(value)


class MooredBody(Fmi2Slave):
    """Moored Body Scheme A in waves and current (DTNSRDC), time-domain co-simulation slave."""

    author = "moored-body"
    description = ("Submerged body moored by a single taut cable in waves and current (DTNSRDC Moored Body "
                   "Scheme A): surge, sway, heave, pitch, yaw and cable tension. SI units.")
    license = "MIT"
    version = getattr(_pkg, "__version__", "0")
    #: the report's nominal case in a moderate regular head sea moves meaningfully in 300 s
    default_experiment = DefaultExperiment(start_time=0.0, stop_time=300.0, step_size=0.05)

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        waves, settings = _td.WaveField(), _td.TimeDomainSettings()
        self._p: dict[str, Any] = _case_defaults()
        self._p.update({k: getattr(waves, f) for k, (f, *_r) in WAVE_PARAMETERS.items()})
        self._p.update({k: getattr(settings, f) for k, (f, *_r) in SETTING_PARAMETERS.items()})
        self._u: dict[str, float] = dict.fromkeys(INPUTS, 0.0)
        self._sim = None  # built in exit_initialization_mode
        self._sim_params: dict[str, Any] | None = None
        self._y: dict[str, float] | None = None  # outputs of the current state, computed on demand
        self._start_time = 0.0
        self._error: str | None = None

        for name, (_f, unit, _d, desc) in CASE_PARAMETERS.items():
            self._register_parameter(Real, name, f"{desc} [{unit}]")
        for table in (WAVE_PARAMETERS, SETTING_PARAMETERS):
            for name, (_f, fmi_type, unit, _d, desc) in table.items():
                self._register_parameter(fmi_type, name, desc + (f" [{unit}]" if unit else ""))
        for name, (unit, _d, desc) in INPUTS.items():
            self.register_variable(Real(name, causality=Fmi2Causality.input, variability=Fmi2Variability.continuous,
                                        description=f"{desc} [{unit}]", getter=self._input_getter(name),
                                        setter=self._input_setter(name)), nested=False)
        for name, (key, fmi_type, unit, _d, desc) in OUTPUTS.items():
            variability = Fmi2Variability.continuous if fmi_type is Real else Fmi2Variability.discrete
            self.register_variable(fmi_type(name, causality=Fmi2Causality.output, variability=variability,
                                            initial=Fmi2Initial.calculated,
                                            description=desc + (f" [{unit}]" if unit else ""),
                                            getter=self._output_getter(key, fmi_type)), nested=False)

    # -- variable plumbing ---------------------------------------------------------------------
    def _register_parameter(self, fmi_type, name: str, description: str) -> None:
        self.register_variable(fmi_type(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed,
                                        initial=Fmi2Initial.exact, description=description,
                                        getter=lambda: self._p[name], setter=self._parameter_setter(name)),
                               nested=False)

    def _parameter_setter(self, name: str):
        def setter(value) -> None:
            if self._sim is not None:
                if value != self._p[name]:
                    self._report(f"{name}: fixed parameter, cannot change after initialization "
                                 f"(kept {self._p[name]!r}, got {value!r})", Fmi2Status.warning)
                return
            self._p[name] = value
        return setter

    def _input_getter(self, name: str):
        return lambda: self._u[name]

    def _input_setter(self, name: str):
        def setter(value) -> None:
            self._u[name] = float(value)
        return setter

    def _output_getter(self, key: str, fmi_type):
        cast = {Real: float, Integer: int, Boolean: bool}[fmi_type]

        def getter():
            if self._sim is None:
                return cast(0)
            if self._y is None:
                try:
                    self._y = self._sim.outputs()
                except Exception as exc:  # never let an exception reach pythonfmu (it becomes fmi2Fatal)
                    self._fail(f"outputs failed: {type(exc).__name__}: {exc}")
                    return cast(0)
            return cast(self._y[key])
        return getter

    def _report(self, msg: str, status: Fmi2Status) -> None:
        logger.log(logging.WARNING if status == Fmi2Status.warning else logging.ERROR, "%s: %s",
                   self.instance_name, msg)
        self.log(msg, status)

    def _fail(self, msg: str) -> None:
        self._error = msg
        self._report(msg, Fmi2Status.error)

    # -- FMI life cycle ------------------------------------------------------------------------
    def setup_experiment(self, start_time: float, stop_time=None, tolerance=None) -> None:
        self._start_time = float(start_time)

    def exit_initialization_mode(self) -> None:
        try:
            self._sim = build_simulator(self._p)
            self._sim_params = dict(self._p)
            self._y = None
            self._error = None
        except _errors.ParameterError as exc:
            self._fail(f"invalid parameter: {exc}")
        except _errors.MooredBodyError as exc:  # e.g. the linear damping's fixed point did not converge
            self._fail(f"could not build the simulator: {exc}")
        except Exception as exc:  # any other failure must not become fmi2Fatal
            self._fail(f"could not build the simulator: {type(exc).__name__}: {exc}")
            logger.debug("%s", traceback.format_exc())

    def do_step(self, current_time: float, step_size: float) -> bool:
        if self._error is not None:
            self.log(f"cannot step: {self._error}", Fmi2Status.error)
            return False
        if self._sim is None:
            self._fail("do_step before exit_initialization_mode")
            return False
        expected = self._start_time + self._sim.t
        if abs(current_time - expected) > 1e-6 * max(1.0, abs(expected)):
            self.log(f"do_step: communication point {current_time!r} s is not the end of the previous step "
                     f"{expected!r} s (set an FMU state to go back in time)", Fmi2Status.error)
            return False
        if not (step_size > 0.0 and math.isfinite(step_size)):
            self.log(f"do_step: step size allowed (0, inf) s. Got: {step_size!r} s", Fmi2Status.error)
            return False
        u = self._u
        try:
            self._sim.step(step_size, current_speed=u["current.speed"], current_direction=u["current.direction"],
                           external_force=tuple(u[k] for k in _FORCE_INPUTS))
        except _errors.ParameterError as exc:  # an input out of range: name the FMI input
            name = _INPUT_FIELDS.get(exc.name, exc.name)
            self._fail(f"step at t = {current_time:g} s failed: "
                       f"{_errors.ParameterError(name, exc.value, exc.allowed, exc.unit)}")
            return False
        except _errors.MooredBodyError as exc:
            self._fail(f"step at t = {current_time:g} s failed: {exc}")
            return False
        except Exception as exc:
            self._fail(f"step at t = {current_time:g} s failed: {type(exc).__name__}: {exc}")
            logger.debug("%s", traceback.format_exc())
            return False
        self._y = None
        return True

    # -- FMU state -----------------------------------------------------------------------------
    def _get_fmu_state(self) -> dict[str, Any]:
        return {
            "format": STATE_FORMAT,
            "params": dict(self._p),
            "inputs": dict(self._u),
            "start_time": self._start_time,
            "error": self._error,
            "sim_params": None if self._sim_params is None else dict(self._sim_params),
            "sim": None if self._sim is None else self._sim.get_state().tolist(),
        }

    def _set_fmu_state(self, state: dict[str, Any]) -> None:
        try:
            if not isinstance(state, dict) or state.get("format") != STATE_FORMAT:
                raise ValueError(f"not a {STATE_FORMAT} state")
            sim_params = state["sim_params"]
            if state["sim"] is None:
                self._sim, self._sim_params = None, None
            else:
                if self._sim is None or self._sim_params != sim_params:
                    self._sim = build_simulator(sim_params)
                self._sim.set_state(np.asarray(state["sim"], dtype=np.float64))
                self._sim_params = dict(sim_params)
            self._p = dict(state["params"])
            self._u = {k: float(v) for k, v in state["inputs"].items()}
            self._start_time = float(state["start_time"])
            self._error = state["error"]
            self._y = None
        except Exception as exc:  # a bad state must not become fmi2Fatal
            self._fail(f"could not restore the FMU state: {type(exc).__name__}: {exc}")

    @staticmethod
    def _fmu_state_to_bytes(state: dict[str, Any]) -> bytes:
        return json.dumps(state, sort_keys=True).encode("utf-8")

    @staticmethod
    def _fmu_state_from_bytes(state: bytes) -> dict[str, Any]:
        try:
            return json.loads(state.decode("utf-8"))
        except (UnicodeDecodeError, ValueError) as exc:  # reported by _set_fmu_state, never fmi2Fatal
            return {"format": f"unreadable ({type(exc).__name__}: {exc})"}
