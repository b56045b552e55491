"""The report's stated numbers beside ours: :func:`summarize` reads a reproduce archive (never recomputes) and
gives one :class:`Row` per stated number, each with a stable ``key``, its source and the relation it states."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..model.units import (
    ANGLE,
    DIMENSIONLESS,
    FORCE,
    FORCE_PER_LENGTH,
    FREQUENCY,
    LENGTH,
    SPEED,
    TIME,
    Quantity,
)
from ..model.units import DEG as _DEG
from ..model.units import FT as _FT
from ..model.units import KNOT as _KNOT
from ..model.units import LBF as _LBF
from ..studies import archive as arc
from .cases import SUMMARY_HS_FT
from .tables import table2, table3


@dataclass(frozen=True)
class Row:
    """One stated number of the report beside ours (SI)."""

    quantity: str
    source: str
    report: float
    ours: float
    q: Quantity
    relation: str = "~"  #: "~" about, "<" report states an upper bound, ">" a lower bound, "=" exact
    note: str = ""
    #: stable identifier of the row (``table2.pitch.row01``, ``current.critical_speed_heading_20ft`` ...)
    key: str = ""
    #: how the table shows a NaN value (a critical speed that does not exist is NaN: "never", null in JSON)
    nan_text: str = ""

    def __post_init__(self) -> None:
        if not self.key:
            raise ValueError(f"summary row {self.quantity!r} has no key")

    @property
    def ratio(self) -> float:
        if self.report == 0 or not math.isfinite(self.report):
            return math.nan
        return self.ours / self.report

    @property
    def holds(self) -> bool | None:
        """For a bound: whether ours satisfies it; None for "about" values."""
        if self.relation == "<":
            return bool(self.ours < self.report)
        if self.relation == ">":
            return bool(self.ours > self.report)
        return None


@dataclass(frozen=True)
class Summary:
    archive: str
    rows: list[Row] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def table(self, units: str = "us") -> str:
        head = ["quantity", "source", "report", "ours", "ratio", "unit", ""]
        body = []
        for r in self.rows:
            rep = r.q.from_si(r.report, units)
            our = r.q.from_si(r.ours, units)
            chk = {True: "bound holds", False: "bound not met", None: ""}[r.holds]
            body.append([r.quantity, r.source, f"{r.relation if r.relation != '~' else ''}{_g(rep, r.nan_text)}",
                         _g(our, r.nan_text),
                         "" if math.isnan(r.ratio) else f"{r.ratio:.3f}", r.q.unit(units), chk])
        w = [max(len(str(x[i])) for x in [head] + body) for i in range(len(head))]
        lines = ["  ".join(str(c).ljust(w[i]) if i < 2 else str(c).rjust(w[i]) for i, c in enumerate(row)).rstrip()
                 for row in [head] + body]
        lines.insert(1, "-" * len(lines[0]))
        out = "The report's stated numbers beside ours (ratio = ours / report)\n" + "\n".join(lines)
        if self.notes:
            out += "\n\n" + "\n".join(f"note: {n}" for n in self.notes)
        return out

    def as_dict(self) -> dict:
        return {"archive": self.archive, "notes": self.notes, "rows": [
            {"key": r.key, "quantity": r.quantity, "source": r.source, "relation": r.relation, "report": r.report,
             "ours": r.ours, "ratio": r.ratio, "units": r.q.si, "holds": r.holds, "note": r.note}
            for r in self.rows]}


def _g(x: float, nan_text: str = "") -> str:
    if math.isnan(x) and nan_text:
        return nan_text
    if not math.isfinite(x):
        return str(x)
    return f"{x:.4g}"


def nearest_index(coord: np.ndarray, value: float) -> int:
    """Index of the entry of ``coord`` nearest ``value`` (SI); a non-finite ``value`` picks
    the first infinite entry (e.g. the infinite cable length)."""
    coord = np.asarray(coord)
    return int(np.argmin(np.abs(coord - value))) if math.isfinite(value) else int(np.argmax(np.isinf(coord)))


def select(v: arc.Variable, ds: arc.Dataset, **index) -> np.ndarray:
    """Values of a variable with some dimensions fixed by coordinate value (nearest)."""
    sl = tuple(nearest_index(ds.coords[d].data, index[d]) if d in index else slice(None) for d in v.dims)
    return v.data[sl]


LBF_FT = FORCE_PER_LENGTH


def in_damping_envelope(cda: np.ndarray) -> np.ndarray:
    """Mask of the damping factors inside the report's envelope 0.2 <= C_D A <= 2.0 ft (``cda`` in m)."""
    cda = np.asarray(cda)
    return (cda >= 0.2 * _FT - 1e-12) & (cda <= 2.0 * _FT + 1e-12)


