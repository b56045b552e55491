"""Archive tab: open an archive (file picker), list its studies, load one, compare two (of
this archive, or one of this archive with one of a second archive file), export."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
from rich.text import Text
from textual import on, work
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.widgets import Button, DataTable, Input, Label, Static

from moored_body.model.errors import ArchiveError, MooredBodyError

from .file_picker import FilePicker
from .messages import JobFinished
from .plots import StudyPlot
from .study_results import show_result


class ArchiveView(Vertical):
    """Browse a moored-body HDF5 archive (``moored_body.studies.archive``)."""

    def __init__(self, **kw) -> None:
        super().__init__(**kw)
        self.path: Path | None = None
        self.studies: list = []
        self.loaded = None
        self.system = "us"
        self.marked: list[str] = []

    def compose(self) -> ComposeResult:
        with Horizontal(classes="toolbar"):
            yield Button("Open... (Ctrl+O)", id="ar-open")
            yield Input("", placeholder="archive path", id="ar-path", classes="st-path")
            yield Button("Load", id="ar-load", disabled=True)
            yield Button("Mark for compare", id="ar-mark", disabled=True)
            yield Button("Compare", id="ar-compare", disabled=True)
        with Horizontal(classes="toolbar"):
            yield Label("export to", markup=False)
            yield Input("", placeholder="export path (.h5, or .csv for the table)", id="ar-export-path",
                        classes="st-path")
            yield Button("Export", id="ar-export", disabled=True)
        with Horizontal(classes="toolbar"):
            yield Label("compare the selected study with study", markup=False)
            yield Input("", placeholder="(same name)", id="ar-other-study", classes="st-short")
            yield Button("of another archive...", id="ar-compare-file", disabled=True)
        yield DataTable(id="ar-studies", cursor_type="row", zebra_stripes=True)
        yield Static("Open an archive (Ctrl+O) to list its studies.", id="ar-status", classes="tab-note", markup=False)
        with Horizontal(id="ar-results"):
            yield DataTable(id="ar-table", zebra_stripes=True, cursor_type="row")
            yield StudyPlot(id="ar-plot")

    def on_mount(self) -> None:
        self.query_one("#ar-studies", DataTable).add_columns("study", "title", "cases", "dims", "analyses",
                                                             "elapsed [s]")

    def set_units(self, system: str) -> None:
        self.system = system
        if self.loaded is not None:
            self._show_loaded()

    # -- opening --------------------------------------------------------------------------------
    def pick(self) -> None:
        start = self.path or Path.cwd()
        self.app.push_screen(FilePicker(start), self._picked)

    def _picked(self, path: Path | None) -> None:
        if path is not None:
            self.open_path(path)

    def open_path(self, path: str | Path) -> None:
        self.query_one("#ar-path", Input).value = str(path)
        self._list(Path(path))

    @work(thread=True, exclusive=True, group="archive")
    def _list(self, path: Path) -> None:
        from moored_body.studies import archive

        try:
            studies = archive.list_studies(path)
        except (MooredBodyError, OSError) as exc:
            self.post_message(JobFinished("archive-list", error=f"{path}: {exc}"))
            return
        self.post_message(JobFinished("archive-list", result=(path, studies)))

    @work(thread=True, exclusive=True, group="archive")
    def _load(self, path: Path, name: str) -> None:
        from moored_body.studies import archive

        try:
            res = archive.load(path, name)
        except (MooredBodyError, OSError) as exc:
            self.post_message(JobFinished("archive-load", error=str(exc)))
            return
        self.post_message(JobFinished("archive-load", result=res))

    @work(thread=True, exclusive=True, group="archive")
    def _compare(self, path: Path, a: str, b: str) -> None:
        from moored_body.studies import archive

        try:
            # same-named comparison of the two studies' analyses
            diffs = archive.compare(archive.load(path, a), replace(archive.load(path, b), name=a))
        except (MooredBodyError, OSError) as exc:
            self.post_message(JobFinished("archive-compare", error=str(exc)))
            return
        self.post_message(JobFinished("archive-compare", result=(a, b, diffs)))

    def selected_study(self) -> str | None:
        t = self.query_one("#ar-studies", DataTable)
        if not self.studies or t.cursor_row is None or t.cursor_row >= len(self.studies):
            return None
        return self.studies[t.cursor_row].name

    def load_selected(self) -> None:
        name = self.selected_study()
        if name is not None and self.path is not None:
            self._load(self.path, name)

    def mark_selected(self) -> None:
        name = self.selected_study()
        if name is None:
            return
        self.marked = [m for m in self.marked if m != name][-1:] + [name]
        self.query_one("#ar-compare", Button).disabled = len(self.marked) < 2
        self.query_one("#ar-status", Static).update("marked for compare: " + ", ".join(self.marked))

    def pick_other(self) -> None:
        """Pick a second archive file; the selected study is compared with one of its studies."""
        if self.selected_study() is None:
            self.app.notify("Open an archive and select a study first.", severity="warning")
            return
        self.app.push_screen(FilePicker(self.path or Path.cwd(), title="Compare with a study of another archive"),
                             self._picked_other)

    def _picked_other(self, path: Path | None) -> None:
        if path is not None:
            self.compare_with_file(path)

    def compare_with_file(self, other: str | Path, study: str | None = None) -> bool:
        """Compare the selected study with ``study`` of the archive ``other`` (thread worker).

        ``study`` defaults to the "vs study" field; blank means the study of the same name, or
        the only study of ``other``.
        """
        name = self.selected_study()
        if name is None or self.path is None:
            self.app.notify("Open an archive and select a study first.", severity="warning")
            return False
        if study is None:
            study = self.query_one("#ar-other-study", Input).value.strip() or None
        self._compare_files(self.path, name, Path(other), study)
        return True

    @work(thread=True, exclusive=True, group="archive")
    def _compare_files(self, path: Path, a: str, other: Path, b: str | None) -> None:
        from moored_body.studies import archive

        try:
            names = [s.name for s in archive.list_studies(other)]
            if b is None:
                if a not in names and len(names) != 1:
                    raise ArchiveError(f"vs study: allowed one of {', '.join(names)} "
                                               f"(no study {a!r} in {other.name}). Got: (same name)")
                b = a if a in names else names[0]
            elif b not in names:
                raise ArchiveError(f"vs study: allowed one of {', '.join(names)}. Got: {b!r}")
            if a == b:
                diffs = archive.compare(path, other, study=a)
            else:  # studies of different names: compare their analyses as if same-named
                diffs = archive.compare(archive.load(path, a), replace(archive.load(other, b), name=a))
        except (MooredBodyError, OSError) as exc:
            self.post_message(JobFinished("archive-compare", error=f"{other}: {exc}"))
            return
        self.post_message(JobFinished("archive-compare", result=(f"{path.name}:{a}", f"{other.name}:{b}", diffs)))

    def compare_marked(self) -> None:
        if len(self.marked) == 2 and self.path is not None:
            self._compare(self.path, *self.marked)

    def export(self, target: str | None = None) -> bool:
        """Start exporting the loaded study (thread worker) as HDF5 or, for ``.csv``, a long table."""
        if self.loaded is None:
            self.app.notify("Load a study first.", severity="warning")
            return False
        target = target or self.query_one("#ar-export-path", Input).value.strip()
        if not target:
            self.app.notify("Export: allowed a file path (.h5 or .csv). Got: empty", severity="error")
            return False
        self._export(target, self.loaded)
        return True

    @work(thread=True, group="archive-export")
    def _export(self, target: str, loaded) -> None:
        from moored_body.studies import archive

        try:
            if target.endswith(".csv"):
                archive.atomic_write(target, lambda tmp: _write_csv(tmp, loaded))
            else:
                archive.write(target, [loaded], history=f"TUI exported {loaded.name}")
        except (MooredBodyError, OSError, ValueError) as exc:
            self.post_message(JobFinished("archive-export", error=f"export {target}: {exc}"))
            return
        self.post_message(JobFinished("archive-export", result=(loaded.name, target)))

    # -- results ------------------------------------------------------------------------------
    @on(JobFinished)
    def _finished(self, event: JobFinished) -> None:
        if not event.job.startswith("archive"):
            return
        event.stop()
        status = self.query_one("#ar-status", Static)
        if event.error:
            status.update(f"! {event.error}")
            self.app.notify(event.error, title="Archive", severity="error")
            return
        if event.job == "archive-list":
            self.path, self.studies = event.result
            t = self.query_one("#ar-studies", DataTable)
            t.clear()
            for s in self.studies:
                t.add_row(Text(s.name), Text(s.title[:40]), f"{s.n_cases:,}", " x ".join(s.dims), ", ".join(s.analyses),
                          f"{s.elapsed:.2f}" if np.isfinite(s.elapsed) else "-")
            self.marked = []
            for b in ("#ar-load", "#ar-mark", "#ar-compare-file"):
                self.query_one(b, Button).disabled = not self.studies
            self.query_one("#ar-compare", Button).disabled = True
            status.update(f"{self.path.name}: {len(self.studies)} studies. Enter or Load opens the selected one.")
        elif event.job == "archive-load":
            self.loaded = event.result
            self.query_one("#ar-export", Button).disabled = False
            self._show_loaded()
            status.update(f"loaded {self.loaded.name!r}: " + ", ".join(self.loaded.analyses))
        elif event.job == "archive-export":
            name, target = event.result
            status.update(f"exported {name!r} to {target}")
            self.app.notify(f"Exported {name!r} to {Path(target).name}.")
        elif event.job == "archive-compare":
            a, b, diffs = event.result
            if not diffs:
                text = f"{a} and {b}: identical results (bit for bit)."
            else:
                lines = [f"{d.analysis}/{d.variable}: {d.reason}" + (
                    f" (max abs {d.max_abs:.3g}, max rel {d.max_rel:.3g})" if d.reason == "values" else "")
                    for d in diffs[:12]]
                text = f"{a} vs {b}: {len(diffs)} differences\n  " + "\n  ".join(lines)
            status.update(text)
            self.app.notify(f"Compared {a} and {b}: {len(diffs)} differences.")

    def _show_loaded(self) -> None:
        show_result(self.loaded, self.query_one("#ar-table", DataTable), self.query_one("#ar-plot", StudyPlot),
                    self.system)

    @on(DataTable.RowSelected, "#ar-studies")
    def _row(self) -> None:
        self.load_selected()

    @on(Button.Pressed, "#ar-open")
    def _open(self) -> None:
        self.pick()

    @on(Input.Submitted, "#ar-path")
    def _path_entered(self, event: Input.Submitted) -> None:
        if event.value.strip():
            self.open_path(event.value.strip())

    @on(Button.Pressed, "#ar-load")
    def _load_pressed(self) -> None:
        self.load_selected()

    @on(Button.Pressed, "#ar-mark")
    def _mark_pressed(self) -> None:
        self.mark_selected()

    @on(Button.Pressed, "#ar-compare")
    def _compare_pressed(self) -> None:
        self.compare_marked()

    @on(Button.Pressed, "#ar-compare-file")
    def _compare_file_pressed(self) -> None:
        self.pick_other()

    @on(Button.Pressed, "#ar-export")
    def _export_pressed(self) -> None:
        self.export()


def _write_csv(tmp: str, result) -> None:
    """Every data variable of every analysis, flattened with its dims and units (one long table)."""
    import csv

    with open(tmp, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["analysis", "variable", "units", "dims", "index", "value"])
        for kind, ds in result.analyses.items():
            for name, v in ds.data_vars.items():
                flat = np.asarray(v.data).ravel()
                for i, x in enumerate(flat):
                    w.writerow([kind, name, v.units, " ".join(v.dims), i, repr(complex(x) if np.iscomplexobj(flat)
                                                                                else x.item())])
