"""HDF5 result archives: schema, atomic writer, reader, comparison (``docs/archive.md``).

An archive holds one group per study, and in each study group one group per analysis
(``natural_frequencies``, ``rao``, ``seaway``, ``time_domain``, ``current``).  Every
analysis group is self-contained, netCDF-4 style: its coordinate variables are HDF5
dimension scales (so ``xarray.open_dataset(path, group="<study>/<analysis>",
engine="h5netcdf")`` gives named coordinates), every dataset has a ``units`` attribute
(UDUNITS), complex amplitudes are HDF5 compounds ``{r, i}`` (read as complex by h5py,
h5netcdf and xarray), and boolean flags are ``uint8`` datasets with ``flag_values``/``flag_meanings``.

Writes are atomic: the whole file is written to a temporary file in the target's folder,
flushed and fsynced, then moved over the target with :func:`os.replace` and the folder is
fsynced.  A reader therefore sees the previous archive or the new one, never a mixture;
leftover temporary files of dead writers are removed by the next writer.
"""

from __future__ import annotations

import datetime as _dt
import logging
import math
import os
import re
import tempfile
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..model.errors import ArchiveError
from ..version import __version__

log = logging.getLogger(__name__)

FORMAT_NAME = "moored-body-archive"
#: major.minor: readers accept any minor of their major, refuse a newer major.
FORMAT_VERSION = "1.0"
#: datasets with at least this many elements are chunked (and compressed, see ``write``)
COMPRESS_MIN_SIZE = 1 << 16
COMPRESSION_LEVEL = 1
#: ``compression`` choices of :func:`write`
COMPRESSIONS = ("auto", "gzip", "lzf", "none")

_TMP_RE = re.compile(r"^\.(?P<base>.+)\.(?P<pid>\d+)\.[A-Za-z0-9_]+\.tmp$")


# -- in-memory model ------------------------------------------------------------------------
@dataclass(frozen=True)
class Variable:
    """An array with named dimensions and a UDUNITS unit.

    ``data`` may be complex (stored as an HDF5 compound ``{r, i}``) or bool (stored as uint8).
    """

    data: np.ndarray
    dims: tuple[str, ...]
    units: str = "1"
    long_name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "data", np.asarray(self.data))
        object.__setattr__(self, "dims", tuple(self.dims))
        if self.data.ndim != len(self.dims):
            raise ValueError(f"Variable: {self.data.ndim}-D data with dims {self.dims}")


@dataclass(frozen=True)
class Dataset:
    """One analysis of one study: coordinates (1-D, one per dimension) and data variables."""

    coords: dict[str, Variable] = field(default_factory=dict)
    data_vars: dict[str, Variable] = field(default_factory=dict)
    attrs: dict[str, Any] = field(default_factory=dict)
    #: names of data variables that are auxiliary coordinates (zip-mode case parameters);
    #: written in the CF ``coordinates`` attribute of the variables that share their dimension
    aux_coords: tuple[str, ...] = ()

    def __getitem__(self, name: str) -> Variable:
        return self.data_vars[name] if name in self.data_vars else self.coords[name]

    def __contains__(self, name: str) -> bool:
        return name in self.data_vars or name in self.coords


@dataclass(frozen=True)
class StudyResult:
    """Everything a study produced: its definition and one :class:`Dataset` per analysis.

    Attributes
    ----------
    name : str
    definition : str
        The study definition as canonical SI TOML (:func:`moored_body.studies.definition.dumps`).
    analyses : dict
        Analysis kind -> :class:`Dataset`.
    attrs : dict
        title, n_cases, mode, dims, created, elapsed (s) ...
    """

    name: str
    definition: str
    analyses: dict[str, Dataset]
    attrs: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class StudySummary:
    """What :func:`list_studies` tells about a study without loading its data."""

    name: str
    title: str
    n_cases: int
    dims: tuple[str, ...]
    shape: tuple[int, ...]
    analyses: tuple[str, ...]
    created: str
    elapsed: float


