"""Running a :class:`~moored_body.study.Study`: work units, executors, checkpoints.

A study is cut into work units ``(analysis, start, stop)``: frequency-domain analyses take
``batch_size`` cases per unit and evaluate them in one vectorised call; time-domain runs are
one case per unit.  The cut depends on the study only, so every executor computes the
same units with the same function and the results are identical bit for bit:

* ``serial``: in this process;
* ``processes``: a :class:`concurrent.futures.ProcessPoolExecutor` (``workers``);
* ``dask``: a ``distributed`` cluster (``scheduler`` address, or a LocalCluster).

Finished units are checkpointed (one ``.npz`` per unit, each written atomically) in a
sidecar folder ``<archive>.parts``; a re-run of the same study skips them.  The runner
reports ``progress(done, total, message)`` (units of cases x analyses) and stops at the
next unit boundary when ``cancel`` is set (or ``progress`` returns ``False``), raising
:class:`Cancelled` with the finished units kept for resumption.
"""

from __future__ import annotations

import hashlib
import logging
import math
import os
import shutil
import time
import uuid
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .archive import Dataset, StudyResult, Variable, atomic_write
from .errors import MooredBodyError
from .frequency_domain import MODES, natural_frequencies, rao
from .study import ANALYSES, Study, dumps
from .waves import pm_characteristics

log = logging.getLogger(__name__)

Progress = Callable[[int, int, str], "bool | None"]

#: UDUNITS unit of each RAO mode per unit wave amplitude
RAO_UNITS = {"surge": "m/m", "sway": "m/m", "pitch": "rad/m", "yaw": "rad/m", "tension": "N/m"}
#: units of seaway statistics
SEAWAY_UNITS = {"surge": "m", "sway": "m", "pitch": "rad", "yaw": "rad", "tension": "N"}
FLAGS = ("tension_limit", "angle_limit", "excursion_limit")


class Cancelled(MooredBodyError):
    """The study was cancelled; finished work units are kept for resumption."""


@dataclass(frozen=True)
class Unit:
    kind: str
    start: int
    stop: int

    @property
    def key(self) -> str:
        return f"{self.kind}-{self.start:09d}-{self.stop:09d}"

    @property
    def size(self) -> int:
        return self.stop - self.start


def units(study: Study) -> list[Unit]:
    """The study's work units, in a fixed order."""
    out = []
    for a in study.analyses:
        if a.kind == "spectrum":
            out.append(Unit(a.kind, 0, 1))
        elif a.kind in ("time_domain", "current"):
            out += [Unit(a.kind, i, i + 1) for i in range(study.n_cases)]
        else:
            out += [Unit(a.kind, s, e) for s, e in study.batches()]
    return out


