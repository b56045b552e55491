"""Terminal line plots (textual-plotext), one widget class per kind of plot.

The widgets only draw arrays they are given (display units).  By default the axes follow
the data: x spans the curves, y the part of the curves inside the x window.  The x window
can be set (:meth:`LinePlot.set_xlim`, the range input of :class:`PlotRange`) and zoomed
with ``+``/``-`` (plot focused) or the mouse wheel (about the pointer); ``0`` resets it.

A curve with more samples than the plot has dot columns is drawn as its min/max envelope
per column (like an oscilloscope), so a long, fast record cannot alias into a false beat.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from rich.text import Text
from textual import on
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.message import Message
from textual.widgets import Button, Input, Label
from textual_plotext import PlotextPlot

from .core import (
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
from .units_input import TextInput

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
#: zoom factor of one +/- step or wheel notch
ZOOM = 1.5
#: plot columns taken by the y tick labels and the frame (plotext), for the dot-column count
Y_AXIS_COLUMNS = 10


def unit_label(q: Quantity, system: str, mode: str = "") -> str:
    if mode in RAO_UNIT_LABEL and q is DIMENSIONLESS:
        return RAO_UNIT_LABEL[mode][system == "us"]
    return q.unit(system)


def envelope(x: np.ndarray, y: np.ndarray, bins: int) -> tuple[np.ndarray, np.ndarray]:
    """``(x, y)`` (x sorted, finite) reduced to at most ``2 bins`` points: per bin of equal x
    width its minimum and its maximum, in the order they occur, so that a line through them
    fills each dot column between the extremes of the samples that fall in it."""
    n = x.size
    if n <= 2 * bins or bins < 1:
        return x, y
    lo, hi = float(x[0]), float(x[-1])
    if not hi > lo:
        return x, y
    idx = np.minimum(((x - lo) / (hi - lo) * bins).astype(np.int64), bins - 1)
    starts = np.flatnonzero(np.r_[True, idx[1:] != idx[:-1]])  # x sorted: each bin is one run
    ends = np.r_[starts[1:], n]
    order = np.lexsort((y, idx))  # by bin, then by value: a bin's min first, its max last
    imin, imax = order[starts], order[ends - 1]
    first, second = np.minimum(imin, imax), np.maximum(imin, imax)
    pos = np.empty(2 * starts.size, dtype=np.int64)
    pos[0::2], pos[1::2] = first, second
    return x[pos], y[pos]


class LinePlot(PlotextPlot):
    """A plot of several labelled curves on one axis; NaNs break a curve, never plotted."""

    can_focus = True
    BINDINGS = [
        Binding("plus,equals_sign", "zoom(1)", "Zoom in", show=False),
        Binding("minus", "zoom(-1)", "Zoom out", show=False),
        Binding("0", "reset_zoom", "Whole range", show=False),
        Binding("left", "pan(-1)", "Pan left", show=False),
        Binding("right", "pan(1)", "Pan right", show=False),
    ]

    drawn: dict | None = None

    class Zoomed(Message):
        """The x window of ``plot`` changed (None: the axes follow the data)."""

        def __init__(self, plot: LinePlot, xlim: tuple[float, float] | None) -> None:
            super().__init__()
            self.plot = plot
            self.xlim = xlim

    def __init__(self, **kw) -> None:
        super().__init__(**kw)
        #: x window in display units, None: follow the data
        self.xlim: tuple[float, float] | None = None
        self._series: list[tuple[np.ndarray, np.ndarray, str]] = []
        self._labels = ("", "", "")
        self._marker = "braille"
        self._built_for: tuple | None = None
        self._cache = None
        #: what was put into plotext at the last render (after windowing and the envelope)
        self.rendered: list[tuple[np.ndarray, np.ndarray]] = []

    # -- data ---------------------------------------------------------------------------------
    def draw(self, x: Sequence[np.ndarray] | np.ndarray, ys: Sequence[np.ndarray], labels: Sequence[str], *,
             title: str, xlabel: str, ylabel: str, marker: str = "braille", keep_xlim: bool = True,
             xq: Quantity | None = None, system: str = "") -> None:
        """Draw ``ys`` against ``x`` (one array for all, or one per curve), display units.

        The x window is kept when ``keep_xlim`` and it still overlaps the data; when the x
        quantity ``xq`` is the same as last time and only the unit ``system`` changed, the
        window is converted to the new unit."""
        old = getattr(self, "_xq", None)
        if self.xlim is not None and xq is not None and old is not None and old[0] is xq and old[1] != system:
            self.xlim = tuple(float(xq.from_si(xq.to_si(v, old[1]), system)) for v in self.xlim)
        elif self.xlim is not None and old is not None and (old[0] is not xq):
            keep_xlim = False
        self._xq = (xq, system)
        xs = [np.asarray(x, dtype=float)] * len(ys) if isinstance(x, np.ndarray) else \
            [np.asarray(v, dtype=float) for v in x]
        self._series = []
        for xi, yi, lab in zip(xs, ys, labels):
            yi = np.asarray(yi, dtype=float)
            order = np.argsort(xi, kind="stable") if xi.size > 1 and np.any(np.diff(xi) < 0) else slice(None)
            self._series.append((xi[order], yi[order], lab))
        self._labels = (title, xlabel, ylabel)
        self._marker = marker
        #: what was drawn last (display units, every sample), for tests and for copying values out
        self.drawn = {"title": title, "x": xs, "ys": [np.asarray(y, dtype=float) for y in ys],
                      "labels": list(labels), "xlabel": xlabel, "ylabel": ylabel}
        lo, hi = self.data_range()
        if not keep_xlim or (self.xlim is not None and (self.xlim[1] < lo or self.xlim[0] > hi)):
            self.xlim = None
        self._built_for = None
        self.post_message(self.Zoomed(self, self.xlim))
        self.refresh()

    def message(self, text: str) -> None:
        """Clear the plot and show ``text`` as its title."""
        self._series = []
        self._labels = (text, "", "")
        self.drawn = {"title": text, "x": [], "ys": [], "labels": []}
        self._built_for = None
        self.refresh()

    def data_range(self) -> tuple[float, float]:
        """Smallest and largest finite x of the curves (0, 1 without data)."""
        v = [s[0][np.isfinite(s[0]) & np.isfinite(s[1])] for s in self._series]
        v = [a for a in v if a.size]
        if not v:
            return 0.0, 1.0
        return float(min(a.min() for a in v)), float(max(a.max() for a in v))

    def view_range(self) -> tuple[float, float]:
        """The x window drawn: :attr:`xlim`, or the data's range."""
        return self.xlim if self.xlim is not None else self.data_range()

    # -- zoom -------------------------------------------------------------------------------------
    def _set_xlim(self, xlim: tuple[float, float] | None) -> None:
        if xlim is not None:
            lo, hi = sorted((float(xlim[0]), float(xlim[1])))
            if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
                raise ValueError(f"plot x range: allowed two different finite numbers. Got: {xlim}")
            xlim = (lo, hi)
        self.xlim = xlim
        self._built_for = None
        self.post_message(self.Zoomed(self, xlim))
        self.refresh()

    def set_xlim(self, xlim: tuple[float, float] | None) -> None:
        """Show x in ``xlim`` (display units); None follows the data again."""
        self._set_xlim(xlim)

    def zoom(self, steps: float, about: float | None = None) -> None:
        """Zoom in (``steps`` > 0) or out by :data:`ZOOM` per step about ``about`` (default: the middle)."""
        lo, hi = self.view_range()
        c = (lo + hi) / 2 if about is None else about
        f = ZOOM ** (-steps)
        dlo, dhi = self.data_range()
        new = (c - (c - lo) * f, c + (hi - c) * f)
        if new[0] <= dlo and new[1] >= dhi:
            self._set_xlim(None)  # zoomed out past the data: follow the data again
            return
        self._set_xlim(new)

    def action_zoom(self, steps: int) -> None:
        self.zoom(steps)

    def action_reset_zoom(self) -> None:
        self._set_xlim(None)

    def action_pan(self, direction: int) -> None:
        if self.xlim is None:
            return
        lo, hi = self.xlim
        d = (hi - lo) * 0.25 * direction
        self._set_xlim((lo + d, hi + d))

    def _x_at(self, screen_x: int) -> float | None:
        lo, hi = self.view_range()
        cols = max(1, self.size.width - Y_AXIS_COLUMNS)
        f = (screen_x - Y_AXIS_COLUMNS) / cols
        return lo + min(max(f, 0.0), 1.0) * (hi - lo) if self._series else None

    def on_mouse_scroll_up(self, event) -> None:
        event.stop()
        event.prevent_default()
        self.zoom(1, self._x_at(event.x))

    def on_mouse_scroll_down(self, event) -> None:
        event.stop()
        event.prevent_default()
        self.zoom(-1, self._x_at(event.x))

    # -- drawing ----------------------------------------------------------------------------------
    def _build(self) -> None:
        plt = self.plt
        plt.clear_data()
        plt.clear_figure()
        title, xlabel, ylabel = self._labels
        self.rendered = []
        if self._series:
            lo, hi = self.view_range()
            bins = max(8, 2 * (self.size.width - Y_AXIS_COLUMNS))  # braille: 2 dots per column
            ymin, ymax = math.inf, -math.inf
            for xi, yi, lab in self._series:
                ok = np.isfinite(xi) & np.isfinite(yi)
                if self.xlim is not None:
                    # one sample either side of the window, so lines reach its edges
                    inside = (xi >= lo) & (xi <= hi)
                    inside |= np.r_[inside[1:], False] | np.r_[False, inside[:-1]]
                    ok &= inside
                if not ok.any():
                    continue
                xv, yv = envelope(xi[ok], yi[ok], bins)
                self.rendered.append((xv, yv))
                plt.plot(xv.tolist(), yv.tolist(), label=lab, marker=self._marker)
                win = (xv >= lo) & (xv <= hi)
                if win.any():
                    ymin, ymax = min(ymin, float(yv[win].min())), max(ymax, float(yv[win].max()))
            # always explicit: plotext keeps axis limits across clear_figure() (and across plots)
            if hi > lo:
                plt.xlim(lo, hi)
            else:
                plt.xlim(lo - 0.5, hi + 0.5)
            if math.isfinite(ymin):
                pad = 0.05 * (ymax - ymin) if ymax > ymin else max(abs(ymax) * 0.05, 1e-12)
                # a curve that never goes below zero (an amplitude) keeps zero as its floor
                plt.ylim(ymin - pad if ymin < 0 or ymin - pad >= 0 else 0.0, ymax + pad)
        plt.title(title)
        plt.xlabel(xlabel)
        plt.ylabel(ylabel)

    def render(self):
        """The plot, rebuilt only when its data, window, size or theme changed (a plotext build
        of a few thousand points takes tens of milliseconds: a screen refresh must not redo it)."""
        key = (self.size.width, self.size.height, self.xlim, self.app.theme)
        if self._built_for != key or self._cache is None:
            self._build()
            self._built_for = key
            self._cache = super().render()
        return self._cache

    def on_resize(self) -> None:
        self._built_for = None


