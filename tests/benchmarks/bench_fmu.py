"""Benchmark: a three-hour irregular sea through the FMU in fmpy, against a do-nothing FMU.

The issue's case: Pierson-Moskowitz sea (200 components, h_1/3 = 10 ft), 0.05 s communication
step, three hours (216 000 steps), run through fmpy's FMI 2.0 API, reading every Real output
after every step.  Measured side by side in one run:

* the body FMU (``MooredBody.fmu``),
* a do-nothing pythonfmu FMU with the same number of inputs and Real outputs, stepped and read
  the same way (the floor set by fmpy + pythonfmu + the Python call per step),
* the library alone (``Simulator.step`` + ``outputs``, no FMI), which splits the body FMU's
  time into the model's own cost and the FMI overhead.

Run: ``python tests/benchmarks/bench_fmu.py [--hours 3]``.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import textwrap
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from moored_body.fmu import build_fmu

from moored_body import scheme_a
from moored_body.time_domain.simulator import Simulator, TimeDomainSettings, WaveField

N_IN, N_OUT = 7, 14

NULL_SLAVE = textwrap.dedent(f'''
    from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability
    from pythonfmu.variables import Real


    class NullBench(Fmi2Slave):
        """Does nothing: {N_IN} inputs, {N_OUT} Real outputs."""

        def __init__(self, **kwargs):
            super().__init__(**kwargs)
            for i in range({N_IN}):
                setattr(self, f"u{{i}}", 0.0)
                self.register_variable(Real(f"u{{i}}", causality=Fmi2Causality.input,
                                            variability=Fmi2Variability.continuous))
            for i in range({N_OUT}):
                setattr(self, f"y{{i}}", float(i))
                self.register_variable(Real(f"y{{i}}", causality=Fmi2Causality.output,
                                            variability=Fmi2Variability.continuous))

        def do_step(self, current_time, step_size):
            return True
''')


def build_null(dest: Path) -> Path:
    from pythonfmu.builder import FmuBuilder
    src = dest / "src" / "moored_body_bench_null.py"
    src.parent.mkdir(parents=True)
    src.write_text(NULL_SLAVE)
    saved = list(sys.path)
    try:
        return FmuBuilder.build_FMU(src, dest=dest)
    finally:
        sys.path[:] = saved


def run_fmu(path: Path, n: int, dt: float, strings: dict[str, str] | None = None) -> float:
    """Wall time (s) of ``n`` steps of ``dt`` with all Real outputs read after each step."""
    md = read_model_description(str(path))
    d = extract(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=d, modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="bench")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    out = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Real"]
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    for name, value in (strings or {}).items():
        fmu.setString([vr[name]], [value])
    fmu.exitInitializationMode()
    t = 0.0
    t0 = time.perf_counter()
    for _ in range(n):
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=dt)
        fmu.getReal(out)
        t += dt
    wall = time.perf_counter() - t0
    fmu.terminate()
    fmu.freeInstance()
    return wall


def run_library(n: int, dt: float) -> float:
    sim = Simulator(scheme_a(), WaveField(kind="irregular", n_components=200), TimeDomainSettings())
    t0 = time.perf_counter()
    for _ in range(n):
        sim.step(dt)
        sim.outputs()
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--hours", type=float, default=3.0, help="simulated duration [h] (default 3)")
    ap.add_argument("--dt", type=float, default=0.05, help="communication step [s] (default 0.05)")
    args = ap.parse_args()
    sim_time = args.hours * 3600.0
    n = int(round(sim_time / args.dt))
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        body = build_fmu(tmp / "body")
        null = build_null(tmp / "null")
        rows = [
            ("body FMU (fmpy)", run_fmu(body, n, args.dt, {"waves.kind": "irregular"})),
            ("do-nothing FMU (fmpy)", run_fmu(null, n, args.dt)),
            ("library, no FMI", run_library(n, args.dt)),
        ]
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"{args.hours:g} h irregular sea (200 components), dt = {args.dt:g} s: {n} steps, "
          f"all Real outputs read every step; {os.cpu_count()} cores, load average {load}")
    print(f"{'run':24s} {'wall [s]':>9s} {'us/step':>9s} {'x real time':>12s}")
    for name, wall in rows:
        print(f"{name:24s} {wall:9.2f} {wall / n * 1e6:9.1f} {sim_time / wall:12.0f}")
    body_wall, null_wall, lib_wall = (w for _, w in rows)
    print(f"body FMU / do-nothing FMU: {body_wall / null_wall:.2f}")
    print(f"body FMU / library:        {body_wall / lib_wall:.2f}  "
          f"(FMI overhead {(body_wall - lib_wall) / n * 1e6:.1f} us/step)")
    print(f"target 1000x real time: {'met' if sim_time / body_wall >= 1000 else 'NOT met'}")


if __name__ == "__main__":
    main()
