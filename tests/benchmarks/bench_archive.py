"""Append cost of the archive (issue 12), measured side by side in one run.

One 1000-case RAO study is computed once and appended 20 times (under 20 names) to one archive;
each append's wall time and the bytes it writes (``wchar`` of ``/proc/self/io``) are printed,
beside an in-place h5py append of the same arrays (no atomicity, no checksums) for scale.

Claims: the 20th append costs at most 2x the first (the median of appends 18-20 against that of
appends 1-3, to stand a loaded machine), and the bytes it writes do not grow with the archive
(at most 1.1x the first plus 16 KiB: the index grows by one link per study).

Run: ``python tests/benchmarks/bench_archive.py [--appends N]``.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import statistics
import tempfile
import time

import h5py
import numpy as np

from moored_body.model.units import DEG, FT
from moored_body.studies import archive as arc
from moored_body.studies import definition as S
from moored_body.studies import runner as ex


def written() -> int:
    with open("/proc/self/io") as fh:
        return int(next(line for line in fh if line.startswith("wchar:")).split()[1])


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--appends", type=int, default=20)
    args = ap.parse_args()
    st = S.Study(name="s", axes=(S.SweepAxis(name="cable_length", values=tuple(np.linspace(10, 80, 40) * FT)),
                                 S.SweepAxis(name="heading", values=tuple(np.linspace(0, 180, 25) * DEG))),
                 analyses=(S.RAOAnalysis(values=tuple(np.linspace(0.25, 1.4, 29)), cda=(FT,)),))
    t0 = time.perf_counter()
    res = ex.run(st)
    print(f"study: {st.n_cases} cases x 29 frequencies, computed in {time.perf_counter() - t0:.1f} s")
    with tempfile.TemporaryDirectory() as d:
        p = os.path.join(d, "a.h5")
        times, nbytes = [], []
        for k in range(args.appends):
            b0, t0 = written(), time.perf_counter()
            arc.write(p, [dataclasses.replace(res, name=f"s{k:02d}")])
            times.append(time.perf_counter() - t0)
            nbytes.append(written() - b0)
        raw = os.path.join(d, "raw.h5")
        rao = res.analyses["rao"]
        t_raw = []
        for k in range(args.appends):
            t0 = time.perf_counter()
            with h5py.File(raw, "a") as f:
                g = f.create_group(f"s{k:02d}")
                for n, v in {**rao.coords, **rao.data_vars}.items():
                    g.create_dataset(n, data=v.data.astype(np.uint8) if v.data.dtype == np.bool_ else v.data)
            t_raw.append(time.perf_counter() - t0)
        size = os.path.getsize(os.path.join(d, "a.h5"))
        folder = os.path.join(d, "a.h5" + arc.STORE_SUFFIX)
        total = sum(os.path.getsize(os.path.join(folder, n)) for n in os.listdir(folder))
        arc.validate(p)
    print(f"{'append':>6} {'wall [s]':>9} {'written [kB]':>13} {'in-place h5py [s]':>18}")
    for k, (t, b, r) in enumerate(zip(times, nbytes, t_raw), 1):
        print(f"{k:>6} {t:>9.3f} {b / 1e3:>13.1f} {r:>18.3f}")
    first = statistics.median(times[:3])
    last = statistics.median(times[-3:])
    ratio = last / first
    print(f"index {size / 1e3:.1f} kB, study files {total / 1e6:.1f} MB")
    print(f"append {args.appends} / append 1 (medians of 3): {ratio:.2f}x wall (claim <= 2), "
          f"{nbytes[-1] / nbytes[0]:.3f}x bytes written (claim <= 1.1 + 16 KiB)")
    print(f"atomic, locked, checksummed append vs in-place h5py append (median): "
          f"{statistics.median(times) / statistics.median(t_raw):.2f}x")
    assert ratio <= 2.0, f"append cost grew: {ratio:.2f}x"
    assert nbytes[-1] <= 1.1 * nbytes[0] + 16384, nbytes


if __name__ == "__main__":
    main()
