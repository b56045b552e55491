"""FMU subcommands: ``fmu build`` writes MooredBody.fmu; ``fmu example`` runs the tidal system.

The FMU machinery lives in :mod:`moored_body.fmu` (an install extra: pythonfmu, fmpy,
libcosimpy); it is imported only when a handler runs, so ``moored-body --help`` works without it.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from ..model.units import ANGLE, FORCE, LENGTH, SPEED
from .common import CliError, add_units_option, emit_json, parse_float


def _fmu_package():
    try:
        from ..fmu import build, cosim, moored_body_slave
    except ImportError as exc:
        raise CliError(f"the FMU tools need the fmu extra (pip install 'moored-body[fmu]'): {exc}") from None
    return build, cosim, moored_body_slave


def _build(args) -> int:
    build, _, _ = _fmu_package()
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise CliError(f"-o/--output: allowed a directory. Got: {out} (an existing file)")
    if args.example:  # build_example builds MooredBody.fmu too
        structure = build.build_example(out)
        written = {"fmu": str(out / "MooredBody.fmu"), "tidal_current_fmu": str(out / "TidalCurrent.fmu"),
                   "system_structure": str(structure)}
    else:
        written = {"fmu": str(build.build_fmu(out))}
    if args.json:
        emit_json(written, {k: "path" for k in written})
    else:
        for v in written.values():
            print(v)
    return 0


def _example(args) -> int:
    build, cosim, slave = _fmu_package()
    duration = args.duration
    if not (duration > 0) or math.isinf(duration):
        raise CliError(f"--duration: allowed (0, inf) s. Got: {duration:g} s")
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise CliError(f"-o/--output: allowed a directory. Got: {out} (an existing file)")
    structure = build.build_example(out)
    body = ["current.speed", "current.direction", "motion.surge", "motion.sway", "motion.pitch", "motion.yaw",
            "cable.tension", "cable.angle"]
    res = cosim.run_system(structure, duration, {"body": body, "tide": ["current.speed"]})
    if not res.completed:
        raise CliError(f"libcosim stopped at t = {res.t[-1] if res.t.size else 0.0:g} s: {res.error.strip()}")
    b = res.values["body"]
    stats = {k: {"min": float(np.min(v)), "max": float(np.max(v)), "last": float(v[-1])} for k, v in b.items()}
    units = {k: slave.UNITS[k][0] for k in body}  # the FMU's own unit of each variable
    if args.json:
        emit_json({"system_structure": str(structure), "duration": duration, "steps": int(res.t.size),
                   "body": stats}, {"duration": "s", "body": units})
        return 0
    q = {"m/s": SPEED, "rad": ANGLE, "m": LENGTH, "N": FORCE}
    print(f"{structure}: body + tidal current in libcosim, {duration:g} s in {res.t.size} steps")
    for k, s in stats.items():
        qq = q[units[k]]
        print(f"  {k:18s} min {qq.from_si(s['min'], args.units):10.4g}  max {qq.from_si(s['max'], args.units):10.4g}"
              f"  last {qq.from_si(s['last'], args.units):10.4g}  {qq.unit(args.units)}")
    return 0


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("fmu", help="FMI 2.0 Co-Simulation FMU of the body (build, example)")
    fsub = p.add_subparsers(dest="fmu_command", metavar="FMU_COMMAND", parser_class=type(p))
    fsub.required = True
    b = fsub.add_parser("build", help="write MooredBody.fmu (bundles the moored_body core; host needs Python, "
                                      "numpy, scipy)")
    b.add_argument("-o", "--output", default=".", help="output directory (default: current directory)")
    b.add_argument("--example", action="store_true",
                   help="also write TidalCurrent.fmu and the example OspSystemStructure.xml beside it")
    b.add_argument("--json", action="store_true", help="write the paths as one JSON object")
    b.set_defaults(func=_build)
    e = fsub.add_parser("example", help="build the body and tidal current FMUs into -o and run the OSP system "
                                        "structure in libcosim")
    e.add_argument("-o", "--output", default="fmu-example", help="output directory (default: fmu-example)")
    e.add_argument("--duration", type=parse_float, default=60.0, help="simulated time [s] (default 60)")
    add_units_option(e)
    e.set_defaults(func=_example)
