"""ctypes driver of the native time-domain model for tests/test_native_model.py (a helper, not a test file).

Compiles fmu/native's model sources (no FMI glue) into a host shared library with zig cc, cached by the hash
of the sources and flags, and mirrors mb_sim.h / mb_sim_setup.h as ctypes structures.
"""

from __future__ import annotations

import ctypes as C
import hashlib
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

from moored_body import Simulator, coefficients
from moored_body.model.waves import depth_factors, wavenumber

ROOT = Path(__file__).resolve().parents[1]
NATIVE = ROOT / "fmu" / "native"
SOURCES = ("mb_rng.c", "mb_integrator.c", "mb_loads.c", "mb_cable.c", "mb_sim.c", "mb_hydro.c")
FLAGS = ("-shared", "-fPIC", "-O2", "-std=c11", "-Wall", "-Wextra", "-Werror", "-ffp-contract=off")


def build_library() -> Path:
    """The host shared library of the model sources (cached by the hash of sources, headers and flags)."""
    h = hashlib.sha256(" ".join(FLAGS).encode())
    for p in sorted(NATIVE.glob("*.[ch]")):
        h.update(p.name.encode())
        h.update(p.read_bytes())
    key = h.hexdigest()[:16]
    out_dir = Path(os.environ.get("MB_NATIVE_CACHE", Path(tempfile.gettempdir()) / "moored_body_native"))
    out = out_dir / f"mb_sim_{key}.so"
    if out.exists():
        return out
    out_dir.mkdir(parents=True, exist_ok=True)
    tmp = out_dir / f".{key}.{os.getpid()}.so"
    cmd = [sys.executable, "-m", "ziglang", "cc", *FLAGS, "-I", str(NATIVE),
           *(str(NATIVE / s) for s in SOURCES), "-lm", "-o", str(tmp)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"zig cc failed ({r.returncode}):\n{r.stderr}")
    os.replace(tmp, out)  # atomic: a concurrent build writes the same bytes
    return out


D = C.c_double
P = C.POINTER(C.c_double)


class MBParams(C.Structure):
    _fields_ = [(n, D) for n in ("depth", "cable_length", "submergence", "static_tension", "snap_tension",
                                 "heading", "zg", "attachment_offset", "drag_coefficient", "surge_drag",
                                 "inertia_cg")] + [
        ("waves_kind", C.c_int), ("amplitude", D), ("omega", D), ("hs", D), ("n_components", C.c_int),
        ("seed", C.c_int64), ("omega_min", D), ("omega_max", D), ("spectrum", C.c_int), ("tp", D), ("tz", D),
        ("gamma", D), ("spreading", C.c_int), ("spreading_exponent", D), ("n_directions", C.c_int),
        ("damping", C.c_int), ("cda", D),
        ("cable", C.c_int), ("axial_stiffness", D), ("orbital_velocity", C.c_int), ("ramp_time", D),
        ("max_step", D), ("hull", C.c_void_p), ("spectrum_table", C.c_void_p)]


MAX_NODES = 480  # mb_sim.h MB_MAX_NODES


MAX_TABLE = 4096  # mb_sim.h MB_MAX_TABLE


class MBTable(C.Structure):
    _fields_ = [("n", C.c_int), ("omega", D * MAX_TABLE), ("value", D * MAX_TABLE)]


class MBHull(C.Structure):
    _fields_ = [("length", D), ("radius", D), ("gyration_radius", D), ("current", C.c_int),
                ("current_static", D * 4), ("current_derivatives", D * 8), ("n_nodes", C.c_int),
                ("s", D * MAX_NODES), ("w", D * MAX_NODES), ("r", D * MAX_NODES)]


class MBInputs(C.Structure):
    _fields_ = [("current_speed", D), ("current_direction", D), ("external_force", D * 5),
                ("cable_force", D * 3), ("cable_stiffness", D)]


OUT_DOUBLES = ("surge", "sway", "heave", "pitch", "yaw", "surge_velocity", "sway_velocity", "heave_velocity",
               "pitch_rate", "yaw_rate", "tension", "tension_linear", "tension_oscillatory", "cable_angle")


