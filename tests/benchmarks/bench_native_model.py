"""The native time-domain model against the Python ``Simulator``: cost per step, measured side by side.

Run: ``python tests/benchmarks/bench_native_model.py [--quick]``

The issue's case: a 3 h Pierson-Moskowitz sea (10 ft, 200 components), quadratic drag, taut cable, 0.05 s
communication steps.  The C model runs the whole 3 h in a C host (fmu/native/tests/bench_host.c, compiled
here with zig cc -O2, no Python in the process); the Python ``Simulator`` runs a part of it (the
per-step cost is steady) in the same run; the ratio of the per-step costs is printed (target >= 10).
Costs are process CPU time per step (``time.process_time`` and C ``clock``), so that a machine shared with
other jobs inflates both alike; the C host's wall time per step is printed too.
Also the elastic cable and linear damping variants, and the same through ctypes (the Python-side overhead a
caller pays per call).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests"))

import native_sim_driver as nd  # noqa: E402

from moored_body import Simulator, TimeDomainSettings, WaveField, scheme_a  # noqa: E402
from moored_body.model.units import FT  # noqa: E402

NATIVE = ROOT / "fmu" / "native"


def build_host() -> Path:
    out = Path(nd.build_library()).with_name("bench_host")
    srcs = [str(NATIVE / s) for s in nd.SOURCES] + [str(NATIVE / "tests" / "bench_host.c")]
    cmd = [sys.executable, "-m", "ziglang", "cc", "-O2", "-std=c11", "-Wall", "-Wextra", "-Werror",
           "-ffp-contract=off", "-I", str(NATIVE), *srcs, "-lm", "-o", str(out)]
    subprocess.run(cmd, check=True)
    return out


def python_per_step(settings: TimeDomainSettings, n: int, dt: float = 0.05) -> float:
    sim = Simulator(scheme_a(), WaveField(kind="irregular", hs=10 * FT, n_components=200), settings)
    for _ in range(100):
        sim.step(dt)
    t = time.process_time()
    for _ in range(n):
        sim.step(dt)
    return (time.process_time() - t) / n


def native_per_step(host: Path, duration: float, cable: int, damping: int) -> tuple[float, float, float]:
    """CPU and wall time per step (s) and set-up wall time (s) of the C host."""
    r = subprocess.run([str(host), str(duration), "0.05", str(10 * FT), "200", str(cable), str(damping)],
                       capture_output=True, text=True, check=True)
    f = r.stdout.split()
    return (float(f[f.index("cpu_step_us") + 1]) * 1e-6, float(f[f.index("step_us") + 1]) * 1e-6,
            float(f[f.index("setup_s") + 1]))


def ctypes_per_step(settings: TimeDomainSettings, n: int) -> float:
    lib = nd.Lib()
    sim = nd.NativeSim(lib, scheme_a(), WaveField(kind="irregular", hs=10 * FT, n_components=200), settings)
    t = time.process_time()
    for _ in range(n):
        sim.step(0.05)
    return (time.process_time() - t) / n


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    host = build_host()
    n_py = 2000 if args.quick else 20000
    duration = 600.0 if args.quick else 3 * 3600.0
    print(f"{'variant (CPU us per step)':34s} {'python':>9s} {'C host':>9s} {'ratio':>7s} {'C wall':>9s} "
          f"{'ctypes':>9s} {'C set-up s':>10s}")
    for name, st, cable, damping in (("quadratic drag, taut (issue case)", TimeDomainSettings(), 0, 1),
                                     ("linear damping, taut", TimeDomainSettings(damping="linear"), 0, 0),
                                     ("quadratic drag, elastic", TimeDomainSettings(cable="elastic"), 1, 1)):
        py = python_per_step(st, n_py)
        c, wall, setup = native_per_step(host, duration, cable, damping)
        ct = ctypes_per_step(st, n_py)
        print(f"{name:34s} {py * 1e6:9.2f} {c * 1e6:9.3f} {py / c:7.1f} {wall * 1e6:9.3f} {ct * 1e6:9.2f} "
              f"{setup:10.4f}")
    print(f"(C host: {duration:g} s of sea = {duration / 0.05:.0f} steps; Python: {n_py} steps of the same case)")


if __name__ == "__main__":
    main()
