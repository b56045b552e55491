"""Benchmark: vectorised RAOs against point-by-point, and the report's whole figure set.

Run: ``python tests/benchmarks/bench_frequency_domain.py``.  Prints figures and ratios measured
side by side in one run (single process; numpy may use its own threads for nothing here: all
operations are element-wise).
"""

from __future__ import annotations

import itertools
import math
import time

import numpy as np

from moored_body import frequency_domain, rao, scheme_a
from moored_body.frequency.seaway import CDA_ENVELOPE, significant
from moored_body.model.units import FT, LBF


def study_cases(n_side: int = 10):
    base = scheme_a()
    grid = itertools.product(np.linspace(120, 400, n_side), np.linspace(10, 100, n_side),
                             np.linspace(20, 120, n_side), np.linspace(0, math.pi, n_side))
    return [base.replace(depth=d * FT, cable_length=hb * FT, static_tension=t * LBF, heading=b)
            for d, hb, t, b in grid]


def figure_set() -> int:
    """All curves of Figures 3-19 (RAOs) and 21-32 (seaway envelopes); returns the number of curves."""
    lam = np.linspace(200, 2000, 181) * FT
    hs = np.linspace(1, 40, 40) * FT
    n = 0
    head, beam = math.pi, math.pi / 2
    # Figure 3: pitch for several C_D A
    cases = [scheme_a()] * 4
    rao(cases, wavelength=lam, cda=np.array([0.2, 0.5, 1.0, 2.0]) * FT)
    n += 4
    fams = {
        "depth": [dict(depth=d * FT, cable_length=(d - 100) * FT) for d in (120, 200, 400)],
        "cable": [dict(depth=120 * FT, cable_length=c * FT) for c in (10, 20, 50)],
        "tension": [dict(static_tension=t * LBF) for t in (20, 60, 120)],
    }
    for fam in fams.values():
        cs = [scheme_a(heading=h, **kw) for kw in fam for h in (head, beam)]
        rao(cs, wavelength=lam, cda=1.0 * FT)  # Figures 6-19 (surge from the same solve, undamped)
        n += 5 * len(fam)
        if fam is not fams["tension"]:
            significant(cs, hs, cda=np.array(CDA_ENVELOPE))  # Figures 21-31
            n += 5 * len(fam)
    # Figure 32: heading at h_1/3 = 25 ft
    significant([scheme_a(heading=math.radians(b)) for b in range(0, 181, 10)], np.array([25.0]) * FT,
                cda=np.array(CDA_ENVELOPE))
    return n + 5


def main() -> None:
    cases = study_cases()
    omega = np.linspace(0.25, 1.4, 100)
    n_pts = len(cases) * omega.size
    print(f"cases {len(cases)} x frequencies {omega.size} = {n_pts:,} points, C_D A = 1 ft, damping iterated")
    rao(cases[:50], omega=omega)  # warm-up
    for method in ("auto", "iterate"):
        t0 = time.perf_counter()
        r = rao(cases, omega=omega, method=method)
        dt = time.perf_counter() - t0
        print(f"  vectorised ({method:7s}): {dt:6.2f} s  {n_pts / dt:12,.0f} points/s  "
              f"converged {r.converged.mean():.4f}  max iterations {r.iterations.max()}")
        if method == "iterate":
            t_vec = dt
    # point by point: the same solver called one case and one frequency at a time
    sample = [(c, w) for c in cases[::1000] for w in omega[::5]]
    t0 = time.perf_counter()
    for c, w in sample:
        rao(c, omega=np.array([w]), method="iterate")
    t_pp = (time.perf_counter() - t0) / len(sample)
    print(f"  point by point (sample of {len(sample)}): {t_pp * 1e3:.3f} ms/point  {1 / t_pp:10,.0f} points/s")
    print(f"  ratio vectorised / point-by-point: {t_pp * n_pts / t_vec:,.0f}x")
    for bp in (6000, 24000, 96000):
        frequency_domain.BLOCK_POINTS = bp
        t0 = time.perf_counter()
        rao(cases[:3000], omega=omega)
        print(f"  block {bp:6d} points: {3000 * omega.size / (time.perf_counter() - t0):12,.0f} points/s")
    frequency_domain.BLOCK_POINTS = 24000
    figure_set()
    t0 = time.perf_counter()
    curves = figure_set()
    print(f"report figure set (Figures 3-19 RAOs, 21-32 seaway envelopes, {curves} curves): "
          f"{time.perf_counter() - t0:.3f} s (target < 2 s)")


if __name__ == "__main__":
    main()