# -- writing -----------------------------------------------------------------------------
def _clean_leftovers(folder: str, base: str) -> None:
    """Remove temporary files of dead writers of ``base`` in ``folder``."""
    try:
        names = os.listdir(folder)
    except OSError:
        return
    for n in names:
        m = _TMP_RE.match(n)
        if not m or m.group("base") != base:
            continue
        pid = int(m.group("pid"))
        if pid != os.getpid() and _alive(pid):
            continue
        try:
            os.unlink(os.path.join(folder, n))
            log.info("removed leftover %s", n)
        except OSError:
            pass


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def fsync_dir(folder: str) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:  # pragma: no cover - platforms without directory fds
        return
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def atomic_write(path, write: Callable[[str], None]) -> None:
    """Call ``write(tmp_path)`` then atomically move the file to ``path``.

    The temporary file lives in the target's folder (same file system), is fsynced before
    :func:`os.replace`, and the folder is fsynced after.  On any error or interruption the
    temporary file is removed and ``path`` is untouched.
    """
    path = os.path.abspath(os.fspath(path))
    folder, base = os.path.split(path)
    if not os.path.isdir(folder):
        raise ArchiveError(f"archive: allowed a path in an existing folder. Got: {path}")
    _clean_leftovers(folder, base)
    fd, tmp = tempfile.mkstemp(prefix=f".{base}.{os.getpid()}.", suffix=".tmp", dir=folder)
    os.close(fd)
    try:
        write(tmp)
        fd = os.open(tmp, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, path)
        fsync_dir(folder)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _filters(data: np.ndarray, compression: str) -> dict[str, Any]:
    """Chunking and compression of one dataset (only for large ones)."""
    if data.size < COMPRESS_MIN_SIZE or not data.ndim:
        return {}
    if compression == "none":
        return {"chunks": True}
    method = compression
    if compression == "auto":  # flags and counters compress > 10x for little time; float64 results do not
        method = "gzip" if data.dtype.kind in "biu" else None
    if method is None:
        return {"chunks": True}
    kw: dict[str, Any] = {"chunks": True, "compression": method, "shuffle": True}
    if method == "gzip":
        kw["compression_opts"] = COMPRESSION_LEVEL
    return kw


def _write_var(g, name: str, var: Variable, scales: Mapping[str, Any], compression: str):
    data = var.data
    if data.dtype == np.bool_:
        data = data.astype(np.uint8)
    if data.dtype.kind in "US" or data.dtype == object:
        raise ArchiveError(f"archive: variable {name} has non-numeric dtype {data.dtype}")
    kw = _filters(data, compression)
    ds = g.create_dataset(name, data=data, **kw)
    ds.attrs["units"] = var.units
    if var.long_name:
        ds.attrs["long_name"] = var.long_name
    if np.iscomplexobj(data):
        ds.attrs["complex_storage"] = "HDF5 compound {r, i} (h5py and h5netcdf convention); time factor exp(-i omega t)"
    if var.data.dtype == np.bool_:
        ds.attrs["flag_values"] = np.array([0, 1], np.uint8)
        ds.attrs["flag_meanings"] = "false true"
        ds.attrs["moored_body_dtype"] = "bool"
    for i, d in enumerate(var.dims):
        ds.dims[i].attach_scale(scales[d])
    return ds


def _write_dataset(g, dset: Dataset, compression: str) -> None:
    scales = {}
    for name, c in dset.coords.items():
        if c.dims != (name,):
            raise ArchiveError(f"archive: coordinate {name} must be 1-D along itself. Got dims {c.dims}")
        ds = g.create_dataset(name, data=c.data)
        ds.attrs["units"] = c.units
        if c.long_name:
            ds.attrs["long_name"] = c.long_name
        ds.make_scale(name)
        scales[name] = ds
    for name, v in dset.data_vars.items():
        missing = [d for d in v.dims if d not in scales]
        if missing:
            raise ArchiveError(f"archive: variable {name} uses dimensions without coordinates: {missing}")
        ds = _write_var(g, name, v, scales, compression)
        aux = [c for c in dset.aux_coords if c != name and set(dset.data_vars[c].dims) <= set(v.dims)]
        if aux and name not in dset.aux_coords:
            ds.attrs["coordinates"] = " ".join(aux)
    if dset.aux_coords:
        g.attrs["aux_coords"] = " ".join(dset.aux_coords)
    for k, v in dset.attrs.items():
        g.attrs[k] = v


