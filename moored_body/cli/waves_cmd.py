"""Frequency-domain subcommands: natural-frequencies, rao, seaway, spectrum, coefficients."""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..frequency.current_rao import rao_in_current
from ..frequency.rao import CDA_A, MODES, natural_frequencies, rao
from ..frequency.seaway import CDA_ENVELOPE, OMEGA_BAND, significant
from ..model.hydrodynamics import DOF, coefficients, excitation
from ..model.spectra import PiersonMoskowitz, Tabulated, spectral_moment
from ..model.units import ANGLE, ANGLE_PER_LENGTH, FORCE, FORCE_PER_LENGTH, FREQUENCY, FT, LENGTH, SPEED, G
from ..model.waves import omega_from_wavelength, pm_characteristics
from .common import (
    CliError,
    add_case_options,
    add_sea_options,
    add_units_option,
    case_from_args,
    emit_json,
    nonnegative_option,
    parse_float,
    positive_option,
    sea_from_args,
    table,
)

#: per-unit-amplitude quantities of each mode: (quantity for display, SI unit of |xi|/A)
_RAO_Q = {"surge": (LENGTH, "m/m"), "sway": (LENGTH, "m/m"), "pitch": (ANGLE_PER_LENGTH, "rad/m"),
          "yaw": (ANGLE_PER_LENGTH, "rad/m"), "tension": (FORCE_PER_LENGTH, "N/m")}
#: quantity of each mode's amplitude (its ``si`` attribute is the JSON unit)
_SIG_Q = {"surge": LENGTH, "sway": LENGTH, "pitch": ANGLE, "yaw": ANGLE, "tension": FORCE}
#: the rao command's default wavelength range, ft
_WAVELENGTHS_FT = (200.0, 2000.0)


def _positive(args, name: str, value: float, unit_q) -> float:
    return positive_option(args, name, value, unit_q)


def _cda(args) -> float:
    return CDA_A if args.cda is None else nonnegative_option(args, "cda", args.cda, LENGTH)


# -- natural-frequencies ----------------------------------------------------------------
def _natural(args) -> int:
    case = case_from_args(args)
    nf = natural_frequencies(case)
    payload = {"pitch": nf.pitch[0], "surge": nf.surge[0], "sway_yaw": nf.sway_yaw[0], "coupled": nf.coupled[0]}
    if args.json:
        emit_json(payload, {k: "rad/s" for k in payload}, case)
        return 0
    print("Natural frequencies (rad/s): the report's uncoupled formulas (Table 2) and the coupled eigenfrequencies")
    print(table(["mode", "report formula", "coupled"],
                 [["pitch", float(nf.pitch[0]), float(nf.coupled[0, 1])],
                  ["surge", float(nf.surge[0]), float(nf.coupled[0, 0])],
                  ["sway-yaw", float(nf.sway_yaw[0]), float(nf.coupled[0, 3])]]))
    return 0