class MBOutputs(C.Structure):
    _fields_ = [(n, D) for n in OUT_DOUBLES] + [
        ("slack", C.c_int), ("slack_count", C.c_int), ("snap_count", C.c_int), ("overload_count", C.c_int),
        ("wave_elevation", D), ("tension_limit", C.c_int), ("angle_limit", C.c_int),
        ("attachment_position", D * 3), ("attachment_velocity", D * 3)]

    def as_dict(self) -> dict[str, float]:
        d = {n: float(getattr(self, n)) for n in OUT_DOUBLES}
        for n in ("slack", "slack_count", "snap_count", "overload_count", "wave_elevation", "tension_limit",
                  "angle_limit"):
            d[n] = float(getattr(self, n))
        for i, c in enumerate("xyz"):
            d["attachment_" + c] = self.attachment_position[i]
            d["attachment_v" + c] = self.attachment_velocity[i]
        return d


class MBError(C.Structure):
    _fields_ = [("message", C.c_char * 512)]


class MBSimSetup(C.Structure):
    _fields_ = [("mass", D * 25), ("restoring", D * 25), ("damping", D * 25)] + [
        (n, D) for n in ("body_mass", "zg", "radius", "length", "x_g", "static_tension", "snap_tension",
                         "tension_margin", "cable_length", "inv_hb", "drag_coefficient", "surge_drag",
                         "heading")] + [
        ("n_strips", C.c_int), ("x", P), ("w", P), ("r", P), ("n_waves", C.c_int), ("omega", P), ("amp", P),
        ("phase", P), ("fk", P), ("wavenumber", P), ("gamma", P), ("delta", P), ("heading_k", P),
        ("current", C.c_int), ("current_static", P), ("current_derivatives", P)]


KINDS = {"none": 0, "regular": 1, "irregular": 2}
DAMPINGS = {"linear": 0, "quadratic": 1}
CABLES = {"taut": 0, "elastic": 1, "external": 2}
SPECTRA = {"pm": 0, "two-parameter": 1, "jonswap": 2, "tabulated": 3}
SPREADINGS = {"none": 0, "cos-2s": 1, "cos-n": 2}