class RaoPlot(LinePlot):
    """|RAO| of one mode against wavelength or frequency, curves overlaid."""


class SeawayPlot(LinePlot):
    """Significant amplitudes against significant wave height with the C_D A envelope."""


class TimePlot(LinePlot):
    """Time series of motions and tension (min/max envelope per dot column)."""


class StudyPlot(LinePlot):
    """Overlaid curves of a study's results."""


def _range_text(xlim: tuple[float, float] | None) -> str:
    return "auto" if xlim is None else f"{xlim[0]:.5g}:{xlim[1]:.5g}"


def parse_range(text: str) -> tuple[float, float] | None:
    """``"auto"``/blank -> None, ``"lo:hi"`` (or ``lo..hi``, ``lo, hi``) -> (lo, hi); ValueError otherwise."""
    t = text.strip().lower()
    if t in ("", "auto"):
        return None
    for sep in ("..", ":", ","):
        if sep in t:
            parts = [p.strip() for p in t.split(sep)]
            break
    else:
        parts = []
    try:
        lo, hi = (float(p) for p in parts)
    except ValueError:
        raise ValueError(f"plot x range: allowed 'lo:hi' or 'auto'. Got: {text.strip()!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo != hi):
        raise ValueError(f"plot x range: allowed two different finite numbers. Got: {text.strip()!r}")
    return (min(lo, hi), max(lo, hi))


class PlotRange(Horizontal):
    """The x window of the plot ``plot_id``: a range input (display units), zoom buttons and
    "auto"; kept in step with the plot's own zoom (keys, wheel)."""

    def __init__(self, plot_id: str, **kw) -> None:
        super().__init__(classes="plot-range", **kw)
        self.plot_id = plot_id

    def compose(self) -> ComposeResult:
        yield Label("x range", classes="pr-label", markup=False)
        yield TextInput("auto", id=f"{self.plot_id}-range", classes="pr-input", compact=True,
                    tooltip="x window of the plot in the axis unit: lo:hi, or auto (follow the data)")
        yield Label("", id=f"{self.plot_id}-range-unit", classes="pr-unit", markup=False)
        yield Button("-", id=f"{self.plot_id}-zoom-out", classes="pr-button", compact=True, tooltip="zoom out (-)")
        yield Button("+", id=f"{self.plot_id}-zoom-in", classes="pr-button", compact=True, tooltip="zoom in (+)")
        yield Button("auto", id=f"{self.plot_id}-zoom-auto", classes="pr-button", compact=True,
                     tooltip="follow the data (0)")

    def plot(self) -> LinePlot:
        return self.screen.query_one(f"#{self.plot_id}", LinePlot)

    def sync(self) -> None:
        """Show the plot's x window and axis unit."""
        plot = self.plot()
        self.query_one(Input).value = _range_text(plot.xlim)
        xl = (plot.drawn or {}).get("xlabel", "")
        self.query_one(".pr-unit", Label).update(Text(xl[xl.find("[") + 1:xl.rfind("]")] if "[" in xl else ""))

    @on(Input.Submitted, ".pr-input")
    def _entered(self, event: Input.Submitted) -> None:
        event.stop()
        try:
            self.plot().set_xlim(parse_range(event.value))
        except ValueError as exc:
            self.app.notify(str(exc), title="Plot range", severity="error")

    @on(Button.Pressed, ".pr-button")
    def _button(self, event: Button.Pressed) -> None:
        event.stop()
        plot = self.plot()
        bid = str(event.button.id)
        if bid.endswith("zoom-in"):
            plot.zoom(1)
        elif bid.endswith("zoom-out"):
            plot.zoom(-1)
        else:
            plot.set_xlim(None)



class PlotPanel(Vertical):
    """A plot with its range row above it."""

    def __init__(self, plot: LinePlot, **kw) -> None:
        super().__init__(classes="plot-panel", **kw)
        self._plot = plot

    def compose(self) -> ComposeResult:
        yield PlotRange(str(self._plot.id))
        yield self._plot

    def on_line_plot_zoomed(self, event: LinePlot.Zoomed) -> None:
        event.stop()
        self.query_one(PlotRange).sync()


__all__ = ["LinePlot", "RaoPlot", "SeawayPlot", "TimePlot", "StudyPlot", "PlotRange", "PlotPanel", "envelope",
           "parse_range", "RAO_QUANTITY", "AMPLITUDE_QUANTITY", "unit_label", "FREQUENCY", "TIME"]