def _now() -> str:
    return _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="seconds")


def write(path, results: Iterable[StudyResult], *, title: str = "", definition: str = "",
          append: bool = True, compression: str = "auto", history: str = "") -> None:
    """Write studies to an archive, atomically.

    Parameters
    ----------
    path : str or Path
    results : iterable of StudyResult
    title : str
        Root title (kept from the existing archive when empty and appending).
    definition : str
        The study definition verbatim (TOML text as the user wrote it).
    append : bool
        Keep the other studies of an existing archive at ``path`` (a study of the same name
        is replaced).  The existing file must be a valid archive.
    compression : "auto" | "gzip" | "lzf" | "none"
        Datasets of at least :data:`COMPRESS_MIN_SIZE` elements are chunked; "auto" gzips
        (level 1, shuffle) the integer and flag datasets and leaves float and complex ones
        uncompressed (float64 RAOs shrink by only ~1.5x for 3-4x the write time, measured
        in ``tests/benchmarks/bench_study.py``); "gzip" and "lzf" compress every large
        dataset (with shuffle).
    history : str
        One line appended to the root ``history`` attribute.
    """
    import h5py



    if compression not in COMPRESSIONS:
        raise ArchiveError(f"compression: allowed {', '.join(COMPRESSIONS)}. Got: {compression!r}")
    results = list(results)
    old: list[StudyResult] = []
    old_attrs: dict[str, Any] = {}
    if append and os.path.exists(path):
        with _open(path) as f:
            old_attrs = dict(f.attrs)
        new_names = {r.name for r in results}
        old = [load(path, s.name) for s in list_studies(path) if s.name not in new_names]
    now = _now()
    hist = str(old_attrs.get("history", ""))
    line = f"{now} moored-body {__version__}: {history or 'wrote ' + ', '.join(r.name for r in results)}"
    hist = f"{hist}\n{line}" if hist else line

    def _w(tmp: str) -> None:
        with h5py.File(tmp, "w", track_order=True) as f:
            f.attrs["format"] = FORMAT_NAME
            f.attrs["format_version"] = FORMAT_VERSION
            f.attrs["title"] = title or str(old_attrs.get("title", ""))
            f.attrs["history"] = hist
            f.attrs["software_version"] = __version__
            f.attrs["created"] = str(old_attrs.get("created", now))
            f.attrs["modified"] = now
            f.attrs["definition"] = definition or str(old_attrs.get("definition", ""))
            f.attrs["Conventions"] = "moored-body-archive-1"
            for r in old + results:
                g = f.create_group(r.name, track_order=True)
                g.attrs["definition"] = r.definition
                for k, v in r.attrs.items():
                    g.attrs[k] = v
                for kind, dset in r.analyses.items():
                    _write_dataset(g.create_group(kind, track_order=True), dset, compression)
            f.flush()

    atomic_write(path, _w)


# -- reading ---------------------------------------------------------------------------------
class _open:
    """Open and check an archive's header; every failure is an :class:`ArchiveError`."""

    def __init__(self, path) -> None:
        self.path = os.fspath(path)

    def __enter__(self):
        import h5py

        p = self.path
        if not os.path.exists(p):
            raise ArchiveError(f"archive: allowed an existing file. Got: {p} (no such file)")
        if os.path.isdir(p):
            raise ArchiveError(f"archive: allowed a file. Got: {p} (a folder)")
        try:
            self.f = h5py.File(p, "r")
        except OSError as exc:
            raise ArchiveError(f"archive: allowed an HDF5 moored-body archive. Got: {p} "
                               f"(not HDF5 or truncated: {_short(exc)})") from None
        try:
            check_header(self.f, p)
        except BaseException:
            self.f.close()
            raise
        return self.f

    def __exit__(self, *exc) -> None:
        self.f.close()


def _short(exc: BaseException) -> str:
    s = str(exc).split("(")[0].strip() or type(exc).__name__
    return s[:120]


def _version_tuple(v: str) -> tuple[int, int]:
    try:
        major, minor = (int(x) for x in str(v).split(".")[:2])
        return major, minor
    except ValueError:
        raise ArchiveError(f"archive: format_version allowed 'major.minor'. Got: {v!r}") from None


