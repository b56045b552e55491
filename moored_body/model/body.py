"""Body, mooring and case definitions: the report's Scheme A is the one source of defaults.

Origin O on the body axis directly above the cable attachment, x forward, y to port, z up.  The
cable is attached to the keel, ``R0`` below the axis, ``attachment_offset`` ahead of the centre of
gravity, so ``x_G = -attachment_offset``.  Static balance ``T_s = B - W`` (Eq. 1) and zero trim
``B x_B = W x_G`` (Eq. 2): other static tensions keep the hull (so ``B``) and change ``W``.  The
moment of inertia about the CG is proportional to the mass (Table 1's footnote, "assume uniform mass
distribution": a fixed radius of gyration, Scheme A's ``k_G^2 = 2405.4 / 86.397 ft^2``) unless an
``inertia_cg`` or a ``gyration_radius`` is given; ``I_y``, ``I_z`` about O follow by the parallel-axis
theorem.

Conventions, other tensions and the moment of inertia: docs/theory.md#conventions, docs/theory.md#body.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from .errors import ParameterError, check_range
from .geometry import MASS_NEUTRAL_A, HullProfile, scheme_a_hull
from .units import FT, LBF, RHO_SEA, SLUG, G

#: Table 1: CG 0.6833 ft above the baseline, axis 0.875 ft above it.
ZG_A = (0.6833 - 0.875) * FT
#: "attached to the keel of the vehicle, two feet ahead of the center of gravity"
ATTACHMENT_OFFSET_A = 2.0 * FT
#: Nominal static cable tension, 60 lbf.
TENSION_A = 60.0 * LBF
#: Table 1, neutral body: I_G = 2405.4 slug ft^2 about the CG at m = 86.397 slug ("assume uniform mass
#: distribution").  Uniform distribution: I_G scales with the mass, so the radius of gyration about the CG
#: is fixed, k_G^2 = 2405.4 / 86.397 ft^2; this gives Table 1's 60 lbf "about y or z" 2691.6 slug ft^2
#: exactly (its printed I_G of 2457.3 is the outlier; ../shared/REPORT-NOTES.md, docs/theory.md#body).
INERTIA_NEUTRAL_A = 2405.4 * SLUG * FT**2
GYRATION_RADIUS_A = math.sqrt(INERTIA_NEUTRAL_A / MASS_NEUTRAL_A)
#: Nominal mooring: 120 ft water depth, 20 ft cable (report, "Motion in regular waves").
DEPTH_A = 120.0 * FT
CABLE_LENGTH_A = 20.0 * FT
#: Report's minimum submergence of the baseline, 100 ft.
SUBMERGENCE_A = 100.0 * FT


@dataclass(frozen=True, kw_only=True)
class Body:
    """Moored Body Scheme A, or a variant of it.

    Parameters
    ----------
    hull : HullProfile
        Hull geometry (default: Table 1 with the fitted tail).
    static_tension : float, N
        ``T_s = B - W`` (Eq. 1), the net buoyancy; > 0 for a taut cable.
    zg : float, m
        Vertical CG relative to the axis (negative below; Table 1: -0.1917 ft).
    attachment_offset : float, m
        Distance of the cable attachment ahead of the CG (report: 2 ft).
    inertia_cg : float or None, kg m^2
        Pitch/yaw moment of inertia about the CG; None: ``m k_G^2`` with ``gyration_radius``.
    gyration_radius : float or None, m
        Radius of gyration about the CG ``k_G`` (used when ``inertia_cg`` is None); None: Scheme A's
        ``sqrt(2405.4 / 86.397) ft`` (Table 1, uniform mass distribution: ``I_G`` proportional to the mass).
    drag_coefficient : float
        Cross-flow drag coefficient ``C_D`` of a circular section (report: 0.4 to 1.2).
    surge_drag : float, kg/m
        Axial quadratic drag ``X_uu`` (force ``-X_uu |u| u``); the report uses 0.
    """

    hull: HullProfile = field(default_factory=scheme_a_hull)
    static_tension: float = TENSION_A
    zg: float = ZG_A
    attachment_offset: float = ATTACHMENT_OFFSET_A
    inertia_cg: float | None = None
    gyration_radius: float | None = None
    drag_coefficient: float = 1.0
    surge_drag: float = 0.0

    def __post_init__(self) -> None:
        b = self.buoyancy
        check_range("static_tension", self.static_tension, 0.0, b, "N", lo_open=True, hi_open=True)
        check_range("zg", self.zg, -self.hull.radius, self.hull.radius, "m", lo_open=True, hi_open=True)
        check_range("attachment_offset", self.attachment_offset, -self.hull.length / 2,
                    self.hull.length / 2, "m")
        if self.inertia_cg is not None:
            check_range("inertia_cg", self.inertia_cg, 0.0, None, "kg m2", lo_open=True)
        if self.gyration_radius is not None:
            check_range("gyration_radius", self.gyration_radius, 0.0, self.hull.length, "m", lo_open=True)
        check_range("drag_coefficient", self.drag_coefficient, 0.0, 10.0, "1")
        check_range("surge_drag", self.surge_drag, 0.0, None, "kg/m")
        # the hull must contain O (the attachment is on the keel)
        xn = self.x_nose
        if not (0.0 < xn < self.hull.length):
            raise ParameterError("attachment_offset", self.attachment_offset,
                                 "an offset that keeps the attachment on the hull", "m")

    # -- mass properties ----------------------------------------------------------
    @property
    def buoyancy(self) -> float:
        """``B = rho g V`` (N)."""
        return RHO_SEA * G * self.hull.volume

    @property
    def weight(self) -> float:
        """``W = B - T_s`` (N), Eq. (1)."""
        return self.buoyancy - self.static_tension

    @property
    def mass(self) -> float:
        """``m = W / g`` (kg)."""
        return self.weight / G

    @property
    def x_g(self) -> float:
        """Longitudinal CG relative to O (m), negative aft."""
        return -self.attachment_offset

    @property
    def x_b(self) -> float:
        """Longitudinal CB relative to O (m), from the zero-trim balance ``B x_B = W x_G`` (Eq. 2)."""
        return self.weight * self.x_g / self.buoyancy

    @property
    def x_nose(self) -> float:
        """Nose position relative to O (m)."""
        return self.x_b + self.hull.lcb_from_nose

    @property
    def i_cg(self) -> float:
        """Moment of inertia about the CG, pitch and yaw (kg m^2): ``inertia_cg``, else ``m k_G^2``."""
        if self.inertia_cg is not None:
            return self.inertia_cg
        k = GYRATION_RADIUS_A if self.gyration_radius is None else self.gyration_radius
        return self.mass * k * k  # Table 1 footnote: uniform mass distribution, I_G proportional to m

    @property
    def i_y(self) -> float:
        """Pitch moment of inertia about O, ``I_G + m (x_G^2 + z_G^2)`` (kg m^2)."""
        return self.i_cg + self.mass * (self.x_g**2 + self.zg**2)

    @property
    def i_z(self) -> float:
        """Yaw moment of inertia about O, ``I_G + m x_G^2`` (kg m^2)."""
        return self.i_cg + self.mass * self.x_g**2

    def body_x(self):
        """Strip nodes in body coordinates: ``(x, w, R)`` in m (x relative to O, forward)."""
        s, w, r = self.hull.nodes()
        return self.x_nose - s, w, r


@dataclass(frozen=True, kw_only=True)
class Mooring:
    """Water depth and cable.

    Parameters
    ----------
    depth : float, m
        Water depth ``h``; ``inf`` for deep water (then ``cable_length`` is ``inf`` too).
    cable_length : float, m
        ``h_B``, bottom to baseline; ``inf`` is allowed (Table 2's infinite cable).
    submergence : float or None, m
        Depth of the baseline below the calm surface.  Derived as ``depth - cable_length``
        when both are finite; required when they are infinite (default 100 ft then).
    snap_tension : float, N
        Breaking tension of the cable (Eq. 9); ``inf`` if not a limit.
    """

    depth: float = DEPTH_A
    cable_length: float = CABLE_LENGTH_A
    submergence: float | None = None
    snap_tension: float = math.inf

    def __post_init__(self) -> None:
        h = check_range("depth", self.depth, 0.0, None, "m", lo_open=True, allow_inf=True)
        hb = check_range("cable_length", self.cable_length, 0.0, None, "m", lo_open=True, allow_inf=True)
        check_range("snap_tension", self.snap_tension, 0.0, None, "N", lo_open=True, allow_inf=True)
        if math.isinf(hb) != math.isinf(h):
            raise ParameterError("cable_length", self.cable_length,
                                 "finite when depth is finite, inf only with depth inf", "m")
        if math.isinf(h):
            sub = SUBMERGENCE_A if self.submergence is None else self.submergence
            check_range("submergence", sub, 0.0, None, "m", lo_open=True)
            object.__setattr__(self, "submergence", float(sub))
        else:
            if hb >= h:
                raise ParameterError("cable_length", self.cable_length, f"(0, {h:g}) (less than depth)", "m")
            derived = h - hb
            if self.submergence is not None and abs(self.submergence - derived) > 1e-9 * h:
                raise ParameterError("submergence", self.submergence,
                                     f"depth - cable_length = {derived:g} (or omitted)", "m")
            object.__setattr__(self, "submergence", float(derived))

    @property
    def deep(self) -> bool:
        return math.isinf(self.depth)


@dataclass(frozen=True, kw_only=True)
class Case:
    """A body on its mooring in a wave heading: the unit every analysis takes.

    Parameters
    ----------
    body : Body
    mooring : Mooring
    heading : float, rad
        Wave heading ``beta`` relative to the body x axis; pi is head seas (Figure 2).
    """

    body: Body = field(default_factory=Body)
    mooring: Mooring = field(default_factory=Mooring)
    heading: float = math.pi

    def __post_init__(self) -> None:
        check_range("heading", self.heading, -2 * math.pi, 2 * math.pi, "rad")
        r0 = self.body.hull.radius
        if self.mooring.submergence <= 2 * r0:
            raise ParameterError("submergence", self.mooring.submergence,
                                 f"more than the body diameter {2 * r0:g} (fully submerged)", "m")

    @property
    def h_c(self) -> float:
        """Height of the body axis above the bottom, ``h_B + R0`` (m)."""
        return self.mooring.cable_length + self.body.hull.radius

    @property
    def axis_depth(self) -> float:
        """Depth of the body axis below the calm surface (m)."""
        return self.mooring.submergence - self.body.hull.radius

    def replace(self, **changes) -> Case:
        """A copy with body, mooring or case fields changed by name (flat keywords)."""
        body_f = {k: changes.pop(k) for k in list(changes) if k in Body.__dataclass_fields__}
        moor_f = {k: changes.pop(k) for k in list(changes) if k in Mooring.__dataclass_fields__}
        unknown = set(changes) - set(Case.__dataclass_fields__)
        if unknown:
            raise ParameterError("case parameter", sorted(unknown)[0], "a Body, Mooring or Case field")
        body = replace(self.body, **body_f) if body_f else self.body
        if moor_f:
            if "submergence" not in moor_f and ("depth" in moor_f or "cable_length" in moor_f):
                moor_f["submergence"] = None
            mooring = replace(self.mooring, **moor_f)
        else:
            mooring = self.mooring
        return replace(self, body=body, mooring=mooring, **changes)


def scheme_a(*, static_tension: float = TENSION_A, **changes) -> Case:
    """The report's nominal case (120 ft depth, 20 ft cable, head seas), with changes."""
    return Case().replace(static_tension=static_tension, **changes)
