"""The FMI 2.0 Co-Simulation FMU: packaging, model description, fmpy and libcosim runs.

The FMUs are built once per session (about 0.1 s each) from the real sources; nothing is mocked.
The reference for every trajectory is the library itself (``moored_body.time_domain.Simulator``
stepped the same way): the FMU is a thin adapter, so it must agree to the last bit.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path
from xml.etree import ElementTree as ET

import numpy as np
import pytest

fmpy = pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")

from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import FMU2Slave, fmi2Discard, fmi2Terminated  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402
from moored_body.fmu import build  # noqa: E402

from moored_body import scheme_a  # noqa: E402
from moored_body.model.units import DEG, FT, LBF, SLUG  # noqa: E402
from moored_body.time_domain.simulator import Simulator, TimeDomainSettings, WaveField  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
#: Simulator.outputs key of every FMI output (the adapter's table)
OUTPUT_KEYS = {
    "motion.surge": "surge", "motion.sway": "sway", "motion.heave": "heave", "motion.pitch": "pitch",
    "motion.yaw": "yaw", "velocity.surge": "surge_velocity", "velocity.sway": "sway_velocity",
    "velocity.heave": "heave_velocity", "velocity.pitch": "pitch_rate", "velocity.yaw": "yaw_rate",
    "cable.tension": "tension", "cable.tension_oscillatory": "tension_oscillatory", "cable.angle": "cable_angle",
    "wave.elevation": "wave_elevation",
}


@pytest.fixture(scope="session")
def example_dir(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("fmu")
    build.build_example(d)
    return d


@pytest.fixture(scope="session")
def body_fmu(example_dir) -> Path:
    return example_dir / "MooredBody.fmu"


@pytest.fixture(scope="session")
def tide_fmu(example_dir) -> Path:
    return example_dir / "TidalCurrent.fmu"


@pytest.fixture(scope="session")
def body_md(body_fmu):
    return read_model_description(str(body_fmu))


@pytest.fixture(scope="session")
def body_dir(body_fmu, tmp_path_factory) -> str:
    return extract(str(body_fmu), unzipdir=str(tmp_path_factory.mktemp("body_extract")))


class Instance:
    """One FMU instance through fmpy's low-level FMI 2.0 API, variables by name."""

    def __init__(self, md, unzip_dir: str, name: str, params: dict | None = None) -> None:
        self.md = md
        self.vars = {v.name: v for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzip_dir, modelIdentifier=md.coSimulation.modelIdentifier,
                             instanceName=name)
        self.fmu.instantiate()
        self.t = 0.0
        self.fmu.setupExperiment(startTime=0.0)
        self.fmu.enterInitializationMode()
        self.set(params or {})
        self.fmu.exitInitializationMode()
        self.out = [n for n, v in self.vars.items() if v.causality == "output" and v.type == "Real"]
        self._out_vr = [self.vars[n].valueReference for n in self.out]

    def set(self, values: dict) -> None:
        for name, value in values.items():
            v = self.vars[name]
            setter = {"Real": self.fmu.setReal, "Integer": self.fmu.setInteger, "Boolean": self.fmu.setBoolean,
                      "String": self.fmu.setString}[v.type]
            setter([v.valueReference], [value])

    def get(self, name: str):
        v = self.vars[name]
        getter = {"Real": self.fmu.getReal, "Integer": self.fmu.getInteger, "Boolean": self.fmu.getBoolean,
                  "String": self.fmu.getString}[v.type]
        return getter([v.valueReference])[0]

    def step(self, dt: float) -> None:
        self.fmu.doStep(currentCommunicationPoint=self.t, communicationStepSize=dt)
        self.t += dt

    def outputs(self) -> np.ndarray:
        return np.array(self.fmu.getReal(self._out_vr))

    def run(self, steps) -> np.ndarray:
        """Outputs after each step of the sequence ``steps`` (s)."""
        rows = []
        for dt in steps:
            self.step(dt)
            rows.append(self.outputs())
        return np.array(rows)

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()


def library_run(steps, *, waves: WaveField | None = None, settings: TimeDomainSettings | None = None,
                names=None, **inputs) -> np.ndarray:
    """The library stepped the same way: outputs after each step, in the FMU's output order."""
    sim = Simulator(scheme_a(), waves or WaveField(), settings or TimeDomainSettings())
    names = names or list(OUTPUT_KEYS)
    rows = []
    for dt in steps:
        sim.step(dt, **inputs)
        o = sim.outputs()
        rows.append([o[OUTPUT_KEYS[n]] for n in names])
    return np.array(rows, dtype=float)