# -- rao ---------------------------------------------------------------------------------
def _rao(args) -> int:
    case = case_from_args(args)
    cda = _cda(args)
    if args.omega:
        omega = np.array([_positive(args, "omega", w, FREQUENCY) for w in args.omega])
        r = rao(case, omega=omega, cda=cda)
    else:
        lam_min, lam_max = (LENGTH.from_si(v * FT, args.units) if given is None else given
                            for v, given in zip(_WAVELENGTHS_FT, (args.wavelength_min, args.wavelength_max)))
        lo = _positive(args, "wavelength-min", lam_min, LENGTH)
        hi = _positive(args, "wavelength-max", lam_max, LENGTH)
        if hi <= lo:
            raise CliError(f"--wavelength-max: allowed > --wavelength-min ({lam_min:g}). "
                           f"Got: {lam_max:g} {LENGTH.unit(args.units)}")
        if not (2 <= args.points <= 100_000):
            raise CliError(f"--points: allowed [2, 100000]. Got: {args.points}")
        r = rao(case, wavelength=np.linspace(lo, hi, args.points), cda=cda)
    amps = r.amplitudes()
    if args.current_speed is not None:
        return _rao_current(args, case, r, cda)
    if args.current_direction is not None:
        raise CliError(f"--current-direction: allowed only with --current-speed. Got: {args.current_direction:g} "
                       f"{ANGLE.unit(args.units)}")
    if args.json:
        payload = {"wavelength": r.wavelength[0], "omega": r.omega[0]}
        payload |= {m: amps[m][0] for m in MODES}
        payload["phase"] = {m: np.angle(getattr(r, m)[0]) for m in MODES}
        payload["converged"] = r.converged[0]
        payload["flags"] = {k: v[0] for k, v in r.flags.items()}
        payload["cda"] = float(r.cda[0])
        payload["wave_amplitude"] = float(r.amplitude[0])
        payload["tension_limit_amplitude"] = r.tension_limit_amplitude[0]
        units = {"wavelength": "m", "omega": "rad/s", **{m: _RAO_Q[m][1] for m in MODES},
                 "phase": {m: "rad" for m in MODES}, "converged": "1", "flags": {k: "1" for k in r.flags},
                 "cda": "m", "wave_amplitude": "m", "tension_limit_amplitude": "m"}
        emit_json(payload, units, case)
        return 0
    s = args.units
    heads = [f"wavelength [{LENGTH.unit(s)}]", "omega [rad/s]"] + [
        f"{m} [{_RAO_Q[m][0].unit(s)}]" for m in MODES] + ["flags"]
    rows = []
    for j in range(r.omega.shape[1]):
        fl = "".join(c for c, k in zip("TAX", ("tension_limit", "angle_limit", "excursion_limit")) if r.flags[k][0, j])
        fl += "" if r.converged[0, j] else "!"
        rows.append([float(LENGTH.from_si(r.wavelength[0, j], s)), float(r.omega[0, j])]
                    + [float(_RAO_Q[m][0].from_si(amps[m][0, j], s)) for m in MODES] + [fl or "-"])
    print(f"Response amplitude operators per unit wave amplitude, C_D A = {LENGTH.from_si(cda, s):g} {LENGTH.unit(s)}")
    print(table(heads, rows))
    print("flags at A = C_D A / C_D: T tension limit (Eq. 11), A angle > 30 deg, X excursion > cable/2, "
          "! not converged")
    return 0


def _rao_current(args, case, r, cda) -> int:
    """The zero-current RAOs beside the current-linearised ones (``frequency.current_rao``) and their ratio:
    where the report's zero-current RAOs go wrong in a current."""
    s = args.units
    u = nonnegative_option(args, "current-speed", args.current_speed, SPEED)
    d = 0.0 if args.current_direction is None else ANGLE.to_si(args.current_direction, s)
    amp = cda / case.body.drag_coefficient  # the wave amplitude of the report's C_D A
    if not amp > 0:
        raise CliError(f"--cda: allowed (0, inf) {LENGTH.unit(s)} with --current-speed (it sets the wave amplitude "
                       f"C_D A / C_D). Got: {LENGTH.from_si(cda, s):g} {LENGTH.unit(s)}")
    c = rao_in_current(case, r.omega[0], amplitude=amp, current_speed=u, current_direction=d)
    zero = r.amplitudes()
    cur = {m: np.abs(getattr(c, m)) for m in MODES}
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = {m: np.where(cur[m] > 0, zero[m][0] / cur[m], np.nan) for m in MODES}
    if args.json:
        payload = {"omega": r.omega[0], "wavelength": r.wavelength[0], "wave_amplitude": amp, "current_speed": u,
                   "current_direction": d, "zero_current": {m: zero[m][0] for m in MODES},
                   "in_current": {m: cur[m] for m in MODES}, "ratio_zero_to_current": ratio,
                   "mean_offset": {"surge": c.mean_offset[:, 0], "sway": c.mean_offset[:, 1],
                                   "pitch": c.mean_offset[:, 2]},
                   "mean_tension": c.mean_tension, "converged": c.converged}
        units = {"omega": "rad/s", "wavelength": "m", "wave_amplitude": "m", "current_speed": "m/s",
                 "current_direction": "rad", "zero_current": {m: _RAO_Q[m][1] for m in MODES},
                 "in_current": {m: _RAO_Q[m][1] for m in MODES}, "ratio_zero_to_current": {m: "1" for m in MODES},
                 "mean_offset": {"surge": "m", "sway": "m", "pitch": "rad"}, "mean_tension": "N", "converged": "1"}
        emit_json(payload, units, case)
        return 0
    print(f"RAOs at zero current (the report's) and in a {SPEED.from_si(u, s):g} {SPEED.unit(s)} current towards "
          f"{ANGLE.from_si(d, s):g} {ANGLE.unit(s)}, strip drag linearised about it; wave amplitude "
          f"{LENGTH.from_si(amp, s):g} {LENGTH.unit(s)}; ratio = zero-current / in current")
    heads = ["omega [rad/s]"] + [f"{m} 0 / U / ratio [{_RAO_Q[m][0].unit(s)}]" for m in MODES]
    rows = []
    for j, w in enumerate(r.omega[0]):
        rows.append([float(w)] + [f"{_RAO_Q[m][0].from_si(zero[m][0, j], s):.4g} / "
                                  f"{_RAO_Q[m][0].from_si(cur[m][j], s):.4g} / {ratio[m][j]:.3g}" for m in MODES])
    print(table(heads, rows))
    print("model: docs/theory.md#waves-and-current (strip drag only; Table 4/5 lift terms not included)")
    return 0