def resonance_index(amp: np.ndarray, k: int) -> int:
    """Index of the damping-controlled peak of ``amp`` (n_cda, n_grid) on curve ``k``.

    The resonance is the interior local maximum of curve ``k`` where the curves of the
    family differ most (largest ratio of the least- to the most-damped curve): "the family
    of curves at the resonance corresponds to different values of C_D A; away from
    resonance the curves merge" (Figure 3 text).  A plain maximum would pick the rise of
    the response toward very long waves instead.
    """
    a = amp[k]
    interior = np.flatnonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:])) + 1
    if interior.size == 0:
        return int(np.argmax(a))
    spread = amp[:, interior].max(axis=0) / np.maximum(amp[:, interior].min(axis=0), 1e-300)
    return int(interior[np.argmax(spread)])


def summarize(path) -> Summary:
    """Read a reproduce archive and put the report's stated numbers beside ours."""
    have = {s.name for s in arc.list_studies(path)}
    rows: list[Row] = []
    notes: list[str] = []

    def need(name: str) -> arc.StudyResult | None:
        if name not in have:
            notes.append(f"study {name} not in the archive: its rows are left out")
            return None
        return arc.load(path, name)

    # Table 2 -------------------------------------------------------------------------------
    r = need("table2")
    if r is not None:
        nf = r.analyses["natural_frequencies"]
        for i, row in enumerate(table2()):
            ts, hb, zg = row[:3]
            label = f"T_s {ts:g} lbf, h_B {hb:g} ft, z_G {zg:g} ft"
            for j, mode in enumerate(("pitch", "surge", "sway_yaw")):
                rep = row[3 + j]
                ours = float(nf.data_vars[mode].data[i])
                rel = "=" if rep == 0.0 else "~"
                rows.append(Row(f"{mode.replace('_', '-')} freq., {label}", "Table 2", rep, ours, FREQUENCY, rel,
                                key=f"table2.{mode}.row{i + 1:02d}"))
    # Figures 3-4 -------------------------------------------------------------------------------
    r = need("fig03_damping")
    if r is not None:
        ds = r.analyses["rao"]
        pitch = np.abs(select(ds.data_vars["pitch"], ds, case=0))  # (cda, wavelength)
        lam = ds.coords["wavelength"].data
        om = ds.data_vars["omega"].data[0]
        cda = ds.coords["cda"].data
        k = nearest_index(cda, 1.0 * _FT)
        i = resonance_index(pitch, k)
        rows.append(Row("pitch resonance wavelength (C_D A = 1 ft)", "Fig. 3 text", 1100 * _FT, float(lam[i]),
                        LENGTH, key="fig03.pitch_resonance_wavelength"))
        rows.append(Row("pitch resonance frequency (C_D A = 1 ft)", "Fig. 3 text, Eq. 3", 0.325, float(om[i]),
                        FREQUENCY, key="fig03.pitch_resonance_frequency"))
        sel = in_damping_envelope(cda)
        win = np.abs(lam / lam[i] - 1.0) < 0.2
        peaks = pitch[sel][:, win].max(axis=1)
        slope = float(np.polyfit(np.log(cda[sel]), np.log(peaks), 1)[0])
        rows.append(Row("slope of log peak pitch vs log C_D A (0.2-2 ft)", "Fig. 4 text", -0.5, slope,
                        DIMENSIONLESS, note="'roughly proportional to the inverse square root'",
                        key="fig04.peak_pitch_slope"))
    # depth family --------------------------------------------------------------------------------
    r = need("fig06_depth")
    if r is not None:
        ds = r.analyses["rao"]
        t = abs(complex(select(ds.data_vars["tension"], ds, depth=400 * _FT, heading=180 * _DEG, cda=1.0 * _FT,
                             wavelength=600 * _FT)))
        rows.append(Row("tension RAO, 400 ft depth, 600 ft wavelength", "Fig. 10 text", 17 * _LBF / _FT, t,
                        LBF_FT, key="fig10.tension_rao_400ft_depth_600ft_wavelength"))
        sw = r.analyses["seaway"]
        hs = sw.coords["hs"].data
        cda = sw.coords["cda"].data
        env = (cda > 0)  # the report's envelope 0.2..2.0 ft; surge at zero damping

        def sig(mode: str, heading: float, damping: str) -> np.ndarray:
            v = select(sw.data_vars[f"significant_{mode}"], sw, heading=heading)  # (depth, cda, hs)
            v = v[:, ~env, :] if damping == "zero" else v[:, env, :]
            return v.max(axis=(0, 1))  # worst case over depths and the damping envelope -> (hs,)

        low = hs < 13 * _FT - 1e-9  # "Sea State <= 5 (h_1/3 < 13 feet)"; Table 3: sea state 5 ends at 12 ft
        for mode, heading, dmp, bound, q, label in (
                ("surge", 180 * _DEG, "zero", 2 * _FT, LENGTH, "surge"),
                ("sway", 90 * _DEG, "env", 2 * _FT, LENGTH, "sway"),
                ("pitch", 180 * _DEG, "env", 10 * _DEG, ANGLE, "pitch"),
                ("yaw", 90 * _DEG, "env", 1 * _DEG, ANGLE, "yaw")):
            rows.append(Row(f"max significant {label}, h_1/3 < 13 ft, worst case", "Conclusion 6", bound,
                            float(sig(mode, heading, dmp)[low].max()), q, "<",
                            key=f"conclusion6.max_significant_{label}_below_13ft"))
        t3 = sig("tension", 180 * _DEG, "env")
        i25 = nearest_index(hs, 25 * _FT)
        rows.append(Row("significant T_3 at h_1/3 = 25 ft, worst case", "Conclusion 6", 170 * _LBF,
                        float(t3[i25]), FORCE, key="conclusion6.significant_tension_25ft"))
        i20 = nearest_index(hs, 20 * _FT)
        rows.append(Row("significant pitch at h_1/3 = 20 ft, worst case", "Conclusion 6", 30 * _DEG,
                        float(sig("pitch", 180 * _DEG, "env")[i20]), ANGLE, ">",
                        key="conclusion6.significant_pitch_20ft"))
        v = select(sw.data_vars["significant_tension"], sw, depth=400 * _FT, heading=180 * _DEG)[env].max(axis=0)
        above = np.flatnonzero(v > 60 * _LBF)
        if above.size:
            j = int(above[0])
            hs_cross = float(np.interp(60 * _LBF, v[j - 1:j + 1], hs[j - 1:j + 1])) if j > 0 else float(hs[0])
        else:
            hs_cross = math.nan
        rows.append(Row("h_1/3 where significant T_3 reaches T_s = 60 lbf, 400 ft depth", "Fig. 26 text",
                        10 * _FT, hs_cross, LENGTH, note="'h_1/3 > 10 feet for the 400 foot' case",
                        key="fig26.hs_where_tension_reaches_static_400ft"))
    # Table 3 ----------------------------------------------------------------------------------------
    r = need("table3")
    if r is not None:
        ds = r.analyses["spectrum"]
        t3 = table3()
        for i, (h, lo, hi, tp, tav, lav) in enumerate(t3[np.isin(t3[:, 1], SUMMARY_HS_FT)][:, 1:]):
            for name, rep, q in (("period_range_low", lo, TIME), ("period_range_high", hi, TIME),
                                 ("peak_period", tp, TIME), ("average_period", tav, TIME),
                                 ("average_wavelength", lav * _FT, LENGTH)):
                rows.append(Row(f"{name.replace('_', ' ')}, h_1/3 = {h:g} ft", "Table 3", rep,
                                float(ds.data_vars[name].data[i]), q, key=f"table3.{name}.hs_{h:g}ft"))
    # current ------------------------------------------------------------------------------------
    if "fig34_current" in have:
        rows += current_rows(arc.load(path, "fig34_current"))
    else:
        notes.append("current results (Figures 34-36, 2.4/1.75/1.10 kn, +-23 deg) not in the archive: "
                     "study fig34_current missing")
    return Summary(archive=str(path), rows=rows, notes=notes)


