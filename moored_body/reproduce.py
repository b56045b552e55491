"""The report reproduced as one job: its whole case set, one archive, a summary table.

:func:`report_studies` defines the case families of the report (DTNSRDC, Moored Body
Scheme A) as :class:`~moored_body.study.Study` objects; :func:`reproduce` runs them into one
archive and :func:`summarize` reads the archive back and puts each number the report
states beside ours.  Our column is always computed from the archive; the report column
holds the report's own numbers, each with its source.

Case set and the choices made where the report is silent:

* ``table2``: the 16 rows of Table 2 (T_s in {60, 120, 20} lbf x h_B in {10, 20, 50, inf} ft
  at z_G = -0.1917 ft, and z_G in {-0.20, -0.15, -0.25} ft at 60 lbf, 20 ft).  The report
  does not give the water depth of the rows; the natural frequencies do not depend on it
  (only on h_B through the wall effect), and we use 120 ft (infinite with the infinite cable).
* ``fig03_damping``: Figures 3-5, the nominal case (120 ft depth, 20 ft cable, 60 lbf, head
  seas) for C_D A from 0.1 to 3 ft; Figure 5's pitch against wave amplitude for a given C_D is
  the same data (A = C_D A / C_D).
* ``fig06_depth``: Figures 6-10 and 22-26, depth 120, 200, 400 ft at 100 ft submergence
  (cable 20, 100, 300 ft), head and beam seas.  RAOs for C_D A = 0 (the report's surge) and
  1 ft; seaway envelope C_D A = 0.2 and 2 ft plus 0 (surge).
* ``fig11_cable``: Figures 11-15 and 27-31, "a constant water depth of 120 feet" with the
  lengths of Table 2, 10, 20 and 50 ft (the figures' lengths are not in the text).  The 50 ft
  cable puts the baseline 70 ft below the surface, shallower than the report's 100 ft
  minimum; we keep the report's stated constant depth and note it here rather than change
  the depth.
* ``fig16_tension``: Figures 16-19, T_s = 20, 60, 120 lbf at 120 ft depth and 20 ft cable.
* ``fig21_damping``: Figure 21, significant pitch of the nominal case for C_D A = 0.2, 0.5,
  1, 2 ft.
* ``fig32_heading``: Figure 32, headings 0 to 180 deg at h_1/3 = 25 ft.
* ``table3``: the Pierson-Moskowitz characteristics of Table 3.
* ``fig34_current``: Figures 34-36 and the critical speeds (needs :mod:`moored_body.current`
  and :mod:`moored_body.stability`; skipped with a note while they are missing).

Wavelength grid of the regular-wave families: 100 to 2000 ft in 5 ft steps (the report's
figure range is not in the text; Figure 7's deep-water pitch peaks lie "beyond the
wavelength range shown", i.e. beyond ~1900 ft at 0.325 rad/s).  Significant heights: 1 to
40 ft in 1 ft steps (Figures 21-31 run to about 40 ft).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from . import archive as arc
from .study import (
    CurrentAnalysis,
    NaturalFrequencyAnalysis,
    RAOAnalysis,
    SeawayAnalysis,
    SpectrumAnalysis,
    Study,
    SweepAxis,
    dumps,
)
from .units import (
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
from .units import DEG as _DEG
from .units import FT as _FT
from .units import LBF as _LBF

log = logging.getLogger(__name__)

#: Table 2 of the report, "Resonant Frequencies of the Moored Body Scheme A":
#: T_s (lbf), h_B (ft), z_G (ft), pitch, surge, sway-yaw (rad/s).
TABLE_2 = (
    (60, 10, -0.1917, 0.326, 0.266, 0.187), (60, 20, -0.1917, 0.325, 0.188, 0.132),
    (60, 50, -0.1917, 0.325, 0.119, 0.084), (60, math.inf, -0.1917, 0.325, 0.0, 0.0),
    (120, 10, -0.1917, 0.340, 0.381, 0.266), (120, 20, -0.1917, 0.339, 0.269, 0.188),
    (120, 50, -0.1917, 0.338, 0.170, 0.119), (120, math.inf, -0.1917, 0.338, 0.0, 0.0),
    (20, 10, -0.1917, 0.317, 0.153, 0.108), (20, 20, -0.1917, 0.316, 0.108, 0.076),
    (20, 50, -0.1917, 0.316, 0.068, 0.048), (20, math.inf, -0.1917, 0.316, 0.0, 0.0),
    (60, 20, -0.1917, 0.325, 0.188, 0.132), (60, 20, -0.2000, 0.332, 0.188, 0.132),
    (60, 20, -0.1500, 0.292, 0.188, 0.132), (60, 20, -0.2500, 0.368, 0.188, 0.132),
)
#: Table 3 rows used in the summary: h_1/3 (ft), significant range low, high (s), period of
#: maximum energy (s), average period (s), average wavelength (ft).
TABLE_3 = (
    (1.0, 1.09, 3.43, 2.76, 1.96, 13.14),
    (10.0, 3.45, 10.86, 8.73, 6.20, 131.36),
    (25.0, 5.45, 17.17, 13.80, 9.80, 328.40),
    (40.0, 6.90, 21.72, 17.46, 12.40, 525.43),
)

WAVELENGTH_FT = np.arange(100.0, 2000.0 + 1e-9, 5.0)
HS_FT = np.arange(1.0, 40.0 + 1e-9, 1.0)


def _ft(x) -> tuple[float, ...]:
    return tuple((np.atleast_1d(np.asarray(x, float)) * _FT).tolist())


def report_studies(*, current: bool = True) -> list[Study]:
    """The report's case set as studies (SI).  ``current=False`` leaves out Figures 34-36."""
    lam = RAOAnalysis(grid="wavelength", values=_ft(WAVELENGTH_FT), cda=_ft([0.0, 1.0]))
    sea = SeawayAnalysis(hs=_ft(HS_FT), cda=_ft([0.0, 0.2, 2.0]))
    heads = SweepAxis(name="heading", values=(90 * _DEG, 180 * _DEG))
    t2 = np.array(TABLE_2, float)
    out = [
        Study(name="table2", title="Table 2: resonant frequencies", mode="zip", axes=(
            SweepAxis(name="static_tension", values=tuple(t2[:, 0] * _LBF)),
            SweepAxis(name="cable_length", values=tuple(t2[:, 1] * _FT)),
            SweepAxis(name="depth", values=tuple(np.where(np.isinf(t2[:, 1]), math.inf, 120.0 * _FT))),
            SweepAxis(name="zg", values=tuple(t2[:, 2] * _FT))),
            analyses=(NaturalFrequencyAnalysis(),)),
        Study(name="fig03_damping", title="Figures 3-5: pitch RAO against the damping factor C_D A",
              analyses=(RAOAnalysis(grid="wavelength", values=_ft(np.arange(100.0, 2000.0 + 1e-9, 2.0)),
                                    cda=_ft([0.1, 0.2, 0.3, 0.5, 0.7, 1.0, 1.5, 2.0, 3.0])),)),
        Study(name="fig06_depth", title="Figures 6-10, 22-26: water depth at 100 ft submergence",
              base={"submergence": 100 * _FT},
              axes=(SweepAxis(name="depth", values=_ft([120.0, 200.0, 400.0])), heads),
              analyses=(NaturalFrequencyAnalysis(), lam, sea)),
        Study(name="fig11_cable", title="Figures 11-15, 27-31: cable length at 120 ft depth",
              base={"depth": 120 * _FT},
              axes=(SweepAxis(name="cable_length", values=_ft([10.0, 20.0, 50.0])), heads),
              analyses=(NaturalFrequencyAnalysis(), lam, sea)),
        Study(name="fig16_tension", title="Figures 16-19: static cable tension at 120 ft depth, 20 ft cable",
              axes=(SweepAxis(name="static_tension", values=tuple(np.array([20.0, 60.0, 120.0]) * _LBF)), heads),
              analyses=(NaturalFrequencyAnalysis(), lam)),
        Study(name="fig21_damping", title="Figure 21: significant pitch against the damping factor",
              analyses=(SeawayAnalysis(hs=_ft(HS_FT), cda=_ft([0.2, 0.5, 1.0, 2.0])),)),
        Study(name="fig32_heading", title="Figure 32: heading at h_1/3 = 25 ft",
              axes=(SweepAxis(name="heading", values=tuple(np.arange(0.0, 181.0, 10.0) * _DEG)),),
              analyses=(SeawayAnalysis(hs=_ft([25.0]), cda=_ft([0.0, 0.2, 2.0])),)),
        Study(name="table3", title="Table 3: Pierson-Moskowitz characteristics",
              analyses=(SpectrumAnalysis(hs=_ft(np.array([r[0] for r in TABLE_3]))),)),
    ]
    if current and current_available():
        out.append(current_study())
    return out


