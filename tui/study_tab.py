"""Study tab: pick sweep axes and values and the analyses (natural frequencies, RAO, seaway,
time domain with a short default run, current against a list of speeds), see the case
count, run in a background worker with progress, ETA and cancel, browse the results as a
table and overlaid curves, save to an archive."""

from __future__ import annotations

import time
from pathlib import Path

from textual import on, work
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.widgets import Button, Checkbox, DataTable, Input, Label, ProgressBar, Select, Static
from textual.worker import Worker, get_current_worker

from moored_body.frequency.rao import MODES
from moored_body.model.body import Case, scheme_a
from moored_body.model.errors import MooredBodyError
from moored_body.model.units import SPEED

from .messages import JobFinished, JobProgress
from .model import fmt
from .plots import StudyPlot
from .study_jobs import (
    TIME_DT,
    TIME_DURATION,
    StudyCancelled,
    case_count,
    make_study,
    parse_values,
    run_study,
)
from .study_results import show_result, study_parameters

N_AXES = 3
DEFAULT_AXES = (("cable_length", "10, 20, 50"), ("static_tension", "20, 60, 120"), ("", ""))
#: current speeds of the current analysis, display units (kn in US units; converted by set_units)
CURRENT_SPEEDS = "0:3:31"
ANALYSIS_BOXES = (("natural_frequencies", "#st-an-natural"), ("rao", "#st-an-rao"), ("seaway", "#st-an-seaway"),
                  ("time_domain", "#st-an-time"), ("current", "#st-an-current"))


