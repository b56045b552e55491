"""Inputs that keep what the user typed across unit switches.

The app owns one unit state (``MooredBodyApp.units``).  A unit switch converts only what is
*displayed*: every quantity input remembers its origin - the text as the user typed it and
the unit system it was typed in, or an exact SI value set by the program (a preset, a case
passed on the command line) - and its value is always computed from that origin.  Switching
SI -> US -> SI therefore shows the typed text again, character for character, and the value
sent to the core never passes through a rounded, converted text: "20, 60, 120" lbf stays
exactly 20, 60 and 120 lbf however often the units are switched.

:class:`UnitText` is that rule without any widget (property-tested); :class:`QuantityInput`
is the Textual ``Input`` around it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from textual.widgets import Input


@dataclass(frozen=True)
class Codec:
    """How a field's text maps to its SI value and back.

    ``parse(text, system)`` returns the SI value (raises ``ValueError`` naming what is
    allowed); ``format(value, system)`` is the text shown for an SI value.
    """

    parse: Callable[[str, str], Any]
    format: Callable[[Any, str], str]


class UnitText:
    """The origin of one input and the text shown for it (no widget, no app).

    ``origin`` is ``("text", text, system)`` for typed text or ``("si", value)`` for a value
    set by the program.  ``shown`` is the text last displayed and ``system`` its unit system;
    :meth:`edited` takes the displayed text as typed when it differs from ``shown``.
    """

    def __init__(self, codec: Codec, text: str, system: str) -> None:
        self.codec = codec
        self.origin: tuple = ("text", text, system)
        self.shown = text
        self.system = system

    def edited(self, current: str) -> None:
        """``current`` is the text now in the field: when the user changed it, it is the new origin."""
        if current != self.shown:
            self.origin = ("text", current, self.system)
            self.shown = current

    def display(self, system: str) -> str:
        """The text to show in ``system`` (computed from the origin, never from shown text)."""
        if self.origin[0] == "si":
            return self.codec.format(self.origin[1], system)
        _, text, typed = self.origin
        if typed == system:
            return text
        try:
            return self.codec.format(self.codec.parse(text, typed), system)
        except ValueError:
            return text  # not a valid entry: left for the user to fix, in the units it was typed in

    def switch(self, current: str, system: str) -> str:
        """Switch to ``system`` given the field's ``current`` text; returns the text to show."""
        self.edited(current)
        self.shown, self.system = self.display(system), system
        return self.shown

    def value(self, current: str) -> Any:
        """The SI value of the field whose text is ``current`` (raises ValueError)."""
        self.edited(current)
        if self.origin[0] == "si":
            return self.origin[1]
        _, text, typed = self.origin
        return self.codec.parse(text, typed)

    def typed_system(self, current: str) -> str:
        """The unit system the field's text was typed in (messages name its unit)."""
        self.edited(current)
        return self.origin[2] if self.origin[0] == "text" else self.system

    def typed_text(self, current: str) -> str:
        self.edited(current)
        return self.origin[1] if self.origin[0] == "text" else self.shown

    def set_si(self, value: Any, system: str) -> str:
        self.origin = ("si", value)
        self.shown, self.system = self.codec.format(value, system), system
        return self.shown

    def set_text(self, text: str, system: str) -> str:
        self.origin = ("text", text, system)
        self.shown, self.system = text, system
        return text

    def set_codec(self, codec: Codec, current: str) -> str:
        """A new codec (e.g. a study axis now sweeps another parameter): the typed text is kept,
        its display recomputed."""
        self.edited(current)
        self.codec = codec
        self.shown = self.display(self.system)
        return self.shown


#: keys a text field leaves to the app: what a terminal's Alt+digit arrives as (the tab keys)
APP_KEYS = frozenset({"inverted_exclamation_mark", "trade_mark_sign", "pound_sign", "cent_sign", "infinity",
                      "section_sign", "pilcrow_sign"})


class TextInput(Input):
    """An ``Input`` that leaves the app's tab keys (Alt+1 .. Alt+7) to the app instead of
    typing the characters Textual reads them as."""

    def check_consume_key(self, key: str, character: str | None) -> bool:
        return key not in APP_KEYS and super().check_consume_key(key, character)


class QuantityInput(TextInput):
    """An ``Input`` whose value is a physical quantity (or a list of them) kept as typed.

    Its owner calls :meth:`show_units` on a unit switch and :meth:`si` to read the value.
    """

    def __init__(self, codec: Codec, text: str = "", system: str = "us", **kw) -> None:
        super().__init__(text, **kw)
        self.unit_text = UnitText(codec, text, system)

    def _put(self, text: str) -> None:
        if self.value != text:
            self.value = text

    def show_units(self, system: str) -> None:
        self._put(self.unit_text.switch(self.value, system))

    def si(self) -> Any:
        return self.unit_text.value(self.value)

    def typed_system(self) -> str:
        return self.unit_text.typed_system(self.value)

    def typed_text(self) -> str:
        return self.unit_text.typed_text(self.value)

    def set_si(self, value: Any, system: str) -> None:
        self._put(self.unit_text.set_si(value, system))

    def set_text(self, text: str, system: str) -> None:
        self._put(self.unit_text.set_text(text, system))

    def set_codec(self, codec: Codec) -> None:
        self._put(self.unit_text.set_codec(codec, self.value))


__all__ = ["Codec", "UnitText", "TextInput", "QuantityInput", "APP_KEYS"]