# -- compute one unit (runs in workers: module-level, picklable arguments) ------------------
def compute_unit(study: Study, kind: str, start: int, stop: int) -> dict[str, np.ndarray]:
    """Arrays of one work unit, leading axis over cases ``start:stop`` (SI)."""
    cases = study.cases(start, stop)
    a = study.analysis(kind)
    if kind == "spectrum":
        ch = pm_characteristics(np.asarray(a.hs))
        rng = ch["significant_period_range"]
        return {"peak_period": ch["peak_period"][None], "average_period": ch["average_period"][None],
                "period_range_low": rng[..., 0][None], "period_range_high": rng[..., 1][None],
                "average_wavelength": ch["average_wavelength"][None]}
    if kind == "natural_frequencies":
        nf = natural_frequencies(cases)
        return {"pitch": nf.pitch, "surge": nf.surge, "sway_yaw": nf.sway_yaw, "coupled": nf.coupled}
    if kind == "rao":
        n, cda = len(cases), np.asarray(a.cda)
        nc = cda.size
        big = [c for c in cases for _ in range(nc)]
        r = rao(big, cda=np.tile(cda, n), **{a.grid: np.asarray(a.values)})
        def rs(x):
            return x.reshape(n, nc, *x.shape[1:])
        out = {m: rs(getattr(r, m)) for m in MODES}
        out["converged"] = rs(r.converged)
        out["iterations"] = rs(r.iterations).astype(np.uint16)
        out.update({f: rs(r.flags[f]) for f in FLAGS})
        other = "wavelength" if a.grid == "omega" else "omega"
        out[other] = getattr(r, other)[::nc]
        out["amplitude"] = rs(r.amplitude)
        return out
    if kind == "seaway":
        from .seaway import significant

        kw = {"omega": np.asarray(a.omega)} if a.omega is not None else {}
        sw = significant(cases, np.asarray(a.hs), cda=np.asarray(a.cda), damping=a.damping,
                         duration=a.duration, **kw)
        out = {}
        for m in MODES:
            out[f"significant_{m}"] = np.asarray(sw.significant[m], float)
            out[f"most_probable_max_{m}"] = np.asarray(sw.most_probable_max[m], float)
            out[f"zero_crossing_period_{m}"] = np.asarray(sw.zero_crossing_period[m], float)
        out["slack_rate"] = np.asarray(sw.slack_rate, float)
        out.update({f: np.asarray(sw.flags[f], bool) for f in FLAGS})
        out["converged"] = np.asarray(sw.converged, bool)
        return out
    if kind == "time_domain":
        from .time_domain import simulate

        waves, settings = a.build()
        ts = simulate(cases[0], waves, settings, duration=a.duration, dt=a.dt, record_every=a.record_every,
                      current_speed=a.current_speed, current_direction=a.current_direction)
        out = {"time": np.asarray(ts.t, float)[None]}
        for k in _series_keys(ts):
            out[k] = np.asarray(getattr(ts, k) if hasattr(ts, k) else ts[k], float)[None]
        return out
    if kind == "current":
        from .current_study import current_unit  # needs current.py / stability.py

        return current_unit(cases[0], a)
    raise MooredBodyError(f"analysis: allowed {', '.join(ANALYSES)}. Got: {kind!r}")


def _series_keys(ts) -> list[str]:
    if hasattr(ts, "__dataclass_fields__"):
        keys = [k for k in ts.__dataclass_fields__ if k != "t"]
        data = getattr(ts, "data", None)
        if isinstance(data, dict):
            return [k for k in data]
        return [k for k in keys if np.ndim(getattr(ts, k)) == 1]
    return [k for k in ts if k != "t"]


# -- executors ---------------------------------------------------------------------------------
class _Serial:
    def map_units(self, study: Study, todo: list[Unit]):
        for u in todo:
            yield u, compute_unit(study, u.kind, u.start, u.stop)

    def close(self) -> None:
        pass


#: BLAS/OpenMP thread variables set to 1 for worker processes (the workers are the parallelism;
#: threaded OpenBLAS on the time-domain model's small matrices was measured 4x slower, see bench_study.py)
_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")


class _SingleThreadedChildren:
    """Set the thread variables (unless the user did) while workers are started; restore after."""

    def __enter__(self):
        self.saved = {k: os.environ.get(k) for k in _THREAD_VARS}
        for k in _THREAD_VARS:
            os.environ.setdefault(k, "1")
        return self

    def __exit__(self, *exc) -> None:
        for k, v in self.saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


class _Processes:
    def __init__(self, workers: int) -> None:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        self.pool = ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("spawn"))
        with _SingleThreadedChildren():  # start every worker now, with single-threaded BLAS
            list(self.pool.map(_noop, range(workers)))

    def map_units(self, study: Study, todo: list[Unit]):
        from concurrent.futures import as_completed

        futs = {self.pool.submit(compute_unit, study, u.kind, u.start, u.stop): u for u in todo}
        try:
            for f in as_completed(futs):
                yield futs[f], f.result()
        finally:
            for f in futs:
                f.cancel()

    def close(self) -> None:
        self.pool.shutdown(wait=True, cancel_futures=True)


