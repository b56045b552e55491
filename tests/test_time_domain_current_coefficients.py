"""The time domain's current loads for a hull other than Scheme A's (issue 11, part 2): the case file's own Table 4/5
style coefficients (given or estimated) go to the Simulator, by ``simulate --case`` and by a study's ``case = FILE``;
without them a run in a current is refused in the one format, naming what is missing.  Scheme A's default is
unchanged bit for bit.  (The C model against these: tests/test_native_model.py, tests/test_fmu_case.py.)"""

from __future__ import annotations

import json

import numpy as np
import pytest
from helpers import cylinder_toml  # noqa: E402

from moored_body import scheme_a
from moored_body.cli import main
from moored_body.current.estimate import current_coefficients
from moored_body.model.casefile import load_case
from moored_body.model.errors import REFUSAL_RE, ParameterError
from moored_body.model.units import RHO_SEA
from moored_body.studies.analyses import time_domain as td
from moored_body.studies.definition import Study
from moored_body.time_domain import Simulator, TimeDomainSettings, WaveField, simulate
from moored_body.time_domain.simulator import OUTPUT_KEYS

CYLINDER = cylinder_toml(heading=2.6)
WAVES = WaveField(kind="regular", omega=0.9, amplitude=0.3)


@pytest.fixture
def files(tmp_path):
    none, est = tmp_path / "none.toml", tmp_path / "est.toml"
    none.write_text(CYLINDER)
    est.write_text(CYLINDER + '[current]\ncoefficients = "estimate"\n')
    return none, est


def _record(sim, n=60, speed=0.4):
    rows = []
    for _ in range(n):
        sim.step(0.1, current_speed=speed, current_direction=2.0)
        o = sim.outputs()
        rows.append([o[k] for k in OUTPUT_KEYS])
    return np.array(rows)


def test_a_hull_without_coefficients_refuses_a_current_naming_what_is_missing(files):
    case = load_case(files[0]).case
    sim = Simulator(case, WAVES)
    sim.step(0.1)  # no current: runs
    before = sim.get_state()
    with pytest.raises(ParameterError) as exc:
        sim.step(0.1, current_speed=0.4)
    msg = str(exc.value)
    assert REFUSAL_RE.match(msg), msg
    assert msg.startswith("current.coefficients: allowed coefficients = 'estimate' or 'given' in the case file's "
                          "[current] table"), msg
    assert "settings.current_loads = false" in msg and msg.endswith(
        "Got: None (current_speed 0.4 m/s on a hull other than Scheme A's)"), msg
    np.testing.assert_array_equal(sim.get_state(), before, err_msg="a refused step changed the state")
    with pytest.raises(ParameterError, match="current.coefficients"):  # simulate refuses before the run
        simulate(case, WAVES, duration=10.0, dt=0.1, current_speed=0.4)
    off = _record(Simulator(case, WAVES, TimeDomainSettings(current_loads=False)), n=20)  # the strip drag only
    assert np.all(np.isfinite(off))
    with pytest.raises(ParameterError, match="current_coefficients: allowed None or"):
        Simulator(case, WAVES, current_coefficients={"z_w": 1.0})


def test_the_case_files_estimate_sets_the_current_loads(files):
    cf = load_case(files[1])
    cc = current_coefficients(cf.case, "estimate")
    sim = Simulator(cf.case, WAVES, current_coefficients=cc)
    length = cf.case.body.hull.length
    f2, f3, f4 = (0.5 * RHO_SEA * length**p for p in (2, 3, 4))
    lift = sim._lift
    for got, want, what in ((lift.z4, f2 * cc.static.z_w, "Table 4 Z'_w"), (lift.zz4, f2 * cc.static.z_ww, "Z'_w|w|"),
                            (lift.zw, f2 * cc.derivatives.z_w, "Table 5 Z'_w"), (lift.mq, f4 * cc.derivatives.m_q,
                                                                                 "Table 5 M'_q"),
                            (lift.zq, f3 * cc.derivatives.z_q, "Table 5 Z'_q")):
        assert got == want, (what, got, want)
    est = _record(sim)
    rep = _record(Simulator(cf.case, WAVES, current_coefficients=current_coefficients(cf.case, "report")))
    assert np.abs(est - rep).max() > 1e-3, "the hull's own coefficients should change the run"


def test_scheme_a_default_is_unchanged_bit_for_bit():
    case = scheme_a()
    a = _record(Simulator(case, WAVES))
    b = _record(Simulator(case, WAVES, current_coefficients=current_coefficients(case, "report")))
    np.testing.assert_array_equal(a, b)


def test_studies_and_simulate_cli_pass_the_case_files_coefficients(files, capsys, tmp_path):
    none, est = files
    cf = load_case(est)
    spec = td.Spec(waves={"kind": "regular", "omega": 0.9, "amplitude": 0.3}, duration=6.0, dt=0.1, record_every=1,
                   current_speed=0.4, current_direction=2.0)
    study = Study(name="s", base={}, analyses=(spec,), case_file=str(est))
    got = td.compute(study, spec, 0, 1)
    ts = simulate(cf.case, WAVES, duration=6.0, dt=0.1, current_speed=0.4, current_direction=2.0,
                  current_coefficients=current_coefficients(cf.case, "estimate"))
    for k in ("pitch", "yaw", "tension"):
        np.testing.assert_array_equal(got[k][0], ts[k], err_msg=k)
    with pytest.raises(ParameterError, match="current.coefficients"):
        td.compute(Study(name="s", base={}, analyses=(spec,), case_file=str(none)), spec, 0, 1)
    args = ["simulate", "--duration", "40", "--dt", "0.1", "--current-speed", "0.4", "--stats-start", "1"]
    assert main([*args, "--case", str(none)]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert "current.coefficients: allowed " in err and "Got: None (current_speed 0.4 m/s" in err, err
    csv = tmp_path / "run.csv"
    assert main([*args, "--case", str(est), "--record-every", "1", "-o", str(csv), "--json", "--quiet"]) == 0
    json.loads(capsys.readouterr().out)
    direct = simulate(cf.case, WaveField(kind="regular", omega=0.4, amplitude=0.3048), duration=40.0, dt=0.1,
                      current_speed=0.4, current_coefficients=current_coefficients(cf.case, "estimate"))
    rows = csv.read_text().splitlines()
    col = rows[0].split(",").index("pitch")
    pitch = np.array([float(r.split(",")[col]) for r in rows[2:]])
    np.testing.assert_array_equal(pitch, direct["pitch"], err_msg="simulate --case: the pitch of the file's hull "
                                  "with its estimated coefficients")
