"""Critical-speed search: batched companion eigenvalues against a per-speed numpy.roots loop.

Run as ``python tests/benchmarks/bench_stability.py``; prints both timings and their ratio, and
checks that the two margins agree on the grid.
"""

from __future__ import annotations

import time

import numpy as np

from moored_body import scheme_a
from moored_body.current import stability as S
from moored_body.model.units import KNOT


def loop_margin(case, u):
    out = np.empty(u.shape)
    for i, ui in enumerate(u):
        p, _ = S.strip_zero_roots(S.horizontal_cubic(case, ui))
        out[i] = np.max(np.roots(p).real)
    return out


def main() -> None:
    case = scheme_a()
    u = S.speed_from_grid(np.linspace(S.T_MIN, 1.0, S.N_SPEED_GRID))
    vec = S.horizontal_margin(case, {})
    reps = 5
    t0 = time.perf_counter()
    for _ in range(reps):
        a = vec(u)
    t1 = time.perf_counter()
    for _ in range(reps):
        b = loop_margin(case, u)
    t2 = time.perf_counter()
    np.testing.assert_allclose(a, b, rtol=1e-9, atol=1e-12, equal_nan=False,
                               err_msg="horizontal margin: batched eigenvalues against the numpy.roots loop")
    tv, tl = (t1 - t0) / reps, (t2 - t1) / reps
    print(f"horizontal margin on {u.size} speeds: batched {tv * 1e3:.2f} ms, loop {tl * 1e3:.2f} ms, "
          f"ratio {tl / tv:.1f}x")
    t0 = time.perf_counter()
    crit = S.horizontal_critical_speed(case)
    vc = S.vertical_critical_speeds(case)
    t1 = time.perf_counter()
    print(f"critical speeds (horizontal, vertical quartic, Eq. 16) {crit / KNOT:.4f}, {vc[0] / KNOT:.4f}, "
          f"{vc[1] / KNOT:.4f} knot in {(t1 - t0) * 1e3:.1f} ms")


if __name__ == "__main__":
    main()