class _Dask:
    def __init__(self, scheduler: str | None, workers: int) -> None:
        try:
            from distributed import Client, LocalCluster
        except ImportError:  # pragma: no cover - optional extra
            raise MooredBodyError("--scheduler: allowed with the dask extra installed "
                                  "(pip install 'moored-body[dask]'). Got: distributed not importable") from None
        self.cluster = None
        if scheduler in (None, "", "local"):
            with _SingleThreadedChildren():
                self.cluster = LocalCluster(n_workers=max(1, workers), threads_per_worker=1, processes=True,
                                            host="127.0.0.1", dashboard_address=None)
            self.client = Client(self.cluster)
        else:
            try:
                self.client = Client(scheduler, timeout=10)
            except OSError as exc:
                raise MooredBodyError(f"--scheduler: allowed a reachable dask scheduler address. "
                                      f"Got: {scheduler!r} ({exc})") from None

    def map_units(self, study: Study, todo: list[Unit]):
        from distributed import as_completed

        s = self.client.scatter(study, broadcast=True)
        tag = uuid.uuid4().hex
        futs = [self.client.submit(compute_unit, s, u.kind, u.start, u.stop, pure=False, key=f"{u.key}-{tag}")
                for u in todo]
        by_key = dict(zip((f.key for f in futs), todo))
        try:
            for f in as_completed(futs):
                yield by_key[f.key], f.result()
        finally:
            for f in futs:
                f.cancel()

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def _noop(i: int) -> int:
    return i


def make_executor(*, workers: int = 1, scheduler: str | None = None, kind: str | None = None):
    """An executor: ``serial`` (workers 1), ``processes`` (workers > 1) or ``dask``."""
    kind = kind or ("dask" if scheduler is not None else "processes" if workers > 1 else "serial")
    if kind == "serial":
        return _Serial()
    if kind == "processes":
        return _Processes(workers)
    if kind == "dask":
        return _Dask(scheduler, workers)
    raise MooredBodyError(f"executor: allowed serial, processes or dask. Got: {kind!r}")


# -- checkpoints -------------------------------------------------------------------------------
class Checkpoint:
    """Finished work units of one study in a sidecar folder (each file written atomically)."""

    def __init__(self, folder: str, study: Study) -> None:
        self.folder = folder
        self.definition = dumps(study)
        self.digest = hashlib.sha256(self.definition.encode()).hexdigest()[:16]
        self.dir = os.path.join(folder, f"{study.name}-{self.digest}")

    def open(self) -> None:
        # parts of an earlier definition of the same study can never be resumed: drop them
        if os.path.isdir(self.folder):
            prefix = os.path.basename(self.dir).rsplit("-", 1)[0] + "-"
            for n in os.listdir(self.folder):
                p = os.path.join(self.folder, n)
                if n.startswith(prefix) and p != self.dir and len(n) == len(prefix) + len(self.digest):
                    log.info("removing checkpoints of an earlier definition: %s", p)
                    shutil.rmtree(p, ignore_errors=True)
        os.makedirs(self.dir, exist_ok=True)
        for n in os.listdir(self.dir):
            if n.endswith(".tmp"):
                try:
                    os.unlink(os.path.join(self.dir, n))
                except OSError:
                    pass

    def done(self) -> set[str]:
        if not os.path.isdir(self.dir):
            return set()
        return {n[:-4] for n in os.listdir(self.dir) if n.endswith(".npz")}

    def save(self, unit: Unit, arrays: dict[str, np.ndarray]) -> None:
        def write(tmp: str) -> None:
            with open(tmp, "wb") as fh:  # a file object: np.savez would append ".npz" to a name
                np.savez(fh, **arrays)

        atomic_write(os.path.join(self.dir, unit.key + ".npz"), write)

    def load(self, unit: Unit) -> dict[str, np.ndarray] | None:
        p = os.path.join(self.dir, unit.key + ".npz")
        try:
            with np.load(p) as z:
                return {k: z[k] for k in z.files}
        except (OSError, ValueError, EOFError) as exc:  # a damaged part is recomputed
            log.warning("checkpoint %s unreadable (%s): recomputing", p, exc)
            return None

    def remove(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)
        try:
            os.rmdir(self.folder)
        except OSError:
            pass


def checkpoint_folder(archive_path) -> str:
    """The sidecar folder of finished work units for an archive path."""
    p = os.path.abspath(os.fspath(archive_path))
    return os.path.join(os.path.dirname(p), f".{os.path.basename(p)}.parts")


