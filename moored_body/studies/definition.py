"""Parameter studies: a base case, sweep axes, and the analyses to run on every case.

A :class:`Study` is the one description shared by the TOML files, the Python API, the
command line (``moored-body study run``) and the TUI.  It is validated completely when it
is built (every case is constructed, every analysis setting range-checked), so a study
that starts never fails on its input half-way.

Everything inside a :class:`Study` is SI.  A TOML file may say ``units = "us"`` at the
top; its numbers are then read in the report's units (ft, lbf, deg, knot, s) and
converted once, here.  :func:`dumps` always writes SI.

TOML layout (see ``docs/archive.md`` and ``docs/examples/*.toml``)::

    name = "cable_length"            # group name in the archive
    title = "Pitch against cable length"
    units = "us"                     # optional, default "si"
    mode = "grid"                    # "grid" (outer product) or "zip" (axes in lockstep)
    batch_size = 256                 # cases per work unit (fixed: results do not depend on workers)

    [base]                           # changes to Scheme A (Case.replace field names)
    depth = 120.0

    [[axes]]
    name = "cable_length"
    values = [10.0, 20.0, 50.0]      # or: start = 10.0, stop = 50.0, num = 5 [, spacing = "log"]

    [analyses.rao]
    wavelength = { start = 100.0, stop = 3000.0, num = 120 }   # or omega = ...
    cda = [0.2, 1.0, 2.0]

    [analyses.seaway]
    hs = { start = 1.0, stop = 40.0, num = 40 }
    cda = [0.2, 2.0]

Several studies can share one file as ``[[study]]`` tables (``moored-body reproduce``
writes its whole case set that way); :func:`load_many` reads both forms.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..model import parameters
from ..model.body import Case, scheme_a
from ..model.casefile import load_case
from ..model.errors import ParameterError
from ..model.units import (
    Quantity,
)
from .analyses import REGISTRY, SPECS, current, natural_frequencies, rao, seaway, spectrum, time_domain
from .spec import StudyError, parameter_message

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

log = logging.getLogger(__name__)

#: Case parameters a study may set or sweep, with their quantity (units): the one table of model.parameters.
CASE_PARAMETERS: dict[str, Quantity] = {p.name: p.quantity for p in parameters.CASE_PARAMETERS}

#: Report's band for the seaway RAOs, 0.25 to 1.4 rad/s ("Motion in a seaway").
OMEGA_BAND_A = (0.25, 1.4)
MODES = ("grid", "zip")
MAX_CASES = 10_000_000
#: studies up to this many cases keep their Case objects in memory (about 2 kB each)
CACHE_MAX_CASES = 100_000


# -- settings ---------------------------------------------------------------------------
@dataclass(frozen=True, kw_only=True)
class SweepAxis:
    """One sweep axis over a case parameter.

    Parameters
    ----------
    name : str
        A key of :data:`CASE_PARAMETERS` (a :meth:`Case.replace` field).
    values : tuple of float
        SI values (unit of the parameter, e.g. m, N, rad); ``inf`` allowed for depth and cable_length.
    """

    name: str
    values: tuple[float, ...]

    def __post_init__(self) -> None:
        if self.name not in CASE_PARAMETERS:
            raise StudyError(f"axes.name: allowed one of {', '.join(CASE_PARAMETERS)}. Got: {self.name!r}")
        vals = tuple(float(v) for v in np.atleast_1d(np.asarray(self.values, dtype=float)))
        if not vals:
            raise StudyError(f"axes.{self.name}.values: allowed at least one value. Got: []")
        if any(math.isnan(v) for v in vals):
            raise StudyError(f"axes.{self.name}.values: allowed numbers. Got: nan")
        object.__setattr__(self, "values", vals)

    @property
    def unit(self) -> str:
        return CASE_PARAMETERS[self.name].si


NaturalFrequencyAnalysis = natural_frequencies.Spec
RAOAnalysis = rao.Spec
SeawayAnalysis = seaway.Spec
TimeDomainAnalysis = time_domain.Spec
CurrentAnalysis = current.Spec
SpectrumAnalysis = spectrum.Spec
#: analysis kind -> its spec (the analyses' modules own them)
ANALYSES = SPECS
Analysis = (NaturalFrequencyAnalysis | RAOAnalysis | SeawayAnalysis | TimeDomainAnalysis | CurrentAnalysis
            | SpectrumAnalysis)


@dataclass(frozen=True, kw_only=True)
class Study:
    """A parameter study.

    Parameters
    ----------
    name : str
        Identifier, the study's group name in an archive (letters, digits, ``_ - .``).
    title : str
    base : dict
        Changes to the report's Scheme A (:func:`moored_body.model.body.scheme_a` keywords, SI).
    axes : tuple of SweepAxis
    mode : "grid" | "zip"
        Outer product of the axes, or the axes in lockstep (equal lengths).
    analyses : tuple of analysis settings
        At most one of each kind.
    batch_size : int
        Cases per work unit.  Batches depend on the study only, never on the executor.
    case_file : str or None
        A case file (TOML, :mod:`moored_body.model.casefile`) whose case ``base`` and the axes change,
        instead of Scheme A (the study file's ``case = "file.toml"``, relative to the study file).
    """

    name: str = "study"
    title: str = ""
    base: Mapping[str, float] = field(default_factory=dict)
    axes: tuple[SweepAxis, ...] = ()
    mode: str = "grid"
    analyses: tuple[Analysis, ...] = field(default_factory=lambda: (NaturalFrequencyAnalysis(), RAOAnalysis()))
    batch_size: int = 256
    case_file: str | None = None

    def __post_init__(self) -> None:
        if self.case_file is not None:
            try:
                load_case(self.case_file)
            except ParameterError as exc:
                raise StudyError(f"case: {exc}") from None
        if not (isinstance(self.name, str) and self.name and all(c.isalnum() or c in "_-." for c in self.name)
                and not self.name.startswith(".")):
            raise StudyError(f"name: allowed letters, digits, '_', '-', '.'. Got: {self.name!r}")
        base = dict(self.base)
        for k, v in base.items():
            if k not in CASE_PARAMETERS:
                raise StudyError(f"base.{k}: allowed keys {', '.join(CASE_PARAMETERS)}. Got: {k!r}")
            base[k] = float(v)
        object.__setattr__(self, "base", base)
        object.__setattr__(self, "axes", tuple(self.axes))
        object.__setattr__(self, "analyses", tuple(self.analyses))
        if self.mode not in MODES:
            raise StudyError(f"mode: allowed 'grid' or 'zip'. Got: {self.mode!r}")
        names = [a.name for a in self.axes]
        if len(set(names)) != len(names):
            raise StudyError(f"axes: allowed each parameter once. Got: {names}")
        if self.mode == "zip" and len({len(a.values) for a in self.axes}) > 1:
            raise StudyError("axes: allowed equal lengths in mode 'zip'. Got: "
                             + ", ".join(f"{a.name} ({len(a.values)})" for a in self.axes))
        kinds = [a.kind for a in self.analyses]
        if len(set(kinds)) != len(kinds):
            raise StudyError(f"analyses: allowed each kind once. Got: {kinds}")
        if not kinds:
            raise StudyError(f"analyses: allowed at least one of {', '.join(ANALYSES)}. Got: none")
        if not (isinstance(self.batch_size, int) and 1 <= self.batch_size <= 1_000_000):
            raise StudyError(f"batch_size: allowed an integer in [1, 1000000]. Got: {self.batch_size!r}")
        if self.n_cases > MAX_CASES:
            raise StudyError(f"axes: allowed at most {MAX_CASES} cases. Got: {self.n_cases}")
        self._validate_cases()

    # -- shape ------------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of the case array: one dimension per axis (grid), one ``case`` dimension (zip)."""
        if not self.axes:
            return (1,)
        if self.mode == "zip":
            return (len(self.axes[0].values),)
        return tuple(len(a.values) for a in self.axes)

    @property
    def dims(self) -> tuple[str, ...]:
        """Names of the case dimensions (axis names, or ``("case",)``)."""
        if self.mode == "grid" and self.axes:
            return tuple(a.name for a in self.axes)
        return ("case",)

    @property
    def n_cases(self) -> int:
        return int(np.prod(self.shape))

    def analysis(self, kind: str):
        """The settings of analysis ``kind`` or None."""
        return next((a for a in self.analyses if a.kind == kind), None)

    def case_parameters(self) -> dict[str, np.ndarray]:
        """Value of each swept parameter for every case, flat arrays (n_cases,) in SI."""
        if not self.axes:
            return {}
        if self.mode == "zip":
            return {a.name: np.asarray(a.values) for a in self.axes}
        grids = np.meshgrid(*[np.asarray(a.values) for a in self.axes], indexing="ij")
        return {a.name: g.ravel() for a, g in zip(self.axes, grids)}

    def _validate_cases(self) -> None:
        """Build every case now (so a study that starts never fails on its input); the list is
        kept for studies of up to :data:`CACHE_MAX_CASES` cases, larger ones are checked in
        chunks and rebuilt per batch by the runner."""
        if self.n_cases <= CACHE_MAX_CASES:
            self.cases()
            return
        for i in range(0, self.n_cases, CACHE_MAX_CASES):
            self.cases(i, min(self.n_cases, i + CACHE_MAX_CASES))

    def __hash__(self) -> int:  # base (a dict) is not hashable; the canonical text is
        return hash(dumps(self))

    def __getstate__(self) -> dict:
        # the case cache is rebuilt where needed (workers build only their batch)
        return {k: v for k, v in self.__dict__.items() if k != "_cases"}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)

    def cases(self, start: int = 0, stop: int | None = None) -> list[Case]:
        """The cases ``start:stop``, flat in C order of :attr:`shape` (all of them by default).

        The full list is built (and so validated) when the study is created and cached.
        """
        cached = self.__dict__.get("_cases")
        stop = self.n_cases if stop is None else stop
        if cached is not None:
            return cached[start:stop]
        pars = self.case_parameters()
        start0 = None if self.case_file is None else load_case(self.case_file).case
        try:
            base = _build_case(self.base, scheme_a() if start0 is None else start0, start0 is not None)
        except ParameterError as exc:
            raise StudyError(f"base.{exc.name}: {parameter_message(exc)}") from None
        out = []
        for i in range(start, stop):
            point = {k: float(v[i]) for k, v in pars.items()}
            try:
                out.append(_build_case({**self.base, **point}, scheme_a() if start0 is None else start0,
                                       start0 is not None) if point else base)
            except ParameterError as exc:
                where = ", ".join(f"{k}={_fmt(v)}" for k, v in point.items())
                raise StudyError(f"case {i} ({where}): {exc.name}: {parameter_message(exc)}") from None
        if start == 0 and stop == self.n_cases and self.n_cases <= CACHE_MAX_CASES:
            object.__setattr__(self, "_cases", out)
        return out

    def batches(self) -> list[tuple[int, int]]:
        """Deterministic ``(start, stop)`` case ranges of the work units."""
        n, b = self.n_cases, self.batch_size
        return [(i, min(n, i + b)) for i in range(0, n, b)]

    def replace(self, **changes) -> Study:
        return dataclasses.replace(self, **changes)




