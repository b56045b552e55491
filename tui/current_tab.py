"""Current tab: steady-current attitude, cable and stability summary (issue 3's
``moored_body.current`` and ``moored_body.stability``; no physics here).

Shows the stable pitch and heading, the cable deflection and tension against current speed
(Figures 34-36), the critical speeds (Eq. 16, C12-C13) and the coefficient tables
(Table 4, Table 5), converted to the display units.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from rich.text import Text
from textual import on, work
from textual.app import ComposeResult
from textual.containers import Horizontal, VerticalScroll
from textual.widgets import ContentSwitcher, DataTable, RadioSet, Static

from .core import (
    ANGLE,
    ANGLE_LIMIT,
    FORCE,
    SPEED,
    TABLE_4,
    TABLE_5,
    Case,
    MooredBodyError,
    bifurcation_speed,
    scheme_a,
    stability_summary,
    steady_attitude,
)
from .current_waves import WavesCurrentView
from .messages import JobFinished
from .plots import LinePlot, PlotPanel
from .toggles import Radio

#: current speeds of the attitude curves, 0 to 3 knots (m/s)
SPEEDS = np.linspace(0.0, 3.0, 31) * SPEED.factor


class CurrentPlot(LinePlot):
    """Stable pitch, stable heading and cable deflection against current speed."""


@dataclasses.dataclass(frozen=True)
class CurrentSummary:
    """What the current tab shows (SI), or the library's ``error`` for this case."""

    attitude: object | None = None
    stability: object | None = None  #: moored_body.current.stability.StabilitySummary
    bifurcation_speed: float | None = None
    tables: tuple = ()
    error: str = ""


def current_summary(case: Case) -> CurrentSummary:
    """Call the library's steady-current and stability functions for ``case`` (worker thread)."""
    tables = (("Table 4", TABLE_4), ("Table 5", TABLE_5))
    try:
        att = steady_attitude(case, SPEEDS)
        summ = stability_summary(case)
        bif = float(bifurcation_speed(case))
    except MooredBodyError as exc:
        return CurrentSummary(tables=tables, error=str(exc))
    return CurrentSummary(att, summ, bif, tables)


def _speed_text(v, system: str) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "none (stable at every speed)" if v is None else str(v)
    return f"{SPEED.from_si(float(v), system):.3g} {SPEED.unit(system)}"