# -- seaway --------------------------------------------------------------------------------
def _seaway(args) -> int:
    case = case_from_args(args)
    hs = np.array([_positive(args, "hs", h, LENGTH) for h in args.hs])
    if not (args.duration > 0 and math.isfinite(args.duration)):
        raise CliError(f"--duration: allowed (0, inf) h. Got: {args.duration:g} h")
    if args.omega_max <= args.omega_min or args.omega_min <= 0:
        raise CliError("--omega-min/--omega-max: allowed 0 < min < max rad/s. "
                       f"Got: {args.omega_min:g}, {args.omega_max:g}")
    omega = np.linspace(args.omega_min, args.omega_max, args.points)
    spectrum, spreading = sea_from_args(args)
    kw = dict(omega=omega, duration=args.duration * 3600.0)
    if not isinstance(spectrum, PiersonMoskowitz) or not spreading.long_crested:
        kw |= dict(spectrum=spectrum, spreading=spreading)
    if args.damping == "stochastic":
        sw = significant(case, hs, damping="stochastic", **kw)
    else:
        sw = significant(case, hs, cda=_cda(args), **kw)
    payload = {"hs": hs, "damping": args.damping,
               "cda": None if args.damping == "stochastic" else float(sw.cda[0])}
    payload |= {m: sw.significant[m][0, 0] for m in MODES}
    payload["most_probable_max"] = {m: sw.most_probable_max[m][0, 0] for m in MODES}
    payload["zero_crossing_period"] = {m: sw.zero_crossing_period[m][0, 0] for m in MODES}
    payload["slack_events_per_hour"] = sw.slack_rate[0, 0]
    payload["flags"] = {k: v[0, 0] for k, v in sw.flags.items()}
    payload["converged"] = sw.converged[0, 0]
    payload["duration"] = sw.duration
    if "spectrum" in kw:
        payload["sea"] = {"spectrum": spectrum.kind, "spreading": spreading.kind,
                          "directions": int(spreading.directions()[0].size)}
    if args.envelope:
        env = significant(case, hs, cda=np.array(CDA_ENVELOPE), **kw)
        payload["envelope"] = {"cda": np.array(CDA_ENVELOPE)} | {
            m: {"min": env.envelope(m)[0][0], "max": env.envelope(m)[1][0]} for m in MODES}
    if args.json:
        units = {"hs": "m", "damping": "1", "cda": "m", **{m: _SIG_Q[m].si for m in MODES},
                 "most_probable_max": {m: _SIG_Q[m].si for m in MODES},
                 "zero_crossing_period": {m: "s" for m in MODES}, "slack_events_per_hour": "1/h",
                 "flags": {k: "1" for k in sw.flags}, "converged": "1", "duration": "s"}
        if "sea" in payload:
            units["sea"] = {"spectrum": "1", "spreading": "1", "directions": "1"}
        if args.envelope:
            units["envelope"] = {"cda": "m"} | {m: {"min": _SIG_Q[m].si, "max": _SIG_Q[m].si} for m in MODES}
        emit_json(payload, units, case)
        return 0
    s = args.units
    damp = "stochastic linearisation" if args.damping == "stochastic" else \
        f"C_D A = {LENGTH.from_si(sw.cda[0], s):g} {LENGTH.unit(s)}"
    sea = "Pierson-Moskowitz seas (Eq. 13)" if "spectrum" not in kw else \
        f"{spectrum.kind} seas, spreading {spreading.kind} ({spreading.directions()[0].size} directions)"
    print(f"Significant amplitudes (Eq. 12) in {sea}, {damp}; maxima in {args.duration:g} h")
    heads = [f"h1/3 [{LENGTH.unit(s)}]"] + [f"{m} [{_SIG_Q[m].unit(s)}]" for m in MODES] + \
        [f"T3 max [{FORCE.unit(s)}]", "slack/h", "flags"]
    rows = []
    for j, h in enumerate(hs):
        fl = "".join(c for c, k in zip("TAX", ("tension_limit", "angle_limit", "excursion_limit"))
                     if sw.flags[k][0, 0, j])
        rows.append([float(LENGTH.from_si(h, s))] + [float(_SIG_Q[m].from_si(sw.significant[m][0, 0, j], s))
                                                      for m in MODES]
                    + [float(FORCE.from_si(sw.most_probable_max["tension"][0, 0, j], s)),
                       float(sw.slack_rate[0, 0, j]), fl or "-"])
    print(table(heads, rows))
    if args.envelope:
        print(f"C_D A envelope {CDA_ENVELOPE[0] / FT:g}..{CDA_ENVELOPE[1] / FT:g} ft:")
        print(table(heads[:6], [[float(LENGTH.from_si(h, s))] + [
            f"{_SIG_Q[m].from_si(payload['envelope'][m]['min'][j], s):.4g}-"
            f"{_SIG_Q[m].from_si(payload['envelope'][m]['max'][j], s):.4g}" for m in MODES]
            for j, h in enumerate(hs)]))
    print("flags: T significant tension >= static (Eq. 11), A angle > 30 deg, X excursion > cable/2")
    return 0


