"""The ``current`` analysis of a study: steady-current attitude, stability and cable (Figures 34-36).

One work unit per case, computed with :mod:`moored_body.current` (static moments, Eqs.
14-15 and Table 4; equilibria; cable deflection and tension, "Cable orientation") and
:mod:`moored_body.stability` (Appendix C: critical speeds from the quartic C3-C4 and Eq. 16
in the vertical plane, the cubic C12 with C13 in the horizontal plane).

Archive variables (group ``<study>/current``; coordinates: the case dimensions, ``speed``
(m/s), ``net_buoyancy`` (N), ``angle`` (rad, -90..90 deg in 1 deg steps)):

* ``critical_speed_vertical``, ``critical_speed_vertical_simplified`` (Eq. 16),
  ``critical_speed_horizontal`` (zero heading, C12-C13), m/s: the largest speed at which the
  zero angle is stable; ``inf``: stable at every speed; ``0``: unstable at every speed.
* ``bifurcation_speed`` (m/s): above it non-zero pitch equilibria exist.
* ``pitch_equilibrium_infinite_speed``, ``stable_heading`` (rad): the positive non-zero
  equilibria at infinite speed (Eqs. 15a, 15b); ``nonzero_pitch_stable``,
  ``nonzero_heading_stable`` (bool): their stability at infinite speed.
* ``pitch_equilibrium`` (case, speed), rad: the largest pitch equilibrium (0 when zero is
  the only one).
* ``cable_deflection`` (rad), ``cable_tension`` (N) over (case, speed, net_buoyancy) at the
  stable heading (Figures 35-36).
* ``pitch_moment_coefficient`` (case, speed, angle; NaN at zero speed),
  ``pitch_moment_coefficient_infinite`` and ``yaw_moment_coefficient`` (case, angle): the
  nondimensional static moments of Figure 34.
"""

from __future__ import annotations

import math

import numpy as np

from . import current as cur
from . import stability as stab
from .archive import Variable
from .body import Case
from .units import ANGLE, DEG, FORCE, FT, KNOT, LBF, SPEED

ANGLES = np.linspace(-90.0, 90.0, 181) * DEG


def _crit(v: float | None) -> float:
    return 0.0 if v is None else float(v)


def current_unit(case: Case, a) -> dict[str, np.ndarray]:
    """Arrays of one case (leading axis of length 1)."""
    speeds = np.asarray(a.speeds, float)
    nb = np.asarray(a.net_buoyancy, float)
    v = stab.vertical_stability(case, math.inf)
    h = stab.horizontal_stability(case, math.inf)
    pos_p = [e for e in v.equilibria if e.angle > 0]
    pos_h = [e for e in h.equilibria if e.angle > 0]
    heading = cur.stable_heading(case)
    peq = np.array([max([0.0] + [float(x) for x in cur.pitch_equilibria(case, float(u)) if x > 0]) for u in speeds])
    cs = cur.cable_state(case, speeds[:, None], heading=heading if math.isfinite(heading) else 0.0,
                         net_buoyancy=nb[None, :])
    with np.errstate(divide="ignore", invalid="ignore"):
        pm = np.array([cur.pitch_moment_coefficient(case, ANGLES, float(u)) if u > 0 else np.full(ANGLES.shape, np.nan)
                       for u in speeds])
    out = {
        "critical_speed_vertical": _crit(v.critical_speed),
        "critical_speed_vertical_simplified": _crit(v.critical_speed_simplified),
        "critical_speed_horizontal": _crit(h.critical_speed),
        "bifurcation_speed": float(cur.bifurcation_speed(case)),
        "pitch_equilibrium_infinite_speed": pos_p[0].angle if pos_p else math.nan,
        "nonzero_pitch_stable": bool(pos_p and pos_p[0].stable),
        "stable_heading": float(heading),
        "nonzero_heading_stable": bool(pos_h and pos_h[0].stable),
        "pitch_equilibrium": peq,
        "cable_deflection": np.asarray(cs.deflection, float),
        "cable_tension": np.asarray(cs.tension, float),
        "pitch_moment_coefficient": pm,
        "pitch_moment_coefficient_infinite": np.asarray(cur.pitch_moment_coefficient(case, ANGLES, math.inf), float),
        "yaw_moment_coefficient": np.asarray(cur.yaw_moment_coefficient(case, ANGLES), float),
    }
    return {k: np.asarray(x)[None] for k, x in out.items()}


_SCALARS = {
    "critical_speed_vertical": ("m/s", "largest speed with stable zero pitch, quartic C3-C4 (0: never, inf: always)"),
    "critical_speed_vertical_simplified": ("m/s", "same by the simplified criterion, Eq. 16"),
    "critical_speed_horizontal": ("m/s", "largest speed with stable zero heading, C12-C13 (0: never, inf: always)"),
    "bifurcation_speed": ("m/s", "speed above which non-zero pitch equilibria exist"),
    "pitch_equilibrium_infinite_speed": ("rad", "positive non-zero pitch equilibrium at infinite speed, Eq. 15a"),
    "nonzero_pitch_stable": ("1", "that pitch equilibrium is stable"),
    "stable_heading": ("rad", "positive non-zero heading equilibrium, Eq. 15b"),
    "nonzero_heading_stable": ("1", "that heading equilibrium is stable"),
}


