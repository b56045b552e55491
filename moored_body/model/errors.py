"""The library's small exception hierarchy.

Every error names what was received and what is allowed ("Got: ...").
"""

from __future__ import annotations


class MooredBodyError(Exception):
    """Base class of every error raised on purpose by moored-body."""


class ParameterError(MooredBodyError, ValueError):
    """A parameter is outside its physical or allowed domain."""

    def __init__(self, name: str, value, allowed: str, unit: str = "") -> None:
        self.name, self.value, self.allowed, self.unit = name, value, allowed, unit
        u = f" {unit}" if unit and unit != "1" else ""
        super().__init__(f"{name}: allowed {allowed}{u}. Got: {value!r}{u}")


class ConvergenceError(MooredBodyError, RuntimeError):
    """An iteration did not converge and the caller asked for a converged answer."""


class ArchiveError(MooredBodyError, OSError):
    """A file is not a readable moored-body archive."""


def check_finite(name: str, value: float, unit: str = "") -> float:
    """Return ``float(value)`` or raise :class:`ParameterError` if it is not finite."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ParameterError(name, value, "a finite number", unit) from None
    if v != v or v in (float("inf"), float("-inf")):
        raise ParameterError(name, value, "a finite number", unit)
    return v


def check_range(name: str, value, lo: float | None, hi: float | None, unit: str = "",
                *, lo_open: bool = False, hi_open: bool = False, allow_inf: bool = False) -> float:
    """Validate ``lo <= value <= hi`` (open ends on request); return it as float."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = float("nan")
    lo_s = "-inf" if lo is None else f"{lo:g}"
    hi_s = "inf" if hi is None else f"{hi:g}"
    allowed = f"{'(' if lo_open else '['}{lo_s}, {hi_s}{')' if hi_open or hi is None else ']'}"
    if v != v or (v in (float("inf"), float("-inf")) and not (allow_inf and v > 0)):
        raise ParameterError(name, value, allowed + (" or inf" if allow_inf else ""), unit)
    if lo is not None and (v < lo or (lo_open and v == lo)):
        raise ParameterError(name, value, allowed, unit)
    if hi is not None and (v > hi or (hi_open and v == hi)):
        raise ParameterError(name, value, allowed, unit)
    return v
