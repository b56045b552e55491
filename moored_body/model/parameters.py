"""The one table of case parameters: name (a :meth:`~moored_body.model.body.Case.replace` field), quantity (SI
unit and the report's display unit), label, description, allowed range, and the names the faces use for it
(CLI option, FMU variable).  The CLI, the TUI, study files and the FMU read their case parameters from here.

The ranges are those :class:`~moored_body.model.body.Body` and :class:`~moored_body.model.body.Mooring` check;
the hull-dependent ends (``static_tension < B``, ``|zg| < R0``, ``|attachment_offset| < L/2``) come from
:func:`hull_range`, and ``cable_length < depth`` is checked by the case.  The descriptions are the FMU's
variable descriptions (the contract co-simulations connect to).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .units import ANGLE, DIMENSIONLESS, FORCE, FT, INERTIA, LENGTH, SLUG, Quantity

#: axial quadratic drag X_uu (kg/m; the report's slug/ft)
DRAG_PER_LENGTH = Quantity("kg/m", "slug/ft", SLUG / FT)


@dataclass(frozen=True, kw_only=True)
class Parameter:
    """One case parameter.

    Parameters
    ----------
    name : str
        The :meth:`Case.replace` field.
    quantity : Quantity
        SI unit, US display unit and factor.
    label : str
        Short label for forms and tables.
    description : str
        What it is (with its report equation where there is one).
    hint : str
        A short hint for forms (the TUI's tooltip).
    lo, hi : float, SI
        Allowed range (``lo_open``/``hi_open``: the ends excluded); ``allow_inf``: ``inf`` is allowed too.
    optional : bool
        ``None`` is allowed (the library derives the value; the FMU writes it as 0).
    cli : str or None
        The CLI option (``--depth``), None where the CLI has none.
    fmu : str
        The FMU variable.
    """

    name: str
    quantity: Quantity
    label: str
    description: str
    hint: str = ""
    lo: float = -math.inf
    hi: float = math.inf
    lo_open: bool = False
    hi_open: bool = False
    allow_inf: bool = False
    optional: bool = False
    cli: str | None = None
    fmu: str = ""

    @property
    def unit(self) -> str:
        """The SI unit."""
        return self.quantity.si

    def allowed(self, system: str = "si") -> str:
        """The allowed interval in ``system`` units, e.g. ``(0, inf]``."""
        def f(v: float) -> str:
            return "inf" if math.isinf(v) else "-inf" if v == -math.inf else f"{self.quantity.from_si(v, system):g}"
        left = "(" if self.lo_open or math.isinf(self.lo) else "["
        right = "]" if self.allow_inf else (")" if self.hi_open or math.isinf(self.hi) else "]")
        return f"{left}{f(self.lo)}, {f(self.hi)}{right}"


CASE_PARAMETERS: tuple[Parameter, ...] = (
    Parameter(name="depth", hint="inf for deep water",
              quantity=LENGTH, label="Water depth h", lo=0.0, lo_open=True, allow_inf=True,
              description="water depth h; INF for deep water (then case.submergence is used)",
              cli="--depth", fmu="case.depth"),
    Parameter(name="cable_length", hint="bottom to baseline; inf with depth inf",
              quantity=LENGTH, label="Cable length h_B", lo=0.0, lo_open=True, allow_inf=True,
              description="cable length h_B, bottom to baseline; INF with depth INF",
              cli="--cable-length", fmu="case.cable_length"),
    Parameter(name="submergence", hint="baseline depth; only with infinite depth (blank: depth - cable)",
              quantity=LENGTH, label="Submergence", lo=0.0, lo_open=True, optional=True,
              description="baseline depth below the calm surface (used only with depth INF)",
              cli="--submergence", fmu="case.submergence"),
    Parameter(name="static_tension", hint="net buoyancy B - W (Eq. 1)",
              quantity=FORCE, label="Static tension T_s", lo=0.0, lo_open=True, hi_open=True,
              description="static cable tension T_s = B - W (Eq. 1)", cli="--tension", fmu="case.static_tension"),
    Parameter(name="snap_tension", hint="cable breaking tension (Eq. 9)",
              quantity=FORCE, label="Snap tension", lo=0.0, lo_open=True, allow_inf=True,
              description="cable breaking tension (Eq. 9); INF if not a limit",
              cli="--snap-tension", fmu="case.snap_tension"),
    Parameter(name="heading", hint="180 deg = head seas",
              quantity=ANGLE, label="Wave heading beta", lo=-2 * math.pi, hi=2 * math.pi,
              description="wave heading beta relative to body x; pi = head seas", cli="--heading",
              fmu="case.heading"),
    Parameter(name="zg", hint="relative to the axis (Table 1: -0.1917 ft)",
              quantity=LENGTH, label="Vertical CG z_G", lo_open=True, hi_open=True,
              description="vertical CG relative to the axis (Table 1: -0.1917 ft)",
              cli="--zg", fmu="case.zg"),
    Parameter(name="attachment_offset", hint="report: 2 ft",
              quantity=LENGTH, label="Attachment ahead of CG",
              description="cable attachment ahead of the CG (report: 2 ft)",
              cli="--attachment-offset", fmu="case.attachment_offset"),
    Parameter(name="inertia_cg", hint="blank: proportional to the mass (Table 1)",
              quantity=INERTIA, label="Inertia about CG I_G", lo=0.0, lo_open=True,
              optional=True,
              description="pitch/yaw moment of inertia about the CG; 0 = proportional to the mass "
                          "(Table 1, uniform mass distribution)",
              fmu="case.inertia_cg"),
    Parameter(name="drag_coefficient", hint="report: 0.4 to 1.2",
              quantity=DIMENSIONLESS, label="Cross-flow C_D", lo=0.0, hi=10.0,
              description="cross-flow drag coefficient C_D", cli="--cd",
              fmu="case.drag_coefficient"),
    Parameter(name="surge_drag", hint="report: 0",
              quantity=DRAG_PER_LENGTH, label="Axial drag X_uu", lo=0.0,
              description="axial quadratic drag X_uu (report: 0)", fmu="case.surge_drag"),
)
def hull_range(p: Parameter, body) -> tuple[float, float]:
    """The allowed ``(lo, hi)`` of parameter ``p`` for a body (SI): the table's, with the ends that depend on the
    hull (and the buoyancy) filled in from ``body``."""
    if p.name == "static_tension":
        return 0.0, body.buoyancy
    if p.name == "zg":
        return -body.hull.radius, body.hull.radius
    if p.name == "attachment_offset":
        return -body.hull.length / 2, body.hull.length / 2
    return p.lo, p.hi


#: name -> parameter
BY_NAME: dict[str, Parameter] = {p.name: p for p in CASE_PARAMETERS}

__all__ = ["Parameter", "CASE_PARAMETERS", "BY_NAME", "DRAG_PER_LENGTH", "hull_range"]