class StudyView(Vertical):
    """Parameter studies over the form's case (the base case)."""

    def __init__(self, **kw) -> None:
        super().__init__(**kw)
        self.base: Case = scheme_a()
        self.system = "us"
        self.params = study_parameters()
        self.result = None
        self._worker: Worker | None = None
        self.saving: Worker | None = None
        self._t0 = 0.0

    def compose(self) -> ComposeResult:
        opts = [(k, k) for k in self.params]
        for i, (name, values) in enumerate(DEFAULT_AXES):
            with Horizontal(classes="toolbar axis-row"):
                yield Label(f"Axis {i + 1}", markup=False)
                yield Select(opts, value=name if name else Select.NULL, prompt="(none)", id=f"st-axis-{i}",
                             classes="st-axis")
                yield Input(values, id=f"st-values-{i}", classes="st-values",
                            placeholder="a, b, c  or  start:stop:num")
                yield Label(self._unit(name), id=f"st-unit-{i}", classes="field-unit", markup=False)
        with Horizontal(classes="toolbar"):
            yield Checkbox("natural freq.", True, id="st-an-natural")
            yield Checkbox("RAO", True, id="st-an-rao")
            yield Checkbox("seaway", False, id="st-an-seaway")
            yield Label("name", markup=False)
            yield Input("study", id="st-name", classes="st-short")
            yield Label("", id="st-count", markup=False)
        with Horizontal(classes="toolbar"):
            yield Checkbox("time domain", False, id="st-an-time")
            yield Label("for", markup=False)
            yield Input(fmt(TIME_DURATION, 5), id="st-td-duration", classes="st-num", tooltip="duration (s)")
            yield Label("s dt", markup=False)
            yield Input(fmt(TIME_DT, 5), id="st-td-dt", classes="st-num", tooltip="time step (s)")
            yield Label("s", markup=False)
            yield Checkbox("current", False, id="st-an-current")
            yield Input(CURRENT_SPEEDS, id="st-cur-speeds", classes="st-values",
                        placeholder="speeds a, b  or  start:stop:num", tooltip="current speeds")
            yield Label(SPEED.unit(self.system), id="st-cur-unit", classes="st-unit", markup=False)
        with Horizontal(classes="toolbar"):
            yield Button("Run (F6)", id="st-run", variant="primary")
            yield Button("Cancel", id="st-cancel", variant="error", disabled=True)
            yield ProgressBar(total=100, show_eta=True, id="st-progress")
            yield Static("", id="st-status", markup=False)
        with Horizontal(classes="toolbar"):
            yield Label("archive", markup=False)
            yield Input("moored-body-tui.h5", id="st-archive", classes="st-path")
            yield Button("Save", id="st-save", disabled=True)
            yield Select([(m, m) for m in MODES], value="pitch", allow_blank=False, id="st-mode")
        with Horizontal(id="st-results"):
            yield DataTable(id="st-table", zebra_stripes=True, cursor_type="row")
            yield StudyPlot(id="st-plot")

    def on_mount(self) -> None:
        self.update_count()

    # -- form ------------------------------------------------------------------------------
    def _unit(self, name: str) -> str:
        q = self.params.get(name)
        return q.unit(self.system) if q is not None else ""

    def set_base(self, case: Case) -> None:
        self.base = case

    def set_units(self, system: str) -> None:
        old, self.system = self.system, system
        for i in range(N_AXES):
            name = self._axis_name(i)
            q = self.params.get(name)
            inp = self.query_one(f"#st-values-{i}", Input)
            if q is not None and inp.value.strip():
                try:
                    vals = parse_values(inp.value, lambda v, q=q: q.to_si(v, old))
                except ValueError:
                    pass
                else:
                    inp.value = _format_values(q, vals, system)
            self.query_one(f"#st-unit-{i}", Label).update(self._unit(name))
        sp = self.query_one("#st-cur-speeds", Input)
        try:
            vals = parse_values(sp.value, lambda v: SPEED.to_si(v, old))
        except ValueError:
            pass
        else:
            sp.value = _format_values(SPEED, vals, system)
        self.query_one("#st-cur-unit", Label).update(SPEED.unit(system))
        if self.result is not None:
            self.show_result(self.result)

    def _axis_name(self, i: int) -> str:
        v = self.query_one(f"#st-axis-{i}", Select).value
        return "" if v is Select.NULL or v is None else str(v)

    def axes(self) -> list[tuple[str, tuple[float, ...]]]:
        """The chosen axes as (parameter, SI values); ValueError names the bad entry."""
        out = []
        for i in range(N_AXES):
            name = self._axis_name(i)
            if not name:
                continue
            q = self.params[name]
            text = self.query_one(f"#st-values-{i}", Input).value
            try:
                vals = parse_values(text, lambda v, q=q: q.to_si(v, self.system))
            except ValueError as exc:
                raise ValueError(f"axis {i + 1} ({name}, {q.unit(self.system)}): {exc}") from None
            out.append((name, vals))
        return out

    def update_count(self) -> int:
        label = self.query_one("#st-count", Label)
        try:
            axes = self.axes()
        except ValueError as exc:
            label.update(f"! {exc}")
            return 0
        n = case_count([len(v) for _, v in axes])
        label.update(f"{n:,} cases")
        return n

    @on(Select.Changed, ".st-axis")
    def _axis_changed(self, event: Select.Changed) -> None:
        i = int(str(event.select.id).rsplit("-", 1)[1])
        self.query_one(f"#st-unit-{i}", Label).update(self._unit(self._axis_name(i)))
        self.update_count()

    @on(Input.Changed, ".st-values")
    def _values_changed(self) -> None:
        self.update_count()

    def form_spec(self) -> dict:
        """The form read into plain values (UI thread); :func:`make_study` builds the Study."""
        analyses = tuple(k for k, wid in ANALYSIS_BOXES if self.query_one(wid, Checkbox).value)
        return {
            "name": self.query_one("#st-name", Input).value.strip() or "study",
            "axes": self.axes(),
            "analyses": analyses,
            "settings": self._settings(analyses),
            "base": self.base,
        }

    def _settings(self, analyses: tuple[str, ...]) -> dict:
        """Settings of the time-domain and current analyses (SI); ValueError names the field."""
        out: dict = {}
        if "time_domain" in analyses:
            td = {}
            for key in ("duration", "dt"):
                text = self.query_one(f"#st-td-{key}", Input).value.strip()
                try:
                    td[key] = float(text)
                except ValueError:
                    raise ValueError(f"time domain {key}: allowed a number of seconds. Got: {text!r}") from None
            out["time_domain"] = td
        if "current" in analyses:
            try:
                speeds = parse_values(self.query_one("#st-cur-speeds", Input).value,
                                      lambda v: SPEED.to_si(v, self.system))
            except ValueError as exc:
                raise ValueError(f"current speeds ({SPEED.unit(self.system)}): {exc}") from None
            out["current"] = {"speeds": speeds}
        return out

    def build_study(self):
        return make_study(self.form_spec())

    # -- running ---------------------------------------------------------------------------------
    def run(self) -> None:
        if self._worker is not None and self._worker.is_running:
            self.app.notify("A study is already running (Escape cancels it).", severity="warning")
            return
        try:
            spec = self.form_spec()
        except ValueError as exc:
            self.app.notify(str(exc), title="Invalid study", severity="error")
            return
        self.query_one("#st-run", Button).disabled = True
        self.query_one("#st-cancel", Button).disabled = False
        self.query_one(ProgressBar).update(total=None, progress=0)
        self.query_one("#st-status", Static).update("building cases...")
        self._t0 = time.perf_counter()
        self._worker = self._run(spec)

    @work(thread=True, exclusive=True, group="study")
    def _run(self, spec: dict) -> None:
        worker = get_current_worker()
        t0 = time.perf_counter()
        try:
            study = make_study(spec)  # builds and validates every case: in the worker, not the UI thread
            def progress(done: float, total: int) -> None:
                el = time.perf_counter() - t0
                eta = el / done * (total - done) if done else None
                self.post_message(JobProgress("study", done, total, eta))

            res = run_study(study, progress=progress, cancelled=lambda: worker.is_cancelled)
        except StudyCancelled:
            self.post_message(JobFinished("study", cancelled=True))
            return
        except (MooredBodyError, ValueError) as exc:
            self.post_message(JobFinished("study", error=str(exc)))
            return
        self.post_message(JobFinished("study", result=res))

    def cancel(self) -> bool:
        if self._worker is not None and self._worker.is_running:
            self._worker.cancel()
            self.query_one("#st-status", Static).update("cancelling...")
            return True
        return False

    @on(JobProgress)
    def _progress(self, event: JobProgress) -> None:
        if event.job != "study":
            return
        event.stop()
        self.query_one(ProgressBar).update(total=event.total, progress=event.done)
        eta = f", ETA {event.eta:.1f} s" if event.eta is not None else ""
        self.query_one("#st-status", Static).update(f"{int(event.done):,}/{event.total:,} cases{eta}")

    @on(JobFinished)
    def _finished(self, event: JobFinished) -> None:
        if event.job != "study":
            return
        event.stop()
        self.query_one("#st-run", Button).disabled = False
        self.query_one("#st-cancel", Button).disabled = True
        status = self.query_one("#st-status", Static)
        if event.cancelled:
            status.update("cancelled")
            self.app.notify("Study cancelled.", severity="warning")
            return
        if event.error:
            status.update(event.error)
            self.app.notify(event.error, title="Study failed", severity="error")
            return
        self.result = event.result
        self.query_one("#st-save", Button).disabled = False
        n = int(self.result.attrs.get("n_cases", 0))
        status.update(f"done: {n:,} cases in {time.perf_counter() - self._t0:.1f} s")
        self.show_result(self.result)
        self.app.notify(f"Study {self.result.name!r} finished: {n:,} cases.")

    # -- results ---------------------------------------------------------------------------------
    def show_result(self, result) -> None:
        """Table (swept parameters, natural frequencies, RAO peaks) and overlaid RAO curves."""
        show_result(result, self.query_one(DataTable), self.query_one(StudyPlot), self.system,
                    str(self.query_one("#st-mode", Select).value))

    @on(Select.Changed, "#st-mode")
    def _mode(self) -> None:
        if self.result is not None:
            self.show_result(self.result)

    def save(self, path: str | None = None) -> bool:
        """Start writing the last result to the archive (thread worker); False if there is none."""
        if self.result is None:
            self.app.notify("No study result to save yet: run one first (F6).", severity="warning")
            return False
        path = path or self.query_one("#st-archive", Input).value.strip()
        if not path:
            self.app.notify("archive: allowed a file path. Got: empty", severity="error")
            return False
        self.saving = self._save(path, self.result)
        return True

    @work(thread=True, group="study-save")
    def _save(self, path: str, result) -> None:
        from moored_body.studies import archive

        try:
            archive.write(path, [result], history=f"TUI saved study {result.name}")  # atomic
        except (MooredBodyError, OSError) as exc:
            self.post_message(JobFinished("study-save", error=f"archive {path}: {exc}"))
            return
        self.post_message(JobFinished("study-save", result=(result.name, path)))

    @on(JobFinished)
    def _saved(self, event: JobFinished) -> None:
        if event.job != "study-save":
            return
        event.stop()
        if event.error:
            self.app.notify(event.error, title="Save failed", severity="error")
        else:
            name, path = event.result
            self.app.notify(f"Saved study {name!r} to {Path(path).name}.")

    @on(Button.Pressed, "#st-run")
    def _run_pressed(self) -> None:
        self.run()

    @on(Button.Pressed, "#st-cancel")
    def _cancel_pressed(self) -> None:
        self.cancel()

    @on(Button.Pressed, "#st-save")
    def _save_pressed(self) -> None:
        self.save()


def _format_values(q, vals, system: str) -> str:
    """Sweep values (SI) written back in ``system``: a list up to 12 values, else ``start:stop:num``."""
    if len(vals) <= 12:
        return ", ".join(fmt(q.from_si(v, system), 5) for v in vals)
    return f"{fmt(q.from_si(vals[0], system), 5)}:{fmt(q.from_si(vals[-1], system), 5)}:{len(vals)}"
