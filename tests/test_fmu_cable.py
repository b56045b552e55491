"""settings.cable = external in OSP libcosim: the body FMU moored by a second FMU, the elastic cable (model_cable.c).

At the default EA = 3e6 N the cable's axial frequency is about 14 rad/s, so explicit coupling at h = 0.05 s
(omega_c h = 0.7) diverges without the stiffness input; with cable.stiffness connected the body treats the line
implicitly over the step and the coupling is stable, and the difference to the built-in elastic cable shrinks as
the communication step halves.  libcosim 0.10 ignores FMI 2 Enumeration variables, so the body FMUs of this test
are variants built with settings.cable = external / elastic as start values (build_model_fmu(start_values=...)).
"""

from __future__ import annotations

import numpy as np
import pytest
from fmu_fixtures import STUB, needs_model
from moored_body.fmu import build, cosim
from moored_body.fmu import compile as cc

pytest.importorskip("libcosimpy")
pytestmark = [needs_model, pytest.mark.slow]

OBSERVE = ["motion.surge", "motion.heave", "motion.pitch", "cable.tension"]
#: a regular head sea of 1.5 ft amplitude at 0.6 rad/s: the cable works but stays taut
WAVES = {"waves.amplitude": 1.5 * 0.3048, "waves.omega": 0.6}


@pytest.fixture(scope="module")
def fmus(tmp_path_factory):
    d = tmp_path_factory.mktemp("cable_fmus")
    host = [cc.HOST]
    ext = build.build_model_fmu("body", 2, d, platforms=host, filename="BodyExternal.fmu", allow_stub=STUB,
                                start_values={"settings.cable": "external", **WAVES})
    ela = build.build_model_fmu("body", 2, d, platforms=host, filename="BodyElastic.fmu", allow_stub=STUB,
                                start_values={"settings.cable": "elastic", **WAVES})
    cable = build.build_model_fmu("cable", 2, d, platforms=host)
    return ext, ela, cable


def _coupled(ext, cable, h: float, duration: float, stiffness: bool) -> cosim.CosimResult:
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimSlave import CosimLocalSlave
    cosim._lib()
    ex = CosimExecution.from_step_size(step_size=int(round(h * cosim.NANO)))
    b = ex.add_local_slave(CosimLocalSlave(fmu_path=str(ext), instance_name="body"))
    c = ex.add_local_slave(CosimLocalSlave(fmu_path=str(cable), instance_name="cable"))
    bv = {v.name.decode(): v.reference for v in ex.slave_variables(b)}
    cv = {v.name.decode(): v.reference for v in ex.slave_variables(c)}
    for ax in "xyz":
        ex.connect_real_variables(b, bv[f"attachment.position.{ax}"], c, cv[f"attachment.position.{ax}"])
        ex.connect_real_variables(b, bv[f"attachment.velocity.{ax}"], c, cv[f"attachment.velocity.{ax}"])
        ex.connect_real_variables(c, cv[f"cable.force.{ax}"], b, bv[f"cable.force.{ax}"])
    if stiffness:
        ex.connect_real_variables(c, cv["cable.stiffness"], b, bv["cable.stiffness"])
    return cosim.run_execution(ex, duration, h, {"body": OBSERVE})


def test_explicit_coupling_needs_the_stiffness_input_at_h_005(fmus):
    ext, ela, cable = fmus
    with_k = _coupled(ext, cable, 0.05, 60.0, stiffness=True)
    without = _coupled(ext, cable, 0.05, 60.0, stiffness=False)
    builtin = cosim.run_fmu(ela, 60.0, 0.05, OBSERVE)
    assert with_k.completed and builtin.completed, with_k.error + builtin.error
    ref = np.max(np.abs(builtin.values["body"]["motion.heave"]))
    heave_k = np.max(np.abs(with_k.values["body"]["motion.heave"]))
    assert heave_k < 2.0 * ref, f"with the stiffness input: max heave {heave_k:.3g} m vs built-in {ref:.3g} m"
    # without it the heave oscillation of the cable mode grows until the cable goes slack (or the run fails)
    if without.completed:
        heave = np.abs(without.values["body"]["motion.heave"])
        n = heave.size
        assert heave[-n // 4:].max() > 20.0 * ref, f"no divergence without the stiffness: {heave.max():.3g} m"


def test_difference_to_the_builtin_elastic_cable_shrinks_as_h_halves(fmus):
    ext, ela, cable = fmus
    diffs = []
    for h in (0.05, 0.025, 0.0125):
        coupled = _coupled(ext, cable, h, 40.0, stiffness=True)
        builtin = cosim.run_fmu(ela, 40.0, h, OBSERVE)
        assert coupled.completed and builtin.completed
        d = {k: np.max(np.abs(coupled.values["body"][k] - builtin.values["body"][k])) /
             max(np.ptp(builtin.values["body"][k]), 1e-12) for k in ("motion.surge", "motion.pitch", "cable.tension")}
        diffs.append(d)
    for k in diffs[0]:
        seq = [d[k] for d in diffs]
        assert seq[1] < seq[0] and seq[2] < seq[1], f"{k}: relative differences {seq} do not shrink as h halves"
