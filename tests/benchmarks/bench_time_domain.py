"""Time-domain model: stepping cost, real-time factor and integrator accuracy, measured side by side.

Run: ``python tests/benchmarks/bench_time_domain.py [--quick]``

1. Cost of ``Simulator.step`` (0.05 s communication step, 200-component P-M sea, 10 ft) for each
   model variant, against a do-nothing Python method call in the same loop: the ratio is the
   model's cost in units of the bare call overhead a host pays anyway.
2. A three-hour irregular sea (200 components, dt = 0.05 s, 216,000 steps) with the default
   settings: wall time and real-time factor.
3. Accuracy against the internal sub-step (reference: sub-step 0.0025 s), taut and elastic
   cables, as the largest error over 200 s relative to the motion's range.
4. The exponential integrator against scipy's ``solve_ivp`` (LSODA, stiff-capable, and RK45) on
   the same equations with a stiff elastic cable (EA = 1e8 N), both stepped per 0.05 s
   communication step as an FMU would: wall time and error against a tight LSODA reference.
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from moored_body import scheme_a
from moored_body.model.units import FT, KNOT
from moored_body.time_domain.simulator import Simulator, TimeDomainSettings, WaveField, ramp, simulate

CASE = scheme_a()
SEA = WaveField(kind="irregular", hs=10 * FT, n_components=200, seed=1)


class _Null:
    def step(self, dt, *, current_speed=0.0, current_direction=0.0, external_force=None):
        return None


def per_step(sim, n: int, dt: float = 0.05, **kw) -> float:
    sim.step(dt, **kw)
    t0 = time.perf_counter()
    for _ in range(n):
        sim.step(dt, **kw)
    return (time.perf_counter() - t0) / n


def bench_cost(n: int) -> None:
    print(f"1. step cost, dt = 0.05 s, {SEA.n_components}-component sea ({n} steps each)")
    null = per_step(_Null(), n)
    print(f"   {'do-nothing method call':38s} {null * 1e6:8.2f} us/step   1.0 x")
    variants = [
        ("linear damping, taut", TimeDomainSettings(damping="linear"), {}),
        ("quadratic drag, taut (default)", TimeDomainSettings(), {}),
        ("quadratic + orbital velocity", TimeDomainSettings(orbital_velocity=True), {}),
        ("quadratic + 1 kn current", TimeDomainSettings(), dict(current_speed=1 * KNOT, current_direction=math.pi)),
        ("quadratic, elastic EA=3e6 N", TimeDomainSettings(cable="elastic"), {}),
        ("quadratic, elastic EA=1e8 N", TimeDomainSettings(cable="elastic", axial_stiffness=1e8), {}),
    ]
    for name, st, kw in variants:
        sim = Simulator(CASE, SEA, st)
        c = per_step(sim, n, **kw)
        sub = max(1, math.ceil(0.05 / sim._max_step - 1e-9))
        print(f"   {name:38s} {c * 1e6:8.2f} us/step {c / null:6.1f} x   ({sub} sub-steps, "
              f"{0.05 / c:7.0f} x real time)")


def bench_three_hours() -> None:
    sim = Simulator(CASE, SEA, TimeDomainSettings())
    n = int(3 * 3600 / 0.05)
    t0 = time.perf_counter()
    for _ in range(n):
        sim.step(0.05)
    wall = time.perf_counter() - t0
    print(f"2. three-hour sea, default settings: {n} steps in {wall:.2f} s, {3 * 3600 / wall:.0f} x real time "
          f"({wall / n * 1e6:.1f} us/step)")


def bench_accuracy() -> None:
    print("3. accuracy vs internal sub-step (max error / range over 200 s; reference sub-step 0.0025 s)")
    cases = [("taut, quadratic", dict()), ("elastic EA=3e6", dict(cable="elastic")),
             ("elastic EA=1e8", dict(cable="elastic", axial_stiffness=1e8))]
    for name, kw in cases:
        ref = simulate(CASE, SEA, TimeDomainSettings(max_step=0.0025, **kw), duration=200.0, dt=0.1)
        row = []
        for ms in (0.1, 0.05, 0.025):
            ts = simulate(CASE, SEA, TimeDomainSettings(max_step=ms, **kw), duration=200.0, dt=0.1)
            sim = Simulator(CASE, SEA, TimeDomainSettings(max_step=ms, **kw))
            err = max(np.max(np.abs(ts[k] - ref[k])) / np.ptp(ref[k]) for k in ("surge", "pitch", "tension"))
            row.append(f"max_step {ms:5.3f} (h={min(ms, sim._max_step):.4f}): {err:.1e}")
        print(f"   {name:16s} " + "; ".join(row))


def _rhs(sim: Simulator):
    """The Simulator's equations as ``y' = f(t, y)`` for solve_ivp (same forces, same matrices)."""
    ia = sim._active
    k = sim._k_grav + sim._kc
    kaa, baa = k[np.ix_(ia, ia)], sim._b[np.ix_(ia, ia)]
    n = ia.size
    idx = np.concatenate([ia, 5 + ia])

    def f(t, ya):
        y = np.zeros(10)
        y[idx] = ya
        z = sim._wave_z(t)
        rr = ramp(t, sim._ramp_t)
        force = sim._force(y, z, rr, 1 if sim._cable.stretch(y) > 0 else 0)[0] + (sim._fk @ z).real * rr
        if sim._cable.stretch(y) <= 0:
            force = force - sim._kc @ y  # slack: the linear part below must not hold the cable
        acc = sim._minv @ (force[ia] - kaa @ y[ia] - baa @ y[5 + ia])
        return np.concatenate([ya[n:], acc])

    return f, idx


def bench_vs_solve_ivp(duration: float) -> None:
    print(f"4. stiff elastic cable (EA = 1e8 N), {duration:.0f} s, stepped per 0.05 s; error vs LSODA rtol 1e-10")
    st = TimeDomainSettings(cable="elastic", axial_stiffness=1e8)
    sim = Simulator(CASE, SEA, st)
    f, idx = _rhs(sim)
    n = int(round(duration / 0.05))

    def run_ivp(method, rtol, atol):
        y = np.zeros(idx.size)
        out = [y.copy()]
        t0 = time.perf_counter()
        nfev = 0
        for i in range(n):
            r = solve_ivp(f, (i * 0.05, (i + 1) * 0.05), y, method=method, rtol=rtol, atol=atol)
            y = r.y[:, -1]
            nfev += r.nfev
            out.append(y.copy())
        return np.array(out), time.perf_counter() - t0, nfev

    ref, t_ref, _ = run_ivp("LSODA", 1e-10, 1e-13)
    own = [np.zeros(10)[idx]]
    t0 = time.perf_counter()
    for _ in range(n):
        sim.step(0.05)
        own.append(sim._y[idx].copy())
    t_own = time.perf_counter() - t0
    own = np.array(own)
    scale = np.ptp(ref, axis=0)
    scale[scale == 0] = 1.0
    cols = [0, 2]  # surge, pitch

    def err(x):
        return float(np.max(np.abs(x[:, cols] - ref[:, cols]) / scale[cols]))

    print(f"   {'exponential (this model)':28s} {t_own:7.2f} s  error {err(own):.1e}")
    for method, rtol in (("LSODA", 1e-6), ("RK45", 1e-6)):
        x, t, nfev = run_ivp(method, rtol, 1e-9)
        print(f"   {method + ' rtol ' + format(rtol, '.0e'):28s} {t:7.2f} s  error {err(x):.1e}  "
              f"({nfev / n:.0f} evaluations per step)   time ratio {t / t_own:.1f} x")
    print(f"   (reference LSODA rtol 1e-10: {t_ref:.2f} s)")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer steps")
    args = ap.parse_args()
    bench_cost(2000 if args.quick else 20000)
    bench_three_hours()
    bench_accuracy()
    bench_vs_solve_ivp(20.0 if args.quick else 60.0)


if __name__ == "__main__":
    main()
