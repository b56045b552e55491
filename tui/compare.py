"""Comparing two studies by their coordinates (the Archive tab's compare).

Two studies are compared where their coordinates match, never by array position:

* case dimensions (a swept parameter, the damping factors ``cda``, the net buoyancy of a
  current study, the ``case`` index of a zip study, matched by its parameter values) are
  matched by value; values only in one study are stated, not compared;
* grid dimensions (wavelength, omega, h_1/3, time, current speed) are interpolated
  linearly: the second study's values at the first study's grid points inside the second's
  range (points outside it are stated, not extrapolated);
* a variable with other dimensions, or a dimension one study lacks, cannot be compared and
  is stated as such.

:func:`compare_studies` returns the differences per variable and the overlaid curves
the Archive tab draws.  (The CLI half of issue 13 may move a library version of this into
``moored_body``; the TUI calls only this module.)
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import interp1d

from .core import CASE_PARAMETERS

#: dimensions matched by value (everything else numeric and monotonic is interpolated)
MATCHED_DIMS = frozenset({*CASE_PARAMETERS, "case", "cda", "net_buoyancy", "coupled_mode"})
#: relative tolerance of "the same coordinate value"
COORD_RTOL = 1e-9


@dataclass(frozen=True)
class VariableDiff:
    """One variable of one analysis compared at matching coordinates.

    ``max_abs`` (the variable's unit) and ``max_rel`` (|a - b| / max(|a|, |b|)) over the
    ``compared`` points; ``nan_mismatch`` points are NaN in one study only; ``reason`` is
    empty when the values could be compared, else why not.
    """

    analysis: str
    variable: str
    units: str = ""
    compared: int = 0
    max_abs: float = 0.0
    max_rel: float = 0.0
    nan_mismatch: int = 0
    interpolated: tuple[str, ...] = ()
    reason: str = ""

    @property
    def differs(self) -> bool:
        return bool(self.reason) or self.max_abs > 0 or self.nan_mismatch > 0

    def text(self) -> str:
        head = f"{self.analysis}/{self.variable}"
        if self.reason:
            return f"{head}: not compared ({self.reason})"
        interp = f", {' and '.join(self.interpolated)} interpolated" if self.interpolated else ""
        nan = f", NaN in one study at {self.nan_mismatch} points" if self.nan_mismatch else ""
        u = f" {self.units}" if self.units and self.units != "1" else ""
        return (f"{head}: max |diff| {self.max_abs:.3g}{u}, max rel {self.max_rel:.3g} "
                f"at {self.compared} matching points{interp}{nan}")


@dataclass
class Comparison:
    """Everything :func:`compare_studies` found: per-variable differences, the notes on
    coordinates (values only in one study, points out of range), and the matched cases."""

    a: str
    b: str
    diffs: list[VariableDiff] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    only_in: dict[str, list[str]] = field(default_factory=dict)

    @property
    def differences(self) -> list[VariableDiff]:
        return [d for d in self.diffs if d.differs]

    def text(self, limit: int = 12) -> str:
        diffs = self.differences
        if not diffs and not self.notes and not self.only_in:
            return f"{self.a} and {self.b}: identical at every coordinate (bit for bit)."
        lines = [f"{self.a} vs {self.b}: {len(diffs)} of {len(self.diffs)} variables differ at matching coordinates"]
        lines += [f"  {n}" for n in self.notes]
        lines += [f"  {d.text()}" for d in diffs[:limit]]
        if len(diffs) > limit:
            lines.append(f"  ... and {len(diffs) - limit} more")
        return "\n".join(lines)


def _coord(ds, dim: str, n: int) -> np.ndarray:
    c = ds.coords.get(dim)
    return np.asarray(c.data) if c is not None else np.arange(n)


def _case_keys(ds, n: int) -> list[tuple]:
    """Zip studies: each case's parameter values (the auxiliary coordinates) as its key."""
    aux = [np.asarray(ds.data_vars[a].data) for a in ds.aux_coords if a in ds.data_vars]
    if not aux:
        return [(i,) for i in range(n)]
    return [tuple(float(v[i]) for v in aux) for i in range(n)]


def _match(ca: np.ndarray, cb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Indices (ia, ib) of equal coordinate values (relative tolerance COORD_RTOL)."""
    ia, ib = [], []
    for i, v in enumerate(ca):
        hit = np.flatnonzero(np.isclose(cb, v, rtol=COORD_RTOL, atol=0.0) | (cb == v))
        if hit.size:
            ia.append(i)
            ib.append(int(hit[0]))
    return np.asarray(ia, dtype=int), np.asarray(ib, dtype=int)


def _fmt_values(dim: str, vals) -> str:
    vals = list(vals)
    shown = ", ".join(f"{v:.6g}" if isinstance(v, float) else str(v) for v in vals[:6])
    return f"{dim} = {shown}" + (" ..." if len(vals) > 6 else "")


class _Aligner:
    """How the dims of one analysis line up between the two studies."""

    def __init__(self, kind: str, da, db, cmp: Comparison) -> None:
        self.kind, self.da, self.db, self.cmp = kind, da, db, cmp
        self.plan: dict[str, tuple] = {}

    def dim(self, dim: str, na: int, nb: int):
        """("take", ia, ib) or ("interp", ia, ca_pts, cb) or None (cannot align)."""
        if dim in self.plan:
            return self.plan[dim]
        plan = None
        if dim == "case" and (self.da.aux_coords or self.db.aux_coords):
            ka, kb = _case_keys(self.da, na), _case_keys(self.db, nb)
            idx = {k: j for j, k in enumerate(kb)}
            ia = np.asarray([i for i, k in enumerate(ka) if k in idx], dtype=int)
            ib = np.asarray([idx[ka[i]] for i in ia], dtype=int)
            self._note_only(dim, [ka[i] for i in range(na) if i not in set(ia.tolist())],
                            [kb[j] for j in range(nb) if j not in set(ib.tolist())])
            plan = ("take", ia, ib)
        else:
            ca, cb = _coord(self.da, dim, na), _coord(self.db, dim, nb)
            if ca.shape == cb.shape and np.array_equal(ca, cb):
                plan = ("take", np.arange(na), np.arange(nb))
            elif dim in MATCHED_DIMS or ca.dtype.kind not in "fi" or cb.dtype.kind not in "fi":
                ia, ib = _match(ca, cb)
                self._note_only(dim, [float(ca[i]) for i in range(na) if i not in set(ia.tolist())],
                                [float(cb[j]) for j in range(nb) if j not in set(ib.tolist())])
                plan = ("take", ia, ib)
            else:
                order = np.argsort(cb)
                lo, hi = float(cb.min()), float(cb.max())
                inside = (ca >= lo) & (ca <= hi)
                if (~inside).any():
                    self.cmp.notes.append(f"{self.kind}: {int((~inside).sum())} of {na} {dim} points outside the "
                                          f"second study's {lo:.4g}..{hi:.4g}: not compared")
                plan = ("interp", np.flatnonzero(inside), ca[inside], order, cb[order])
        self.plan[dim] = plan
        return plan

    def _note_only(self, dim: str, only_a: list, only_b: list) -> None:
        for who, vals in ((self.cmp.a, only_a), (self.cmp.b, only_b)):
            if vals:
                key = f"{self.kind}: only in {who}"
                text = _fmt_values(dim, vals)
                if text not in self.cmp.only_in.setdefault(key, []):
                    self.cmp.only_in[key].append(text)


def _pair(al: _Aligner, va, vb) -> tuple[np.ndarray, np.ndarray, tuple[str, ...]] | str:
    """The two arrays on common coordinates, or the reason they cannot be put on them."""
    if tuple(va.dims) != tuple(vb.dims):
        return f"dims {va.dims} vs {vb.dims}"
    a, b = np.asarray(va.data), np.asarray(vb.data)
    if a.dtype.kind == "b" or b.dtype.kind == "b":
        a, b = a.astype(float), b.astype(float)
    interpolated = []
    for axis, dim in enumerate(va.dims):
        plan = al.dim(dim, a.shape[axis], b.shape[axis])
        if plan[0] == "take":
            a, b = np.take(a, plan[1], axis=axis), np.take(b, plan[2], axis=axis)
        else:
            _, ia, pts, order, cb = plan
            a = np.take(a, ia, axis=axis)
            bb = np.take(b, order, axis=axis)
            if cb.size < 2:
                return f"{dim}: one grid point in the second study"
            b = interp1d(cb, bb, axis=axis, assume_sorted=True)(pts) if pts.size else np.take(bb, [], axis=axis)
            interpolated.append(dim)
    return a, b, tuple(interpolated)


def compare_studies(a, b, *, name_a: str = "", name_b: str = "") -> Comparison:
    """Compare StudyResults ``a`` and ``b`` at matching coordinates (see the module docstring)."""
    cmp = Comparison(name_a or a.name, name_b or b.name)
    for kind in [k for k in a.analyses if k not in b.analyses]:
        cmp.notes.append(f"{kind}: only in {cmp.a}")
    for kind in [k for k in b.analyses if k not in a.analyses]:
        cmp.notes.append(f"{kind}: only in {cmp.b}")
    for kind in [k for k in a.analyses if k in b.analyses]:
        da, db = a.analyses[kind], b.analyses[kind]
        al = _Aligner(kind, da, db, cmp)
        for name, va in da.data_vars.items():
            if name in da.aux_coords:
                continue
            vb = db.data_vars.get(name)
            if vb is None:
                cmp.diffs.append(VariableDiff(kind, name, va.units, reason=f"not in {cmp.b}"))
                continue
            got = _pair(al, va, vb)
            if isinstance(got, str):
                cmp.diffs.append(VariableDiff(kind, name, va.units, reason=got))
                continue
            x, y, interp = got
            if x.size == 0:
                cmp.diffs.append(VariableDiff(kind, name, va.units, reason="no matching coordinates"))
                continue
            fx, fy = np.isfinite(x), np.isfinite(y)
            both = fx & fy
            d = np.abs(x - y)[both]
            scale = np.maximum(np.abs(x), np.abs(y))[both]
            rel = np.divide(d, scale, out=np.zeros_like(d, dtype=float), where=scale > 0)
            cmp.diffs.append(VariableDiff(kind, name, va.units, compared=int(both.sum()),
                                          max_abs=float(d.max()) if d.size else 0.0,
                                          max_rel=float(rel.max()) if rel.size else 0.0,
                                          nan_mismatch=int((fx != fy).sum()), interpolated=interp))
    for key, texts in cmp.only_in.items():
        cmp.notes.append(f"{key}: " + "; ".join(texts))
    return cmp


#: (analysis, variable pattern, grid dim) of the overlaid curves, in order of preference
OVERLAY = (("rao", "{mode}", ("wavelength", "omega")), ("seaway", "significant_{mode}", ("hs",)),
           ("time_domain", "{mode}", ("time",)), ("current", "cable_tension", ("speed",)))
MAX_OVERLAID = 4


@dataclass(frozen=True)
class Overlay:
    """Curves of both studies at matching cases (SI): ``curves`` are (study, case, x, y), the
    case as ((dimension, value), ...) - the swept parameters' SI values, or the zip case's
    parameter values under the dimension "case"."""

    analysis: str
    variable: str
    grid: str
    units: str
    curves: tuple[tuple[str, tuple, np.ndarray, np.ndarray], ...]
    matched: int


def _curves(ds, var: str, grid: str) -> dict[tuple, tuple[np.ndarray, np.ndarray, tuple]]:
    """Case key -> (x, |y| over the grid at the first damping factor / net buoyancy, case) of one study."""
    v = ds.data_vars[var]
    data = np.abs(np.asarray(v.data, dtype=complex if np.iscomplexobj(v.data) else float))
    dims = list(v.dims)
    if grid not in dims:
        return {}
    x = _coord(ds, grid, data.shape[dims.index(grid)])
    case_dims = [d for d in dims if d != grid and d in MATCHED_DIMS and d not in ("cda", "net_buoyancy")]
    other = [d for d in dims if d != grid and d not in case_dims]
    # the first damping factor / net buoyancy (as the study table does), the grid last
    for d in other:
        data = np.take(data, 0, axis=dims.index(d))
        dims.remove(d)
    data = np.moveaxis(data, dims.index(grid), -1)
    dims.remove(grid)
    out = {}
    shape = data.shape[:-1]
    for idx in np.ndindex(*shape) if shape else [()]:
        key, parts = [], []
        for d, i in zip(dims, idx):
            if d == "case":
                k = _case_keys(ds, data.shape[dims.index("case")])[i]
                key.append(k)
                aux = [a for a in ds.aux_coords if a in ds.data_vars]
                parts += list(zip(aux, k)) if aux else [("case", k[0])]
            else:
                c = float(_coord(ds, d, shape[dims.index(d)])[i])
                key.append(float(f"{c:.12g}"))  # equal to 12 digits: the same coordinate
                parts.append((d, c))
        out[tuple(key)] = (x, data[idx], tuple(parts))
    return out


def overlay(a, b, mode: str = "pitch", *, name_a: str = "A", name_b: str = "B") -> Overlay | None:
    """Overlaid curves of ``mode`` from both studies at their matching cases (the first kind of
    :data:`OVERLAY` both hold); None when they share none."""
    for kind, pattern, grids in OVERLAY:
        da, db = a.analyses.get(kind), b.analyses.get(kind)
        var = pattern.format(mode=mode)
        if da is None or db is None or var not in da.data_vars or var not in db.data_vars:
            continue
        grid = next((g for g in grids if g in da.data_vars[var].dims and g in db.data_vars[var].dims), None)
        if grid is None:
            continue
        ca, cb = _curves(da, var, grid), _curves(db, var, grid)
        common = [k for k in ca if k in cb]
        if not common:
            continue
        pick = [common[int(i)] for i in np.unique(np.linspace(0, len(common) - 1,
                                                               min(len(common), MAX_OVERLAID)).round())]
        curves = []
        for k in pick:
            for who, src in ((name_a, ca), (name_b, cb)):
                x, y, label = src[k]
                curves.append((who, label, x, y))
        return Overlay(kind, var, grid, da.data_vars[var].units, tuple(curves), len(common))
    return None


__all__ = ["Comparison", "VariableDiff", "Overlay", "compare_studies", "overlay", "MATCHED_DIMS"]
