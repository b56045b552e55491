"""The report's figures redrawn from a ``moored-body reproduce`` archive (optional extra ``plot``).

Every curve is read from the archive (never recomputed here) and drawn in the report's
units (ft, deg, lbf, knot).  Files are ``figNN.png`` (one per report figure or family) and
are written atomically (:func:`moored_body.studies.archive.atomic_write`).
"""

from __future__ import annotations

import logging
import math
import os

import numpy as np

from ..model.errors import MooredBodyError
from ..model.units import DEG, FT, KNOT, LBF
from ..studies import archive as arc
from .summary import in_damping_envelope, nearest_index, resonance_index

log = logging.getLogger(__name__)

MODES_Q = {  # mode -> (RAO scale to report units, RAO label, significant scale, significant label)
    "surge": (1.0, "surge / A (ft/ft)", 1 / FT, "significant surge (ft)"),
    "sway": (1.0, "sway / A (ft/ft)", 1 / FT, "significant sway (ft)"),
    "pitch": (FT / DEG, "pitch / A (deg/ft)", 1 / DEG, "significant pitch (deg)"),
    "yaw": (FT / DEG, "yaw / A (deg/ft)", 1 / DEG, "significant yaw (deg)"),
    "tension": (FT / LBF, "tension / A (lbf/ft)", 1 / LBF, "significant tension T_3 (lbf)"),
}
#: order of the modes in each family of figures (the report's numbering)
FIGURE_ORDER = ("surge", "pitch", "sway", "yaw", "tension")


def check_available() -> None:
    """Raise a clear error when matplotlib (the ``plot`` extra) is missing."""
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        raise MooredBodyError("--plots: allowed with the plot extra installed (pip install 'moored-body[plot]'). "
                              "Got: matplotlib not importable") from None


def _save(fig, folder: str, name: str) -> str:
    import matplotlib.pyplot as plt

    path = os.path.join(folder, name)
    try:
        arc.atomic_write(path, lambda tmp: fig.savefig(tmp, format="png", dpi=110))
    finally:
        plt.close(fig)
    return path