# -- packaging and model description -------------------------------------------------------------
def test_validate_fmu_reports_no_problem(body_fmu, tide_fmu):
    assert validate_fmu(str(body_fmu)) == []
    assert validate_fmu(str(tide_fmu)) == []


def test_every_real_variable_has_a_defined_si_unit(body_fmu, tide_fmu):
    for path in (body_fmu, tide_fmu):
        root = ET.fromstring(zipfile.ZipFile(path).read("modelDescription.xml"))
        units = {u.get("name"): u for u in root.find("UnitDefinitions")}
        reals = [sv for sv in root.iter("ScalarVariable") if sv.find("Real") is not None]
        assert reals
        for sv in reals:
            r = sv.find("Real")
            assert r.get("unit") in units, sv.get("name")
            if r.get("displayUnit"):
                assert r.get("displayUnit") in {d.get("name") for d in units[r.get("unit")].iter("DisplayUnit")}


def test_units_and_display_factors(body_md):
    units = {u.name: u for u in body_md.unitDefinitions}
    v = {x.name: x for x in body_md.modelVariables}

    def factor(unit, display):
        return next(d.factor for d in units[unit].displayUnits if d.name == display)

    assert (v["case.depth"].unit, v["case.depth"].displayUnit) == ("m", "ft")
    assert factor("m", "ft") == pytest.approx(1 / 0.3048, rel=1e-15)
    assert factor("N", "lbf") == pytest.approx(1 / 4.4482216152605, rel=1e-15)
    assert factor("m/s", "knot") == pytest.approx(3600 / 1852, rel=1e-15)
    assert factor("rad", "deg") == pytest.approx(180 / math.pi, rel=1e-15)
    assert (v["current.speed"].unit, v["current.speed"].displayUnit) == ("m/s", "knot")
    assert (v["cable.tension"].unit, v["cable.tension"].displayUnit) == ("N", "lbf")
    assert (v["motion.pitch"].unit, v["motion.pitch"].displayUnit) == ("rad", "deg")
    assert (v["external.moment.pitch"].unit, v["external.moment.pitch"].displayUnit) == ("N.m", "lbf.ft")
    n = units["N"].baseUnit
    assert (n.kg, n.m, n.s) == (1, 1, -2)


def test_defaults_are_the_reports_nominal_case(body_md):
    v = {x.name: x for x in body_md.modelVariables}
    assert float(v["case.depth"].start) == pytest.approx(120 * FT, rel=1e-15)
    assert float(v["case.cable_length"].start) == pytest.approx(20 * FT, rel=1e-15)
    assert float(v["case.static_tension"].start) == pytest.approx(60 * LBF, rel=1e-15)
    assert float(v["case.heading"].start) == pytest.approx(math.pi, rel=1e-15)  # head seas
    assert math.isinf(float(v["case.snap_tension"].start))  # written as xs:double INF
    assert v["waves.kind"].start == "regular"
    assert float(v["waves.amplitude"].start) == pytest.approx(WaveField().amplitude, rel=1e-15)
    de = body_md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 300.0, 0.05)
    cs = body_md.coSimulation
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate and cs.canHandleVariableCommunicationStepSize
    assert not cs.canBeInstantiatedOnlyOncePerProcess


def test_bundle_has_core_sources_under_a_hashed_name(body_fmu):
    names = zipfile.ZipFile(body_fmu).namelist()
    slave = zipfile.ZipFile(body_fmu).read("resources/slavemodule.txt").decode().strip()
    digest = slave.rsplit("_", 1)[1]
    assert f"resources/{slave}.py" in names
    pkg = f"resources/moored_body_{digest}/"
    for module in ("time_domain/simulator.py", "model/body.py", "model/hydrodynamics.py", "model/units.py",
                   "__init__.py"):
        assert pkg + module in names
    assert not any("/cli/" in n or "/tui/" in n or "test" in n.split("/")[-1] for n in names)
    assert "binaries/linux64/MooredBody.so" in names and "resources/pythonfmu/fmi2slave.py" in names


def test_build_is_deterministic_in_its_names(body_fmu, tmp_path):
    again = build.build_fmu(tmp_path)
    a = zipfile.ZipFile(body_fmu).read("resources/slavemodule.txt")
    b = zipfile.ZipFile(again).read("resources/slavemodule.txt")
    assert a == b  # same sources -> same module name, so two copies share one import


