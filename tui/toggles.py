"""Check boxes and radio buttons whose state shows in the glyph, not in the colour only."""

from __future__ import annotations

from textual.widgets import Checkbox, RadioButton


class Check(Checkbox):
    """A check box drawn ``X`` when ticked and blank when not (Textual draws ``X`` for both)."""

    @property
    def BUTTON_INNER(self) -> str:  # noqa: N802 - the name Textual's ToggleButton reads
        return "X" if self.value else " "


class Radio(RadioButton):
    """A radio button drawn with a dot when selected and blank when not."""

    @property
    def BUTTON_INNER(self) -> str:  # noqa: N802
        return "\u25cf" if self.value else " "


__all__ = ["Check", "Radio"]
