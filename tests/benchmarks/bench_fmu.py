"""Benchmark: the native FMU against the Python Simulator, and its per-step cost through fmpy.

The issue's case: Pierson-Moskowitz sea (200 components, h_1/3 = 10 ft), quadratic drag, taut cable, 0.05 s
communication steps, three hours (216 000 steps).  Measured side by side in one run:

1. the C host (fmu/examples/c_host.c, compiled with zig cc, no Python in the process) stepping
   ``binaries/linux64/MooredBody.so`` through FMI 2.0 (step loop timed inside the host), against the Python
   ``Simulator`` on the same case (``step`` only): the ratio is the speed-up (target >= 10x);
2. per-step cost through fmpy's ``FMU2Slave`` (doStep + getReal of every Real output): the body FMU against a
   do-nothing native FMU (model_null.c) with the same number of outputs read, i.e. what fmpy + the FMI layer
   cost per step and what the model adds.

Run: ``python tests/benchmarks/bench_fmu.py [--hours 3] [--fmpy-steps 20000]``.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from moored_body.fmu import build
from moored_body.fmu import compile as cc

from moored_body import Simulator, TimeDomainSettings, WaveField, scheme_a

REPO = Path(__file__).resolve().parents[2]
WAVES = {"kind": "irregular", "hs": 10 * 0.3048, "n_components": 200}


def python_simulator(steps: int, dt: float) -> float:
    sim = Simulator(scheme_a(), WaveField(**WAVES), TimeDomainSettings(damping="quadratic", cable="taut"))
    t0 = time.perf_counter()
    for _ in range(steps):
        sim.step(dt)
    return time.perf_counter() - t0


def c_host_run(host: Path, lib: Path, md, steps: int, dt: float) -> float:
    vr = {v.name: v.valueReference for v in md.modelVariables}
    out = subprocess.run([str(host), str(lib), md.guid, str(steps), str(dt), "-i", f"{vr['waves.kind']}=2",
                          "-r", f"{vr['waves.hs']}={WAVES['hs']!r}", "-i", f"{vr['waves.n_components']}=200",
                          "-i", f"{vr['settings.damping']}=1", "-i", f"{vr['settings.cable']}=0"],
                         capture_output=True, text=True, check=True, env={"PATH": "/usr/bin:/bin"})
    return float(dict(line.split(" ", 1) for line in out.stdout.splitlines())["step_seconds"])


def fmpy_per_step(fmu: Path, steps: int, dt: float, n_read: int, params: dict[str, int | float]) -> float:
    md = read_model_description(str(fmu))
    d = extract(str(fmu))
    f = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="b")
    f.instantiate()
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    vr = {v.name: v for v in md.modelVariables}
    for name, value in params.items():
        (f.setInteger if isinstance(value, int) else f.setReal)([vr[name].valueReference], [value])
    f.exitInitializationMode()
    outs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    outs = (outs * n_read)[:n_read]
    t, t0 = 0.0, time.perf_counter()
    for _ in range(steps):
        f.doStep(currentCommunicationPoint=t, communicationStepSize=dt)
        f.getReal(outs)
        t += dt
    elapsed = time.perf_counter() - t0
    f.terminate()
    f.freeInstance()
    return elapsed / steps


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hours", type=float, default=3.0, help="simulated time of the C host / Simulator runs [h]")
    ap.add_argument("--python-hours", type=float, default=None,
                    help="simulated time of the Python run (default: the same; the ratio is per step)")
    ap.add_argument("--fmpy-steps", type=int, default=20000, help="steps of the fmpy per-step measurement")
    args = ap.parse_args()
    dt = 0.05
    steps = int(round(args.hours * 3600 / dt))
    py_steps = int(round((args.python_hours or args.hours) * 3600 / dt))
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        t0 = time.perf_counter()
        fmu = build.build_model_fmu("body", 2, tmp, platforms=[cc.HOST])
        null = build.build_model_fmu("null", 2, tmp, platforms=[cc.HOST])
        host = build.build_c_program(REPO / "fmu" / "examples" / "c_host.c", tmp, name="c_host")
        print(f"build (cached unless the sources changed): {time.perf_counter() - t0:.1f} s")
        md = read_model_description(str(fmu))
        lib = Path(extract(str(fmu))) / "binaries" / "linux64" / "MooredBody.so"
        c_s = c_host_run(host, lib, md, steps, dt)
        py_s = python_simulator(py_steps, dt)
        c_per, py_per = c_s / steps, py_s / py_steps
        print(f"3 h P-M sea, 200 components, quadratic drag, taut, {dt} s steps ({steps} steps):")
        print(f"  C host (native FMU, FMI 2): {c_s:8.2f} s  {c_per * 1e6:7.2f} us/step  "
              f"{steps * dt / c_s:9.0f} x real time")
        print(f"  Python Simulator:           {py_s:8.2f} s  {py_per * 1e6:7.2f} us/step  "
              f"{py_steps * dt / py_s:9.0f} x real time  ({py_steps} steps)")
        print(f"  ratio Python / C: {py_per / c_per:.1f} x (target >= 10)")
        n_read = sum(1 for v in md.modelVariables if v.causality == "output" and v.type == "Real")
        body = fmpy_per_step(fmu, args.fmpy_steps, dt, n_read, {"waves.kind": 2, "waves.hs": WAVES["hs"],
                                                                "waves.n_components": 200,
                                                                "settings.damping": 1})
        nothing = fmpy_per_step(null, args.fmpy_steps, dt, n_read, {})
        print(f"through fmpy FMU2Slave (doStep + getReal of {n_read} outputs), {args.fmpy_steps} steps:")
        print(f"  body FMU       {body * 1e6:7.2f} us/step")
        print(f"  do-nothing FMU {nothing * 1e6:7.2f} us/step  (fmpy + FMI layer floor)")
        print(f"  body / do-nothing: {body / nothing:.2f}; model share {max(body - nothing, 0) * 1e6:.2f} us/step")


if __name__ == "__main__":
    sys.exit(main())