def _never(critical_speed: float) -> float:
    """A critical speed of the archive (0: never stable) as the summary states it (NaN: never)."""
    return math.nan if critical_speed == 0.0 else critical_speed


def current_rows(result) -> list[Row]:
    """Summary rows of the report's current numbers (study ``fig34_current`` of :mod:`.cases`)."""
    ds = result.analyses["current"]
    hb = ds["cable_length"].data  # a coordinate (grid study) or an auxiliary coordinate (zip)

    def at(name: str, cable_ft: float) -> float:
        return float(ds.data_vars[name].data[nearest_index(hb, cable_ft * _FT)])

    rows = [
        Row("critical speed, zero pitch (Eq. 16), h_B inf", "p. current; Concl. 1", 2.4 * _KNOT,
            at("critical_speed_vertical_simplified", math.inf), SPEED, key="current.critical_speed_pitch_eq16_inf"),
        Row("critical speed, zero pitch (quartic C3-C4), h_B 20 ft", "p. current; Concl. 1", 2.4 * _KNOT,
            at("critical_speed_vertical", 20.0), SPEED, key="current.critical_speed_pitch_quartic_20ft"),
        Row("critical speed, zero heading, h_B 20 ft", "p. current (C-13)", 1.75 * _KNOT,
            at("critical_speed_horizontal", 20.0), SPEED, key="current.critical_speed_heading_20ft"),
        Row("critical speed, zero heading, h_B 50 ft", "p. current (C-13)", 1.10 * _KNOT,
            at("critical_speed_horizontal", 50.0), SPEED, key="current.critical_speed_heading_50ft"),
        # the archive stores 0 for "never stable"; here, as in `stability --json`, a speed that does not exist is
        # null (NaN), shown as "never"
        Row("critical speed, zero heading, h_B inf (never stable: null)", "p. current", math.nan,
            _never(at("critical_speed_horizontal", math.inf)), SPEED, "=",
            note="'unstable at all current speeds'", key="current.critical_speed_heading_inf", nan_text="never"),
        Row("non-zero pitch equilibria appear above", "Fig. 34 text", 2.0 * _KNOT,
            at("bifurcation_speed", math.inf), SPEED, note="'approximately two knots'",
            key="current.bifurcation_speed"),
        Row("pitch equilibrium at infinite speed", "Fig. 34 text; Concl. 1", 23 * _DEG,
            at("pitch_equilibrium_infinite_speed", math.inf), ANGLE, key="current.pitch_equilibrium_infinite_speed"),
        Row("stable heading relative to the current", "Fig. 34 text; Concl. 1", 23 * _DEG,
            at("stable_heading", 20.0), ANGLE, key="current.stable_heading"),
    ]
    sp = ds.coords["speed"].data
    nb = ds.coords["net_buoyancy"].data
    j = nearest_index(nb, 60 * _LBF)
    defl = ds.data_vars["cable_deflection"].data
    ten = ds.data_vars["cable_tension"].data
    i20 = nearest_index(hb, 20 * _FT)
    k1 = nearest_index(sp, 1.0 * _KNOT)
    rows.append(Row("cable deflection at 1 kn, T_s 60 lbf", "Concl. 1", 10 * _DEG, float(defl[i20, k1, j]), ANGLE, "<",
                    key="current.cable_deflection_1kn_conclusion1"))
    rows.append(Row("cable deflection at 1 kn, T_s 60 lbf", "p. current, Figs. 35-36 text", 20 * _DEG,
                    float(defl[i20, k1, j]), ANGLE, "<", key="current.cable_deflection_1kn_text"))
    rows.append(Row("static cable tension at 1 kn, T_s 60 lbf", "Concl. 1", 60 * _LBF, float(ten[i20, k1, j]),
                    FORCE, note="'not significantly changed from the net buoyancy'", key="current.static_tension_1kn"))
    return rows


__all__ = ["Row", "Summary", "summarize", "current_rows", "nearest_index", "select", "in_damping_envelope",
           "resonance_index"]