class CurrentView(VerticalScroll):
    """Stability and current summary (report: "Body attitude in a steady current"), and the RAOs in waves on a
    current beside the report's zero-current ones (issue 11, :class:`WavesCurrentView`)."""

    def __init__(self, **kw) -> None:
        super().__init__(classes="tab-view", **kw)
        self.case: Case = scheme_a()
        self.data: CurrentSummary | None = None

    @property
    def system(self) -> str:
        return self.app.units

    def compose(self) -> ComposeResult:
        with Horizontal(classes="toolbar"):
            with RadioSet(id="cur-show", compact=True):
                yield Radio("Steady current", value=True, id="cur-show-steady", compact=True)
                yield Radio("Waves on a current (RAOs)", id="cur-show-waves", compact=True)
        with ContentSwitcher(initial="cur-steady", id="cur-switcher"):
            with VerticalScroll(id="cur-steady", classes="tab-subview"):
                yield Static("Steady current: stable attitude and cable (Figures 34-36), dynamic stability (Eq. 16, "
                             "App. C), Tables 4-5", classes="tab-note", markup=False)
                yield DataTable(id="cur-table", zebra_stripes=True, show_cursor=False)
                yield Static("", id="cur-note", classes="warnings", markup=False)
                yield PlotPanel(CurrentPlot(id="cur-plot"))
                yield Static("", id="cur-coefficients", markup=False)
            yield WavesCurrentView(id="cur-waves", classes="tab-subview")

    def show_view(self, view: str) -> None:
        """Show ``"cur-steady"`` or ``"cur-waves"`` (the RAOs in a current, computed when first shown)."""
        self.query_one(ContentSwitcher).current = view
        with self.prevent(RadioSet.Changed):
            self.query_one("#cur-show-steady" if view == "cur-steady" else "#cur-show-waves", Radio).value = True
        if view == "cur-waves":
            self.query_one(WavesCurrentView).ensure()

    @on(RadioSet.Changed, "#cur-show")
    def _show(self, event: RadioSet.Changed) -> None:
        event.stop()
        self.show_view("cur-waves" if event.pressed.id == "cur-show-waves" else "cur-steady")

    def on_mount(self) -> None:
        self.query_one(DataTable).add_columns("quantity", "value")
        self.watch(self.app, "units", self._units_changed, init=False)

    def set_case(self, case: Case, system: str = "") -> None:
        self.case = case
        self._compute(case)
        self.query_one(WavesCurrentView).set_case(case)

    def _units_changed(self, system: str) -> None:
        self.redraw()

    @work(thread=True, exclusive=True, group="current")
    def _compute(self, case: Case) -> None:
        self.post_message(JobFinished("current", result=current_summary(case)))

    def on_job_finished(self, event: JobFinished) -> None:
        if event.job != "current":
            return
        event.stop()
        self.data = event.result
        self.redraw()

    def redraw(self) -> None:
        d, s = self.data, self.system
        if d is None:
            return
        t = self.query_one(DataTable)
        t.clear()
        note = self.query_one("#cur-note", Static)
        plot = self.query_one(CurrentPlot)
        rows: list[tuple[str, str]] = []
        if d.error:
            rows.append(("error", d.error))
        if d.stability:
            st = d.stability
            rows += [("vertical critical speed, quartic", _speed_text(st.vertical_critical_speed, s)),
                     ("vertical critical speed, Eq. 16", _speed_text(st.vertical_critical_speed_eq16, s)),
                     ("horizontal critical speed, C12-C13", _speed_text(st.horizontal_critical_speed, s)),
                     (f"stable pitch at infinite speed ({ANGLE.unit(s)})",
                      ", ".join(f"{ANGLE.from_si(a, s):.4g}" for a in st.stable_pitch_infinite_speed))]
        if d.bifurcation_speed is not None:
            rows.append(("pitch bifurcation speed (Eqs. 14-15)", _speed_text(d.bifurcation_speed, s)))
        coef = []
        for title, tab in d.tables:
            items = [f"{f.name}={getattr(tab, f.name):.4g}" for f in dataclasses.fields(tab)]
            coef.append(f"{title}:")
            coef += ["  " + "  ".join(f"{it:<17}" for it in items[i:i + 3]).rstrip() for i in range(0, len(items), 3)]
        self.query_one("#cur-coefficients", Static).update("\n".join(coef))
        for k, v in rows:
            t.add_row(Text(k), Text(v))
        att = d.attitude
        if att is None:
            plot.message("steady attitude: not computed (the error is in the table)")
            note.update("")
            return
        x = SPEED.from_si(np.asarray(att.speed), s)
        ys = [ANGLE.from_si(np.asarray(v), s) for v in (att.cable_deflection, att.equilibrium_heading,
                                                       att.equilibrium_pitch)]
        plot.draw(x, ys, ["cable deflection", "stable heading", "stable pitch"],
                  title="steady current: attitude and cable", xlabel=f"current speed [{SPEED.unit(s)}]",
                  ylabel=f"[{ANGLE.unit(s)}]", xq=SPEED, system=s)
        big = np.flatnonzero(np.asarray(att.cable_deflection) > ANGLE_LIMIT)
        lines = []
        if big.size:
            lines.append(f"! cable deflection above 30 deg (large angles) from {_speed_text(att.speed[big[0]], s)}")
        ten = np.asarray(att.static_tension)
        lines.append(f"cable tension {FORCE.from_si(float(ten[0]), s):.4g} at rest, "
                     f"{FORCE.from_si(float(ten[-1]), s):.4g} {FORCE.unit(s)} at {_speed_text(att.speed[-1], s)}")
        note.update("\n".join(lines))