def test_complete_model_description_rejects_a_real_without_unit():
    xml = (b'<fmiModelDescription fmiVersion="2.0"><ModelVariables><ScalarVariable name="x" valueReference="0">'
           b'<Real/></ScalarVariable></ModelVariables><ModelStructure/></fmiModelDescription>')
    with pytest.raises(build.FmuBuildError, match="x: Real variable without a unit"):
        build.complete_model_description(xml, {})


def test_the_fmu_runs_its_bundled_copy_with_only_numpy_and_scipy(body_fmu, tmp_path):
    """A fresh interpreter that cannot import moored_body (nor h5py, textual...) runs the FMU."""
    script = textwrap.dedent(f"""
        import importlib.abc, json, sys
        BLOCK = ("moored_body", "h5py", "textual", "xarray", "dask", "h5netcdf")
        class Block(importlib.abc.MetaPathFinder):
            def find_spec(self, name, path=None, target=None):
                if name.split(".")[0] in BLOCK:
                    raise ImportError("blocked: " + name)
        sys.meta_path.insert(0, Block())
        sys.path = [p for p in sys.path if not p.startswith({str(REPO)!r})]
        import fmpy
        r = fmpy.simulate_fmu({str(body_fmu)!r}, stop_time=20.0, output=["motion.pitch", "cable.tension"])
        mods = {{n: m.__file__ for n, m in sys.modules.items() if n.startswith("moored_body")}}
        print(json.dumps({{"mods": mods, "pitch": float(abs(r["motion.pitch"]).max()), "n": len(r),
                          "pythonfmu": sys.modules["pythonfmu"].__file__}}), flush=True)
        # skip interpreter finalisation: pythonfmu 0.7's teardown rarely corrupts the heap at exit
        # (upstream issue 228; README), which is not what this test is about
        import os
        os._exit(0)
    """)
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, cwd=tmp_path, timeout=120)
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert out["n"] == 401 and out["pitch"] > 0
    assert out["mods"], "the FMU imported no moored_body package"
    assert all(name.startswith("moored_body_") for name in out["mods"])  # the hashed copy only
    assert all(str(REPO) not in f for f in out["mods"].values())
    # pythonfmu's runtime comes from the FMU too, not from the pythonfmu installed here
    slave_dir = Path(next(f for n, f in out["mods"].items() if n.startswith("moored_body_slave_"))).parent
    assert Path(out["pythonfmu"]).parent.parent == slave_dir


# -- fmpy runs ----------------------------------------------------------------------------------
def test_default_experiment_moves_and_equals_the_library(body_fmu):
    res = fmpy.simulate_fmu(str(body_fmu), output=["motion.pitch", "cable.tension", "wave.elevation", "motion.surge"])
    t = res["time"]
    assert t[-1] == pytest.approx(300.0)
    late = t > 150.0  # after the ramp (30 s) and the transient
    pitch, tension = res["motion.pitch"][late], res["cable.tension"][late]
    assert np.ptp(pitch) > 1.0 * DEG  # pitch oscillates by degrees in the 1 ft head sea (3.7 deg)
    assert np.ptp(tension) > 2.0 * LBF  # and so does the cable tension (5.9 lbf)
    assert np.max(res["wave.elevation"][late]) == pytest.approx(WaveField().amplitude, rel=1e-3)
    # the same run in the library, sampled at fmpy's output interval (0.4 s = 8 steps)
    ref = library_run([0.05] * 6000, names=["motion.pitch", "cable.tension"])
    idx = np.round(t[1:] / 0.05).astype(int) - 1
    np.testing.assert_allclose(res["motion.pitch"][1:], ref[idx, 0], rtol=0, atol=1e-12)
    np.testing.assert_allclose(res["cable.tension"][1:], ref[idx, 1], rtol=1e-12)