class Lib:
    def __init__(self, path: Path | None = None) -> None:
        self.dll = C.CDLL(str(path or build_library()))
        d = self.dll
        d.mb_sim_new.restype = C.c_void_p
        d.mb_sim_new.argtypes = [C.POINTER(MBParams), C.POINTER(MBError)]
        d.mb_sim_new_setup.restype = C.c_void_p
        d.mb_sim_new_setup.argtypes = [C.POINTER(MBParams), C.POINTER(MBSimSetup), C.POINTER(MBError)]
        d.mb_sim_free.argtypes = [C.c_void_p]
        d.mb_sim_step.argtypes = [C.c_void_p, D, C.POINTER(MBInputs), C.POINTER(MBError)]
        d.mb_sim_outputs.argtypes = [C.c_void_p, C.POINTER(MBInputs), C.POINTER(MBOutputs)]
        d.mb_sim_time.restype = D
        d.mb_sim_time.argtypes = [C.c_void_p]
        d.mb_sim_state_size.restype = C.c_size_t
        d.mb_sim_state_size.argtypes = [C.c_void_p]
        d.mb_sim_state_save.argtypes = [C.c_void_p, C.c_void_p, C.c_size_t]
        d.mb_sim_state_load.argtypes = [C.c_void_p, C.c_void_p, C.c_size_t, C.POINTER(MBError)]
        d.mb_params_default.argtypes = [C.POINTER(MBParams)]
        d.mb_params_check.argtypes = [C.POINTER(MBParams), C.POINTER(MBError)]
        d.mb_rng_uniform.restype = D
        d.mb_rng_uniform.argtypes = [C.c_uint64, C.c_uint64]
        d.mb_hull_parse.argtypes = [C.c_char_p, C.c_char_p, C.POINTER(MBHull), C.POINTER(MBError)]
        d.mb_spectrum_parse.argtypes = [C.c_char_p, C.c_char_p, C.POINTER(MBTable), C.POINTER(MBError)]
        d.mb_rng_bits.restype = C.c_uint64
        d.mb_rng_bits.argtypes = [C.c_uint64, C.c_uint64]

    def hull(self, text: str, where: str = "hull.txt") -> MBHull:
        """The C model's MBHull of a resources/hull.txt text (mb_hull_parse); ValueError with its refusal."""
        h, err = MBHull(), MBError()
        if self.dll.mb_hull_parse(text.encode(), where.encode(), C.byref(h), C.byref(err)) != 0:
            raise ValueError(err.message.decode())
        return h

    def table(self, text: str, where: str = "spectrum.txt") -> MBTable:
        """The C model's MBTable of a resources/spectrum.txt text (mb_spectrum_parse); ValueError with its refusal."""
        t, err = MBTable(), MBError()
        if self.dll.mb_spectrum_parse(text.encode(), where.encode(), C.byref(t), C.byref(err)) != 0:
            raise ValueError(err.message.decode())
        return t

    def params(self, case, waves, settings, current=None) -> MBParams:
        """MBParams of a Python (case, waves, settings), as the FMU sets them; a case file's hull (other than
        Scheme A's) goes through the FMU's resource text (fmu.build.hull_resource) and mb_hull_parse, as in the FMU."""
        p = MBParams()
        self.dll.mb_params_default(C.byref(p))
        from moored_body.fmu.build import hull_resource

        text = hull_resource(case, current)  # with the current-load coefficients (None: Tables 4, 5 or none)
        if text is not None:
            self._hulls = getattr(self, "_hulls", [])
            self._hulls.append(self.hull(text))  # kept alive with the library
            p.hull = C.cast(C.pointer(self._hulls[-1]), C.c_void_p)
        if waves.spectrum == "tabulated":  # the table through the FMU's resource text and mb_spectrum_parse
            from moored_body.fmu.build import spectrum_resource

            self._tables = getattr(self, "_tables", [])
            self._tables.append(self.table(spectrum_resource(waves.spectrum_model())))
            p.spectrum_table = C.cast(C.pointer(self._tables[-1]), C.c_void_p)
        b, m = case.body, case.mooring
        p.depth, p.cable_length, p.submergence = m.depth, m.cable_length, m.submergence
        p.static_tension, p.snap_tension, p.heading = b.static_tension, m.snap_tension, case.heading
        p.zg, p.attachment_offset, p.drag_coefficient = b.zg, b.attachment_offset, b.drag_coefficient
        p.surge_drag, p.inertia_cg = b.surge_drag, 0.0 if b.inertia_cg is None else b.inertia_cg
        p.waves_kind, p.amplitude, p.omega, p.hs = KINDS[waves.kind], waves.amplitude, waves.omega, waves.hs
        p.n_components, p.seed = waves.n_components, waves.seed
        p.omega_min, p.omega_max = waves.omega_min, waves.omega_max
        p.spectrum, p.gamma = SPECTRA[waves.spectrum], waves.gamma
        p.tp, p.tz = (0.0 if v is None else v for v in (waves.tp, waves.tz))  # 0 = not given
        p.spreading, p.spreading_exponent = SPREADINGS[waves.spreading], waves.spreading_exponent
        p.n_directions = waves.n_directions
        p.damping, p.cda, p.cable = DAMPINGS[settings.damping], settings.cda, CABLES[settings.cable]
        p.axial_stiffness, p.orbital_velocity = settings.axial_stiffness, int(settings.orbital_velocity)
        p.ramp_time, p.max_step = settings.ramp_time, settings.max_step
        return p


class NativeSim:
    """One native simulator, from the full C set-up (``setup=None``) or from the Python set-up of ``ref``."""

    def __init__(self, lib: Lib, case, waves, settings, ref: Simulator | None = None, current=None) -> None:
        self.lib = lib
        self.p = lib.params(case, waves, settings, current if ref is None else ref.current_coefficients)
        err = MBError()
        if ref is None:
            h = lib.dll.mb_sim_new(C.byref(self.p), C.byref(err))
        else:
            self._keep, setup = _setup_from_python(case, ref)
            h = lib.dll.mb_sim_new_setup(C.byref(self.p), C.byref(setup), C.byref(err))
        if not h:
            raise ValueError(err.message.decode())
        self.h = h
        self.u = MBInputs()
        if settings.cable == "external":
            self.u.cable_force[2] = -case.body.static_tension

    def __del__(self) -> None:
        h, self.h = getattr(self, "h", None), None
        if h:
            self.lib.dll.mb_sim_free(h)

    def step(self, dt, *, current_speed=0.0, current_direction=0.0, external_force=(0.0,) * 5,
             cable_force=None, cable_stiffness=0.0) -> None:
        u = self.u
        u.current_speed, u.current_direction = current_speed, current_direction
        for i, v in enumerate(external_force):
            u.external_force[i] = v
        if cable_force is not None:
            for i, v in enumerate(cable_force):
                u.cable_force[i] = v
        u.cable_stiffness = cable_stiffness
        err = MBError()
        if self.lib.dll.mb_sim_step(self.h, dt, C.byref(u), C.byref(err)) != 0:
            raise RuntimeError(err.message.decode())

    @property
    def t(self) -> float:
        return self.lib.dll.mb_sim_time(self.h)

    def outputs(self) -> dict[str, float]:
        o = MBOutputs()
        self.lib.dll.mb_sim_outputs(self.h, C.byref(self.u), C.byref(o))
        return o.as_dict()

    def save(self) -> bytes:
        n = self.lib.dll.mb_sim_state_size(self.h)
        buf = C.create_string_buffer(n)
        assert self.lib.dll.mb_sim_state_save(self.h, buf, n) == 0
        return buf.raw

    def load(self, data: bytes) -> None:
        err = MBError()
        buf = C.create_string_buffer(data, len(data))
        if self.lib.dll.mb_sim_state_load(self.h, buf, len(data), C.byref(err)) != 0:
            raise ValueError(err.message.decode())


