"""``moored-body-tui``: the Textual app over the moored_body library (no physics here).

Opens on the report's nominal case (Scheme A, 60 lbf, 120 ft depth, 20 ft cable, head
seas) with its results computed in a thread worker.  Screens and widgets live in their own
modules; styles in ``app.tcss``.
"""

from __future__ import annotations

import argparse
import logging
import time
from collections import deque
from collections.abc import Sequence

from textual import on, work
from textual.app import App, ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal
from textual.widgets import Footer, Header, TabbedContent, TabPane
from textual.worker import get_current_worker

from moored_body.model.body import Case
from moored_body.model.errors import MooredBodyError

from .archive_tab import ArchiveView
from .case_panel import CasePanel
from .commands import MooredBodyCommands
from .current_tab import CurrentView
from .help_screen import HelpScreen
from .jobs import Results, compute_results, relabel
from .messages import CaseApplied, CaseInvalid, UnitsChanged
from .natural_tab import NaturalView
from .rao_tab import RaoView
from .seaway_tab import SeawayView
from .study_tab import StudyView
from .time_tab import TimeView

log = logging.getLogger(__name__)

TABS = ("tab-rao", "tab-natural", "tab-seaway", "tab-current", "tab-time", "tab-study", "tab-archive")


class MooredBodyApp(App[None]):
    """Explore Scheme A cases, run studies and browse archives in a terminal."""

    TITLE = "moored-body"
    SUB_TITLE = "Moored Body Scheme A"
    CSS_PATH = "app.tcss"
    COMMANDS = App.COMMANDS | {MooredBodyCommands}
    BINDINGS = [
        Binding("f1", "help", "Help"),
        Binding("f2", "toggle_units", "Units"),
        Binding("f5", "recompute", "Recompute"),
        Binding("f6", "run_study", "Run study"),
        Binding("f7", "run_time", "Run time"),
        Binding("escape", "cancel_job", "Cancel job", show=False),
        Binding("f9", "next_theme", "Theme"),
        Binding("ctrl+o", "open_archive", "Open archive"),
        Binding("f12", "ping", "Ping", show=False),
    ]

    def __init__(self, *, system: str = "us", archive: str | None = None, case: Case | None = None) -> None:
        super().__init__()
        self.system = system
        self.initial_archive = archive
        self.initial_case = case
        self.results: Results | None = None
        #: perf_counter times at which action_ping ran and at which the screen refresh after it
        #: completed (benchmark hook, tests/benchmarks/bench_tui.py)
        self.pings: deque[float] = deque(maxlen=10_000)
        self.pings_refreshed: deque[float] = deque(maxlen=10_000)

    def compose(self) -> ComposeResult:
        yield Header()
        with Horizontal(id="main"):
            yield CasePanel(self.initial_case, self.system, id="case-panel")
            with TabbedContent(id="tabs", initial="tab-rao"):
                with TabPane("RAO", id="tab-rao"):
                    yield RaoView(id="rao-view")
                with TabPane("Natural", id="tab-natural"):
                    yield NaturalView(id="natural-view")
                with TabPane("Seaway", id="tab-seaway"):
                    yield SeawayView(id="seaway-view")
                with TabPane("Current", id="tab-current"):
                    yield CurrentView(id="current-view")
                with TabPane("Time", id="tab-time"):
                    yield TimeView(id="time-view")
                with TabPane("Study", id="tab-study"):
                    yield StudyView(id="study-view")
                with TabPane("Archive", id="tab-archive"):
                    yield ArchiveView(id="archive-view")
        yield Footer()

    def on_mount(self) -> None:
        self._set_view_units()  # views start in US units
        self.query_one(CasePanel).apply()  # the nominal case, results shown on start
        if self.initial_archive:
            self.query_one(ArchiveView).open_path(self.initial_archive)

    # -- case -> results --------------------------------------------------------------------
    @on(CaseApplied)
    def _case_applied(self, event: CaseApplied) -> None:
        self.system = event.system
        self.sub_title = "computing..."
        self.compute(event.members, event.cda, event.system)
        self.query_one(TimeView).set_case(event.members[0][1])
        self.query_one(StudyView).set_base(event.members[0][1])
        self.query_one(CurrentView).set_case(event.members[0][1], self.system)

    @on(CaseInvalid)
    def _case_invalid(self, event: CaseInvalid) -> None:
        self.notify(event.text, title="Invalid case", severity="error", timeout=8)

    @on(UnitsChanged)
    def _units_changed(self, event: UnitsChanged) -> None:
        self.system = event.system
        if self.results is not None:
            self._show_results(self.results)  # its texts restated in the new units, no recompute
        self._set_view_units()

    def _set_view_units(self) -> None:
        """The unit system of the views that convert their own inputs."""
        for view in (TimeView, StudyView, ArchiveView, CurrentView):
            self.query_one(view).set_units(self.system)

    @work(thread=True, exclusive=True, group="results")
    def compute(self, members: Sequence[tuple[str, Case]], cda: Sequence[float], system: str = "us") -> None:
        """Recompute the results tabs (thread worker; exclusive: a newer case supersedes)."""
        worker = get_current_worker()
        try:
            res = compute_results(members, cda, system=system)
        except MooredBodyError as exc:
            self.call_from_thread(self.notify, str(exc), title="Computation failed", severity="error")
            return
        if not worker.is_cancelled:
            self.call_from_thread(self._show_results, res)

    def _show_results(self, res: Results) -> None:
        if res.system != self.system:  # the units were switched while it was computed, or since
            res = relabel(res, self.system)
        self.results = res
        self.query_one(RaoView).show(res, self.system)
        self.query_one(NaturalView).show(res, self.system)
        self.query_one(SeawayView).show(res, self.system)
        n = len(res.members)
        self.sub_title = f"{n} case{'s' if n > 1 else ''}, {len(res.cda)} damping factors" + (
            f", {len(res.warnings)} warnings" if res.warnings else "")

    # -- actions -------------------------------------------------------------------------------
    def action_help(self) -> None:
        if not isinstance(self.screen, HelpScreen):
            self.push_screen(HelpScreen())

    def action_toggle_units(self) -> None:
        panel = self.query_one(CasePanel)
        target = "si" if panel.system == "us" else "us"
        self.query_one(f"#units-{target}").value = True  # the RadioSet posts the change

    def action_recompute(self) -> None:
        self.query_one(CasePanel).apply()

    def action_show_tab(self, tab: str) -> None:
        if tab in TABS:
            self.query_one(TabbedContent).active = tab

    def action_run_study(self) -> None:
        self.action_show_tab("tab-study")
        self.query_one(StudyView).run()

    def action_run_time(self) -> None:
        self.action_show_tab("tab-time")
        self.query_one(TimeView).run()

    def action_cancel_job(self) -> None:
        cancelled = self.query_one(StudyView).cancel() | self.query_one(TimeView).cancel()
        if not cancelled and isinstance(self.screen, HelpScreen):
            self.screen.dismiss(None)

    def action_save_study(self) -> None:
        self.action_show_tab("tab-study")
        self.query_one(StudyView).save()

    def action_open_archive(self) -> None:
        self.action_show_tab("tab-archive")
        self.query_one(ArchiveView).pick()

    def action_next_theme(self) -> None:
        names = sorted(self.available_themes)
        i = names.index(self.theme) if self.theme in names else -1
        self.theme = names[(i + 1) % len(names)]
        self.notify(f"Theme: {self.theme}", timeout=2)

    def action_ping(self) -> None:
        """A cheap action for the responsiveness benchmark: records when it ran and when the
        screen refresh it requests has been done."""
        self.pings.append(time.perf_counter())
        self.screen.refresh()
        self.call_after_refresh(lambda: self.pings_refreshed.append(time.perf_counter()))


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``moored-body-tui``."""
    p = argparse.ArgumentParser(prog="moored-body-tui", description="Terminal UI for Moored Body Scheme A")
    p.add_argument("--units", choices=("si", "us"), default="us",
                   help="initial display units: si or the report's us (ft, lbf, deg); default us")
    p.add_argument("--archive", help="open this archive file on start")
    p.add_argument("--theme", help="initial Textual theme (e.g. textual-dark, textual-light)")
    args = p.parse_args(argv)
    app = MooredBodyApp(system=args.units, archive=args.archive)
    if args.theme:
        if args.theme not in app.available_themes:
            p.error(f"--theme: allowed one of {', '.join(sorted(app.available_themes))}. Got: {args.theme!r}")
        app.theme = args.theme
    app.run()
    return 0


__all__ = ["MooredBodyApp", "main"]


if __name__ == "__main__":  # pragma: no cover - python -m moored_body.tui.app
    raise SystemExit(main())
