"""Natural frequencies tab: the report's Table 2 formulas and the coupled eigenfrequencies.

One column per family member (the table stays narrow whatever the labels), one row per
quantity."""

from __future__ import annotations

import math

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import VerticalScroll
from textual.widgets import DataTable, Static

from .core import LENGTH
from .jobs import Results

#: a member label longer than this is shown as "case i" in the header and spelled out below
HEADER_WIDTH = 18


def _f(w: float) -> str:
    return f"{w:.3f}" if math.isfinite(w) else "-"


def _period(w: float) -> str:
    return f"{2 * math.pi / w:.1f}" if w > 0 and math.isfinite(w) else "inf"


class NaturalView(VerticalScroll):
    """Resonant frequencies (rad/s), periods (s) and resonant wavelengths of the family."""

    def __init__(self, **kw) -> None:
        super().__init__(classes="tab-view", **kw)

    def compose(self) -> ComposeResult:
        yield Static("Resonant frequencies (Table 2 formulas; coupled = undamped eigenfrequencies of "
                     "Eqs. 5-8)", classes="tab-note", markup=False)
        yield DataTable(id="natural-table", zebra_stripes=True, cursor_type="row", show_cursor=False)
        yield Static("", id="natural-note", classes="tab-note", markup=False)

    def show(self, results: Results, system: str) -> None:
        t = self.query_one(DataTable)
        t.clear(columns=True)
        n = results.natural
        u = LENGTH.unit(system)
        labels = [lab for lab, _ in results.members]
        heads = [lab if len(lab) <= HEADER_WIDTH else f"case {i + 1}" for i, lab in enumerate(labels)]
        t.add_columns(Text("quantity"), *(Text(h) for h in heads))
        rows: list[tuple[str, list[str]]] = [
            ("pitch [rad/s]", [_f(float(v)) for v in n.pitch]),
            ("surge [rad/s]", [_f(float(v)) for v in n.surge]),
            ("sway-yaw [rad/s]", [_f(float(v)) for v in n.sway_yaw]),
            ("coupled surge-pitch [rad/s]", [", ".join(_f(float(v)) for v in n.coupled[i, :2])
                                             for i in range(len(labels))]),
            ("coupled sway-yaw [rad/s]", [", ".join(_f(float(v)) for v in n.coupled[i, 2:])
                                          for i in range(len(labels))]),
            ("pitch period [s]", [_period(float(v)) for v in n.pitch]),
            (f"pitch wavelength [{u}]", [f"{LENGTH.from_si(float(lam), system):.0f}"
                                          for lam in results.pitch_wavelength]),
        ]
        for name, vals in rows:
            t.add_row(Text(name), *(Text(v) for v in vals))
        legend = [f"{h} = {lab}" for h, lab in zip(heads, labels) if h != lab]
        self.query_one("#natural-note", Static).update(
            ("\n".join(legend) + "\n" if legend else "")
            + "Below about 0.25 rad/s a seaway holds little energy, so the pitch resonance is the "
            "one a real sea excites (report, after Table 2).")
