"""Benchmarks of the study engine, measured side by side in one run.

1. A 10^4-case RAO study: computing it against writing its archive and reading it back
   (with and without compression).  Claim: the archive costs a small fraction of the compute.
2. A time-domain study of 8 runs on 2 local worker processes against 1 (both through the same
   process-pool executor).  Claim: at least 1.7x faster on 2 workers (needs 2 free cores).

Run: ``python tests/benchmarks/bench_study.py [--quick]``.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np

from moored_body.model.units import DEG, FT, LBF
from moored_body.studies import archive as arc
from moored_body.studies import definition as S
from moored_body.studies import runner as ex


def rao_study(scale: int = 1) -> S.Study:
    """25 cable lengths x 20 tensions x 20 headings = 10^4 cases (scale 1), 116 frequencies."""
    return S.Study(name="rao10k", batch_size=500, axes=(
        S.SweepAxis(name="cable_length", values=tuple(np.linspace(10, 80, 25 // scale) * FT)),
        S.SweepAxis(name="static_tension", values=tuple(np.linspace(20, 120, 20 // scale) * LBF)),
        S.SweepAxis(name="heading", values=tuple(np.linspace(0, 180, 20) * DEG))),
        analyses=(S.RAOAnalysis(values=tuple(np.linspace(0.25, 1.4, 116)), cda=(FT,)),))


def bench_archive(scale: int) -> None:
    st = rao_study(scale)
    t0 = time.perf_counter()
    res = ex.run(st)
    t_compute = time.perf_counter() - t0
    print(f"RAO study: {st.n_cases} cases x 116 frequencies, computed in {t_compute:.2f} s (serial)")
    with tempfile.TemporaryDirectory() as d:
        for compression in ("auto", "none", "gzip", "lzf"):
            p = os.path.join(d, f"a-{compression}.h5")
            t0 = time.perf_counter()
            arc.write(p, [res], compression=compression, append=False)
            t_write = time.perf_counter() - t0
            t0 = time.perf_counter()
            back = arc.load(p, st.name)
            t_read = time.perf_counter() - t0
            assert arc.compare(back, res) == []
            size = os.path.getsize(p) / 1e6
            print(f"  archive, compression {compression:<4}: write {t_write:.2f} s "
                  f"(incl. fsync), read {t_read:.2f} s, {size:.1f} MB; "
                  f"(write + read) / compute = {(t_write + t_read) / t_compute:.3f}")


def td_study(duration: float) -> S.Study:
    return S.Study(name="td8", axes=(S.SweepAxis(name="heading", values=tuple(np.linspace(90, 180, 8) * DEG)),),
                   analyses=(S.TimeDomainAnalysis(duration=duration, dt=0.05, record_every=20,
                                                  waves={"kind": "irregular", "hs": 10 * FT, "n_components": 100}),))


def bench_workers(duration: float, repeats: int = 3) -> None:
    """1 and 2 workers alternately, ``repeats`` times each; the best of each is compared
    (the machine may be shared: the minimum is the least disturbed measurement)."""
    st = td_study(duration)
    times: dict[int, list[float]] = {1: [], 2: []}
    results = {}
    pools = {w: ex.make_executor(kind="processes", workers=w) for w in (1, 2)}  # started, warm
    try:
        for w in (1, 2):  # warm-up: imports in the workers
            ex.run(td_study(5.0), executor=pools[w])
        for _ in range(repeats):
            for w in (1, 2):
                t0 = time.perf_counter()
                results[w] = ex.run(st, executor=pools[w])
                times[w].append(time.perf_counter() - t0)
    finally:
        for p in pools.values():
            p.close()
    same = arc.compare(results[1], results[2]) == []
    best = {w: min(t) for w, t in times.items()}
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"time-domain study: 8 runs of {duration:g} s (dt 0.05 s), {os.cpu_count()} cores, load {load:.1f}")
    print("  1 worker: " + ", ".join(f"{t:.2f}" for t in times[1]) + " s; 2 workers: "
          + ", ".join(f"{t:.2f}" for t in times[2]) + " s")
    print(f"  best 1 worker {best[1]:.2f} s, best 2 workers {best[2]:.2f} s: speed-up {best[1] / best[2]:.2f}x "
          f"(claim >= 1.7x); results identical: {same}")


if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--quick", action="store_true", help="smaller sizes (smoke test)")
    a = p.parse_args()
    bench_archive(5 if a.quick else 1)
    bench_workers(100.0 if a.quick else 1500.0)