def _rao_family(plt, res: arc.StudyResult, axis: str, label, folder: str, first: int, title: str,
                modes: tuple[str, ...] = FIGURE_ORDER) -> list[str]:
    """Figures of a regular-wave family: surge (C_D A = 0), pitch, sway, yaw, tension (1 ft)."""
    ds = res.analyses["rao"]
    lam = ds.coords["wavelength"].data / FT
    vals = ds.coords[axis].data
    heads = ds.coords["heading"].data
    cda = ds.coords["cda"].data
    out = []
    for n, mode in enumerate(modes):
        heading = 90 * DEG if mode in ("sway", "yaw") else 180 * DEG
        k = nearest_index(cda, 0.0 if mode == "surge" else 1.0 * FT)
        h = nearest_index(heads, heading)
        scale, ylab = MODES_Q[mode][:2]
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for i, v in enumerate(vals):
            y = np.abs(ds.data_vars[mode].data[i, h, k]) * scale
            ax.plot(lam, y, label=label(v))
        ax.set_xlabel("wavelength (ft)")
        ax.set_ylabel(ylab)
        ax.set_title(f"Figure {first + n}: {title}, {mode}, beta = {heading / DEG:.0f} deg, "
                     f"C_D A = {cda[k] / FT:g} ft", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        out.append(_save(fig, folder, f"fig{first + n:02d}.png"))
    return out


def _seaway_family(plt, res: arc.StudyResult, axis: str, label, folder: str, first: int, title: str) -> list[str]:
    """Figures of a seaway family: surge (C_D A = 0), then pitch, sway, yaw, tension envelopes."""
    ds = res.analyses["seaway"]
    hs = ds.coords["hs"].data / FT
    vals = ds.coords[axis].data
    heads = ds.coords["heading"].data
    cda = ds.coords["cda"].data
    env = cda > 0
    out = []
    for n, mode in enumerate(FIGURE_ORDER):
        heading = 90 * DEG if mode in ("sway", "yaw") else 180 * DEG
        h = nearest_index(heads, heading)
        scale, ylab = MODES_Q[mode][2:]
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for i, v in enumerate(vals):
            y = ds.data_vars[f"significant_{mode}"].data[i, h] * scale  # (cda, hs)
            if mode == "surge":
                ax.plot(hs, y[nearest_index(cda, 0.0)], label=label(v))
            else:
                lo, hi = y[env].min(axis=0), y[env].max(axis=0)
                line = ax.plot(hs, hi, label=label(v))[0]
                ax.fill_between(hs, lo, hi, color=line.get_color(), alpha=0.25)
        if mode == "tension":
            ax.axhline(60.0, color="k", lw=0.8, ls="--", label="T_s = 60 lbf (Eq. 11)")
        ax.set_xlabel("significant wave height h_1/3 (ft)")
        ax.set_ylabel(ylab)
        damp = "C_D A = 0" if mode == "surge" else "0.2 <= C_D A <= 2.0 ft (shaded)"
        ax.set_title(f"Figure {first + n}: {title}, {mode}, beta = {heading / DEG:.0f} deg, {damp}", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        out.append(_save(fig, folder, f"fig{first + n:02d}.png"))
    return out


#: the families of regular-wave (and seaway) figures: study, swept axis, curve label,
#: (first RAO figure, title), (first seaway figure, title) or None, RAO modes drawn
_FAMILIES = (
    ("fig06_depth", "depth", lambda v: f"depth {v / FT:g} ft", (6, "water depth, 100 ft submergence"),
     (22, "water depth, irregular seas"), FIGURE_ORDER),
    ("fig11_cable", "cable_length", lambda v: f"cable {v / FT:g} ft", (11, "cable length, 120 ft depth"),
     (27, "cable length, irregular seas"), FIGURE_ORDER),
    ("fig16_tension", "static_tension", lambda v: f"T_s {v / LBF:g} lbf", (16, "static tension"),
     None, ("surge", "pitch", "sway", "yaw")),  # Figures 16-19: no tension figure
)


def draw_all(path, folder) -> list[str]:
    """Draw every figure whose study is in the archive; returns the PNG paths."""
    check_available()
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    folder = os.fspath(folder)
    os.makedirs(folder, exist_ok=True)
    have = set(arc.studies_in(path))
    out: list[str] = []

    if "fig03_damping" in have:
        ds = arc.load(path, "fig03_damping").analyses["rao"]
        lam = ds.coords["wavelength"].data / FT
        cda = ds.coords["cda"].data
        pitch = np.abs(ds.data_vars["pitch"].data[0]) * FT / DEG  # (cda, wavelength)
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for k in np.flatnonzero(in_damping_envelope(cda)):
            ax.plot(lam, pitch[k], label=f"C_D A = {cda[k] / FT:g} ft")
        ax.set(xlabel="wavelength (ft)", ylabel="pitch / A (deg/ft)", xlim=(100, 2000))
        ax.set_title("Figure 3: pitch in regular waves, 120 ft depth, 20 ft cable, head seas", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        out.append(_save(fig, folder, "fig03.png"))
        i = resonance_index(pitch, nearest_index(cda, 1.0 * FT))
        win = np.abs(lam / lam[i] - 1.0) < 0.2
        peak = pitch[:, win].max(axis=1)
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        ax.loglog(cda / FT, peak, "o-", label="ours")
        ax.loglog(cda / FT, peak[nearest_index(cda, FT)] * (cda / FT) ** -0.5, "k--", lw=0.8, label="(C_D A)^(-1/2)")
        ax.set(xlabel="C_D A (ft)", ylabel="peak pitch / A (deg/ft)")
        ax.set_title("Figure 4: peak pitch response at resonance against C_D A", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3, which="both")
        out.append(_save(fig, folder, "fig04.png"))
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for cd in (0.4, 0.8, 1.2):  # the report's range of C_D
            amp = cda / cd  # A = (C_D A) / C_D, in m
            ax.plot(amp / FT, peak * amp / FT, "o-", label=f"C_D = {cd:g}")
        ax.set(xlabel="wave amplitude A (ft)", ylabel="pitch amplitude at resonance (deg)")
        ax.set_title("Figure 5: pitch at resonance against wave amplitude", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        out.append(_save(fig, folder, "fig05.png"))
    for name, axis, label, rao, sea, modes in _FAMILIES:
        if name in have:
            r = arc.load(path, name)
            out += _rao_family(plt, r, axis, label, folder, *rao, modes=modes)
            if sea is not None:
                out += _seaway_family(plt, r, axis, label, folder, *sea)
    if "fig21_damping" in have:
        ds = arc.load(path, "fig21_damping").analyses["seaway"]
        fig, ax = plt.subplots(figsize=(6.4, 4.2))
        for k, c in enumerate(ds.coords["cda"].data):
            ax.plot(ds.coords["hs"].data / FT, ds.data_vars["significant_pitch"].data[0, k] / DEG,
                    label=f"C_D A = {c / FT:g} ft")
        ax.axhline(30.0, color="k", lw=0.8, ls="--", label="30 deg (linear-theory limit)")
        ax.set(xlabel="significant wave height h_1/3 (ft)", ylabel="significant pitch (deg)")
        ax.set_title("Figure 21: effect of damping on pitch in irregular waves", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        out.append(_save(fig, folder, "fig21.png"))
    if "fig32_heading" in have:
        ds = arc.load(path, "fig32_heading").analyses["seaway"]
        head = ds.coords["heading"].data / DEG
        cda = ds.coords["cda"].data
        env = cda > 0
        fig, axes = plt.subplots(5, 1, figsize=(6.4, 10), sharex=True)
        for ax, mode in zip(axes, FIGURE_ORDER):
            y = ds.data_vars[f"significant_{mode}"].data[:, :, 0] * MODES_Q[mode][2]  # (heading, cda)
            if mode == "surge":
                ax.plot(head, y[:, nearest_index(cda, 0.0)])
            else:
                ax.fill_between(head, y[:, env].min(axis=1), y[:, env].max(axis=1), alpha=0.4)
            ax.set_ylabel(MODES_Q[mode][3].replace("significant ", ""), fontsize=8)
            ax.grid(alpha=0.3)
        axes[-1].set_xlabel("heading beta (deg)")
        axes[0].set_title("Figure 32: heading, h_1/3 = 25 ft, T_s = 60 lbf, 0.2 <= C_D A <= 2.0 ft (shaded)",
                          fontsize=9)
        out.append(_save(fig, folder, "fig32.png"))
    if "fig34_current" in have:
        ds = arc.load(path, "fig34_current").analyses["current"]
        ang = ds.coords["angle"].data / DEG
        sp = ds.coords["speed"].data
        hb = ds.data_vars["cable_length"].data
        i = nearest_index(hb, math.inf)  # Figure 34: h_B infinite
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4.2))
        for kn in (1.0, 2.0, 2.5, 3.0):
            j = nearest_index(sp, kn * KNOT)
            a1.plot(ang, ds.data_vars["pitch_moment_coefficient"].data[i, j], label=f"{sp[j] / KNOT:.1f} kn")
        a1.plot(ang, ds.data_vars["pitch_moment_coefficient_infinite"].data[i], "k", label="infinite speed")
        a2.plot(ang, ds.data_vars["yaw_moment_coefficient"].data[i], "k", label="all speeds")
        for a, xl, t in ((a1, "angle of attack (deg)", "pitch"), (a2, "heading relative to current (deg)", "yaw")):
            a.axhline(0.0, color="grey", lw=0.6)
            a.set(xlabel=xl, ylabel=f"nondimensional static {t} moment")
            a.legend(fontsize=8)
            a.grid(alpha=0.3)
        a1.set_ylim(-0.05, 0.05)
        fig.suptitle("Figure 34: static pitch and yaw moment in a steady current (T_s = 60 lbf, h_B infinite)",
                     fontsize=9)
        out.append(_save(fig, folder, "fig34.png"))
        k = nearest_index(hb, 20 * FT)
        nb = ds.coords["net_buoyancy"].data
        for num, var, scale, ylab in ((35, "cable_deflection", 1 / DEG, "cable deflection from vertical (deg)"),
                                      (36, "cable_tension", 1 / LBF, "static cable tension (lbf)")):
            fig, ax = plt.subplots(figsize=(6.4, 4.2))
            for m, b in enumerate(nb):
                ax.plot(sp / KNOT, ds.data_vars[var].data[k, :, m] * scale, label=f"B - W = {b / LBF:g} lbf")
            ax.set(xlabel="current speed (knot)", ylabel=ylab)
            head = float(ds.data_vars["stable_heading"].data[k]) / DEG
            ax.set_title(f"Figure {num}: static cable {var.split('_')[1]} in a steady current, "
                         f"beta_0 = {head:.1f} deg", fontsize=9)
            ax.legend(fontsize=8)
            ax.grid(alpha=0.3)
            out.append(_save(fig, folder, f"fig{num}.png"))
    log.info("wrote %d figures to %s", len(out), folder)
    return out


__all__ = ["draw_all", "check_available"]
