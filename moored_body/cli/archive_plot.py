"""``moored-body archive show ARCHIVE STUDY --plot FILE.png``: the main results of a study, one row of panels
per analysis, one curve per case (at most :data:`MAX_CURVES`, the first of any other dimension), read from the
archive (never recomputed)."""

from __future__ import annotations

import itertools

import numpy as np

from ..studies import archive as arc
from .common import display
from .plots import pyplot, save_figure

#: analysis -> (x coordinates in order of preference, variables drawn)
PANELS = {
    "rao": (("wavelength", "omega"), ("pitch", "surge", "tension")),
    "seaway": (("hs",), ("significant_pitch", "significant_surge", "significant_tension")),
    "time_domain": (("time",), ("pitch", "surge", "tension")),
    "current": (("speed",), ("cable_deflection", "cable_tension", "pitch_equilibrium")),
    "spectrum": (("hs",), ("peak_period", "average_period", "average_wavelength")),
    "natural_frequencies": ((), ("pitch", "surge", "sway_yaw")),
}
MAX_CURVES = 12


def _x_dim(kind: str, ds: arc.Dataset, v: arc.Variable) -> str | None:
    for d in PANELS.get(kind, ((), ()))[0]:
        if d in v.dims:
            return d
    return next((d for d in v.dims if ds.coords[d].data.dtype.kind == "f"), v.dims[0] if v.dims else None)


def _label(ds: arc.Dataset, dims: tuple[str, ...], index: tuple[int, ...], system: str) -> str:
    parts = []
    for d, i in zip(dims, index):
        c = ds.coords[d]
        if d == "case" and ds.aux_coords:
            for a in ds.aux_coords:
                val, unit = display(ds.data_vars[a].data[i], ds.data_vars[a].units, system)
                parts.append(f"{a} {float(val):.4g} {unit}")
            continue
        val, unit = display(c.data[i], c.units, system)
        parts.append(f"{d} {float(val):.4g}" + (f" {unit}" if unit not in ("1", "") else ""))
    return ", ".join(parts)


def plot_study(result: arc.StudyResult, path: str, system: str = "si") -> None:
    """Draw ``result`` to the PNG ``path`` (units ``system``)."""
    plt = pyplot()
    kinds = [k for k in result.analyses if any(n in result.analyses[k].data_vars for n in PANELS.get(k, ((), ()))[1])]
    if not kinds:
        kinds = list(result.analyses)[:1]
    ncol = 3
    fig, axes = plt.subplots(len(kinds), ncol, figsize=(4.2 * ncol, 3.2 * len(kinds)), squeeze=False)
    for row, kind in zip(axes, kinds):
        ds = result.analyses[kind]
        names = [n for n in PANELS.get(kind, ((), ()))[1] if n in ds.data_vars]
        names = names or [n for n in ds.data_vars if n not in ds.aux_coords][:ncol]
        for ax, name in itertools.zip_longest(row, names[:ncol]):
            if name is None:
                ax.set_visible(False)
                continue
            v = ds.data_vars[name]
            data = np.abs(v.data) if np.iscomplexobj(v.data) else v.data.astype(float)
            data, unit = display(data, v.units, system)
            xd = _x_dim(kind, ds, v)
            if xd is None:  # a scalar
                ax.bar([0], [float(data)])
                ax.set_title(f"{kind}: {name} [{unit}]", fontsize=9)
                continue
            ax_i = v.dims.index(xd)
            x, xunit = display(ds.coords[xd].data, ds.coords[xd].units, system)
            data = np.moveaxis(data, ax_i, -1)
            others = tuple(d for d in v.dims if d != xd)
            shown = 0
            for index in itertools.product(*(range(n) for n in data.shape[:-1])):
                if shown == MAX_CURVES:
                    break
                ax.plot(x, data[index], lw=1.0, marker="." if len(x) < 20 else None,
                        label=_label(ds, others, index, system) or None)
                shown += 1
            n_all = int(np.prod(data.shape[:-1])) if others else 1
            more = f" (first {shown} of {n_all} curves)" if n_all > shown else ""
            ax.set_title(f"{kind}: {name}{' amplitude' if np.iscomplexobj(v.data) else ''}{more}", fontsize=8)
            ax.set_xlabel(f"{xd} [{xunit}]")
            ax.set_ylabel(unit)
            ax.grid(True, alpha=0.3)
            if others and shown <= 6:
                ax.legend(fontsize=6)
    fig.suptitle(f"{result.name}: {result.attrs.get('title', '')}", fontsize=10)
    save_figure(fig, path)


__all__ = ["plot_study", "PANELS", "MAX_CURVES"]