def test_fmu_equals_library_with_inputs_and_other_parameters(body_md, body_dir):
    params = {"waves.amplitude": 2 * FT, "waves.omega": 0.5, "settings.damping": "linear",
              "case.static_tension": 120 * LBF}
    inst = Instance(body_md, body_dir, "inputs", params)
    inst.set({"current.speed": 0.3, "current.direction": 0.4, "external.force.sway": 50.0,
              "external.moment.yaw": 20.0})
    got = inst.run([0.05] * 400)
    inst.close()
    sim = Simulator(scheme_a(static_tension=120 * LBF), WaveField(amplitude=2 * FT, omega=0.5),
                    TimeDomainSettings(damping="linear"))
    rows = []
    for _ in range(400):
        sim.step(0.05, current_speed=0.3, current_direction=0.4, external_force=(0.0, 50.0, 0.0, 0.0, 20.0))
        o = sim.outputs()
        rows.append([o[OUTPUT_KEYS[n]] for n in inst.out])
    np.testing.assert_array_equal(got, np.array(rows))


SLUG_FT2 = SLUG * FT**2  # slug ft^2 in kg m^2


@pytest.mark.parametrize("deep", [False, True])
def test_every_parameter_reaches_the_library(body_md, body_dir, deep):
    """Every parameter set away from its default: the FMU equals the library built from the same values."""
    case = dict(depth=150 * FT, cable_length=30 * FT, static_tension=80 * LBF, snap_tension=500 * LBF, heading=2.5,
                zg=-0.15 * FT, attachment_offset=2.2 * FT, drag_coefficient=0.8, surge_drag=1.0,
                inertia_cg=2500 * SLUG_FT2)
    if deep:
        case.update(depth=math.inf, cable_length=math.inf, submergence=120 * FT)
    waves = dict(kind="irregular", amplitude=0.5, omega=0.3, hs=12 * FT, n_components=50, seed=7, omega_min=0.25,
                 omega_max=1.4)
    settings = dict(damping="quadratic", cda=0.5, cable="taut" if deep else "elastic", axial_stiffness=2.0e6,
                    orbital_velocity=True, ramp_time=10.0, max_step=0.025)
    params = {f"case.{k}": v for k, v in case.items()} | {f"waves.{k}": v for k, v in waves.items()} \
        | {f"settings.{k}": v for k, v in settings.items()}
    inst = Instance(body_md, body_dir, "all", params)
    got = inst.run([0.05] * 200)
    counts = [inst.get("cable.slack_count"), inst.get("cable.snap_count")]
    inst.close()
    lib_case = dict(case)
    if not deep:
        lib_case["submergence"] = None
    sim = Simulator(scheme_a(**lib_case), WaveField(**waves), TimeDomainSettings(**settings))
    rows = []
    for _ in range(200):
        sim.step(0.05)
        o = sim.outputs()
        rows.append([o[OUTPUT_KEYS[n]] for n in inst.out])
    np.testing.assert_array_equal(got, np.array(rows))
    assert counts == [o["slack_count"], o["snap_count"]]


def test_variable_communication_steps(body_md, body_dir):
    """Uneven steps: identical to the library stepped the same way, and within the integrator's
    discretisation error of the uniform 0.05 s run at the common times.

    The simulator splits a communication step into ceil(dt / max_step) equal sub-steps, so the
    sub-steps differ between the two runs.  Its linear part and the harmonic wave forcing are
    integrated exactly; only the explicit forces (here the quadratic drag, a small part of the
    pitch balance) carry the second-order ETD2RK error, O((omega h)^2) with omega h <= 0.02.
    Measured: 1.3e-6 of the amplitude (pitch); we allow 2e-5, which a first-order error
    (~omega h ~ 1e-2) or a mishandled step (an input or sub-step lost) would exceed.
    """
    rng = np.random.default_rng(4)
    uneven = []
    while sum(uneven) < 120.0 - 1e-9:
        uneven += list(rng.choice([0.01, 0.02, 0.05, 0.13, 0.2, 0.27], size=1))
    # finish exactly on the 1 s grid
    uneven = uneven[:-1]
    uneven.append(round(120.0 - sum(uneven), 12))
    inst = Instance(body_md, body_dir, "uneven")
    got = inst.run(uneven)
    inst.close()
    np.testing.assert_array_equal(got, library_run(uneven, names=inst.out))
    t_uneven = np.cumsum(uneven)
    inst = Instance(body_md, body_dir, "uniform")
    ref = inst.run([0.05] * 2400)
    inst.close()
    t_ref = 0.05 * np.arange(1, 2401)
    common = [(i, j) for i, ti in enumerate(t_uneven) for j in [int(round(ti / 0.05)) - 1]
              if abs(t_ref[j] - ti) < 1e-9]
    assert len(common) > 50
    i, j = np.array(common).T
    scale = np.max(np.abs(ref), axis=0) + 1e-12
    for k, name in enumerate(inst.out):
        if name == "cable.tension":
            err = np.max(np.abs(got[i, k] - ref[j, k])) / np.ptp(ref[:, k])
        else:
            err = np.max(np.abs(got[i, k] - ref[j, k])) / scale[k]
        assert err < 2e-5, (name, err)