def current_dataset(study, a, d, coords, dv, cv):
    """Coordinates and variables of the ``current`` group (see the module docstring)."""
    coords = dict(coords)
    dv = dict(dv)
    coords["speed"] = Variable(np.asarray(a.speeds), ("speed",), "m/s", "current speed")
    coords["net_buoyancy"] = Variable(np.asarray(a.net_buoyancy), ("net_buoyancy",), "N", "B - W")
    coords["angle"] = Variable(ANGLES, ("angle",), "rad", "angle of attack or heading relative to the current")
    for k, (u, ln) in _SCALARS.items():
        dv[k] = cv(d[k], (), u, ln)
    dv["pitch_equilibrium"] = cv(d["pitch_equilibrium"], ("speed",), "rad", "largest pitch equilibrium")
    dv["cable_deflection"] = cv(d["cable_deflection"], ("speed", "net_buoyancy"), "rad",
                                "static cable deflection from the vertical at the stable heading, Figure 35")
    dv["cable_tension"] = cv(d["cable_tension"], ("speed", "net_buoyancy"), "N", "static cable tension, Figure 36")
    dv["pitch_moment_coefficient"] = cv(d["pitch_moment_coefficient"], ("speed", "angle"), "1",
                                        "nondimensional total static pitch moment, Eq. 15a, Figure 34")
    dv["pitch_moment_coefficient_infinite"] = cv(d["pitch_moment_coefficient_infinite"], ("angle",), "1",
                                                 "the same at infinite speed")
    dv["yaw_moment_coefficient"] = cv(d["yaw_moment_coefficient"], ("angle",), "1",
                                      "nondimensional static yaw moment, Eq. 15b, Figure 34")
    return coords, dv


def current_rows(result, Row) -> list:
    """Summary rows of the report's current numbers (study ``fig34_current`` of :mod:`reproduce`)."""
    from .reproduce import nearest_index

    ds = result.analyses["current"]
    hb = ds["cable_length"].data  # a coordinate (grid study) or an auxiliary coordinate (zip)

    def at(name: str, cable_ft: float) -> float:
        return float(ds.data_vars[name].data[nearest_index(hb, cable_ft * FT)])

    rows = [
        Row("critical speed, zero pitch (Eq. 16), h_B inf", "p. current; Concl. 1", 2.4 * KNOT,
            at("critical_speed_vertical_simplified", math.inf), SPEED),
        Row("critical speed, zero pitch (quartic C3-C4), h_B 20 ft", "p. current; Concl. 1", 2.4 * KNOT,
            at("critical_speed_vertical", 20.0), SPEED),
        Row("critical speed, zero heading, h_B 20 ft", "p. current (C-13)", 1.75 * KNOT,
            at("critical_speed_horizontal", 20.0), SPEED),
        Row("critical speed, zero heading, h_B 50 ft", "p. current (C-13)", 1.10 * KNOT,
            at("critical_speed_horizontal", 50.0), SPEED),
        Row("critical speed, zero heading, h_B inf (0: never stable)", "p. current", 0.0,
            at("critical_speed_horizontal", math.inf), SPEED, "=",
            note="'unstable at all current speeds'"),
        Row("non-zero pitch equilibria appear above", "Fig. 34 text", 2.0 * KNOT,
            at("bifurcation_speed", math.inf), SPEED, note="'approximately two knots'"),
        Row("pitch equilibrium at infinite speed", "Fig. 34 text; Concl. 1", 23 * DEG,
            at("pitch_equilibrium_infinite_speed", math.inf), ANGLE),
        Row("stable heading relative to the current", "Fig. 34 text; Concl. 1", 23 * DEG,
            at("stable_heading", 20.0), ANGLE),
    ]
    sp = ds.coords["speed"].data
    nb = ds.coords["net_buoyancy"].data
    j = nearest_index(nb, 60 * LBF)
    defl = ds.data_vars["cable_deflection"].data
    ten = ds.data_vars["cable_tension"].data
    i20 = nearest_index(hb, 20 * FT)
    k1 = nearest_index(sp, 1.0 * KNOT)
    rows.append(Row("cable deflection at 1 kn, T_s 60 lbf", "Concl. 1", 10 * DEG, float(defl[i20, k1, j]), ANGLE, "<"))
    rows.append(Row("cable deflection at 1 kn, T_s 60 lbf", "p. current, Figs. 35-36 text", 20 * DEG,
                    float(defl[i20, k1, j]), ANGLE, "<"))
    rows.append(Row("static cable tension at 1 kn, T_s 60 lbf", "Concl. 1", 60 * LBF, float(ten[i20, k1, j]),
                    FORCE, note="'not significantly changed from the net buoyancy'"))
    return rows


__all__ = ["current_unit", "current_dataset", "current_rows", "ANGLES"]