def estimate(study: Study, *, sample: int = 32) -> float:
    """Estimated serial run time (s): one small unit of every analysis timed and scaled.

    Frequency-domain units are timed on ``min(sample, batch_size)`` cases and scaled by
    the case count; a time-domain run is timed over a tenth of its duration (at most 30 s
    of simulated time) and scaled by duration and case count.
    """
    total = 0.0
    for a in study.analyses:
        n = study.n_cases
        if a.kind == "time_domain":
            import dataclasses as _dc

            short = min(a.duration, max(a.dt * 20, min(30.0, a.duration / 10)))
            sub = study.replace(analyses=(_dc.replace(a, duration=short),))
            t0 = time.perf_counter()
            compute_unit(sub, a.kind, 0, 1)
            total += (time.perf_counter() - t0) * a.duration / short * n
            continue
        m = 1 if a.kind in ("spectrum", "current") else min(sample, study.batch_size, n)
        n = 1 if a.kind == "spectrum" else n
        t0 = time.perf_counter()
        compute_unit(study, a.kind, 0, m)
        total += (time.perf_counter() - t0) * n / m
    return total


# -- the runner --------------------------------------------------------------------------------
def run(study: Study, *, workers: int = 1, scheduler: str | None = None, executor=None,
        progress: Progress | None = None, cancel=None, checkpoint: str | None = None) -> StudyResult:
    """Run every analysis of a study and return its :class:`~moored_body.archive.StudyResult`.

    Parameters
    ----------
    study : Study
    workers : int
        Local worker processes (1: in this process), or LocalCluster workers with ``scheduler="local"``.
    scheduler : str or None
        Dask scheduler address (``tcp://host:port``) or ``"local"`` for a LocalCluster.
    executor : optional
        A ready executor from :func:`make_executor` (not closed here).
    progress : callable ``(done, total, message)``, optional
        Called after every unit; ``done``/``total`` count cases x analyses.  Returning ``False`` cancels.
    cancel : threading.Event or callable returning bool, optional
        Checked between units; when set, :class:`Cancelled` is raised.
    checkpoint : str or None
        Folder for finished units (see :func:`checkpoint_folder`); a re-run skips them.

    Run statistics are in ``result.attrs`` (``units``, ``computed``, ``resumed``, ``elapsed`` s).
    """
    t0 = time.perf_counter()
    todo_all = units(study)
    total = sum(u.size for u in todo_all)
    ck = Checkpoint(checkpoint, study) if checkpoint else None
    parts: dict[Unit, dict[str, np.ndarray]] = {}
    if ck is not None:
        ck.open()
        have = ck.done()
        for u in todo_all:
            if u.key in have:
                arr = ck.load(u)
                if arr is not None:
                    parts[u] = arr
    resumed = len(parts)
    done = sum(u.size for u in parts)
    todo = [u for u in todo_all if u not in parts]
    if resumed:
        log.info("%s: resuming, %d of %d work units already done", study.name, resumed, len(todo_all))
    if progress is not None:
        progress(done, total, f"{study.name}: resumed {resumed} units" if resumed else f"{study.name}: start")

    def cancelled() -> bool:
        if cancel is None:
            return False
        return bool(cancel.is_set() if hasattr(cancel, "is_set") else cancel())

    own = executor is None
    ex = make_executor(workers=workers, scheduler=scheduler) if own and todo else executor
    try:
        if todo:
            if cancelled():
                raise Cancelled(f"{study.name}: cancelled before start")
            for u, arrays in ex.map_units(study, todo):
                parts[u] = arrays
                if ck is not None:
                    ck.save(u, arrays)
                done += u.size
                keep = progress(done, total, f"{study.name}: {u.kind} {u.start}-{u.stop}") if progress else None
                if keep is False or cancelled():
                    raise Cancelled(f"{study.name}: cancelled after {len(parts)} of {len(todo_all)} work units "
                                    "(finished units kept; run again to resume)")
    finally:
        if own and ex is not None:
            ex.close()
    elapsed = time.perf_counter() - t0
    result = assemble(study, parts, elapsed=elapsed)
    result.attrs.update({"units": len(todo_all), "computed": len(todo_all) - resumed, "resumed": resumed})
    return result


def _concat(kind: str, parts: dict[Unit, dict[str, np.ndarray]]) -> dict[str, np.ndarray]:
    mine = sorted((u for u in parts if u.kind == kind), key=lambda u: u.start)
    if not mine:
        return {}
    return {k: np.concatenate([parts[u][k] for u in mine]) for k in parts[mine[0]]}


