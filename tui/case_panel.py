"""The case panel: every case parameter in a validated form, a units switch and presets.

The unit system is the app's (``MooredBodyApp.units``); the fields are
:class:`~moored_body.tui.units_input.QuantityInput`, so a unit switch changes what is shown
and never the case.
"""

from __future__ import annotations

from textual import on
from textual.app import ComposeResult
from textual.containers import Horizontal, VerticalScroll
from textual.widgets import Button, Label, RadioSet, Select, Static

from .core import LENGTH, Case, scheme_a
from .messages import CaseApplied, CaseInvalid
from .model import (
    CDA_CODEC,
    CDA_REPORT,
    FIELDS,
    PRESET_BY_KEY,
    PRESETS,
    FormError,
    case_from_values,
    case_values,
    edits,
    family,
    field_codec,
)
from .toggles import Radio
from .units_input import QuantityInput

#: short titles of the presets (the Select is narrow); the full title is in the tooltip / label
PRESET_SHORT = {"nominal": "Nominal (Figure 3)", "depth": "Water depth family", "cable": "Cable length family",
                "tension": "Static tension family", "zg": "Vertical CG family", "heading": "Heading family",
                "deep": "Infinite depth"}


class CasePanel(VerticalScroll):
    """Form over :class:`Case` (defaults: the report's Scheme A).

    Posts :class:`CaseApplied` for a valid form (Enter in any field, or Apply) and
    :class:`CaseInvalid` with the core's message restated in the user's units otherwise.
    """

    def __init__(self, case: Case | None = None, system: str = "us", **kw) -> None:
        super().__init__(**kw)
        self.case = case or scheme_a()
        self._initial_system = system
        self.preset = PRESET_BY_KEY["nominal"]
        #: the case the preset set (the reference of the "edited" note)
        self.preset_case = self.case
        self.cda: tuple[float, ...] = CDA_REPORT
        self.edited: list[str] = []

    @property
    def system(self) -> str:
        """The app's unit system."""
        return getattr(self.app, "units", self._initial_system)

    # -- layout ----------------------------------------------------------------------------
    def compose(self) -> ComposeResult:
        system = self._initial_system
        yield Static("Case", classes="panel-title", markup=False)
        with RadioSet(id="units", compact=True):
            yield Radio("SI (m, N)", value=system == "si", id="units-si", compact=True)
            yield Radio("US (ft, lbf)", value=system == "us", id="units-us", compact=True)
        with Horizontal(classes="field-row"):
            yield Label("Preset", classes="preset-label", markup=False)
            yield Select([(PRESET_SHORT[p.key], p.key) for p in PRESETS], value=self.preset.key, allow_blank=False,
                         id="preset", compact=True, tooltip="report case family, overlaid in the plots")
        yield Static(self._preset_text(), id="preset-status", classes="preset-status", markup=False)
        vals = case_values(self.case)
        for f in FIELDS:
            with Horizontal(classes="field-row"):
                yield Label(f.label, classes="field-label", markup=False)
                inp = QuantityInput(field_codec(f), "", system, id=f"f-{f.name}", classes="field-input",
                                    tooltip=f.help, placeholder="default" if f.optional else "", compact=True)
                inp.set_si(vals[f.name], system)
                yield inp
                yield Label(f.quantity.unit(system), id=f"u-{f.name}", classes="field-unit", markup=False)
        with Horizontal(classes="field-row"):
            yield Label("Damping C_D A", classes="field-label", markup=False)
            cda = QuantityInput(CDA_CODEC, "", system, id="f-cda", classes="field-input", compact=True,
                                tooltip="comma-separated damping factors, overlaid in the RAO plots")
            cda.set_si(self.cda, system)
            yield cda
            yield Label(LENGTH.unit(system), id="u-cda", classes="field-unit", markup=False)
        yield Button("Apply (Enter, F5)", id="apply", variant="primary", compact=True)
        yield Static("", id="case-error", markup=False)

    def on_mount(self) -> None:
        self.watch(self.app, "units", self._units_changed, init=False)

    # -- reading the form ---------------------------------------------------------------
    def inputs(self) -> dict[str, QuantityInput]:
        return {f.name: self.query_one(f"#f-{f.name}", QuantityInput) for f in FIELDS}

    def texts(self) -> dict[str, str]:
        """The texts shown (display units)."""
        return {name: inp.value for name, inp in self.inputs().items()}

    def read_case(self) -> Case:
        """The form's case, each field from its typed origin (raises FormError)."""
        vals = {name: (inp.si(), inp.typed_text(), inp.typed_system()) for name, inp in self.inputs().items()}
        return case_from_values(vals, self.system)

    def read_cda(self) -> tuple[float, ...]:
        return tuple(self.query_one("#f-cda", QuantityInput).si())

    def _mark(self, field: str | None) -> None:
        for inp in self.query(".field-input"):
            inp.set_class(inp.id == f"f-{field}", "-invalid-field")

    def apply(self) -> bool:
        """Validate the form; post CaseApplied or CaseInvalid. Returns True when valid."""
        err = self.query_one("#case-error", Static)
        try:
            case = self.read_case()
            cda = self.read_cda()
            members = family(case, self.preset)
        except FormError as exc:
            self._mark(exc.field)
            err.update(str(exc))
            err.add_class("-shown")
            self.post_message(CaseInvalid(exc.field, str(exc)))
            return False
        self._mark(None)
        err.update("")
        err.remove_class("-shown")
        self.case, self.cda = case, cda
        self.edited = self._edits(case)
        self._show_preset_status()
        if self.edited:
            note = ", ".join(self.edited)
            members = [(f"edited: {note}" if self.preset.key == "nominal" else f"{label}, edited", c)
                       for label, c in members]
        self.post_message(CaseApplied(members, cda, self.system, tuple(self.edited)))
        return True

    def _edits(self, case: Case) -> list[str]:
        skip = set()
        for _, ch in self.preset.members:
            skip |= set(ch)
        return edits(case, self.preset_case, self.system, skip)

    def _preset_text(self) -> str:
        text = self.preset.title
        if self.edited:
            text += " - edited: " + ", ".join(self.edited)
        return text

    def _show_preset_status(self) -> None:
        st = self.query_one("#preset-status", Static)
        st.update(self._preset_text())
        st.set_class(bool(self.edited), "-edited")

    def set_field(self, name: str, text: str) -> None:
        self.query_one(f"#f-{name}", QuantityInput).set_text(text, self.system)

    def set_case(self, case: Case) -> None:
        """Show ``case`` in the form (exact SI values, shown in the current units)."""
        vals = case_values(case)
        for name, inp in self.inputs().items():
            inp.set_si(vals[name], self.system)

    # -- units -------------------------------------------------------------------------------
    def _units_changed(self, system: str) -> None:
        with self.prevent(RadioSet.Changed):
            self.query_one(f"#units-{system}", Radio).value = True
        for f in FIELDS:
            self.query_one(f"#f-{f.name}", QuantityInput).show_units(system)
            self.query_one(f"#u-{f.name}", Label).update(f.quantity.unit(system))
        self.query_one("#f-cda", QuantityInput).show_units(system)
        self.query_one("#u-cda", Label).update(LENGTH.unit(system))
        if self.edited:
            self.edited = self._edits(self.case)
            self._show_preset_status()

    # -- events ---------------------------------------------------------------------------
    @on(QuantityInput.Submitted, ".field-input")
    def _submitted(self) -> None:
        self.apply()

    @on(Button.Pressed, "#apply")
    def _apply_pressed(self) -> None:
        self.apply()

    @on(RadioSet.Changed, "#units")
    def _units(self, event: RadioSet.Changed) -> None:
        self.app.units = "si" if event.pressed.id == "units-si" else "us"

    @on(Select.Changed, "#preset")
    def _preset(self, event: Select.Changed) -> None:
        preset = PRESET_BY_KEY[str(event.value)]
        if preset is self.preset:
            return
        self.preset = preset
        base = scheme_a(**preset.base)
        if preset.key == "deep":
            base = family(base, preset)[0][1]
        self.preset_case = base
        self.set_case(base)
        self.apply()
