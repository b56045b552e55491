"""Study results for display: the table (swept parameters, natural frequencies, RAO peaks,
seaway maxima) and the overlaid curves of a :class:`moored_body.archive.StudyResult`,
shared by the Study and Archive tabs.  Unit conversion only, no physics."""

from __future__ import annotations

import numpy as np
from rich.text import Text
from textual.widgets import DataTable

from moored_body.units import FREQUENCY, LENGTH

from .jobs import optional_module
from .model import fmt
from .plots import AMPLITUDE_QUANTITY, RAO_QUANTITY, StudyPlot, unit_label

TABLE_ROWS = 200
MAX_CURVES = 9


def study_parameters() -> dict:
    """The study layer's case parameters and their quantities (``moored_body.study.CASE_PARAMETERS``)."""
    mod = optional_module("moored_body.study")
    return dict(getattr(mod, "CASE_PARAMETERS", {}))


def _param_columns(result) -> list[tuple[str, np.ndarray, str]]:
    """(name, flat SI values, SI unit) of each swept parameter of a StudyResult."""
    ds = next(iter(result.analyses.values()), None)
    if ds is None:
        return []
    dims = tuple(result.attrs.get("dims", ()))
    shape = tuple(int(s) for s in np.atleast_1d(result.attrs.get("shape", ())))
    cols = []
    if dims and dims != ("case",) and all(d in ds.coords for d in dims):
        grids = np.meshgrid(*[ds.coords[d].data for d in dims], indexing="ij")
        cols = [(d, g.ravel(), ds.coords[d].units) for d, g in zip(dims, grids)]
    else:
        n = int(np.prod(shape)) if shape else 0
        for name, v in ds.data_vars.items():
            if v.dims == dims and name not in ("pitch", "surge", "sway_yaw") and v.data.size == n:
                cols.append((name, v.data.ravel(), v.units))
    return cols


def _labels(params, pick, quantities, system: str) -> list[str]:
    out = []
    for i in pick:
        parts = []
        for name, vals, _ in params:
            qq = quantities.get(name)
            parts.append(f"{name}={fmt(qq.from_si(float(vals[i]), system) if qq else float(vals[i]), 4)}")
        out.append(", ".join(parts) or f"case {i}")
    return out


def show_result(result, table: DataTable, plot: StudyPlot, system: str, mode: str = "pitch") -> None:
    """Fill ``table`` and ``plot`` from a :class:`moored_body.archive.StudyResult`.

    Table: swept parameters (display units), natural frequencies (rad/s), the peak |RAO| of
    ``mode`` over the grid and damping factors, the largest significant amplitude of ``mode``
    over h_1/3 and damping factors.  Plot: overlaid |RAO| curves (first C_D A) of up to
    :data:`MAX_CURVES` cases, or the seaway envelope maximum against h_1/3 when there is no RAO.
    """
    params = _param_columns(result)
    quantities = study_parameters()
    table.clear(columns=True)
    cols = [f"{n} [{quantities[n].unit(system)}]" if n in quantities else f"{n} [{u}]" for n, _, u in params]
    nat = result.analyses.get("natural_frequencies")
    rao_ds = result.analyses.get("rao")
    sw_ds = result.analyses.get("seaway")
    sig_name = f"significant_{mode}"
    if sw_ds is not None and sig_name not in sw_ds.data_vars:
        sw_ds = None
    if nat is not None:
        cols += ["w pitch", "w surge", "w sway-yaw"]
    q = RAO_QUANTITY[mode]
    qs = AMPLITUDE_QUANTITY[mode]
    if rao_ds is not None:
        cols += [f"max |{mode}|/A [{unit_label(q, system, mode)}]"]
    if sw_ds is not None:
        cols += [f"max A_1/3 {mode} [{qs.unit(system)}]"]
    table.add_columns(*[Text(c) for c in cols])  # Text: no markup in '[unit]'
    n = int(result.attrs.get("n_cases", len(params[0][1]) if params else 1))
    peak = sig = None
    if rao_ds is not None and mode in rao_ds.data_vars:
        a = np.abs(rao_ds.data_vars[mode].data).reshape(n, -1)
        peak = q.from_si(np.nanmax(np.where(np.isfinite(a), a, np.nan), axis=1), system)
    if sw_ds is not None:
        sa = np.asarray(sw_ds.data_vars[sig_name].data, dtype=float).reshape(n, -1)
        sig = qs.from_si(np.nanmax(sa, axis=1), system)
    for i in range(min(n, TABLE_ROWS)):
        row = []
        for name, vals, _ in params:
            qq = quantities.get(name)
            row.append(fmt(qq.from_si(float(vals[i]), system) if qq else float(vals[i]), 5))
        if nat is not None:
            row += [f"{float(nat.data_vars[k].data.ravel()[i]):.3f}" for k in ("pitch", "surge", "sway_yaw")]
        if peak is not None:
            row.append(f"{peak[i]:.4g}")
        if sig is not None:
            row.append(f"{sig[i]:.4g}")
        table.add_row(*row)
    pick = np.unique(np.linspace(0, n - 1, min(n, MAX_CURVES)).round().astype(int))
    labels = _labels(params, pick, quantities, system)
    if rao_ds is not None and mode in rao_ds.data_vars:
        var = rao_ds.data_vars[mode]
        grid = var.dims[-1]
        x = rao_ds.coords[grid].data
        xq = LENGTH if grid == "wavelength" else FREQUENCY
        amp = np.abs(var.data).reshape(n, -1, x.size)
        plot.draw(xq.from_si(x, system), [q.from_si(amp[i, 0], system) for i in pick], labels,
                  title=f"{result.name}: |{mode}|/A, first C_D A ({len(pick)} of {n} cases)",
                  xlabel=f"{grid} [{xq.unit(system)}]", ylabel=f"[{unit_label(q, system, mode)}]")
    elif sw_ds is not None and "hs" in sw_ds.coords:
        hs = sw_ds.coords["hs"].data
        a = np.asarray(sw_ds.data_vars[sig_name].data, dtype=float).reshape(n, -1, hs.size)
        plot.draw(LENGTH.from_si(hs, system), [qs.from_si(np.nanmax(a[i], axis=0), system) for i in pick], labels,
                  title=f"{result.name}: A_1/3 of {mode}, max over C_D A ({len(pick)} of {n} cases)",
                  xlabel=f"h_1/3 [{LENGTH.unit(system)}]", ylabel=f"[{qs.unit(system)}]")
    else:
        plot.message("no RAO or seaway analysis in this study")
