"""The reproduce-style table of where the report's zero-current RAOs go wrong in a current (issue 11, part 4):
``moored_body.report.current_table`` and ``moored-body current-raos``."""

from __future__ import annotations

import contextlib
import io
import json
import math

import numpy as np
import pytest

from moored_body import rao, scheme_a
from moored_body.cli import main
from moored_body.frequency.current_rao import rao_in_current
from moored_body.model.errors import REFUSAL_RE, ParameterError
from moored_body.model.units import FT, KNOT
from moored_body.report.current_table import DIRECTIONS, default_omega, zero_current_error_table


def test_rows_are_the_two_models_side_by_side():
    """Every row: the zero-current RAO is rao()'s at C_D A = C_D x 1 ft, the in-current one rao_in_current's,
    the ratio their quotient; the grid is speeds x directions x frequencies with the pitch resonance."""
    case = scheme_a()
    rows = zero_current_error_table()
    w = default_omega(case)
    assert len(rows) == 2 * 3 * w.size and w.size == 4
    zero = rao(case, omega=w, cda=1.0 * FT)
    for r in rows:
        k = int(np.flatnonzero(w == r.omega)[0])
        c = rao_in_current(case, [r.omega], amplitude=1.0 * FT, current_speed=r.speed,
                           current_direction=DIRECTIONS[r.direction])
        assert r.pitch_zero == pytest.approx(abs(zero.pitch[0, k]), rel=1e-12)
        assert r.pitch_current == pytest.approx(abs(c.pitch[0]), rel=1e-6), (r.speed, r.direction, r.omega)
        assert r.tension_ratio == pytest.approx(r.tension_zero / r.tension_current, rel=1e-12)
        assert r.converged


def test_where_the_zero_current_raos_go_wrong():
    """Measured (zero-current / in current, 1 ft waves): at the pitch resonance (0.326 rad/s) the report's
    pitch RAO is 4.3 times too large in a 0.5 kn cross current and 8.6 times in 1 kn, 3.1 and 6.1 times
    oblique, but only 1.03 and 1.10 along (the head current's damping is the attitude's cross-flow); its
    tension RAO 1.27 times too large across and 0.94 along (too small: the attitude's lift-like force);
    at 1 rad/s every ratio is within 8 % of 1."""
    rows = {(round(r.speed / KNOT, 3), r.direction, round(r.omega, 3)): r for r in zero_current_error_table()}
    wp = round(float(default_omega(scheme_a())[1]), 3)
    want = {(0.5, "across"): (4.31, 1.27), (1.0, "across"): (8.60, 1.23), (0.5, "oblique"): (3.06, 1.29),
            (1.0, "oblique"): (6.09, 1.25), (0.5, "along"): (1.03, 0.94), (1.0, "along"): (1.10, 0.95)}
    for (u, d), (p, t) in want.items():
        r = rows[(u, d, wp)]
        assert r.pitch_ratio == pytest.approx(p, abs=0.01), (u, d, r.pitch_ratio)
        assert r.tension_ratio == pytest.approx(t, abs=0.01), (u, d, r.tension_ratio)
        assert rows[(u, d, 1.0)].pitch_ratio == pytest.approx(1.0, abs=0.08)
        assert rows[(u, d, 1.0)].tension_ratio == pytest.approx(1.0, abs=0.08)


def test_bad_inputs_are_refused():
    with pytest.raises(ParameterError, match="^direction: allowed one of along, across, oblique"):
        zero_current_error_table(directions=("sideways",))
    with pytest.raises(ParameterError, match=r"^speed: allowed \(0, 50\] m/s"):
        zero_current_error_table(speeds=(0.0,))


def test_cli_text_json_and_refusals(capsys):
    assert main(["current-raos", "--units", "us", "--speed", "0.5", "--directions", "across", "--omega", "0.33"]) == 0
    out = capsys.readouterr().out
    assert "ratio = zero-current / in current" in out and "deg/ft" in out and "lbf/ft" in out
    js = io.StringIO()
    with contextlib.redirect_stdout(js):
        assert main(["current-raos", "--speed", "0.3", "--directions", "across", "--omega", "0.33", "--json"]) == 0
    d = json.loads(js.getvalue())
    assert d["units"]["pitch_ratio"] == "1" and d["units"]["tension_zero"] == "N/m"
    assert d["rows"]["pitch_ratio"][0] == pytest.approx(4.95, abs=0.01)  # the time-domain-checked 'across' case
    assert math.isclose(d["wave_amplitude"], 0.3048)
    for argv, name in ((["--speed", "0"], "--speed"), (["--speed", "-1"], "--speed"), (["--omega", "0"], "--omega"),
                       (["--wave-amplitude", "-1"], "--wave-amplitude")):
        assert main(["current-raos", *argv]) == 2
        err = capsys.readouterr().err.strip().split("error: ", 1)[1]
        assert err.startswith(f"{name}: allowed") and REFUSAL_RE.match(err), err


def test_with_the_current_loads_the_head_current_damps_the_resonance():
    """With Table 4/5's loads (the time-domain default model, checked in test_current_rao.py): in a head current
    the report's pitch RAO at the resonance is 1.74 times too large at 0.5 kn and 3.00 times at 1 kn, its
    tension RAO 1.54 and 1.47 times (the strip drag alone: 1.03, 1.10 and 0.94, 0.95); across and oblique
    rows are flagged: with the current loads they are no heading equilibrium."""
    from moored_body.current.statics import TABLE_4, TABLE_5

    rows = zero_current_error_table(current_loads=(TABLE_4, TABLE_5), directions=("along", "across"))
    wp = round(float(default_omega(scheme_a())[1]), 3)
    by = {(round(r.speed / KNOT, 3), r.direction, round(r.omega, 3)): r for r in rows}
    for u, p, t in ((0.5, 1.74, 1.54), (1.0, 3.00, 1.47)):
        r = by[(u, "along", wp)]
        assert r.current_loads and r.equilibrium and r.converged
        assert r.pitch_ratio == pytest.approx(p, abs=0.01) and r.tension_ratio == pytest.approx(t, abs=0.01), r
    assert not any(r.equilibrium for r in rows if r.direction == "across")


def test_cli_current_loads_uses_the_case_coefficients(tmp_path, capsys):
    p = tmp_path / "cyl.toml"
    body = ('units = "si"\n[hull]\nlength = 4.0\nradius = 0.3\n[body]\nstatic_tension = 300.0\nzg = -0.03\n'
            'attachment_offset = 0.3\ngyration_radius = 1.0\n[mooring]\ndepth = 40.0\ncable_length = 6.0\n')
    p.write_text(body)
    argv = ["current-raos", "--case", str(p), "--speed", "0.3", "--directions", "along", "--omega", "0.5"]
    assert main(argv) == 0  # the strip drag needs no current coefficients
    capsys.readouterr()
    assert main([*argv, "--current-loads"]) == 2
    assert "current.coefficients: allowed" in capsys.readouterr().err
    p.write_text(body + '[current]\ncoefficients = "estimate"\n')
    js = io.StringIO()
    with contextlib.redirect_stdout(js):
        assert main([*argv, "--current-loads", "--json"]) == 0
    d = json.loads(js.getvalue())
    assert d["current_coefficients"]["estimate"] is True and d["rows"]["equilibrium"] == [True]
    assert main([*argv, "--current-loads"]) == 0
    assert "ESTIMATE" in capsys.readouterr().out
