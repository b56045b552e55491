"""Natural frequencies tab: the report's Table 2 formulas and the coupled eigenfrequencies."""

from __future__ import annotations

import math

from textual.app import ComposeResult
from textual.containers import Vertical
from textual.widgets import DataTable, Static

from moored_body.model.units import LENGTH

from .jobs import Results


def _f(w: float) -> str:
    return f"{w:.3f}" if math.isfinite(w) else "-"


def _period(w: float) -> str:
    return f"{2 * math.pi / w:.1f}" if w > 0 and math.isfinite(w) else "inf"


class NaturalView(Vertical):
    """Resonant frequencies (rad/s), periods (s) and resonant wavelengths of the family."""

    def compose(self) -> ComposeResult:
        yield Static("Resonant frequencies (Table 2 formulas; coupled = undamped eigenfrequencies of "
                     "Eqs. 5-8)", classes="tab-note", markup=False)
        yield DataTable(id="natural-table", zebra_stripes=True, cursor_type="row")
        yield Static("", id="natural-note", classes="tab-note", markup=False)

    def on_mount(self) -> None:
        t = self.query_one(DataTable)
        t.add_columns("case", "pitch", "surge", "sway-yaw", "coupled s-p", "coupled s-y",
                      "T pitch [s]", "lambda pitch")

    def show(self, results: Results, system: str) -> None:
        t = self.query_one(DataTable)
        t.clear()
        n = results.natural
        u = LENGTH.unit(system)
        for i, (label, _case) in enumerate(results.members):
            wp = float(n.pitch[i])
            lam = results.pitch_wavelength[i]
            cp = ", ".join(_f(float(v)) for v in n.coupled[i, :2])
            cy = ", ".join(_f(float(v)) for v in n.coupled[i, 2:])
            t.add_row(label, _f(wp), _f(float(n.surge[i])), _f(float(n.sway_yaw[i])), cp, cy, _period(wp),
                      f"{LENGTH.from_si(float(lam), system):.0f} {u}")
        self.query_one("#natural-note", Static).update(
            "rad/s. Below about 0.25 rad/s a seaway holds little energy, so the pitch resonance is the "
            "one a real sea excites (report, after Table 2).")