def check_header(f, path: str = "") -> None:
    """Raise :class:`ArchiveError` unless ``f`` is a moored-body archive this version reads."""
    try:
        fmt = f.attrs.get("format")
        ver = f.attrs.get("format_version")
    except (OSError, KeyError, RuntimeError) as exc:
        raise ArchiveError(f"archive: unreadable header in {path} ({_short(exc)})") from None
    if isinstance(fmt, bytes):
        fmt = fmt.decode()
    if fmt != FORMAT_NAME:
        raise ArchiveError(f"archive: allowed format {FORMAT_NAME!r}. Got: {fmt!r} in {path} "
                           "(an HDF5 file that is not a moored-body archive)")
    major, minor = _version_tuple(ver.decode() if isinstance(ver, bytes) else ver)
    ours = _version_tuple(FORMAT_VERSION)
    if major > ours[0]:
        raise ArchiveError(f"archive: allowed format version {ours[0]}.x (this is moored-body's reader "
                           f"{FORMAT_VERSION}). Got: {major}.{minor} in {path}; upgrade moored-body to read it")


def info(path) -> dict[str, Any]:
    """Root attributes of an archive (format, version, title, history, definition...)."""
    with _open(path) as f:
        return {k: (v.decode() if isinstance(v, bytes) else v) for k, v in f.attrs.items()}


def list_studies(path) -> list[StudySummary]:
    """The studies of an archive, in the order they were written."""
    out = []
    with _open(path) as f:
        try:
            for name, g in f.items():
                a = g.attrs
                out.append(StudySummary(
                    name=name, title=str(a.get("title", "")), n_cases=int(a.get("n_cases", 0)),
                    dims=tuple(str(x) for x in np.atleast_1d(a.get("dims", []))),
                    shape=tuple(int(x) for x in np.atleast_1d(a.get("shape", []))),
                    analyses=tuple(g.keys()), created=str(a.get("created", "")),
                    elapsed=float(a.get("elapsed", math.nan))))
        except (OSError, KeyError, RuntimeError, ValueError) as exc:
            raise ArchiveError(f"archive: damaged study index in {path} ({_short(exc)})") from None
    return out


def _read_dataset(g) -> Dataset:
    coords: dict[str, Variable] = {}
    data_vars: dict[str, Variable] = {}
    for name, ds in g.items():
        a = ds.attrs
        dims = tuple(_dim_name(ds, i) for i in range(ds.ndim))
        data = ds[()]
        if a.get("moored_body_dtype") == "bool":
            data = data.astype(bool)
        v = Variable(data, dims, str(a.get("units", "1")), str(a.get("long_name", "")))
        if dims == (name,) and a.get("CLASS") == b"DIMENSION_SCALE":
            coords[name] = v
        else:
            data_vars[name] = v
    attrs = {k: _attr(v) for k, v in g.attrs.items() if k != "aux_coords"}
    aux = tuple(str(_attr(g.attrs.get("aux_coords", ""))).split())
    return Dataset(coords=coords, data_vars=data_vars, attrs=attrs, aux_coords=aux)


def _attr(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.ndarray) and v.dtype.kind in "OS":
        return tuple(x.decode() if isinstance(x, bytes) else str(x) for x in v)
    if isinstance(v, np.ndarray):
        return v
    if isinstance(v, np.generic):
        return v.item()
    return v


def _dim_name(ds, i: int) -> str:
    dim = ds.dims[i]
    if len(dim):
        return dim[0].name.rsplit("/", 1)[-1]
    if ds.attrs.get("CLASS") == b"DIMENSION_SCALE":
        return ds.name.rsplit("/", 1)[-1]
    return f"phony_dim_{i}"