def test_two_instances_in_one_process_are_independent(body_md, body_dir, body_fmu, tmp_path):
    other_dir = extract(str(body_fmu), unzipdir=str(tmp_path / "second"))  # a second copy of the binary too
    a = Instance(body_md, body_dir, "a", {"waves.amplitude": 1 * FT})
    b = Instance(body_md, body_dir, "b", {"waves.amplitude": 3 * FT, "waves.omega": 0.6})
    c = Instance(body_md, other_dir, "c", {"settings.damping": "linear"})
    ra, rb, rc = [], [], []
    for _ in range(300):  # interleaved
        a.step(0.05)
        b.step(0.05)
        b.step(0.05)
        c.step(0.1)
        ra.append(a.outputs())
        rb.append(b.outputs())
        rc.append(c.outputs())
    for inst in (a, b, c):
        inst.close()
    np.testing.assert_array_equal(np.array(ra), library_run([0.05] * 300, waves=WaveField(amplitude=1 * FT),
                                                            names=a.out))
    np.testing.assert_array_equal(np.array(rb)[:, :], library_run([0.05] * 600, names=a.out,
                                                                 waves=WaveField(amplitude=3 * FT, omega=0.6))[1::2])
    np.testing.assert_array_equal(np.array(rc), library_run([0.1] * 300, names=a.out,
                                                            settings=TimeDomainSettings(damping="linear")))


def test_two_different_builds_in_one_process_each_run_their_own_sources(body_fmu, body_md, body_dir, tmp_path):
    """pythonfmu imports slaves by module name: without the hashed names the second build would
    silently run the first one's code.  Build a variant whose body.py has another nominal tension."""
    import moored_body
    src = Path(moored_body.__file__).parent
    variant = tmp_path / "variant" / "moored_body"
    for f in src.rglob("*.py"):
        (variant / f.relative_to(src)).parent.mkdir(parents=True, exist_ok=True)
        (variant / f.relative_to(src)).write_bytes(f.read_bytes())
    body_py = (variant / "model" / "body.py").read_text()
    assert body_py.count("TENSION_A = 60.0 * LBF") == 1
    (variant / "model" / "body.py").write_text(body_py.replace("TENSION_A = 60.0 * LBF", "TENSION_A = 61.0 * LBF"))
    other = build.build_fmu(tmp_path / "out", package_dir=variant)
    other_md = read_model_description(str(other))
    assert float({v.name: v for v in other_md.modelVariables}["case.static_tension"].start) == pytest.approx(61 * LBF)
    a = Instance(body_md, body_dir, "original")
    b = Instance(other_md, extract(str(other), unzipdir=str(tmp_path / "variant_x")), "variant")
    assert a.get("case.static_tension") == pytest.approx(60 * LBF)
    assert b.get("case.static_tension") == pytest.approx(61 * LBF)
    a.step(0.05)
    b.step(0.05)
    assert a.get("cable.tension") == pytest.approx(60 * LBF, rel=1e-3)  # at rest after one step of the ramp
    assert b.get("cable.tension") == pytest.approx(61 * LBF, rel=1e-3)
    a.close()
    b.close()


def test_body_and_tidal_current_fmus_in_one_process(body_md, body_dir, tide_fmu, tmp_path):
    """Two different pythonfmu FMUs side by side: their slaves must not clash by module name."""
    md = read_model_description(str(tide_fmu))
    tide = Instance(md, extract(str(tide_fmu), unzipdir=str(tmp_path / "tide")), "tide")
    body = Instance(body_md, body_dir, "body")
    for _ in range(20):
        tide.step(0.05)
        body.set({"current.speed": tide.get("current.speed"), "current.direction": tide.get("current.direction")})
        body.step(0.05)
    assert tide.get("current.speed") == pytest.approx(0.4 * math.cos(2 * math.pi * 1.0 / (12.4206012 * 3600)))
    assert body.get("current.speed") == tide.get("current.speed")
    tide.close()
    body.close()


