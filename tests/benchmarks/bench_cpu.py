"""Process CPU time against wall time of the frequency-domain solver (issue 12), before and after, side by side.

"before": the excitation's strip-integral product with OpenBLAS's own threads (the limit of
``moored_body.model.numerics.single_threaded_blas`` switched off in this process); "after": as shipped,
one BLAS thread around that product.  Each variant runs the CLI-sized problem (one case, 91
wavelengths, ``rao``) and a serial-study-sized one (100 cases x 29 frequencies), in alternating rounds
so machine load affects both alike.  Printed: CPU seconds (``time.process_time``: every thread of
the process, spinning ones included), wall seconds, and their ratio; a ratio above 1 on one busy core's
worth of work is CPU burnt by idle threads.

Run: ``python tests/benchmarks/bench_cpu.py [--rounds N]``.
"""

from __future__ import annotations

import argparse
import contextlib
import statistics
import time

import numpy as np

from moored_body import rao, scheme_a
from moored_body.model import hydrodynamics
from moored_body.model.units import FT


def measure(fn, n: int) -> tuple[float, float]:
    fn()
    c0, w0 = time.process_time(), time.perf_counter()
    for _ in range(n):
        fn()
    return time.process_time() - c0, time.perf_counter() - w0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=5)
    args = ap.parse_args()
    case = scheme_a()
    lam = np.linspace(200, 2000, 91) * FT
    cases = [case.replace(cable_length=h * FT) for h in np.linspace(10, 80, 100)]
    omega = np.linspace(0.25, 1.4, 29)
    problems = {"CLI rao (1 case x 91)": (lambda: rao(case, wavelength=lam, cda=FT), 100),
                "study batch (100 cases x 29)": (lambda: rao(cases, omega=omega, cda=FT), 10)}
    shipped = hydrodynamics.single_threaded_blas
    variants = {"before (BLAS threads)": contextlib.nullcontext, "after (1 BLAS thread)": shipped}
    out: dict[tuple[str, str], list[tuple[float, float]]] = {}
    try:
        for _ in range(args.rounds):
            for vname, ctx in variants.items():
                hydrodynamics.single_threaded_blas = ctx
                for pname, (fn, n) in problems.items():
                    out.setdefault((pname, vname), []).append(measure(fn, n))
    finally:
        hydrodynamics.single_threaded_blas = shipped
    try:
        from threadpoolctl import threadpool_info

        blas = ", ".join(f"{i['internal_api']} {i['num_threads']} threads" for i in threadpool_info()
                         if i["user_api"] == "blas")
    except ImportError:
        blas = "threadpoolctl missing"
    print(f"BLAS: {blas}; {args.rounds} alternating rounds, medians")
    print(f"{'problem':<30} {'variant':<24} {'CPU [s]':>8} {'wall [s]':>9} {'CPU/wall':>9}")
    for (pname, vname), rows in out.items():
        cpu = statistics.median(r[0] for r in rows)
        wall = statistics.median(r[1] for r in rows)
        print(f"{pname:<30} {vname:<24} {cpu:>8.3f} {wall:>9.3f} {cpu / wall:>9.2f}")


if __name__ == "__main__":
    main()