def load(path, study: str) -> StudyResult:
    """Load one study with all its analyses (arrays with dims and units)."""
    with _open(path) as f:
        if study not in f:
            names = ", ".join(f.keys()) or "none"
            raise ArchiveError(f"archive: study allowed one of: {names}. Got: {study!r}")
        try:
            g = f[study]
            analyses = {kind: _read_dataset(sub) for kind, sub in g.items()}
            attrs = {k: _attr(v) for k, v in g.attrs.items() if k != "definition"}
            definition = _attr(g.attrs["definition"])
        except (OSError, KeyError, RuntimeError, ValueError, TypeError) as exc:
            raise ArchiveError(f"archive: damaged study {study!r} in {path} ({_short(exc)})") from None
    return StudyResult(name=study, definition=str(definition), analyses=analyses, attrs=attrs)


def validate(path) -> list[StudySummary]:
    """Read every dataset of every study; raise :class:`ArchiveError` on any damage."""
    studies = list_studies(path)
    for s in studies:
        load(path, s.name)
    return studies


# -- comparison ------------------------------------------------------------------------------
@dataclass(frozen=True)
class Difference:
    """One differing variable of :func:`compare`."""

    study: str
    analysis: str
    variable: str
    reason: str  #: "missing", "shape", "units", "values"
    max_abs: float = math.nan
    max_rel: float = math.nan


def compare(a, b, *, study: str | None = None, rtol: float = 0.0, atol: float = 0.0) -> list[Difference]:
    """Differences between two archives (or two :class:`StudyResult`); empty when equal.

    Values are equal when ``|x - y| <= atol + rtol |y|`` everywhere (NaN equals NaN); with
    the default tolerances the comparison is bit for bit.
    """
    ra = _results(a, study)
    rb = _results(b, study)
    out: list[Difference] = []
    for name in sorted(set(ra) | set(rb)):
        if name not in ra or name not in rb:
            out.append(Difference(name, "", "", "missing"))
            continue
        x, y = ra[name], rb[name]
        for kind in sorted(set(x.analyses) | set(y.analyses)):
            if kind not in x.analyses or kind not in y.analyses:
                out.append(Difference(name, kind, "", "missing"))
                continue
            dx, dy = x.analyses[kind], y.analyses[kind]
            vx = {**dx.coords, **dx.data_vars}
            vy = {**dy.coords, **dy.data_vars}
            for v in sorted(set(vx) | set(vy)):
                if v not in vx or v not in vy:
                    out.append(Difference(name, kind, v, "missing"))
                    continue
                p, q = vx[v], vy[v]
                if p.data.shape != q.data.shape or p.dims != q.dims:
                    out.append(Difference(name, kind, v, "shape"))
                elif p.units != q.units:
                    out.append(Difference(name, kind, v, "units"))
                else:
                    d = _value_diff(p.data, q.data, rtol, atol)
                    if d is not None:
                        out.append(Difference(name, kind, v, "values", *d))
    return out


def _results(src, study: str | None) -> dict[str, StudyResult]:
    if isinstance(src, StudyResult):
        return {src.name: src}
    if isinstance(src, Mapping):
        return dict(src)
    names = [study] if study else [s.name for s in list_studies(src)]
    return {n: load(src, n) for n in names}


def _value_diff(p: np.ndarray, q: np.ndarray, rtol: float, atol: float):
    if p.dtype == np.bool_ or q.dtype == np.bool_:
        n = int(np.count_nonzero(p != q))
        return (float(n), math.nan) if n else None
    p = p.astype(complex if np.iscomplexobj(p) or np.iscomplexobj(q) else float)
    q = q.astype(p.dtype)
    both_nan = np.isnan(p) & np.isnan(q)
    same = (p == q) | both_nan
    if same.all():
        return None
    with np.errstate(invalid="ignore", over="ignore"):
        err = np.where(same, 0.0, np.abs(p - q))
        err = np.where(np.isnan(err), np.inf, err)
        ok = err <= atol + rtol * np.abs(q)
        if ok.all():
            return None
        rel = err / np.where(np.abs(q) > 0, np.abs(q), np.inf)
    return float(err.max()), float(np.nanmax(rel))


def studies_in(path) -> list[str]:
    """Names of the studies in an archive."""
    return [s.name for s in list_studies(path)]


__all__ = ["Variable", "Dataset", "StudyResult", "StudySummary", "Difference", "FORMAT_NAME", "FORMAT_VERSION",
           "write", "load", "list_studies", "validate", "compare", "info", "atomic_write", "check_header",
           "studies_in"]
