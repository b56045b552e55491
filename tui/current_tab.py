"""Current tab: steady-current and stability summary from ``moored_body.current`` and
``moored_body.stability`` (issue 3), whichever parts of them exist.

The library's coefficient tables (Table 4 static coefficients, Table 5 stability
derivatives) are listed; speed-dependent results are shown when the library provides a
summary function (``current.summary(case, speeds)`` / ``stability.summary(case)`` returning
mappings of labelled values).  No physics here.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from textual import work
from textual.app import ComposeResult
from textual.containers import Vertical
from textual.widgets import DataTable, Static

from moored_body.body import Case, scheme_a
from moored_body.errors import MooredBodyError
from moored_body.units import SPEED

from .jobs import optional_module
from .messages import JobFinished

#: current speeds of the summary, 0 to 3 knots (m/s)
SPEEDS = tuple(float(v) * SPEED.factor for v in np.arange(0.0, 3.01, 0.5))


def _rows_of(obj) -> list[tuple[str, str]]:
    """(name, value) rows of a dataclass or mapping (numbers formatted)."""
    if dataclasses.is_dataclass(obj):
        items = [(f.name, getattr(obj, f.name)) for f in dataclasses.fields(obj)]
    elif isinstance(obj, dict):
        items = list(obj.items())
    else:
        return [("value", str(obj))]
    out = []
    for k, v in items:
        if isinstance(v, (int, float, np.floating)) and not isinstance(v, bool):
            out.append((str(k), f"{float(v):.6g}" if math.isfinite(float(v)) else str(v)))
        elif isinstance(v, np.ndarray) and v.size <= 8:
            out.append((str(k), ", ".join(f"{x:.4g}" for x in np.ravel(v))))
        else:
            out.append((str(k), str(v)[:60]))
    return out


def current_summary(case: Case) -> list[tuple[str, str, str]]:
    """(section, quantity, value) rows of whatever the current/stability modules provide."""
    rows: list[tuple[str, str, str]] = []
    cur = optional_module("moored_body.current")
    stab = optional_module("moored_body.stability")
    for mod, label in ((cur, "current"), (stab, "stability")):
        if mod is None:
            rows.append((label, "(module not available yet)", ""))
            continue
        fn = getattr(mod, "summary", None)
        if callable(fn):
            try:
                res = fn(case, SPEEDS) if mod is cur else fn(case)
            except TypeError:
                res = fn(case)
            except MooredBodyError as exc:
                rows.append((label, "error", str(exc)))
                continue
            rows += [(label, k, v) for k, v in _rows_of(res)]
    if cur is not None:
        for name in ("TABLE_4", "TABLE_5"):
            tab = getattr(cur, name, None)
            if tab is not None:
                rows += [(name.replace("_", " ").title(), k, v) for k, v in _rows_of(tab)]
    return rows


class CurrentView(Vertical):
    """Stability and current summary (report: "Body attitude in a steady current")."""

    def __init__(self, **kw) -> None:
        super().__init__(**kw)
        self.case: Case = scheme_a()
        self.system = "us"

    def compose(self) -> ComposeResult:
        yield Static("Steady current and stability (Eqs. 14-17, Tables 4-5, Figures 34-36)", classes="tab-note",
                     markup=False)
        yield DataTable(id="cur-table", zebra_stripes=True)
        yield Static("", id="cur-note", classes="tab-note", markup=False)

    def on_mount(self) -> None:
        self.query_one(DataTable).add_columns("section", "quantity", "value")

    def set_case(self, case: Case, system: str) -> None:
        self.case, self.system = case, system
        self._compute(case)

    def set_units(self, system: str) -> None:
        self.system = system

    @work(thread=True, exclusive=True, group="current")
    def _compute(self, case: Case) -> None:
        self.post_message(JobFinished("current", result=current_summary(case)))

    def on_job_finished(self, event: JobFinished) -> None:
        if event.job != "current":
            return
        event.stop()
        t = self.query_one(DataTable)
        t.clear()
        for row in event.result:
            t.add_row(*row)
        self.query_one("#cur-note", Static).update(
            "Report: stable at zero pitch below 2.4 knots; heading +-23 deg relative to the current is "
            "stable for all speeds (conclusions 1-2).")
