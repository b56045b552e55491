"""Terminal line plots (textual-plotext), one widget class per kind of plot.

The widgets only draw arrays they are given; units are converted with
:mod:`moored_body.model.units` for display.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from textual_plotext import PlotextPlot

from moored_body.model.units import (
    ANGLE,
    ANGLE_PER_LENGTH,
    DIMENSIONLESS,
    FORCE,
    FORCE_PER_LENGTH,
    FREQUENCY,
    LENGTH,
    TIME,
    Quantity,
)

#: |RAO| per unit wave amplitude, by mode
RAO_QUANTITY: dict[str, Quantity] = {
    "surge": DIMENSIONLESS, "sway": DIMENSIONLESS, "pitch": ANGLE_PER_LENGTH, "yaw": ANGLE_PER_LENGTH,
    "tension": FORCE_PER_LENGTH,
}
RAO_UNIT_LABEL = {"surge": ("m/m", "ft/ft"), "sway": ("m/m", "ft/ft")}
#: response amplitude (significant amplitudes, time series), by mode
AMPLITUDE_QUANTITY: dict[str, Quantity] = {
    "surge": LENGTH, "sway": LENGTH, "heave": LENGTH, "pitch": ANGLE, "yaw": ANGLE, "tension": FORCE,
    "tension_oscillatory": FORCE, "cable_angle": ANGLE, "wave_elevation": LENGTH,
}


def unit_label(q: Quantity, system: str, mode: str = "") -> str:
    if mode in RAO_UNIT_LABEL and q is DIMENSIONLESS:
        return RAO_UNIT_LABEL[mode][system == "us"]
    return q.unit(system)


class LinePlot(PlotextPlot):
    """A plot of several labelled curves on one axis; NaNs break a curve, never plotted."""

    drawn: dict | None = None

    def draw(self, x: Sequence[np.ndarray] | np.ndarray, ys: Sequence[np.ndarray], labels: Sequence[str], *,
             title: str, xlabel: str, ylabel: str, marker: str = "braille") -> None:
        plt = self.plt
        plt.clear_data()
        plt.clear_figure()
        xs = [np.asarray(x)] * len(ys) if isinstance(x, np.ndarray) else [np.asarray(v) for v in x]
        for xi, yi, lab in zip(xs, ys, labels):
            yi = np.asarray(yi, dtype=float)
            ok = np.isfinite(yi) & np.isfinite(xi)
            if ok.any():
                plt.plot(xi[ok].tolist(), yi[ok].tolist(), label=lab, marker=marker)
        plt.title(title)
        plt.xlabel(xlabel)
        plt.ylabel(ylabel)
        #: what was drawn last (display units), for tests and for copying values out
        self.drawn = {"title": title, "x": xs, "ys": [np.asarray(y, dtype=float) for y in ys],
                      "labels": list(labels)}
        self.refresh()

    def message(self, text: str) -> None:
        """Clear the plot and show ``text`` as its title."""
        self.plt.clear_data()
        self.plt.clear_figure()
        self.plt.title(text)
        self.drawn = {"title": text, "x": [], "ys": [], "labels": []}
        self.refresh()


class RaoPlot(LinePlot):
    """|RAO| of one mode against wavelength or frequency, curves overlaid."""


class SeawayPlot(LinePlot):
    """Significant amplitudes against significant wave height with the C_D A envelope."""


class TimePlot(LinePlot):
    """Time series of motions and tension."""


class StudyPlot(LinePlot):
    """Overlaid curves of a study's results."""


__all__ = ["LinePlot", "RaoPlot", "SeawayPlot", "TimePlot", "StudyPlot", "RAO_QUANTITY", "AMPLITUDE_QUANTITY",
           "unit_label", "FREQUENCY", "TIME"]