# -- FMU state ----------------------------------------------------------------------------------
def test_get_set_state_reproduces_the_trajectory_exactly(body_md, body_dir):
    inst = Instance(body_md, body_dir, "state", {"waves.kind": "irregular", "waves.hs": 8 * FT})
    inst.run([0.05] * 400)
    state = inst.fmu.getFMUstate()
    t_saved = inst.t
    first = inst.run([0.05] * 300)
    inst.fmu.setFMUstate(state)
    inst.t = t_saved
    second = inst.run([0.05] * 300)
    np.testing.assert_array_equal(first, second)
    # serialized, restored into a fresh instance built with other parameters
    blob = inst.fmu.serializeFMUstate(state)
    inst.fmu.freeFMUstate(state)
    inst.close()
    fresh = Instance(body_md, body_dir, "fresh", {"waves.amplitude": 5 * FT, "settings.damping": "linear"})
    restored = fresh.fmu.deSerializeFMUstate(blob)
    fresh.fmu.setFMUstate(restored)
    fresh.fmu.freeFMUstate(restored)
    fresh.t = t_saved
    assert fresh.get("waves.kind") == b"irregular"  # the parameters come back with the state
    third = fresh.run([0.05] * 300)
    fresh.close()
    np.testing.assert_array_equal(first, third)


def test_state_is_a_snapshot_not_a_live_reference(body_md, body_dir):
    inst = Instance(body_md, body_dir, "snap")
    inst.run([0.05] * 100)
    s1 = inst.fmu.getFMUstate()
    b1 = bytes(inst.fmu.serializeFMUstate(s1))
    inst.run([0.05] * 100)  # stepping on must not change the saved state
    assert bytes(inst.fmu.serializeFMUstate(s1)) == b1
    inst.fmu.freeFMUstate(s1)
    inst.close()


# -- errors: FMI status and log message, never a crash ----------------------------------------
def _collect(fmu_path, start_values, stop_time=1.0):
    messages = []
    res = fmpy.simulate_fmu(str(fmu_path), start_values=start_values, stop_time=stop_time, debug_logging=True,
                            logger=lambda _c, _n, status, cat, msg: messages.append((status, msg.decode())))
    return res, messages


def test_bad_parameter_stops_with_a_logged_error_naming_it(body_fmu):
    res, messages = _collect(body_fmu, {"case.static_tension": -5.0})
    assert res["time"][-1] == 0.0  # no step was taken
    errors = [m for s, m in messages if s == 3]  # fmi2Error
    assert errors, messages
    buoyancy = scheme_a().body.buoyancy
    assert "case.static_tension: allowed (0, " in errors[0] and f"{buoyancy:g}) N" in errors[0]
    assert "Got: -5.0 N" in errors[0]


@pytest.mark.parametrize("name, value, expect", [
    ("settings.damping", "cubic", "settings.damping: allowed one of linear, quadratic"),
    ("waves.kind", "tsunami", "waves.kind: allowed one of none, regular, irregular"),
    ("case.cable_length", 200 * FT, "case.cable_length: allowed (0, 36.576)"),
    ("waves.n_components", 0, "waves.n_components: allowed an integer in [1, 5000]"),
])
def test_other_bad_parameters(body_fmu, name, value, expect):
    _, messages = _collect(body_fmu, {name: value})
    assert any(expect in m for _s, m in messages), messages


def test_failed_step_is_discard_then_terminated_and_state_recovers(body_md, body_dir):
    inst = Instance(body_md, body_dir, "fail")
    inst.run([0.05] * 10)
    state = inst.fmu.getFMUstate()
    inst.set({"current.speed": -1.0})
    with pytest.raises(FMICallException) as err:
        inst.step(0.05)
    assert err.value.status == fmi2Discard  # not fmi2Fatal: the host may go on
    assert inst.fmu.getBooleanStatus(fmi2Terminated)
    inst.set({"current.speed": 0.2})
    with pytest.raises(FMICallException):  # the failure is latched
        inst.step(0.05)
    inst.fmu.setFMUstate(state)  # ... until an earlier state is restored
    inst.set({"current.speed": 0.2})
    inst.step(0.05)
    assert inst.get("current.speed") == 0.2
    inst.fmu.freeFMUstate(state)
    inst.close()


def test_failed_step_message_names_the_input(body_fmu):
    _, messages = _collect(body_fmu, {"current.speed": -1.0})
    assert any("current.speed: allowed [0, 20] m/s. Got: -1.0 m/s" in m for _s, m in messages), messages


