"""Seaway tab: significant amplitudes against significant wave height, C_D A envelope (Eq. 12)."""

from __future__ import annotations

import numpy as np
from textual import on
from textual.app import ComposeResult
from textual.containers import Horizontal, VerticalScroll
from textual.widgets import Label, Select, Static

from .core import LENGTH, MODES, TIME
from .jobs import Results
from .plots import AMPLITUDE_QUANTITY, PlotPanel, SeawayPlot

#: Seaway attribute -> label
STATISTICS = {
    "significant": "significant A_1/3 (Eq. 12)",
    "most_probable_max": "most probable max",
    "zero_crossing_period": "zero-crossing period",
}


class SeawayView(VerticalScroll):
    """Pierson-Moskowitz seas (Eq. 13): envelope over C_D A of the significant amplitude."""

    def __init__(self, **kw) -> None:
        super().__init__(classes="tab-view", **kw)
        self.results: Results | None = None
        self.system = "us"
        self.mode = "pitch"
        self.statistic = "significant"

    def compose(self) -> ComposeResult:
        with Horizontal(classes="toolbar"):
            yield Label("Mode", markup=False)
            yield Select([(m, m) for m in MODES], value=self.mode, allow_blank=False, id="seaway-mode",
                         compact=True)
            yield Label("Statistic", markup=False)
            yield Select([(label, key) for key, label in STATISTICS.items()], value=self.statistic,
                         allow_blank=False, id="seaway-stat", compact=True)
        yield PlotPanel(SeawayPlot(id="seaway-plot"))
        yield Static("", id="seaway-note", classes="tab-note", markup=False)

    def show(self, results: Results | None = None, system: str | None = None) -> None:
        if results is not None:
            self.results = results
        if system is not None:
            self.system = system
        self.redraw()

    def redraw(self) -> None:
        r, s = self.results, self.system
        plot = self.query_one(SeawayPlot)
        note = self.query_one("#seaway-note", Static)
        if r is None:
            return
        if r.seaway is None:
            plot.message("seaway statistics not computed (with_seaway=False)")
            return
        sw = r.seaway
        stat = self.statistic
        q = TIME if stat == "zero_crossing_period" else AMPLITUDE_QUANTITY[self.mode]
        a = np.asarray(getattr(sw, stat)[self.mode])
        lo, hi = np.nanmin(a, axis=1), np.nanmax(a, axis=1)  # envelope over the damping factors
        hs = LENGTH.from_si(np.asarray(sw.hs), s)
        ys, labels = [], []
        for i, lab in enumerate(r.seaway_labels):
            ys += [q.from_si(lo[i], s), q.from_si(hi[i], s)]
            labels += [f"{lab} min", f"{lab} max"] if len(r.seaway_labels) > 1 else ["min over C_D A", "max over C_D A"]
        extra = f" in {sw.duration / 3600:g} h" if stat == "most_probable_max" else ""
        plot.draw(hs, ys, labels, title=f"{STATISTICS[stat]}{extra} of {self.mode}, envelope "
                  f"{LENGTH.from_si(float(np.min(sw.cda)), s):.3g}..{LENGTH.from_si(float(np.max(sw.cda)), s):.3g} "
                  f"{LENGTH.unit(s)} C_D A", xlabel=f"h_1/3 [{LENGTH.unit(s)}]",
                  ylabel=f"{self.mode} [{q.unit(s)}]", xq=LENGTH, system=s)
        slack = np.asarray(sw.slack_rate)
        slack_txt = (f" Slack-cable events (Rice) at h_1/3 = {hs[-1]:.3g} {LENGTH.unit(s)}: "
                     f"{np.min(slack[..., -1]):.3g}..{np.max(slack[..., -1]):.3g} per hour.")
        n_bad = int(np.count_nonzero(~np.asarray(sw.converged)))
        flags = [f"{k}: {int(np.count_nonzero(v))} of {v.size} points" for k, v in sw.flags.items() if np.any(v)]
        note.update("A_1/3 = 2 sqrt(m0), RAOs over the report's 0.25..1.4 rad/s band. "
                    + ("Flags raised (significant amplitudes): " + "; ".join(flags) + "." if flags
                       else "No validity flag raised.")
                    + slack_txt + (f" Not converged: {n_bad} points." if n_bad else ""))

    @on(Select.Changed, "#seaway-stat")
    def _stat(self, event: Select.Changed) -> None:
        self.statistic = str(event.value)
        self.redraw()

    @on(Select.Changed, "#seaway-mode")
    def _mode(self, event: Select.Changed) -> None:
        self.mode = str(event.value)
        self.redraw()
