"""Seaway tab: significant amplitudes against significant wave height, C_D A envelope (Eq. 12)."""

from __future__ import annotations

import numpy as np
from textual import on
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.widgets import Label, Select, Static

from moored_body.frequency_domain import MODES
from moored_body.units import LENGTH

from .jobs import Results
from .plots import AMPLITUDE_QUANTITY, SeawayPlot


class SeawayView(Vertical):
    """Pierson-Moskowitz seas (Eq. 13): envelope over C_D A of the significant amplitude."""

    def __init__(self, **kw) -> None:
        super().__init__(**kw)
        self.results: Results | None = None
        self.system = "us"
        self.mode = "pitch"

    def compose(self) -> ComposeResult:
        with Horizontal(classes="toolbar"):
            yield Label("Mode", markup=False)
            yield Select([(m, m) for m in MODES], value=self.mode, allow_blank=False, id="seaway-mode")
        yield SeawayPlot(id="seaway-plot")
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
            plot.message("seaway statistics not available (moored_body.seaway missing)")
            return
        sw = r.seaway
        q = AMPLITUDE_QUANTITY[self.mode]
        lo, hi = sw.envelope(self.mode)
        hs = LENGTH.from_si(np.asarray(sw.hs), s)
        ys, labels = [], []
        for i, lab in enumerate(r.seaway_labels):
            ys += [q.from_si(lo[i], s), q.from_si(hi[i], s)]
            labels += [f"{lab} min", f"{lab} max"] if len(r.seaway_labels) > 1 else ["min C_D A", "max C_D A"]
        plot.draw(hs, ys, labels, title=f"significant {self.mode} amplitude, envelope "
                  f"{LENGTH.from_si(float(np.min(sw.cda)), s):.3g}..{LENGTH.from_si(float(np.max(sw.cda)), s):.3g} "
                  f"{LENGTH.unit(s)} C_D A", xlabel=f"h_1/3 [{LENGTH.unit(s)}]",
                  ylabel=f"{self.mode} [{q.unit(s)}]")
        n_bad = int(np.count_nonzero(~np.asarray(sw.converged)))
        flags = [f"{k}: {int(np.count_nonzero(v))} of {v.size} points" for k, v in sw.flags.items() if np.any(v)]
        note.update("A_1/3 = 2 sqrt(m0), RAOs over the report's 0.25..1.4 rad/s band. "
                    + ("Flags raised: " + "; ".join(flags) if flags else "No validity flag raised.")
                    + (f" Not converged: {n_bad} points." if n_bad else ""))

    @on(Select.Changed, "#seaway-mode")
    def _mode(self, event: Select.Changed) -> None:
        self.mode = str(event.value)
        self.redraw()
