"""Dry runs of huge studies (issue 12): validating a study file, its memory estimate and its run-time estimate,
for 10^4 to 9 x 10^6 cases, measured side by side in one run.

Studies above ``CACHE_MAX_CASES`` (10^5) are validated on a sample (every axis value, the grid's corners), not
case by case, so the dry run's time does not grow with the case count beyond that.  Claim: a 9 x 10^6-case dry
run answers within 3x the time of a 10^5-case one (printed; before issue 12 it was still validating after a
minute).

Run: ``python tests/benchmarks/bench_study_dry_run.py``.
"""

from __future__ import annotations

import time

from moored_body.studies import definition as S
from moored_body.studies import runner as ex


def text(n_zg: int, n_heading: int, n_cd: int) -> str:
    return (f'name = "big"\n[[axes]]\nname = "zg"\nstart = -0.07\nstop = -0.05\nnum = {n_zg}\n'
            f'[[axes]]\nname = "heading"\nstart = 0.0\nstop = 3.0\nnum = {n_heading}\n'
            f'[[axes]]\nname = "drag_coefficient"\nstart = 0.5\nstop = 1.2\nnum = {n_cd}\n[analyses.rao]\n')


def main() -> None:
    rows = []
    for shape in ((100, 10, 10), (100, 100, 10), (100, 100, 100), (300, 300, 100)):
        t0 = time.perf_counter()
        st = S.loads(text(*shape))
        t_load = time.perf_counter() - t0
        t0 = time.perf_counter()
        need, _ = ex.memory_estimate(st)
        t_mem = time.perf_counter() - t0
        t0 = time.perf_counter()
        serial = ex.estimate(st)
        t_est = time.perf_counter() - t0
        rows.append((st.n_cases, t_load, t_mem, t_est, need, serial))
    print(f"{'cases':>9} {'validate [s]':>13} {'memory est. [s]':>16} {'time est. [s]':>14} {'memory':>10} "
          f"{'serial run':>11}")
    for n, a, b, c, need, serial in rows:
        print(f"{n:>9} {a:>13.3f} {b:>16.5f} {c:>14.3f} {need / 2**30:>7.2f} GiB {serial / 60:>7.1f} min")
    base = rows[1][1] + rows[1][3]
    big = rows[-1][1] + rows[-1][3]
    print(f"dry run of {rows[-1][0]} cases / {rows[1][0]} cases: {big / base:.2f}x (claim <= 3)")


if __name__ == "__main__":
    main()
