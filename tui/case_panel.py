"""The case panel: every case parameter in a validated form, a units switch and presets."""

from __future__ import annotations

from textual import on
from textual.app import ComposeResult
from textual.containers import Horizontal, VerticalScroll
from textual.widgets import Button, Input, Label, RadioButton, RadioSet, Select, Static

from moored_body.model.body import Case, scheme_a
from moored_body.model.units import LENGTH

from .messages import CaseApplied, CaseInvalid, UnitsChanged
from .model import (
    CDA_REPORT,
    FIELDS,
    PRESET_BY_KEY,
    PRESETS,
    FormError,
    case_from_texts,
    case_values,
    cda_from_text,
    cda_text,
    family,
    fmt,
    form_texts,
)


class CasePanel(VerticalScroll):
    """Form over :class:`~moored_body.model.body.Case` (defaults: the report's Scheme A).

    Posts :class:`CaseApplied` for a valid form (Enter in any field, or Apply) and
    :class:`CaseInvalid` with the core's message restated in the user's units otherwise.
    """

    def __init__(self, case: Case | None = None, system: str = "us", **kw) -> None:
        super().__init__(**kw)
        self.case = case or scheme_a()
        self.system = system
        self.preset = PRESET_BY_KEY["nominal"]
        self.cda: tuple[float, ...] = CDA_REPORT
        #: field -> (text shown, exact SI value it stands for), for lossless unit switches
        self._shown: dict[str, tuple[str, float | None]] = {}

    # -- layout ----------------------------------------------------------------------------
    def compose(self) -> ComposeResult:
        yield Static("Case", classes="panel-title", markup=False)
        with RadioSet(id="units"):
            yield RadioButton("SI (m, N, rad)", value=self.system == "si", id="units-si")
            yield RadioButton("US (ft, lbf, deg)", value=self.system == "us", id="units-us")
        yield Label("Preset (report case family)", markup=False)
        yield Select([(p.title, p.key) for p in PRESETS], value=self.preset.key, allow_blank=False, id="preset")
        texts = form_texts(self.case, self.system)
        vals = case_values(self.case)
        self._shown = {k: (texts[k], vals[k]) for k in texts}
        for f in FIELDS:
            with Horizontal(classes="field-row"):
                yield Label(f.label, classes="field-label", markup=False)
                yield Input(texts[f.name], id=f"f-{f.name}", classes="field-input", tooltip=f.help,
                            placeholder="default" if f.optional else "")
                yield Label(f.quantity.unit(self.system), id=f"u-{f.name}", classes="field-unit", markup=False)
        with Horizontal(classes="field-row"):
            yield Label("Damping C_D A", classes="field-label", markup=False)
            yield Input(cda_text(self.cda, self.system), id="f-cda", classes="field-input",
                        tooltip="comma-separated damping factors, overlaid in the RAO plots")
            yield Label(LENGTH.unit(self.system), id="u-cda", classes="field-unit", markup=False)
        yield Button("Apply", id="apply", variant="primary")
        yield Static("", id="case-error", markup=False)

    # -- reading the form ---------------------------------------------------------------
    def texts(self) -> dict[str, str]:
        return {f.name: self.query_one(f"#f-{f.name}", Input).value for f in FIELDS}

    def _mark(self, field: str | None) -> None:
        for inp in self.query(".field-input"):
            inp.set_class(inp.id == f"f-{field}", "-invalid-field")

    def apply(self) -> bool:
        """Validate the form; post CaseApplied or CaseInvalid. Returns True when valid."""
        err = self.query_one("#case-error", Static)
        try:
            case = case_from_texts(self.texts(), self.system)
            cda = cda_from_text(self.query_one("#f-cda", Input).value, self.system)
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
        self.post_message(CaseApplied(members, cda, self.system))
        return True

    def set_field(self, name: str, text: str) -> None:
        self.query_one(f"#f-{name}", Input).value = text

    def set_case(self, case: Case) -> None:
        """Show ``case`` in the form (in the current units)."""
        vals = case_values(case)
        for name, text in form_texts(case, self.system).items():
            self.set_field(name, text)
            self._shown[name] = (text, vals[name])

    def set_units(self, system: str) -> None:
        """Switch the form to ``system``, converting every parseable field in place."""
        if system == self.system:
            return
        old = self.system
        for f in FIELDS:
            inp = self.query_one(f"#f-{f.name}", Input)
            shown = self._shown.get(f.name)
            if shown is not None and shown[0] == inp.value and shown[1] is not None:
                si = shown[1]  # untouched since shown: convert the exact value, not its rounded text
            else:
                try:
                    si = f.quantity.to_si(float(inp.value), old)
                except ValueError:
                    si = None  # leave text that is not a number for the user to fix
            if si is not None:
                inp.value = fmt(f.quantity.from_si(si, system))
                self._shown[f.name] = (inp.value, si)
            self.query_one(f"#u-{f.name}", Label).update(f.quantity.unit(system))
        cda_inp = self.query_one("#f-cda", Input)
        try:
            cda_inp.value = cda_text(cda_from_text(cda_inp.value, old), system)
        except FormError:
            pass
        self.query_one("#u-cda", Label).update(LENGTH.unit(system))
        self.system = system
        self.post_message(UnitsChanged(system))

    # -- events ---------------------------------------------------------------------------
    @on(Input.Submitted, ".field-input")
    def _submitted(self) -> None:
        self.apply()

    @on(Button.Pressed, "#apply")
    def _apply_pressed(self) -> None:
        self.apply()

    @on(RadioSet.Changed, "#units")
    def _units(self, event: RadioSet.Changed) -> None:
        self.set_units("si" if event.pressed.id == "units-si" else "us")

    @on(Select.Changed, "#preset")
    def _preset(self, event: Select.Changed) -> None:
        preset = PRESET_BY_KEY[str(event.value)]
        if preset is self.preset:
            return
        self.preset = preset
        base = scheme_a(**preset.base)
        if preset.key == "deep":
            base = family(base, preset)[0][1]
        self.set_case(base)
        self.apply()