def current_available() -> bool:
    """True when the steady-current modules needed for Figures 34-36 are importable."""
    try:
        from . import current_study  # noqa: F401
    except ImportError as exc:
        log.info("current results unavailable: %s", exc)
        return False
    return True


def current_study() -> Study:
    """Figures 34-36: T_s = 60 lbf; cable 20, 50 ft and infinite (Appendix C's critical speeds)."""
    return Study(name="fig34_current", title="Figures 34-36: steady current", mode="zip", axes=(
        SweepAxis(name="cable_length", values=_ft([20.0, 50.0, math.inf])),
        SweepAxis(name="depth", values=(120 * _FT, 120 * _FT, math.inf))),
        analyses=(CurrentAnalysis(speeds=tuple((np.linspace(0.0, 3.0, 31) * SPEED.factor).tolist())),))


# -- summary -----------------------------------------------------------------------------------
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
            body.append([r.quantity, r.source, f"{r.relation if r.relation != '~' else ''}{_g(rep)}", _g(our),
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
            {"quantity": r.quantity, "source": r.source, "relation": r.relation, "report": r.report,
             "ours": r.ours, "ratio": r.ratio, "units": r.q.si, "holds": r.holds, "note": r.note}
            for r in self.rows]}


def _g(x: float) -> str:
    if not math.isfinite(x):
        return str(x)
    return f"{x:.4g}"