# -- libcosim -----------------------------------------------------------------------------------
libcosim = pytest.importorskip("libcosimpy")


def test_libcosim_runs_the_body_alone_and_equals_the_library(body_fmu):
    from moored_body.fmu.cosim import run_fmu
    names = ["motion.pitch", "motion.surge", "cable.tension"]
    res = run_fmu(body_fmu, 30.0, 0.05, names + ["cable.slack"])
    assert res.completed and res.t.size == 600
    ref = library_run([0.05] * 600, names=names)
    for k, name in enumerate(names):  # to round-off: libcosim calls the FMU from its worker thread
        np.testing.assert_allclose(res.values["body"][name], ref[:, k], rtol=0, atol=1e-12 * np.max(np.abs(ref[:, k])))


def test_libcosim_example_system_couples_the_tidal_current(example_dir):
    from moored_body.fmu.cosim import run_system
    from moored_body.fmu.examples.tidal_current import M2_PERIOD, tidal_current
    names = ["motion.pitch", "motion.surge", "motion.sway", "motion.yaw", "cable.tension"]
    res = run_system(example_dir / "OspSystemStructure.xml", 20.0,
                     {"body": ["current.speed", "current.direction"] + names,
                      "tide": ["current.speed", "current.direction"]})
    assert res.completed and res.t.size == 400
    body, tide = res.values["body"], res.values["tide"]
    # the tide FMU follows its formula (the example's 0.4 m/s M2 tide from peak flood, toward pi - 0.2)
    flood = math.pi - 0.2
    expected = np.array([tidal_current(t, 0.0, 0.4, M2_PERIOD, 0.0, flood) for t in res.t])
    np.testing.assert_allclose(tide["current.speed"], expected[:, 0], rtol=1e-14)
    np.testing.assert_array_equal(tide["current.direction"], expected[:, 1])
    # libcosim passes the tide's output to the body's input between steps: step k (from t_k to
    # t_k + dt) holds the tide's value at t_k (the initial output for the first step)
    first = tidal_current(0.0, 0.0, 0.4, M2_PERIOD, 0.0, flood)
    speeds = np.concatenate([[first[0]], tide["current.speed"][:-1]])
    directions = np.concatenate([[first[1]], tide["current.direction"][:-1]])
    np.testing.assert_array_equal(body["current.speed"], speeds)
    np.testing.assert_array_equal(body["current.direction"], directions)
    assert np.max(np.abs(body["motion.sway"])) > 0.05  # head seas alone give no sway: the tide moves it
    # the body stepped with the current it was given equals the library with the same inputs
    sim = Simulator(scheme_a(), WaveField(), TimeDomainSettings())
    ref = []
    for u, d in zip(speeds, directions):
        sim.step(0.05, current_speed=float(u), current_direction=float(d))
        o = sim.outputs()
        ref.append([o[OUTPUT_KEYS[n]] for n in names])
    ref = np.array(ref)
    for k, name in enumerate(names):  # to round-off, as above
        np.testing.assert_allclose(body[name], ref[:, k], rtol=0, atol=1e-12 * np.max(np.abs(ref[:, k])))


def _run_in_subprocess(code: str, tmp_path: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                          cwd=tmp_path, timeout=300)


def test_libcosim_bad_parameter_fails_the_step_without_crashing(body_fmu, tmp_path):
    """After fmi2Fatal libcosim always crashes on teardown; after our fmi2Discard it must not.

    pythonfmu 0.7's own teardown very rarely aborts a process at exit whatever the FMU did
    (upstream issue 228; seen in about 2 of 100 short processes here), so one retry is allowed:
    a systematic crash still fails."""
    code = f"""
        import json
        from moored_body.fmu.cosim import run_fmu
        r = run_fmu({str(body_fmu)!r}, 1.0, 0.05, ["motion.pitch"], initial_values={{"case.static_tension": -5.0}})
        print(json.dumps({{"completed": r.completed, "error": r.error, "n": int(r.t.size)}}))
    """
    for _attempt in range(2):
        proc = _run_in_subprocess(code, tmp_path)
        if proc.returncode == 0:
            break
    assert proc.returncode == 0, proc.stderr[-2000:]  # teardown after the failure does not crash
    out = json.loads(proc.stdout.strip().splitlines()[-1])
    assert not out["completed"] and out["n"] == 0
    assert "body" in out["error"]
    assert "case.static_tension: allowed (0, " in proc.stderr  # libcosim logs the FMU's message