def _arr(a) -> tuple[np.ndarray, C.POINTER]:
    a = np.ascontiguousarray(a, dtype=np.float64)
    return a, a.ctypes.data_as(P)


def _setup_from_python(case, sim: Simulator):
    """MBSimSetup filled from the Python Simulator's own set-up (to hold the stepping alone)."""
    coef = coefficients(case)
    s = MBSimSetup()
    keep = []
    for name, m in (("mass", sim._mass), ("restoring", coef.restoring_matrix()[0]), ("damping", sim._b)):
        getattr(s, name)[:] = np.asarray(m, dtype=float).reshape(-1).tolist()
    b, mo = case.body, case.mooring
    s.body_mass, s.zg, s.radius, s.length, s.x_g = b.mass, b.zg, b.hull.radius, b.hull.length, b.x_g
    s.static_tension, s.snap_tension, s.tension_margin = b.static_tension, mo.snap_tension, sim._margin
    s.cable_length, s.inv_hb = mo.cable_length, float(coef.inv_hb[0])
    s.drag_coefficient, s.surge_drag, s.heading = b.drag_coefficient, b.surge_drag, case.heading
    x, w, r = b.body_x()
    s.n_strips = x.size
    for name, a in (("x", x), ("w", w), ("r", r)):
        arr, ptr = _arr(a)
        keep.append(arr)
        setattr(s, name, ptr)
    om, amp, ph = sim.waves.components()
    s.n_waves = om.size
    fk = np.ascontiguousarray(sim._fk.T)  # K x 5 complex
    for name, a in (("omega", om), ("amp", amp), ("phase", ph), ("fk", fk.view(np.float64).reshape(-1))):
        arr, ptr = _arr(a if a.size else np.zeros(1))
        keep.append(arr)
        setattr(s, name, ptr)
    if om.size:
        k = wavenumber(om, mo.depth)
        g, dl = depth_factors(k, mo.depth, case.h_c, case.axis_depth)
        for name, a in (("wavenumber", k), ("gamma", g), ("delta", dl)):
            arr, ptr = _arr(np.broadcast_to(a, om.shape))
            keep.append(arr)
            setattr(s, name, ptr)
        if not np.all(sim._heading_k == case.heading):  # a short-crested sea: the components' own headings
            arr, ptr = _arr(sim._heading_k)
            keep.append(arr)
            s.heading_k = ptr
    cc = sim.current_coefficients  # the Python simulator's current-load coefficients (None: Tables 4, 5 or none)
    if cc is not None:
        from moored_body.current.estimate import DERIVATIVE_KEYS, STATIC_KEYS

        for name, keys, src in (("current_static", STATIC_KEYS, cc.static),
                                ("current_derivatives", DERIVATIVE_KEYS, cc.derivatives)):
            arr, ptr = _arr([getattr(src, k) for k in keys])
            keep.append(arr)
            setattr(s, name, ptr)
        s.current = 1  # MB_CURRENT_GIVEN
    elif sim._lift is None:
        s.current = 2  # MB_CURRENT_NONE
    return keep, s


def elastic_line_force(p, ea: float, l0: float) -> tuple[float, float, float]:
    """A straight unilateral elastic line from the anchor: its force on the body at the attachment p (N)."""
    length = math.sqrt(p[0] ** 2 + p[1] ** 2 + p[2] ** 2)
    t = ea * (length - l0) / l0
    if t <= 0.0:
        return 0.0, 0.0, 0.0
    return -t * p[0] / length, -t * p[1] / length, -t * p[2] / length
