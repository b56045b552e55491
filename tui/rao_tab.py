"""RAO tab: |RAO| of every mode, wavelength or frequency axis, damping factors overlaid."""

from __future__ import annotations

import numpy as np
from textual import on
from textual.app import ComposeResult
from textual.containers import Horizontal, VerticalScroll
from textual.widgets import Label, RadioSet, Select, Static

from .core import FREQUENCY, LENGTH, MODES
from .jobs import Results, mode_values
from .plots import RAO_QUANTITY, PlotPanel, RaoPlot, unit_label
from .toggles import Radio


class RaoView(VerticalScroll):
    """Regular-wave responses per unit wave amplitude (report Figures 3, 6-19)."""

    def __init__(self, **kw) -> None:
        super().__init__(classes="tab-view", **kw)
        self.results: Results | None = None
        self.system = "us"
        self.mode = "pitch"
        self.axis = "wavelength"

    def compose(self) -> ComposeResult:
        with Horizontal(classes="toolbar"):
            yield Label("Mode", markup=False)
            yield Select([(m, m) for m in MODES], value=self.mode, allow_blank=False, id="rao-mode", compact=True)
            with RadioSet(id="rao-axis", compact=True):
                yield Radio("wavelength", value=True, id="axis-wavelength", compact=True)
                yield Radio("frequency", id="axis-frequency", compact=True)
        yield PlotPanel(RaoPlot(id="rao-plot"))
        yield Static("", id="rao-warnings", classes="warnings", markup=False)

    def show(self, results: Results | None = None, system: str | None = None) -> None:
        if results is not None:
            self.results = results
        if system is not None:
            self.system = system
        self.redraw()

    def redraw(self, keep_xlim: bool = True) -> None:
        r = self.results
        if r is None:
            return
        s = self.system
        res = r.rao_lambda if self.axis == "wavelength" else r.rao_omega
        q = RAO_QUANTITY[self.mode]
        ys = [q.from_si(v, s) for v in mode_values(res, self.mode)]
        if self.axis == "wavelength":
            xq, x = LENGTH, [LENGTH.from_si(v, s) for v in res.wavelength]
            xlabel = f"wavelength [{LENGTH.unit(s)}]"
        else:
            xq, x = FREQUENCY, [np.asarray(v) for v in res.omega]
            xlabel = f"frequency [{FREQUENCY.unit(s)}]"
        self.query_one(RaoPlot).draw(x, ys, r.labels, title=f"{self.mode} per unit wave amplitude", xlabel=xlabel,
                                     ylabel=f"|{self.mode}|/A [{unit_label(q, s, self.mode)}]", keep_xlim=keep_xlim,
                                     xq=xq, system=s)
        warn = self.query_one("#rao-warnings", Static)
        lines = [f"  {x}" for x in r.limits]
        if r.warnings:
            warn.update("\n".join(["Validity:", *lines, *(f"  ! {w}" for w in r.warnings)]))
            warn.add_class("-active")
        else:
            warn.update("\n".join(["Linear theory valid at these damping factors (A = C_D A / C_D): no flag "
                                   "raised.", *lines]))
            warn.remove_class("-active")

    def set_mode(self, mode: str) -> None:
        self.query_one("#rao-mode", Select).value = mode

    @on(Select.Changed, "#rao-mode")
    def _mode(self, event: Select.Changed) -> None:
        self.mode = str(event.value)
        self.redraw()

    @on(RadioSet.Changed, "#rao-axis")
    def _axis(self, event: RadioSet.Changed) -> None:
        self.axis = "frequency" if event.pressed.id == "axis-frequency" else "wavelength"
        self.redraw(keep_xlim=False)
