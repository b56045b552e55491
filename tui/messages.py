"""Typed messages between the TUI's widgets, its workers and the app."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from textual.message import Message

from moored_body.model.body import Case


class CaseApplied(Message):
    """The case form produced a valid case family (SI) and damping factors (m)."""

    def __init__(self, members: Sequence[tuple[str, Case]], cda: Sequence[float], system: str) -> None:
        super().__init__()
        self.members = tuple(members)
        self.cda = tuple(cda)
        self.system = system


class CaseInvalid(Message):
    """The case form was rejected; ``field`` names the offending field ("" if none)."""

    def __init__(self, field: str, text: str) -> None:
        super().__init__()
        self.field = field
        self.text = text


class UnitsChanged(Message):
    """The unit system of the display changed ("si" or "us")."""

    def __init__(self, system: str) -> None:
        super().__init__()
        self.system = system


@dataclass
class JobProgress(Message):
    """A background job advanced: ``done`` (may be fractional) of ``total`` units, ``eta`` s left (None unknown)."""

    job: str
    done: float
    total: int
    eta: float | None = None


@dataclass
class JobFinished(Message):
    """A background job ended; ``result`` is None when cancelled or failed (``error`` says why)."""

    job: str
    result: object = None
    error: str = ""
    cancelled: bool = False