def _fmt(v: float) -> str:
    return "inf" if math.isinf(v) else f"{v:.6g}"


def _build_case(changes: Mapping[str, float], start: Case, from_start: bool = False) -> Case:
    """The case of one grid point.

    Rules beyond :meth:`Case.replace`: an infinite ``cable_length`` without a ``depth``
    means infinite depth; with a finite depth, a ``submergence`` and no ``cable_length``
    give ``cable_length = depth - submergence`` (so a depth sweep at constant submergence,
    the report's Figures 6-10, is one axis); with both given they must agree.
    """
    ch = dict(changes)
    if math.isinf(ch.get("cable_length", 0.0)) and "depth" not in ch:
        ch["depth"] = math.inf
    depth = ch.get("depth", start.mooring.depth)
    if "submergence" in ch and not math.isinf(depth):
        sub = ch.pop("submergence")
        if "cable_length" not in ch:
            ch["cable_length"] = depth - sub
            if not ch["cable_length"] > 0:
                raise ParameterError("submergence", sub, f"(0, {depth:g}) (less than depth)", "m")
        elif abs(ch["cable_length"] - (depth - sub)) > 1e-9 * depth:
            raise ParameterError("submergence", sub, f"depth - cable_length = {depth - ch['cable_length']:g} "
                                 "(or omitted)", "m")
    return start.replace(**ch) if from_start else scheme_a(**ch)