# -- CLI ----------------------------------------------------------------------------------------
def test_cli_fmu_build(tmp_path, capsys):
    from moored_body.cli.main import main
    assert main(["fmu", "build", "-o", str(tmp_path / "out"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert Path(out["fmu"]).is_file() and validate_fmu(out["fmu"]) == []
    (tmp_path / "afile").write_text("x")
    assert main(["fmu", "build", "-o", str(tmp_path / "afile")]) == 2
    assert "-o/--output: allowed a directory" in capsys.readouterr().err


def test_cli_fmu_example_runs_the_system(tmp_path, capsys):
    from moored_body.cli.main import main
    assert main(["fmu", "example", "-o", str(tmp_path / "ex"), "--duration", "2", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["steps"] == 40 and out["units"]["body"]["cable.tension"] == "N"
    assert out["body"]["current.speed"]["last"] == pytest.approx(0.4, rel=1e-6)
    assert (tmp_path / "ex" / "OspSystemStructure.xml").is_file()
    assert main(["fmu", "example", "-o", str(tmp_path / "ex"), "--duration", "-1"]) == 2
    assert "--duration: allowed (0, inf) s. Got: -1 s" in capsys.readouterr().err


def test_tidal_fmu_rejects_a_bad_period_without_crashing(tide_fmu):
    messages = []
    res = fmpy.simulate_fmu(str(tide_fmu), start_values={"tide.period": 0.0}, stop_time=2.0, debug_logging=True,
                            logger=lambda _c, _n, status, _cat, msg: messages.append((status, msg.decode())))
    assert res["time"][-1] == 0.0
    assert any(s == 3 and "tide.period: allowed (0, inf) s" in m for s, m in messages), messages


def test_tidal_current_formula():
    from moored_body.fmu.examples.tidal_current import M2_PERIOD, tidal_current
    assert tidal_current(0.0, 0.0, 0.4, M2_PERIOD, 0.0, 0.3) == (pytest.approx(0.4), pytest.approx(0.3))
    speed, direction = tidal_current(M2_PERIOD / 2, 0.0, 0.4, M2_PERIOD, 0.0, 0.3)  # ebb
    assert speed == pytest.approx(0.4) and direction == pytest.approx(0.3 - math.pi)
    speed, _ = tidal_current(M2_PERIOD / 4, 0.1, 0.4, M2_PERIOD, 0.0, 0.0)  # slack water + mean flow
    assert speed == pytest.approx(0.1)


# -- a C host -----------------------------------------------------------------------------------
def test_c_host_runs_the_fmu(body_fmu, body_md, tmp_path):
    """fmu/examples/c_host.c, compiled here, runs the FMU as the README says a C host must."""
    import shutil
    import sysconfig
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None or not sysconfig.get_config_var("Py_ENABLE_SHARED"):
        pytest.skip("needs a C compiler and a shared libpython")
    fmi_headers = Path(fmpy.__file__).parent / "c-code"
    libdir = sysconfig.get_config_var("LIBDIR")
    libname = f"python{sysconfig.get_config_var('LDVERSION')}"
    exe = tmp_path / "c_host"
    subprocess.run([cc, str(REPO / "fmu" / "examples" / "c_host.c"), "-I", str(fmi_headers),
                    "-I", sysconfig.get_paths()["include"], "-L", libdir, f"-Wl,-rpath,{libdir}", f"-l{libname}",
                    "-ldl", "-lm", "-o", str(exe)], check=True, capture_output=True, timeout=120)
    unzipped = extract(str(body_fmu), unzipdir=str(tmp_path / "mb"))
    vr = {v.name: v.valueReference for v in body_md.modelVariables}
    names = ["motion.pitch", "cable.tension"]
    env = {"PATH": "/usr/bin:/bin", "PYTHONHOME": sys.base_prefix}
    proc = subprocess.run([str(exe), unzipped, "MooredBody", "2000", "0.05"] + [f"{n}={vr[n]}" for n in names],
                          capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr[-2000:]
    got = dict(line.split() for line in proc.stdout.strip().splitlines())
    assert float(got["time"]) == pytest.approx(100.0)
    ref = library_run([0.05] * 2000, names=names)[-1]
    for k, name in enumerate(names):
        assert float(got[name]) == pytest.approx(ref[k], rel=1e-12, abs=1e-15)
