"""A modal file picker: a directory tree plus a path field (Enter accepts)."""

from __future__ import annotations

from pathlib import Path

from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen
from textual.widgets import Button, DirectoryTree, Input, Label

#: the files each picker lists (besides directories)
ARCHIVE_SUFFIXES = (".h5", ".hdf5", ".nc")
CASE_SUFFIXES = (".toml",)


class ArchiveTree(DirectoryTree):
    """Directories and the files of ``suffixes`` only (default: HDF5 archives)."""

    SUFFIXES = ARCHIVE_SUFFIXES

    def __init__(self, path, *, suffixes: tuple[str, ...] = ARCHIVE_SUFFIXES, **kw) -> None:
        self.suffixes = suffixes
        super().__init__(path, **kw)

    def filter_paths(self, paths):
        return [p for p in paths if not p.name.startswith(".") and (p.is_dir() or p.suffix in self.suffixes)]


class FilePicker(ModalScreen[Path | None]):
    """Pick a file; dismisses with its path, or None on Escape."""

    BINDINGS = [Binding("escape", "cancel", "Cancel")]

    def __init__(self, start: str | Path = ".", title: str = "Open archive", *,
                 suffixes: tuple[str, ...] = ARCHIVE_SUFFIXES, placeholder: str = "path to an archive (.h5)",
                 button: str = "Open") -> None:
        super().__init__()
        self.start = Path(start)
        self.title_text = title
        self.suffixes = suffixes
        self.placeholder = placeholder
        self.button = button

    def compose(self) -> ComposeResult:
        with Vertical(id="picker-box"):
            yield Label(self.title_text, classes="panel-title", markup=False)
            yield ArchiveTree(self.start if self.start.is_dir() else self.start.parent, suffixes=self.suffixes,
                              id="picker-tree")
            yield Input(str(self.start) if self.start.is_file() else "", placeholder=self.placeholder,
                        id="picker-path")
            with Horizontal(id="picker-buttons"):
                yield Button(self.button, id="picker-open", variant="primary")
                yield Button("Cancel", id="picker-cancel")

    @on(DirectoryTree.FileSelected)
    def _file(self, event: DirectoryTree.FileSelected) -> None:
        self.query_one("#picker-path", Input).value = str(event.path)

    @on(Input.Submitted, "#picker-path")
    @on(Button.Pressed, "#picker-open")
    def _open(self) -> None:
        text = self.query_one("#picker-path", Input).value.strip()
        if text:
            self.dismiss(Path(text))

    @on(Button.Pressed, "#picker-cancel")
    def action_cancel(self) -> None:
        self.dismiss(None)
