"""The seaway tab's sea: spectrum kind and its parameters, directional spreading (issue 11, part 3).

No physics here: the texts are checked against the one parameter table
(``model.parameters.ANALYSIS_PARAMETERS``: ``tp``, ``tz``, ``gamma``, ``spreading_exponent``, ``directions``)
and the spectrum and spreading are the library's (``make_spectrum``, ``Spreading``).  Which field each kind
uses is stated once, :data:`USED_BY`: the seaway tab disables the others, and :func:`sea_from_texts` refuses
a value given to a field the kind does not use, so nothing is ever silently ignored.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from .core import (
    ANALYSIS_PARAMETERS,
    LENGTH,
    MooredBodyError,
    ParameterError,
    Spreading,
    Tabulated,
    make_spectrum,
    refusal,
)
from .model import FormError

#: spectrum kind -> what the seaway tab calls it
SPECTRUM_TITLES = {"pm": "Pierson-Moskowitz (Eq. 13)", "two-parameter": "two-parameter P-M",
                   "jonswap": "JONSWAP", "tabulated": "tabulated (CSV)"}
SPREADING_TITLES = {"none": "none (long-crested)", "cos-2s": "cos-2s", "cos-n": "cos^n"}
#: field -> the spectrum kinds (or, for the spreading fields, the spreading kinds) that use it
USED_BY: dict[str, tuple[str, ...]] = {
    "tp": ("two-parameter", "jonswap"), "tz": ("two-parameter",), "gamma": ("jonswap",),
    "spectrum_file": ("tabulated",), "spreading_exponent": ("cos-2s", "cos-n"), "directions": ("cos-2s", "cos-n"),
}
SPREADING_FIELDS = ("spreading_exponent", "directions")
#: field -> its label (the refusals name it so)
LABELS = {"tp": "T_p", "tz": "T_z", "gamma": "gamma", "spectrum_file": "Spectrum file",
          "spreading_exponent": "Spreading exponent", "directions": "Directions"}
#: what the fields hold when the tab opens: the library's defaults where it has one, shown, never implied
DEFAULT_TEXTS = {"tp": "", "tz": "", "gamma": "3.3", "spectrum_file": "", "spreading_exponent": "2",
                 "directions": "25"}


def used(field: str, kind: str, spreading: str) -> bool:
    """Whether ``field`` is used by spectrum ``kind`` with spreading ``spreading``."""
    return (spreading if field in SPREADING_FIELDS else kind) in USED_BY[field]


@dataclass(frozen=True)
class Sea:
    """The sea the seaway tab computes: the library's spectrum and spreading, and how to name them."""

    kind: str = "pm"
    spreading_kind: str = "none"
    spectrum: object = None  #: None: Eq. (13)
    spreading: Spreading = Spreading()
    texts: tuple[tuple[str, str], ...] = ()

    @property
    def default(self) -> bool:
        """The report's sea (Eq. 13, long-crested): the results tab's own statistics are shown."""
        return self.kind == "pm" and self.spreading_kind == "none"

    def describe(self, system: str) -> str:
        t = dict(self.texts)
        if self.kind == "pm":
            sea = "Pierson-Moskowitz seas (Eq. 13)"
        elif self.kind == "two-parameter":
            sea = "two-parameter Pierson-Moskowitz seas, " + (f"T_p {t['tp']} s" if t.get("tp") else f"T_z {t['tz']} s")
        elif self.kind == "jonswap":
            sea = f"JONSWAP seas, T_p {t['tp']} s, gamma {t['gamma']} (renormalised to h_1/3)"
        else:
            sp = self.spectrum
            hs = f"{LENGTH.from_si(sp.hs, system):.3g} {LENGTH.unit(system)}" if isinstance(sp, Tabulated) else "?"
            sea = f"tabulated spectrum {t.get('spectrum_file', '')} (own h_1/3 {hs}), scaled to each h_1/3"
        if self.spreading_kind == "none":
            return sea + ", long-crested"
        n = self.spreading.directions()[0].size
        sym = "s" if self.spreading_kind == "cos-2s" else "n"
        return (f"{sea}, short-crested: {SPREADING_TITLES[self.spreading_kind]} spreading, {sym} = "
                f"{t['spreading_exponent']}, {n} directions about the heading")


