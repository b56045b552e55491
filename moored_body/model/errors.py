"""The library's small exception hierarchy and the one format of every refusal.

Every refusal, wherever it is raised (CLI options, study-file keys, the TUI's forms, archives, the FMU's
parameters), is one line made by :func:`refusal`::

    <name>: allowed <allowed>[ <unit>]. Got: <value>[ <unit>][ (<detail>)]

``name`` is the user's own name for the thing (``--depth``, ``base.depth``, ``archive``), ``allowed`` the
allowed range or set, ``unit`` the unit the user works in.  :data:`REFUSAL_RE` matches such a line (the
fuzz tests check every refusal against it).
"""

from __future__ import annotations

import math
import re


def format_value(value) -> str:
    """A value as it appears after ``Got:`` (numbers with ``g``-format, ``inf``/``nan`` spelled so)."""
    if isinstance(value, bool):
        return "true" if value else "false"  # as TOML and JSON spell them
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return repr(value)
    return repr(value)


def refusal(name: str, value, allowed: str, unit: str = "", *, detail: str = "", raw: bool = False) -> str:
    """The one refusal message: ``name: allowed ALLOWED UNIT. Got: VALUE UNIT (detail)``.

    ``raw``: ``value`` is already text (a path, an expression) and is printed as is.
    """
    u = f" {unit}" if unit and unit != "1" else ""
    v = str(value) if raw else format_value(value)
    d = f" ({detail})" if detail else ""
    return f"{name}: allowed {allowed}{u}. Got: {v}{u}{d}"


#: one refusal line (as made by :func:`refusal`)
REFUSAL_RE = re.compile(r"^(?P<name>\S.*?): allowed (?P<allowed>.+?)\. Got: (?P<value>.*)$", re.S)


def stated_in(exc: ParameterError, quantity, system: str) -> tuple | None:
    """``(value, allowed, unit)`` of a :class:`ParameterError` (raised in SI) in the user's ``system`` units of
    ``quantity`` (a :class:`~moored_body.model.units.Quantity`), the range converted where it is a plain
    interval (else stated as SI); None where there is nothing to convert (SI, no quantity, a value that is not
    a number)."""
    v = exc.value
    if quantity is None or system == "si" or isinstance(v, bool) or not isinstance(v, (int, float)):
        return None
    allowed = quantity.interval_from_si(exc.allowed, system)
    return (quantity.from_si(v, system), allowed if allowed is not None else f"{exc.allowed} {exc.unit} (SI)",
            quantity.unit(system))


class MooredBodyError(Exception):
    """Base class of every error raised on purpose by moored-body."""


class ParameterError(MooredBodyError, ValueError):
    """A parameter is outside its physical or allowed domain."""

    def __init__(self, name: str, value, allowed: str, unit: str = "", *, shown: str | None = None) -> None:
        self.name, self.value, self.allowed, self.unit = name, value, allowed, unit
        super().__init__(refusal(name, value if shown is None else shown, allowed, unit, raw=shown is not None))


class ConvergenceError(MooredBodyError, RuntimeError):
    """An iteration did not converge and the caller asked for a converged answer."""


class ArchiveError(MooredBodyError, OSError):
    """A file is not a readable moored-body archive, or an archive cannot be written."""


class NonFiniteResultError(MooredBodyError, ArithmeticError):
    """A computed result holds NaN (or an undocumented infinity): refused before it is printed or stored."""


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