# -- spectrum ------------------------------------------------------------------------------
def _characteristics(spectrum, hs: float) -> dict:
    """Table 3's characteristics: closed forms for Eq. (13) (``pm_characteristics``), numerical otherwise
    (the peak of the density, ``2 pi sqrt(m0/m2)``, the 3 %/95 % co-cumulative range, ``(2/3) g Tz^2/(2 pi)``)."""
    if isinstance(spectrum, PiersonMoskowitz):
        c = pm_characteristics(hs)
        return {k: (float(v) if np.ndim(v) == 0 else v) for k, v in c.items()}
    wp = float(np.max(spectrum.omega)) if isinstance(spectrum, Tabulated) else 25 * spectrum.peak_frequency()
    w = np.linspace(0.0, wp, 200001)
    sd = spectrum.density(w, hs)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (sd[1:] + sd[:-1]) * np.diff(w))])
    cum /= cum[-1]
    w_lo, w_hi = np.interp([0.05, 0.97], cum, w)
    m0, m2 = (float(spectral_moment(spectrum, n, hs)[0]) for n in (0, 2))
    t_z = 2 * np.pi * np.sqrt(m0 / m2)
    return {"peak_period": float(2 * np.pi / w[int(np.argmax(sd))]), "average_period": t_z,
            "significant_period_range": np.array([2 * np.pi / w_hi, 2 * np.pi / w_lo]),
            "average_wavelength": float((2.0 / 3.0) * G * t_z**2 / (2 * np.pi))}


