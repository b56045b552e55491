"""Steady-current subcommands: ``stability`` and ``current``.

``moored-body stability [--speed U]``: critical current speeds of the zero-angle equilibria and
the stability of every static equilibrium at ``U`` (default infinite speed), vertical and
horizontal plane (Appendix C).  ``moored-body current --speed U [U ...]``: stable pitch and
heading, cable deflection and static tension against speed, and the wave-current regime
(from a regular wave, ``--wave-amplitude A --omega w``, or a Pierson-Moskowitz sea, ``--hs H``).
Speeds are m/s, or knots with ``--units us``; ``--json`` is always SI.
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..current import stability as st
from ..current.regimes import (
    REGIMES,
    RegimeThresholds,
    classify_regime,
    oscillation_velocity,
    oscillation_velocity_irregular,
)
from ..current.statics import bifurcation_speed
from ..frequency.rao import CDA_A
from ..model.units import ANGLE, FORCE, LENGTH, SPEED
from .common import (
    CliError,
    add_case_options,
    case_from_args,
    describe_case,
    emit_json,
    nonnegative_option,
    parse_float,
    positive_option,
    require_current_coefficients,
    table,
)

_SOURCE_HELP = ("mass properties in the stability equations: 'table' (Table 5's m', I', x'_G, the report's set) or "
                "'case' (the case's own)")


def _speed_si(args, value: float, option: str, allow_inf: bool) -> float:
    unit = SPEED.unit(args.units)
    if math.isnan(value) or value < 0 or (math.isinf(value) and not allow_inf) or (value == 0 and allow_inf):
        allowed = "(0, inf]" if allow_inf else "[0, inf)"
        raise CliError(f"{option}: allowed {allowed} {unit}. Got: {value:g} {unit}")
    return SPEED.to_si(value, args.units)


def _fmt(value, q, system: str, digits: int = 4) -> str:
    if value is None:
        return "none"
    v = float(value)
    if math.isnan(v):
        return "-"
    if math.isinf(v):
        return "inf"
    return f"{q.from_si(v, system):.{digits}g}"


def _critical_text(value, system: str) -> str:
    if value is None:
        return "none (unstable at every speed)"
    if math.isinf(value):
        return "inf (stable at every speed)"
    return f"{_fmt(value, SPEED, system)} {SPEED.unit(system)}"


# -- stability -------------------------------------------------------------------------------
def _plane_json(res: st.PlaneStability, derivative: str) -> dict:
    return {
        "critical_speed": res.critical_speed,
        "equilibria": [{"angle": e.angle, "stable": e.stable} for e in res.equilibria],
        "details": [{"angle": e.angle, "stable": e.stable, "stable_simplified": e.stable_simplified,
                     derivative: e.derivative, "assumption": e.assumption,
                     "max_real_root": float(np.max(e.roots.real)) if e.roots.size else None}
                    for e in res.equilibria],
    }


def _stability(args) -> int:
    case = case_from_args(args)
    require_current_coefficients(args, case)
    speed = math.inf if args.speed is None else _speed_si(args, args.speed, "--speed", allow_inf=True)
    v = st.vertical_stability(case, speed, source=args.mass_properties)
    h = st.horizontal_stability(case, speed, source=args.mass_properties)
    if args.json:
        vert = _plane_json(v, "m_w")
        vert["critical_speed_simplified"] = v.critical_speed_simplified
        payload = {"speed": speed, "mass_properties": args.mass_properties, "vertical": vert,
                   "horizontal": _plane_json(h, "n_v")}
        plane_units = {"critical_speed": "m/s", "equilibria": {"angle": "rad"},
                       "details": {"angle": "rad", "m_w": "1", "n_v": "1", "max_real_root": "1 (sigma' = L s / U)"}}
        units = {"speed": "m/s", "vertical": {**plane_units, "critical_speed_simplified": "m/s"},
                 "horizontal": plane_units}
        emit_json(payload, units, case)
        return 0
    s = args.units
    su, au = SPEED.unit(s), ANGLE.unit(s)
    print(f"Case: {describe_case(case, s)}")
    print(f"Stability in a steady current (Appendix C, Table 5 derivatives, {args.mass_properties} mass properties)")
    print(f"Vertical plane, zero pitch stable below: {_critical_text(v.critical_speed, s)} (quartic C3-C4); "
          f"{_critical_text(v.critical_speed_simplified, s)} (simplified, Eq. 16)")
    print(f"Horizontal plane, zero heading stable below: {_critical_text(h.critical_speed, s)} (C12-C13)")
    print(f"Equilibria at {_fmt(speed, SPEED, s)} {su}:")
    for name, res in (("pitch", v), ("heading", h)):
        for e in res.equilibria:
            extra = ("" if e.stable_simplified is None
                     else f" (Eq. 16: {'stable' if e.stable_simplified else 'unstable'})")
            print(f"  {name} {_fmt(e.angle, ANGLE, s)} {au}: {'stable' if e.stable else 'unstable'}{extra}")
    notes = {e.assumption for res in (v, h) for e in res.equilibria if e.assumption}
    for n in sorted(notes):
        print(f"  note: {n}")
    return 0


# -- current ---------------------------------------------------------------------------------
def _velocity_amplitude(args, case) -> tuple[float, str, dict]:
    """Oscillation velocity amplitude (m/s) for the regime, how it was obtained, extra JSON fields."""
    s = args.units
    given = [o for o, v in (("--oscillation-velocity", args.oscillation_velocity),
                            ("--wave-amplitude", args.wave_amplitude), ("--hs", args.hs)) if v is not None]
    if len(given) > 1:
        raise CliError(f"{given[0]}: allowed without {' or '.join(given[1:])}. Got: {' and '.join(given)}")
    cda = None
    if args.cda is not None:
        cda = nonnegative_option(args, "cda", args.cda, LENGTH)
        if args.wave_amplitude is None and args.hs is None:
            raise CliError("--cda: allowed only with --wave-amplitude or --hs. Got: --cda alone")
    if args.oscillation_velocity is not None:
        return _speed_si(args, args.oscillation_velocity, "--oscillation-velocity", allow_inf=False), "given", {}
    if args.hs is not None:
        h = args.hs
        hs = positive_option(args, "hs", h, LENGTH)
        if args.damping == "stochastic" and cda is not None:
            raise CliError(f"--cda: allowed only with --damping equivalent (stochastic damping uses the body's "
                           f"C_D). Got: {args.cda:g} {LENGTH.unit(s)} with --damping stochastic")
        vel = oscillation_velocity_irregular(case, [hs], cda=cda, damping=args.damping)
        cda_used = CDA_A if cda is None else cda
        how = (f"significant velocities 2 sqrt(m2), P-M sea h_1/3 {h:g} {LENGTH.unit(s)}, "
               + ("stochastic damping" if args.damping == "stochastic"
                  else f"C_D A {LENGTH.from_si(cda_used, s):g} {LENGTH.unit(s)}"))
        extra = {"hs": hs, "damping": args.damping, "cda": None if args.damping == "stochastic" else cda_used,
                 "velocity_by_mode": {m: float(vel[m][0]) for m in ("surge", "sway", "pitch", "yaw")},
                 "converged": bool(vel["converged"][0])}
        return float(vel["max"][0]), how, extra
    if args.damping != "equivalent":
        raise CliError(f"--damping: allowed {args.damping} only with --hs. Got: --damping {args.damping} without --hs")
    if args.wave_amplitude is None:
        return 0.0, "no waves", {}
    a = args.wave_amplitude
    amplitude = nonnegative_option(args, "wave-amplitude", a, LENGTH)
    w = args.omega
    if w is None or math.isnan(w) or not (0 < w < math.inf):
        got = "missing" if w is None else f"{w:g} rad/s"
        raise CliError(f"--omega: allowed (0, inf) rad/s with --wave-amplitude. Got: {got}")
    vel = oscillation_velocity(case, omega=[w], amplitude=amplitude, cda=cda)
    return float(vel["max"][0]), f"zero-current RAOs at omega {w:g} rad/s, A {a:g} {LENGTH.unit(s)}", {}


def _tension_cases(args, base):
    """The cases of ``--tensions`` (one per static tension ``B - W``), or ``[base]`` without it."""
    if args.tensions is None:
        return [base]
    s = args.units
    if args.tension is not None:
        raise CliError(f"--tensions: allowed without --tension. Got: --tension {args.tension:g} {FORCE.unit(s)} "
                       "and --tensions")
    cases = []
    for t in args.tensions:
        positive_option(args, "tensions", t, FORCE)
        one = argparse.Namespace(**{**vars(args), "tension": t})
        try:
            cases.append(case_from_args(one))
        except CliError as exc:  # the body's own upper bound (the buoyancy), restated for --tensions
            raise CliError(str(exc).replace("--tension:", "--tensions:", 1)) from None
    return cases


def _one_tension(args, case, speeds) -> dict:
    """Attitude, cable and regime of one case over the speeds (SI)."""
    vel, how, extra = _velocity_amplitude(args, case)
    att = st.steady_attitude(case, speeds, source=args.mass_properties)
    regime = classify_regime(speeds, vel, RegimeThresholds())
    return {"speed": speeds, "equilibrium_pitch": att.equilibrium_pitch,
            "equilibrium_heading": att.equilibrium_heading, "zero_heading_stable": att.zero_heading_stable,
            "cable_deflection": att.cable_deflection, "static_tension": att.static_tension,
            "lateral_force": att.lateral_force, "bifurcation_speed": bifurcation_speed(case),
            "regime": {"oscillation_velocity": vel, "source": how, "condition": regime,
                       "description": [REGIMES[int(c)][0] for c in regime],
                       "formulation": [REGIMES[int(c)][1] for c in regime], **extra},
            "mass_properties": args.mass_properties}


_PER_SPEED = ("equilibrium_pitch", "equilibrium_heading", "zero_heading_stable", "cable_deflection",
              "static_tension", "lateral_force")


def _stack(results: list[dict], cases) -> dict:
    """Several tensions: per-speed arrays become (n_tensions, n_speeds), scalars (n_tensions,)."""
    first = results[0]
    out = {"tension": np.array([c.body.static_tension for c in cases]), "speed": first["speed"]}
    out |= {k: np.stack([r[k] for r in results]) for k in _PER_SPEED}
    out["bifurcation_speed"] = np.array([r["bifurcation_speed"] for r in results])
    reg = dict(first["regime"])
    for k in ("oscillation_velocity", "condition", "converged"):
        if k in reg:
            reg[k] = np.array([r["regime"][k] for r in results])
    for k in ("description", "formulation"):
        reg[k] = [r["regime"][k] for r in results]
    if "velocity_by_mode" in reg:
        reg["velocity_by_mode"] = {m: np.array([r["regime"]["velocity_by_mode"][m] for r in results])
                                   for m in reg["velocity_by_mode"]}
    out["regime"] = reg
    out["mass_properties"] = first["mass_properties"]
    return out


def _print_block(res: dict, s: str) -> None:
    su, au, fu = SPEED.unit(s), ANGLE.unit(s), FORCE.unit(s)
    print(f"Non-zero pitch equilibria exist above {_fmt(res['bifurcation_speed'], SPEED, s)} {su} (Eq. 15a)")
    head = ["speed " + su, "pitch " + au, "heading " + au, "0-heading", "cable defl. " + au, "tension " + fu,
            "regime"]
    reg = res["regime"]
    rows = [[_fmt(u, SPEED, s), _fmt(p, ANGLE, s), _fmt(h, ANGLE, s),
             "-" if u == 0 else ("stable" if z else "unstable"),
             _fmt(d, ANGLE, s), _fmt(t, FORCE, s), str(int(c))]
            for u, p, h, z, d, t, c in zip(res["speed"], res["equilibrium_pitch"], res["equilibrium_heading"],
                                           res["zero_heading_stable"], res["cable_deflection"],
                                           res["static_tension"], reg["condition"])]
    print(table(head, rows))
    print(f"Oscillation velocity {_fmt(reg['oscillation_velocity'], SPEED, s)} {su} ({reg['source']})")
    if reg.get("converged") is False:
        print("  warning: the damping fixed point was not reached for this sea state; the velocity is not final")


def _current(args) -> int:
    base = case_from_args(args)
    require_current_coefficients(args, base)
    cases = _tension_cases(args, base)
    speeds = np.array([_speed_si(args, u, "--speed", allow_inf=False) for u in args.speed])
    results = [_one_tension(args, c, speeds) for c in cases]
    if args.json:
        units = {"speed": "m/s", "equilibrium_pitch": "rad", "equilibrium_heading": "rad", "zero_heading_stable": "1",
                 "cable_deflection": "rad", "static_tension": "N", "lateral_force": "N", "bifurcation_speed": "m/s",
                 "regime": {"oscillation_velocity": "m/s", "condition": "1"}}
        if "hs" in results[0]["regime"]:
            units["regime"].update({"hs": "m", "cda": "m", "converged": "1",
                                    "velocity_by_mode": dict.fromkeys(("surge", "sway", "pitch", "yaw"), "m/s")})
        if len(cases) == 1:
            payload = results[0]
        else:  # the Figures 35-36 families; the echoed case is the first tension's
            payload = _stack(results, cases)
            units = {"tension": "N", **units}
        emit_json(payload, units, cases[0])
        return 0
    s = args.units
    print(f"Case: {describe_case(cases[0], s)}")
    for c, res in zip(cases, results):
        if len(cases) > 1:
            print(f"\nStatic tension T_s = B - W = {_fmt(c.body.static_tension, FORCE, s)} {FORCE.unit(s)}:")
        _print_block(res, s)
    print("Angles are +- (mirror-image equilibria are equally stable). Regimes:")
    for c in sorted({int(c) for res in results for c in res["regime"]["condition"]}):
        print(f"  {c}: {REGIMES[c][0]}. Valid: {REGIMES[c][1]}")
    return 0


def register(subparsers) -> None:
    p = subparsers.add_parser("stability", help="critical current speeds and stability of the equilibria (App. C)",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--speed", type=parse_float, default=None,
                   help="current speed for the equilibria [m/s | knot] (default inf, the report's infinite speed)")
    p.add_argument("--mass-properties", choices=("table", "case"), default="table", help=_SOURCE_HELP)
    add_case_options(p)
    p.set_defaults(func=_stability)

    p = subparsers.add_parser("current", help="stable attitude, cable deflection and tension against current speed",
                              description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--speed", type=parse_float, nargs="+", required=True, metavar="U",
                   help="current speed(s) [m/s | knot], >= 0")
    p.add_argument("--wave-amplitude", type=parse_float, default=None,
                   help="regular-wave amplitude A for the regime [m | ft] (with --omega)")
    p.add_argument("--omega", type=parse_float, default=None, help="wave frequency for the regime [rad/s]")
    p.add_argument("--oscillation-velocity", type=parse_float, default=None,
                   help="oscillation velocity amplitude for the regime [m/s | knot], instead of a wave")
    p.add_argument("--hs", type=parse_float, default=None,
                   help="significant wave height h_1/3 of a P-M sea for the regime [m | ft]: significant "
                        "velocities 2 sqrt(m2), the largest of xi_1dot, xi_2dot, L/2 xi_5dot, L/2 xi_6dot")
    p.add_argument("--cda", type=parse_float, default=None,
                   help="damping factor C_D A for --hs or --wave-amplitude [m | ft] (defaults: 1 ft for --hs, "
                        "C_D times A for --wave-amplitude)")
    p.add_argument("--damping", choices=("equivalent", "stochastic"), default="equivalent",
                   help="damping in the sea for --hs: the report's fixed C_D A, or the stochastic linearisation")
    p.add_argument("--tensions", type=parse_float, nargs="+", default=None, metavar="T",
                   help="several static tensions T_s = B - W [N | lbf] (the Figures 35-36 families; instead of "
                        "--tension): JSON per-speed arrays become (n_tensions, n_speeds) with a 'tension' axis")
    p.add_argument("--mass-properties", choices=("table", "case"), default="table", help=_SOURCE_HELP)
    add_case_options(p)
    p.set_defaults(func=_current)