def _case_coords(study: Study) -> tuple[dict[str, Variable], dict[str, Variable], tuple[str, ...]]:
    """Case dimension coordinates, auxiliary per-case parameter variables, aux names."""
    if study.mode == "grid" and study.axes:
        return {a.name: Variable(np.asarray(a.values), (a.name,), a.unit) for a in study.axes}, {}, ()
    n = study.n_cases
    coords = {"case": Variable(np.arange(n, dtype=np.int64), ("case",), "1", "case index")}
    aux = {a.name: Variable(np.asarray(a.values), ("case",), a.unit) for a in study.axes}
    return coords, aux, tuple(aux)


def assemble(study: Study, parts: dict[Unit, dict[str, np.ndarray]], *, elapsed: float = math.nan) -> StudyResult:
    """Turn the arrays of all work units into a :class:`StudyResult` (case dims reshaped)."""
    from . import __version__

    shape, cdims = study.shape, study.dims
    case_coords, aux, aux_names = _case_coords(study)
    analyses: dict[str, Dataset] = {}

    def cv(arr: np.ndarray, extra: tuple[str, ...], units: str, long_name: str = "") -> Variable:
        arr = np.asarray(arr)
        return Variable(arr.reshape(shape + arr.shape[1:]), cdims + extra, units, long_name)

    for a in study.analyses:
        d = _concat(a.kind, parts)
        coords = dict(case_coords)
        dv = dict(aux)
        if a.kind == "natural_frequencies":
            coords["coupled_mode"] = Variable(np.arange(4), ("coupled_mode",), "1",
                                              "surge-pitch low, high; sway-yaw low, high")
            dv["pitch"] = cv(d["pitch"], (), "rad/s", "pitch natural frequency, Table 2 formula")
            dv["surge"] = cv(d["surge"], (), "rad/s", "surge natural frequency, Table 2 formula")
            dv["sway_yaw"] = cv(d["sway_yaw"], (), "rad/s", "sway-yaw natural frequency, Table 2 formula")
            dv["coupled"] = cv(d["coupled"], ("coupled_mode",), "rad/s", "coupled undamped eigenfrequencies")
        elif a.kind == "rao":
            g = a.grid
            other = "wavelength" if g == "omega" else "omega"
            coords[g] = Variable(np.asarray(a.values), (g,), "rad/s" if g == "omega" else "m")
            coords["cda"] = Variable(np.asarray(a.cda), ("cda",), "m", "damping factor C_D A")
            ex = ("cda", g)
            for m in MODES:
                dv[m] = cv(d[m], ex, RAO_UNITS[m], f"complex {m} amplitude per unit wave amplitude, exp(-i omega t)")
            dv["converged"] = cv(d["converged"], ex, "1", "damping fixed point converged")
            dv["iterations"] = cv(d["iterations"], ex, "1")
            for f in FLAGS:
                dv[f] = cv(d[f], ex, "1", f"validity flag {f} at wave amplitude C_D A / C_D")
            dv[other] = cv(d[other], (g,), "m" if other == "wavelength" else "rad/s")
            dv["amplitude"] = cv(d["amplitude"], ("cda",), "m", "wave amplitude the flags refer to")
        elif a.kind == "seaway":
            coords["hs"] = Variable(np.asarray(a.hs), ("hs",), "m", "significant wave height")
            cda = np.asarray(a.cda) if a.damping == "equivalent" else np.array([np.nan])
            coords["cda"] = Variable(cda, ("cda",), "m", "damping factor C_D A (NaN: stochastic)")
            ex = ("cda", "hs")
            for m in MODES:
                dv[f"significant_{m}"] = cv(d[f"significant_{m}"], ex, SEAWAY_UNITS[m], f"significant {m}, Eq. 12")
                dv[f"most_probable_max_{m}"] = cv(d[f"most_probable_max_{m}"], ex, SEAWAY_UNITS[m])
                dv[f"zero_crossing_period_{m}"] = cv(d[f"zero_crossing_period_{m}"], ex, "s")
            dv["slack_rate"] = cv(d["slack_rate"], ex, "h-1", "expected slack-cable events per hour")
            for f in FLAGS:
                dv[f] = cv(d[f], ex, "1")
            dv["converged"] = cv(d["converged"], ex, "1")
        elif a.kind == "time_domain":
            t = d.pop("time")
            coords["time"] = Variable(t[0], ("time",), "s")
            for k, v in d.items():
                dv[k] = cv(v, ("time",), TIME_SERIES_UNITS.get(k, "1"))
        elif a.kind == "spectrum":
            coords = {"hs": Variable(np.asarray(a.hs), ("hs",), "m", "significant wave height")}
            dv = {"peak_period": Variable(d["peak_period"][0], ("hs",), "s", "period of maximum energy, Table 3"),
                  "average_period": Variable(d["average_period"][0], ("hs",), "s", "average period, Table 3"),
                  "period_range_low": Variable(d["period_range_low"][0], ("hs",), "s",
                                               "significant range of periods, low end, Table 3"),
                  "period_range_high": Variable(d["period_range_high"][0], ("hs",), "s",
                                                "significant range of periods, high end, Table 3"),
                  "average_wavelength": Variable(d["average_wavelength"][0], ("hs",), "m",
                                                 "average wavelength, Table 3")}
            analyses[a.kind] = Dataset(coords=coords, data_vars=dv, attrs={"analysis": a.kind})
            continue
        elif a.kind == "current":
            from .current_study import current_dataset

            coords, dv = current_dataset(study, a, d, coords, dv, cv)
        analyses[a.kind] = Dataset(coords=coords, data_vars=dv, attrs={"analysis": a.kind}, aux_coords=aux_names)
    attrs = {
        "title": study.title, "n_cases": study.n_cases, "mode": study.mode,
        "dims": np.array(cdims, dtype=object), "shape": np.array(shape, dtype=np.int64),
        "elapsed": float(elapsed), "software_version": __version__,
        "created": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
        "case_parameters": " ".join(a.name for a in study.axes),
        "base": " ".join(f"{k}={v!r}" for k, v in study.base.items()),
    }
    return StudyResult(name=study.name, definition=dumps(study), analyses=analyses, attrs=attrs)