# -- TOML ---------------------------------------------------------------------------------
def _values(name: str, spec, q: Quantity, system: str) -> list[float]:
    """A list, a number, or ``{start, stop, num[, spacing]}`` in the file's units -> SI list."""
    if isinstance(spec, Mapping):
        unknown = set(spec) - {"start", "stop", "num", "spacing", "values"}
        if unknown:
            raise StudyError(f"{name}: allowed keys start, stop, num, spacing or values. Got: {sorted(unknown)}")
        if "values" in spec:
            return _values(name, spec["values"], q, system)
        try:
            start, stop, num = float(spec["start"]), float(spec["stop"]), spec["num"]
        except KeyError as exc:
            raise StudyError(f"{name}: allowed a list or {{start, stop, num}}. Got: missing {exc.args[0]}") from None
        if not (isinstance(num, int) and 1 <= num <= MAX_CASES):
            raise StudyError(f"{name}.num: allowed an integer in [1, {MAX_CASES}]. Got: {num!r}")
        spacing = spec.get("spacing", "linear")
        if spacing == "linear":
            arr = np.linspace(start, stop, num)
        elif spacing == "log":
            if not (start > 0 and stop > 0):
                raise StudyError(f"{name}: allowed start, stop > 0 with spacing 'log'. Got: {start}, {stop}")
            arr = np.geomspace(start, stop, num)
        else:
            raise StudyError(f"{name}.spacing: allowed 'linear' or 'log'. Got: {spacing!r}")
    else:
        items = spec if isinstance(spec, list) else [spec]
        try:
            arr = np.array([float(v) for v in items])
        except (TypeError, ValueError):
            raise StudyError(f"{name}: allowed numbers. Got: {spec!r}") from None
    return [float(v) for v in q.to_si(arr, system)]


