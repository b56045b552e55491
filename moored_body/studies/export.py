"""Tidy CSV tables of a study's analyses, shared by ``moored-body archive export`` and the TUI's export.

One block per distinct set of dimensions of an analysis: a comment row naming the study, the analysis and
the dimensions, a row of column names, a row of units, then one row per element. The coordinates come
first (a meshgrid of the dimension coordinates), then every variable over those dimensions; the auxiliary
case coordinates of zip studies are repeated as columns; a complex variable gives ``_re``, ``_im``, ``_abs``
and ``_phase_deg`` columns. Numbers are written with the shortest text that reads back to the same double.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Callable, Iterable, Iterator
from typing import TextIO

import numpy as np

from .archive import Dataset, StudyResult

Block = tuple[tuple[str, ...], dict[str, np.ndarray], dict[str, str]]


def blocks(ds: Dataset) -> Iterator[Block]:
    """``(dims, columns, units)`` of each tidy table of one analysis (see the module docstring)."""
    groups: dict[tuple[str, ...], list[str]] = {}
    for name, v in ds.data_vars.items():
        if name not in ds.aux_coords:
            groups.setdefault(tuple(v.dims), []).append(name)
    for dims, names in sorted(groups.items(), key=lambda kv: (len(kv[0]), kv[0])):
        coords = [np.asarray(ds.coords[d].data) for d in dims]
        shape = tuple(c.size for c in coords)
        grids = np.meshgrid(*coords, indexing="ij") if dims else []
        cols: dict[str, np.ndarray] = {d: g.ravel() for d, g in zip(dims, grids)}
        units: dict[str, str] = {d: ds.coords[d].units for d in dims}
        for name in [*ds.aux_coords, *names]:
            v = ds.data_vars[name]
            if not set(v.dims) <= set(dims):
                continue
            data = np.asarray(v.data)
            # v's dims in the block's order, then broadcast over the block's other dims
            data = np.moveaxis(data.reshape(data.shape + (1,) * (len(dims) - data.ndim)),
                               list(range(data.ndim)), [dims.index(d) for d in v.dims])
            data = np.broadcast_to(data, shape) if dims else data.reshape(())
            flat = np.ravel(data)
            if np.iscomplexobj(flat):
                for suffix, part, unit in (("_re", flat.real, v.units), ("_im", flat.imag, v.units),
                                           ("_abs", np.abs(flat), v.units),
                                           ("_phase_deg", np.degrees(np.angle(flat)), "deg")):
                    cols[name + suffix], units[name + suffix] = part, unit
            else:
                cols[name], units[name] = flat, v.units
        yield dims, cols, units


def csv_number(x) -> str:
    """A number as CSV text: booleans 1/0, integers as such, floats by ``repr`` (``nan``, ``inf``, ``-inf``)."""
    if isinstance(x, (bool, np.bool_)):
        return "1" if x else "0"
    if isinstance(x, (int, np.integer)):
        return str(int(x))
    v = float(x)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    return repr(v)  # shortest text that reads back to the same double


def write_csv(out: TextIO, result: StudyResult, kinds: Iterable[str] | None = None,
              convert: Callable[[np.ndarray, str], tuple[np.ndarray, str]] | None = None) -> None:
    """Write the CSV blocks of the analyses ``kinds`` (default all) of ``result`` to the text stream ``out``.

    ``convert(values, unit) -> (values, unit)``: a display-unit conversion applied to every column (the
    CLI's ``--units us``); None writes SI.
    """
    w = csv.writer(out)
    first = True
    for kind in (list(result.analyses) if kinds is None else list(kinds)):
        for dims, cols, units in blocks(result.analyses[kind]):
            if convert is not None:
                for c in cols:
                    cols[c], units[c] = convert(cols[c], units[c])
            if not first:
                w.writerow([])
            first = False
            w.writerow([f"# study {result.name}; analysis {kind}; dims ({' '.join(dims)}); rows: names, units, "
                        "values"])
            w.writerow(list(cols))
            w.writerow([units[c] for c in cols])
            data = [np.asarray(cols[c]) for c in cols]
            n = data[0].size if data else 0
            for j in range(n):
                w.writerow([csv_number(col[j]) for col in data])


__all__ = ["blocks", "csv_number", "write_csv", "Block"]