TIME_SERIES_UNITS = {
    "surge": "m", "sway": "m", "heave": "m", "pitch": "rad", "yaw": "rad", "surge_velocity": "m/s",
    "sway_velocity": "m/s", "heave_velocity": "m/s", "pitch_rate": "rad/s", "yaw_rate": "rad/s",
    "tension": "N", "tension_oscillatory": "N", "cable_angle": "rad", "slack": "1", "slack_count": "1",
    "snap_count": "1", "wave_elevation": "m", "tension_limit": "1", "angle_limit": "1",
}

__all__ = ["estimate", "run", "assemble", "units", "compute_unit", "make_executor", "checkpoint_folder", "Checkpoint",
           "Cancelled", "Unit", "run_to_archive"]


def run_to_archive(studies, path, *, title: str = "", definition: str = "", workers: int = 1,
                   scheduler: str | None = None, progress: Progress | None = None, cancel=None,
                   resume: bool = True, compression: str = "auto") -> list[StudyResult]:
    """Run studies and write them (with any other studies already there) to one archive, atomically.

    Finished work units are checkpointed beside the archive (:func:`checkpoint_folder`)
    and removed once the archive is written; a run that was killed or cancelled resumes
    from them (``resume=False`` discards them).
    """
    from .archive import list_studies, write

    studies = [studies] if isinstance(studies, Study) else list(studies)
    if os.path.exists(path):
        list_studies(path)  # an existing file must be a readable archive: fail before computing
    folder = checkpoint_folder(path)
    if not resume:
        shutil.rmtree(folder, ignore_errors=True)
    results = []
    ex = make_executor(workers=workers, scheduler=scheduler) if (workers > 1 or scheduler) else None
    try:
        for st in studies:
            results.append(run(st, executor=ex, progress=progress, cancel=cancel, checkpoint=folder))
    finally:
        if ex is not None:
            ex.close()
    names = ", ".join(s.name for s in studies)
    write(path, results, title=title, definition=definition or dumps(studies), compression=compression,
          history=f"ran {names}")
    for st in studies:
        Checkpoint(folder, st).remove()
    return results