def _spectrum(args) -> int:
    spectrum, _spreading = sea_from_args(args)
    if args.hs is None:
        if not isinstance(spectrum, Tabulated):
            raise CliError(f"--hs: allowed (0, inf) {LENGTH.unit(args.units)} (required unless --spectrum tabulated). "
                           "Got: none")
        hs = spectrum.hs
    else:
        hs = _positive(args, "hs", args.hs, LENGTH)
    if args.omega_max <= args.omega_min or args.omega_min < 0:
        raise CliError("--omega-min/--omega-max: allowed 0 <= min < max rad/s. "
                       f"Got: {args.omega_min:g}, {args.omega_max:g}")
    if not (2 <= args.points <= 100_000):
        raise CliError(f"--points: allowed [2, 100000]. Got: {args.points}")
    c = _characteristics(spectrum, hs)
    omega = np.linspace(args.omega_min, args.omega_max, args.points)
    dens = spectrum.density(omega, hs)
    moments = {f"m{n}": float(spectral_moment(spectrum, n, hs)[0]) for n in (0, 1, 2)}
    payload = {"hs": hs, "peak_period": float(c["peak_period"]), "average_period": float(c["average_period"]),
               "significant_period_range": c["significant_period_range"],
               "average_wavelength": float(c["average_wavelength"]),
               "spectrum": spectrum.kind, "omega": omega, "density": dens, "moments": moments,
               "hs_from_m0": 4 * np.sqrt(moments["m0"])}
    if args.json:
        emit_json(payload, {"hs": "m", "peak_period": "s", "average_period": "s",
                            "significant_period_range": "s", "average_wavelength": "m", "spectrum": "1",
                            "omega": "rad/s", "density": "m2 s/rad",
                            "moments": {"m0": "m2", "m1": "m2/s", "m2": "m2/s2"}, "hs_from_m0": "m"})
        return 0
    s = args.units
    lo, hi = c["significant_period_range"]
    name = {"pm": "Pierson-Moskowitz spectrum (Eq. 13)", "two-parameter": "two-parameter Pierson-Moskowitz spectrum",
            "jonswap": "JONSWAP spectrum (renormalised to Hs)", "tabulated": "tabulated spectrum"}[spectrum.kind]
    print(f"{name}, h1/3 = {LENGTH.from_si(hs, s):g} {LENGTH.unit(s)} (Table 3 characteristics)")
    print(f"  period of maximum energy   {payload['peak_period']:.3f} s")
    print(f"  average period             {payload['average_period']:.3f} s")
    print(f"  significant range          {lo:.3f} - {hi:.3f} s")
    print(f"  average wavelength         {LENGTH.from_si(payload['average_wavelength'], s):.4g} {LENGTH.unit(s)}")
    print(f"  moments m0 {moments['m0']:.5g} m2, m1 {moments['m1']:.5g} m2/s, m2 {moments['m2']:.5g} m2/s2; "
          f"4 sqrt(m0) = {LENGTH.from_si(payload['hs_from_m0'], s):.5g} {LENGTH.unit(s)}")
    print(table(["omega [rad/s]", "S [m2 s/rad]"], [[float(w), float(d)] for w, d in zip(omega, dens)]))
    return 0


# -- coefficients ----------------------------------------------------------------------------
def _units_matrix(base: str) -> list[list[str]]:
    """Units of a 5x5 matrix in DOF order: translation rows/cols carry m, rotation carry rad."""
    rot = {3, 4}
    out = []
    for i in range(5):
        row = []
        for j in range(5):
            n = (i in rot) + (j in rot)
            row.append({0: base, 1: f"{base} m", 2: f"{base} m2"}[n])
        out.append(row)
    return out


