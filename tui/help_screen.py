"""The help screen (F1): what each tab shows, the keys, and where the numbers come from."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Markdown

HELP = """\
# moored-body terminal UI

Motions and cable tension of the DTNSRDC **Moored Body Scheme A** (one taut cable, waves and
current).  The UI computes nothing itself: every number comes from the `moored_body` library,
in SI inside; the units switch only changes what is shown and typed.

## Case panel (left)
Every case parameter, in SI or the report's US units (ft, lbf, deg).  **Enter** in a field or
**Apply** validates the whole case; a rejected value is marked and the message names the
allowed range and its unit.  *Preset* picks one of the report's case families (water depth,
cable length, static tension, z_G, heading); its members are overlaid in the plots.
*Damping C_D A* is a comma-separated list of damping factors (report: 0.2 to 2.0 ft).

## Tabs
- **RAO**: |response| per unit wave amplitude of surge, sway, pitch, yaw and tension, against
  wavelength or frequency (Figures 3, 6-19), with validity warnings (Eq. 11 tension limit,
  angles above 30 deg, excursions above half the cable length).
- **Natural**: resonant frequencies (Table 2) and the coupled eigenfrequencies.
- **Seaway**: significant amplitudes (Eq. 12) in Pierson-Moskowitz seas against h_1/3, the
  envelope over C_D A (Figures 21-32).
- **Current**: steady-current and stability summary (when the library provides it).
- **Time**: time-domain run of a sea state: motions, tension, slack events.
- **Study**: sweep axes, case count, run in the background (progress, ETA, cancel), table and
  curves, save to an archive.
- **Archive**: open an archive file, list and load its studies, compare two, export.

## Keys
| key | action |
|---|---|
| F1 | this help |
| F2 | switch units SI / US |
| F5 | recompute the case |
| F6 | run the study |
| F7 | run the time-domain case |
| Escape | cancel the running job |
| F9 | next theme |
| Ctrl+O | open an archive |
| Ctrl+P | command palette (every action) |
| Ctrl+Q | quit |
"""


class HelpScreen(ModalScreen[None]):
    """Modal help; Escape, F1 or q closes it."""

    BINDINGS = [Binding("escape,f1,q", "dismiss", "Close help")]

    def compose(self) -> ComposeResult:
        with VerticalScroll(id="help-box"):
            yield Markdown(HELP, id="help-text")

    def action_dismiss(self, result: None = None) -> None:
        self.dismiss(None)
