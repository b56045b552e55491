"""Command palette provider: every app action, searchable (Ctrl+P)."""

from __future__ import annotations

from functools import partial

from textual.command import DiscoveryHit, Hit, Hits, Provider

#: (title, help, action name) of the app actions offered in the palette
ACTIONS: tuple[tuple[str, str, str], ...] = (
    ("Help", "Show the help screen", "help"),
    ("Switch units", "Toggle SI / US (ft, lbf, deg)", "toggle_units"),
    ("Recompute case", "Validate the case form and recompute the results", "recompute"),
    ("Load case file", "Pick a TOML case file and load it into the case form (its hull too)", "load_case"),
    ("Save case file", "Save the form's case to the case-file path (reads back identically)", "save_case"),
    ("Run study", "Run the study defined in the Study tab", "run_study"),
    ("Run time domain", "Run the time-domain case defined in the Time tab", "run_time"),
    ("Cancel job", "Cancel the running study or time-domain job", "cancel_job"),
    ("Save study to archive", "Save the last study's results to the archive file", "save_study"),
    ("Open archive", "Pick an archive file and list its studies", "open_archive"),
    ("Type an archive path", "Focus the Archive tab's path field (Enter lists the archive)", "archive_path"),
    ("Export loaded study", "Export the study loaded in the Archive tab (.csv, .nc or .h5)", "export_study"),
    ("Next theme", "Cycle through the available themes", "next_theme"),
    ("Show RAO tab", "Regular-wave responses (Alt+1)", "show_tab('tab-rao')"),
    ("Show natural frequencies tab", "Table 2 resonances (Alt+2)", "show_tab('tab-natural')"),
    ("Show seaway tab", "Significant amplitudes in the chosen sea (Alt+3)", "show_tab('tab-seaway')"),
    ("Show current tab", "Current, stability, RAOs in a current (Alt+4)", "show_tab('tab-current')"),
    ("Show time-domain tab", "Time series and slack events (Alt+5)", "show_tab('tab-time')"),
    ("Show study tab", "Parameter studies (Alt+6)", "show_tab('tab-study')"),
    ("Show archive tab", "Archives (Alt+7)", "show_tab('tab-archive')"),
    ("Quit", "Leave the application", "quit"),
)


class MooredBodyCommands(Provider):
    """The app's actions for the command palette."""

    async def _run(self, action: str) -> None:
        await self.app.run_action(action)

    async def discover(self) -> Hits:
        for title, help_text, action in ACTIONS:
            yield DiscoveryHit(title, partial(self._run, action), help=help_text)

    async def search(self, query: str) -> Hits:
        matcher = self.matcher(query)
        for title, help_text, action in ACTIONS:
            score = matcher.match(title)
            if score > 0:
                yield Hit(score, matcher.highlight(title), partial(self._run, action), help=help_text)