def _coefficients(args) -> int:
    case = case_from_args(args)
    lam = _positive(args, "wavelength", args.wavelength, LENGTH)
    omega = float(omega_from_wavelength(lam, case.mooring.depth))
    c = coefficients(case)
    f = excitation(case, np.array([omega]))[0, 0]
    payload = {
        "dof": list(DOF), "wavelength": lam, "omega": omega,
        "mass": c.mass_matrix()[0], "added_mass": c.added_mass_matrix()[0], "restoring": c.restoring_matrix()[0],
        "excitation": {"re": f.real, "im": f.imag},
        "drag_integrals": {"g22": float(c.g22[0]), "g62": float(c.g62[0]), "g26": float(c.g26[0]),
                           "g35": float(c.g35[0]), "g55": float(c.g55[0])},
    }
    exc_units = ["N/m", "N/m", "N/m", "N m/m", "N m/m"]
    # restoring: translation-translation N/m, translation-rotation N/rad, rotation-rotation N m/rad
    restoring_units = [[{0: "N/m", 1: "N/rad", 2: "N m/rad"}[(i in (3, 4)) + (j in (3, 4))] for j in range(5)]
                       for i in range(5)]
    units = {"dof": "1", "wavelength": "m", "omega": "rad/s", "mass": _units_matrix("kg"),
             "added_mass": _units_matrix("kg"), "restoring": restoring_units,
             "excitation": {"re": exc_units, "im": exc_units},
             "drag_integrals": {"g22": "m2", "g62": "m3", "g26": "m3", "g35": "m3", "g55": "m4"}}
    if args.json:
        emit_json(payload, units, case)
        return 0
    np.set_printoptions(precision=5, suppress=False, linewidth=140)
    print(f"Strip-theory coefficients (SI) at wavelength {args.wavelength:g} {LENGTH.unit(args.units)}, "
          f"omega {omega:.5f} rad/s; DOF order {', '.join(DOF)}")
    print("added mass A_ij (kg, kg m, kg m2):\n", payload["added_mass"])
    print("restoring C_ij (N/m, N/rad, N m/rad):\n", payload["restoring"])
    print("excitation F_0i per unit amplitude (N/m, N m/m):\n", f)
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("natural-frequencies", help="natural frequencies (Table 2 formulas and coupled)")
    add_case_options(p)
    p.set_defaults(func=_natural)

    p = sub.add_parser("rao", help="response amplitude operators in regular waves")
    add_case_options(p)
    p.add_argument("--cda", type=parse_float, help="damping factor C_D A [m | ft] (default 1 ft)")
    p.add_argument("--wavelength-min", type=parse_float, default=None, help="[m | ft] (default 200 ft)")
    p.add_argument("--wavelength-max", type=parse_float, default=None, help="[m | ft] (default 2000 ft)")
    p.add_argument("--points", type=int, default=91, help="wavelength grid points (default 91)")
    p.add_argument("--omega", type=parse_float, nargs="+", help="frequencies [rad/s] instead of wavelengths")
    p.add_argument("--current-speed", type=parse_float,
                   help="[m/s | knot]: also the RAOs with the strip drag linearised about this current, beside the "
                        "zero-current ones (wave amplitude C_D A / C_D)")
    p.add_argument("--current-direction", type=parse_float,
                   help="direction the current flows towards, from the body's x axis [rad | deg] (default 0)")
    p.set_defaults(func=_rao)

    p = sub.add_parser("seaway", help="significant amplitudes, maxima and slack events in irregular seas")
    add_case_options(p)
    p.add_argument("--hs", type=parse_float, nargs="+", required=True, help="significant wave heights [m | ft]")
    p.add_argument("--cda", type=parse_float, help="damping factor C_D A [m | ft] (default 1 ft)")
    p.add_argument("--damping", choices=("equivalent", "stochastic"), default="equivalent",
                   help="fixed C_D A (report) or Gaussian linearisation iterated on the spectrum")
    p.add_argument("--envelope", action="store_true", help="also the report's 0.2..2.0 ft C_D A envelope")
    p.add_argument("--duration", type=parse_float, default=3.0, help="exposure for maxima [h] (default 3)")
    p.add_argument("--omega-min", type=parse_float, default=OMEGA_BAND[0], help="[rad/s] (default 0.25)")
    p.add_argument("--omega-max", type=parse_float, default=OMEGA_BAND[1], help="[rad/s] (default 1.4)")
    p.add_argument("--points", type=int, default=116, help="frequency grid points (default 116)")
    add_sea_options(p)
    p.set_defaults(func=_seaway)

    p = sub.add_parser("spectrum", help="spectrum ordinates, moments and Table 3 characteristics")
    p.add_argument("--hs", type=parse_float, help="significant wave height [m | ft] (default: a tabulated file's)")
    p.add_argument("--omega-min", type=parse_float, default=0.2, help="ordinates from [rad/s] (default 0.2)")
    p.add_argument("--omega-max", type=parse_float, default=2.0, help="ordinates to [rad/s] (default 2.0)")
    p.add_argument("--points", type=int, default=37, help="ordinates (default 37)")
    add_units_option(p)
    add_sea_options(p)
    p.set_defaults(func=_spectrum)

    p = sub.add_parser("coefficients", help="added inertia, restoring terms and exciting forces")
    add_case_options(p)
    p.add_argument("--wavelength", type=parse_float, required=True, help="[m | ft]")
    p.set_defaults(func=_coefficients)