def _number(field: str, text: str, system: str) -> float:
    p = ANALYSIS_PARAMETERS[field]
    label = LABELS[field]
    try:
        v = float(text)
    except ValueError:
        raise FormError(field, refusal(label, text, p.allowed(system) + (" (an integer)" if p.integer else ""),
                                       p.quantity.unit(system))) from None
    if p.integer and math.isfinite(v) and v == int(v):
        v = int(v)
    try:
        si = p.check(v, system, name=label)
    except ParameterError as exc:
        raise FormError(field, str(exc)) from None
    return int(si) if p.integer else si


def sea_from_texts(kind: str, spreading_kind: str, texts: Mapping[str, str], system: str = "us") -> Sea:
    """The :class:`Sea` of the tab's choices and field texts.

    Raises
    ------
    FormError
        naming the field, in the one refusal format: a missing or bad value of a field the kind uses, a value
        in a field it does not use, both or neither of T_p and T_z (two-parameter), a bad spectrum file.
    """
    t = {k: texts.get(k, "").strip() for k in USED_BY}
    for f, text in t.items():
        if text and not used(f, kind, spreading_kind):
            what = kind if f not in SPREADING_FIELDS else spreading_kind
            owner = "spectrum" if f not in SPREADING_FIELDS else "spreading"
            raise FormError(f, refusal(LABELS[f], text, f"only with {owner} {' or '.join(USED_BY[f])}",
                                       detail=f"not used by {owner} {what}: clear it", raw=True))
    vals: dict[str, object] = {}
    for f in ("tp", "tz", "gamma", "spreading_exponent", "directions"):
        if used(f, kind, spreading_kind) and t[f]:
            vals[f] = _number(f, t[f], system)
    if kind == "two-parameter" and ("tp" in vals) == ("tz" in vals):
        if vals:
            raise FormError("tz", refusal("T_z", t["tz"], "only without T_p (give T_p or T_z)", "s", raw=True))
        raise FormError("tp", refusal("T_p", "empty", f"{ANALYSIS_PARAMETERS['tp'].allowed()} s, or T_z instead",
                                      raw=True))
    for f in ("tp", "gamma", "spreading_exponent", "directions"):
        if used(f, kind, spreading_kind) and f not in vals and (f != "tp" or kind == "jonswap"):
            p = ANALYSIS_PARAMETERS[f]
            unit = p.quantity.unit(system)
            allowed = p.allowed(system) + (f" {unit}" if unit != "1" else "")
            raise FormError(f, refusal(LABELS[f], "empty", allowed, raw=True))
    if kind == "tabulated" and not t["spectrum_file"]:
        raise FormError("spectrum_file", refusal("Spectrum file", "empty", "a CSV file (f or omega, S)", raw=True))
    try:  # the library's refusals (a bad file names its line), already one line each
        spectrum = None if kind == "pm" else make_spectrum(
            kind, tp=vals.get("tp"), tz=vals.get("tz"), gamma=vals.get("gamma", 3.3),
            file=t["spectrum_file"] or None)
    except MooredBodyError as exc:
        raise FormError("spectrum_file" if kind == "tabulated" else "tp", str(exc)) from None
    try:
        spreading = Spreading() if spreading_kind == "none" else Spreading(
            kind=spreading_kind, exponent=vals["spreading_exponent"], n_directions=vals["directions"])
    except MooredBodyError as exc:
        raise FormError("spreading_exponent", str(exc)) from None
    return Sea(kind=kind, spreading_kind=spreading_kind, spectrum=spectrum, spreading=spreading,
               texts=tuple((f, t[f]) for f in USED_BY if t[f] and used(f, kind, spreading_kind)))


__all__ = ["Sea", "sea_from_texts", "used", "USED_BY", "LABELS", "DEFAULT_TEXTS", "SPECTRUM_TITLES",
           "SPREADING_TITLES", "SPREADING_FIELDS"]