def from_dict(data: Mapping[str, Any], *, units: str | None = None, root=None) -> Study:
    """Build a :class:`Study` from parsed TOML (numbers in ``units``, default the file's ``units``; a relative
    ``case`` file is found from ``root``, the study file's folder)."""
    d = dict(data)
    system = units or d.pop("units", "si")
    d.pop("units", None)
    if system not in ("si", "us"):
        raise StudyError(f"units: allowed 'si' or 'us'. Got: {system!r}")
    known = {"name", "title", "base", "axes", "mode", "analyses", "batch_size", "case"}
    unknown = set(d) - known
    if unknown:
        raise StudyError(f"{sorted(unknown)[0]}: allowed top-level keys {', '.join(sorted(known | {'units'}))}. "
                         f"Got: {sorted(unknown)[0]!r}")
    base = {}
    for k, v in dict(d.get("base", {})).items():
        if k not in CASE_PARAMETERS:
            raise StudyError(f"base.{k}: allowed keys {', '.join(CASE_PARAMETERS)}. Got: {k!r}")
        base[k] = _values(f"base.{k}", v, CASE_PARAMETERS[k], system)[0]
    axes = []
    for i, ax in enumerate(d.get("axes", [])):
        if not isinstance(ax, Mapping) or "name" not in ax:
            raise StudyError(f"axes[{i}]: allowed a table with 'name' and 'values' (or start/stop/num). Got: {ax!r}")
        nm = ax["name"]
        if nm not in CASE_PARAMETERS:
            raise StudyError(f"axes[{i}].name: allowed one of {', '.join(CASE_PARAMETERS)}. Got: {nm!r}")
        spec = ax["values"] if "values" in ax else {k: v for k, v in ax.items() if k != "name"}
        axes.append(SweepAxis(name=nm, values=tuple(_values(f"axes.{nm}", spec, CASE_PARAMETERS[nm], system))))
    analyses = []
    for kind, settings in dict(d.get("analyses", {"natural_frequencies": {}, "rao": {}})).items():
        if kind not in ANALYSES:
            raise StudyError(f"analyses.{kind}: allowed {', '.join(ANALYSES)}. Got: {kind!r}")
        analyses.append(_analysis_from_dict(kind, dict(settings or {}), system))
    kw = {k: d[k] for k in ("name", "title", "mode", "batch_size") if k in d}
    if "case" in d:
        if not isinstance(d["case"], str):
            raise StudyError(f"case: allowed the path of a case file (TOML). Got: {d['case']!r}")
        path = Path(d["case"]) if root is None or Path(d["case"]).is_absolute() else Path(root) / d["case"]
        kw["case_file"] = str(path.resolve())
    return Study(base=base, axes=tuple(axes), analyses=tuple(analyses), **kw)