def nearest_index(coord: np.ndarray, value: float) -> int:
    """Index of the entry of ``coord`` nearest ``value`` (SI); a non-finite ``value`` picks
    the first infinite entry (e.g. the infinite cable length)."""
    coord = np.asarray(coord)
    return int(np.argmin(np.abs(coord - value))) if math.isfinite(value) else int(np.argmax(np.isinf(coord)))


def _sel(v: arc.Variable, ds: arc.Dataset, **index) -> np.ndarray:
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
        for i, row in enumerate(TABLE_2):
            ts, hb, zg = row[:3]
            label = f"T_s {ts:g} lbf, h_B {hb:g} ft, z_G {zg:g} ft"
            for j, mode in enumerate(("pitch", "surge", "sway_yaw")):
                rep = row[3 + j]
                ours = float(nf.data_vars[mode].data[i])
                rel = "=" if rep == 0.0 else "~"
                rows.append(Row(f"{mode.replace('_', '-')} freq., {label}", "Table 2", rep, ours, FREQUENCY, rel))
    # Figures 3-4 -------------------------------------------------------------------------------
    r = need("fig03_damping")
    if r is not None:
        ds = r.analyses["rao"]
        pitch = np.abs(_sel(ds.data_vars["pitch"], ds, case=0))  # (cda, wavelength)
        lam = ds.coords["wavelength"].data
        om = ds.data_vars["omega"].data[0]
        cda = ds.coords["cda"].data
        k = nearest_index(cda, 1.0 * _FT)
        i = resonance_index(pitch, k)
        rows.append(Row("pitch resonance wavelength (C_D A = 1 ft)", "Fig. 3 text", 1100 * _FT, float(lam[i]),
                        LENGTH))
        rows.append(Row("pitch resonance frequency (C_D A = 1 ft)", "Fig. 3 text, Eq. 3", 0.325, float(om[i]),
                        FREQUENCY))
        sel = in_damping_envelope(cda)
        win = np.abs(lam / lam[i] - 1.0) < 0.2
        peaks = pitch[sel][:, win].max(axis=1)
        slope = float(np.polyfit(np.log(cda[sel]), np.log(peaks), 1)[0])
        rows.append(Row("slope of log peak pitch vs log C_D A (0.2-2 ft)", "Fig. 4 text", -0.5, slope,
                        DIMENSIONLESS, note="'roughly proportional to the inverse square root'"))
    # depth family --------------------------------------------------------------------------------
    r = need("fig06_depth")
    if r is not None:
        ds = r.analyses["rao"]
        t = abs(complex(_sel(ds.data_vars["tension"], ds, depth=400 * _FT, heading=180 * _DEG, cda=1.0 * _FT,
                             wavelength=600 * _FT)))
        rows.append(Row("tension RAO, 400 ft depth, 600 ft wavelength", "Fig. 10 text", 17 * _LBF / _FT, t,
                        LBF_FT))
        sw = r.analyses["seaway"]
        hs = sw.coords["hs"].data
        cda = sw.coords["cda"].data
        env = (cda > 0)  # the report's envelope 0.2..2.0 ft; surge at zero damping

        def sig(mode: str, heading: float, damping: str) -> np.ndarray:
            v = _sel(sw.data_vars[f"significant_{mode}"], sw, heading=heading)  # (depth, cda, hs)
            v = v[:, ~env, :] if damping == "zero" else v[:, env, :]
            return v.max(axis=(0, 1))  # worst case over depths and the damping envelope -> (hs,)

        low = hs < 13 * _FT - 1e-9  # "Sea State <= 5 (h_1/3 < 13 feet)"; Table 3: sea state 5 ends at 12 ft
        for mode, heading, dmp, bound, q, label in (
                ("surge", 180 * _DEG, "zero", 2 * _FT, LENGTH, "surge"),
                ("sway", 90 * _DEG, "env", 2 * _FT, LENGTH, "sway"),
                ("pitch", 180 * _DEG, "env", 10 * _DEG, ANGLE, "pitch"),
                ("yaw", 90 * _DEG, "env", 1 * _DEG, ANGLE, "yaw")):
            rows.append(Row(f"max significant {label}, h_1/3 < 13 ft, worst case", "Conclusion 6", bound,
                            float(sig(mode, heading, dmp)[low].max()), q, "<"))
        t3 = sig("tension", 180 * _DEG, "env")
        i25 = nearest_index(hs, 25 * _FT)
        rows.append(Row("significant T_3 at h_1/3 = 25 ft, worst case", "Conclusion 6", 170 * _LBF,
                        float(t3[i25]), FORCE))
        i20 = nearest_index(hs, 20 * _FT)
        rows.append(Row("significant pitch at h_1/3 = 20 ft, worst case", "Conclusion 6", 30 * _DEG,
                        float(sig("pitch", 180 * _DEG, "env")[i20]), ANGLE, ">"))
        v = _sel(sw.data_vars["significant_tension"], sw, depth=400 * _FT, heading=180 * _DEG)[env].max(axis=0)
        above = np.flatnonzero(v > 60 * _LBF)
        if above.size:
            j = int(above[0])
            hs_cross = float(np.interp(60 * _LBF, v[j - 1:j + 1], hs[j - 1:j + 1])) if j > 0 else float(hs[0])
        else:
            hs_cross = math.nan
        rows.append(Row("h_1/3 where significant T_3 reaches T_s = 60 lbf, 400 ft depth", "Fig. 26 text",
                        10 * _FT, hs_cross, LENGTH, note="'h_1/3 > 10 feet for the 400 foot' case"))
    # Table 3 ----------------------------------------------------------------------------------------
    r = need("table3")
    if r is not None:
        ds = r.analyses["spectrum"]
        for i, (h, lo, hi, tp, tav, lav) in enumerate(TABLE_3):
            for name, rep, q in (("period_range_low", lo, TIME), ("period_range_high", hi, TIME),
                                 ("peak_period", tp, TIME), ("average_period", tav, TIME),
                                 ("average_wavelength", lav * _FT, LENGTH)):
                rows.append(Row(f"{name.replace('_', ' ')}, h_1/3 = {h:g} ft", "Table 3", rep,
                                float(ds.data_vars[name].data[i]), q))
    # current ------------------------------------------------------------------------------------
    if "fig34_current" in have:
        from .current_study import current_rows

        rows += current_rows(arc.load(path, "fig34_current"), Row)
    else:
        notes.append("current results (Figures 34-36, 2.4/1.75/1.10 kn, +-23 deg) not in the archive: "
                     "moored_body.current / moored_body.stability not available when it was written")
    return Summary(archive=str(path), rows=rows, notes=notes)


def reproduce(path, *, workers: int = 1, progress: Callable | None = None, plots: str | None = None,
              resume: bool = True) -> Summary:
    """Run the report's case set into the archive ``path`` and summarise it.

    Parameters
    ----------
    path : str
        Archive to write (replaced atomically; other studies in it are kept).
    workers : int
        Local worker processes.
    progress : callable ``(done, total, message)``, optional
    plots : str or None
        Folder for PNG figures redrawn from the archive (needs matplotlib, the ``plot`` extra).
    """
    from .executors import run_to_archive

    if plots is not None:
        from .figures import check_available

        check_available()
    studies = report_studies()
    run_to_archive(studies, path, title="DTNSRDC Moored Body Scheme A: the report's case set",
                   definition=dumps(studies), workers=workers, progress=progress, resume=resume)
    summary = summarize(path)
    if plots is not None:
        from .figures import draw_all

        draw_all(path, plots)
    return summary


__all__ = ["report_studies", "reproduce", "summarize", "Summary", "Row", "TABLE_2", "TABLE_3"]