def _analysis_from_dict(kind: str, s: dict, system: str):
    cls = ANALYSES[kind]
    allowed = {f.name for f in dataclasses.fields(cls) if f.init}
    if kind == "rao":
        allowed = (allowed - {"grid", "values"}) | {"omega", "wavelength"}
    unknown = set(s) - allowed
    if unknown:
        raise StudyError(f"analyses.{kind}.{sorted(unknown)[0]}: allowed keys {', '.join(sorted(allowed))}. "
                         f"Got: {sorted(unknown)[0]!r}")
    out: dict[str, Any] = {}
    for k, v in s.items():
        q = REGISTRY[kind].QUANTITIES.get(k)
        if k in ("waves", "settings"):
            qs = time_domain.WAVE_QUANTITIES if k == "waves" else time_domain.SETTINGS_QUANTITIES
            out[k] = {kk: (qs[kk].to_si(float(vv), system) if kk in qs else vv) for kk, vv in dict(v).items()}
        elif q is None:
            out[k] = v
        elif isinstance(v, (list, Mapping)) or k in ("hs", "cda", "speeds", "omega", "wavelength", "net_buoyancy"):
            out[k] = tuple(_values(f"analyses.{kind}.{k}", v, q, system))
        else:
            out[k] = _values(f"analyses.{kind}.{k}", v, q, system)[0]
    if kind == "rao":
        if "omega" in out and "wavelength" in out:
            raise StudyError("analyses.rao: allowed one of omega or wavelength. Got: both")
        for g in ("omega", "wavelength"):
            if g in out:
                out["grid"], out["values"] = g, out.pop(g)
    try:
        return cls(**out)
    except TypeError as exc:
        raise StudyError(f"analyses.{kind}: {exc}") from None


def to_dict(study: Study) -> dict[str, Any]:
    """The TOML-ready dictionary of a study (SI, ``units = "si"``; inf as the float inf)."""
    analyses: dict[str, Any] = {}
    for a in study.analyses:
        s = {f.name: getattr(a, f.name) for f in dataclasses.fields(a) if f.init}
        if a.kind == "rao":
            s = {a.grid: list(a.values), "cda": list(a.cda)}
        s = {k: (list(v) if isinstance(v, tuple) else dict(v) if isinstance(v, Mapping) else v)
             for k, v in s.items() if v is not None}
        analyses[a.kind] = s
    out = {} if study.case_file is None else {"case": study.case_file}
    return out | {
        "name": study.name, "title": study.title, "units": "si", "mode": study.mode,
        "batch_size": study.batch_size, "base": dict(study.base),
        "axes": [{"name": a.name, "values": list(a.values)} for a in study.axes],
        "analyses": analyses,
    }


def dumps(study: Study | Sequence[Study]) -> str:
    """TOML text of one study, or of several as ``[[study]]`` tables (SI)."""
    import tomli_w

    if isinstance(study, Study):
        return tomli_w.dumps(to_dict(study))
    return tomli_w.dumps({"study": [to_dict(s) for s in study]})


def loads_many(text: str, root=None) -> list[Study]:
    """Studies from TOML text (one study, or ``[[study]]`` tables; a top-level ``units`` applies to all)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise StudyError(f"study file: allowed valid TOML. Got: {exc}") from None
    if "study" in data:
        system = data.get("units")
        extra = set(data) - {"study", "units", "title"}
        if extra:
            raise StudyError(f"{sorted(extra)[0]}: allowed 'study', 'units', 'title' beside [[study]]. "
                             f"Got: {sorted(extra)[0]!r}")
        studies = [from_dict(s, units=s.get("units", system), root=root) for s in data["study"]]
    else:
        studies = [from_dict(data, root=root)]
    names = [s.name for s in studies]
    if len(set(names)) != len(names):
        raise StudyError(f"study.name: allowed distinct names. Got: {names}")
    return studies


def loads(text: str) -> Study:
    """One study from TOML text."""
    studies = loads_many(text)
    if len(studies) != 1:
        raise StudyError(f"study file: allowed exactly one study here. Got: {len(studies)}")
    return studies[0]


def study_of(result) -> Study:
    """The :class:`Study` an archived :class:`~moored_body.studies.archive.StudyResult` came from."""
    return loads(result.definition)


def load_many(path) -> tuple[list[Study], str]:
    """Studies of a TOML file and its verbatim text."""
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except OSError as exc:
        raise StudyError(f"study file: allowed a readable file. Got: {path!s} ({exc.strerror})") from None
    return loads_many(text, root=Path(path).parent), text


def load(path) -> Study:
    studies, _ = load_many(path)
    if len(studies) != 1:
        raise StudyError(f"study file: allowed exactly one study. Got: {len(studies)} in {path!s}")
    return studies[0]


__all__ = ["Study", "SweepAxis", "NaturalFrequencyAnalysis", "RAOAnalysis", "SeawayAnalysis",
           "TimeDomainAnalysis", "CurrentAnalysis", "SpectrumAnalysis", "StudyError", "CASE_PARAMETERS", "ANALYSES",
           "from_dict", "to_dict", "dumps", "loads", "loads_many", "load", "load_many"]
