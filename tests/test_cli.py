"""The moored-body command line: JSON contract, units, errors (in-process and the real entry point)."""

from __future__ import annotations

import contextlib
import json
import math
import subprocess
import sys

import pytest

from moored_body.cli import main
from moored_body.model.units import FT, LBF


def run_json(capsys, *argv):
    rc = main([*argv, "--json"])
    out = capsys.readouterr().out
    assert rc == 0, out
    return json.loads(out)


def _all_numeric_fields_have_units(payload, units, path=""):
    for k, v in payload.items():
        if k in ("units", "case", "dof", "damping"):
            continue
        assert k in units, f"{path}{k} has no unit"
        if isinstance(v, dict):
            _all_numeric_fields_have_units(v, units[k], f"{path}{k}.")


def test_natural_frequencies_json(capsys):
    d = run_json(capsys, "natural-frequencies", "--units", "us", "--cable-length", "50")
    assert set(d) >= {"pitch", "surge", "sway_yaw", "coupled", "units", "case"}
    assert d["units"]["pitch"] == "rad/s"
    assert d["case"]["cable_length"] == pytest.approx(50 * FT)  # echoed in SI
    assert d["surge"] == pytest.approx(0.119, rel=0.03)  # Table 2 row 3
    assert len(d["coupled"]) == 4


def test_infinite_cable_json_uses_inf_string(capsys):
    d = run_json(capsys, "natural-frequencies", "--cable-length", "inf")
    assert d["case"]["cable_length"] == "inf" and d["case"]["depth"] == "inf"
    assert d["surge"] == 0.0


def test_rao_json_contract(capsys):
    d = run_json(capsys, "rao", "--units", "us", "--wavelength-min", "300", "--wavelength-max", "1500",
                 "--points", "13", "--cda", "1.0")
    for k in ("wavelength", "omega", "surge", "sway", "pitch", "yaw", "tension", "converged", "flags"):
        assert k in d and (not isinstance(d[k], list) or len(d[k]) == 13), k
    assert d["wavelength"][0] == pytest.approx(300 * FT)
    assert d["cda"] == pytest.approx(FT)
    assert all(d["converged"])
    _all_numeric_fields_have_units(d, d["units"])
    assert d["units"]["pitch"] == "rad/m" and d["units"]["tension"] == "N/m"


def test_rao_by_frequency(capsys):
    d = run_json(capsys, "rao", "--omega", "0.3", "0.5", "--heading", "1.5707963")
    assert d["omega"] == [0.3, 0.5] and max(d["sway"]) > 0


def test_seaway_json(capsys):
    d = run_json(capsys, "seaway", "--units", "us", "--hs", "10", "25", "--envelope", "--depth", "400",
                 "--cable-length", "300")
    assert d["hs"] == pytest.approx([10 * FT, 25 * FT])
    for k in ("surge", "sway", "pitch", "yaw", "tension", "most_probable_max", "slack_events_per_hour"):
        assert k in d
    assert d["envelope"]["tension"]["max"][1] / LBF == pytest.approx(170, rel=0.06)
    _all_numeric_fields_have_units(d, d["units"])
    s = run_json(capsys, "seaway", "--hs", "3", "--damping", "stochastic")
    assert s["cda"] is None and all(s["converged"])


def test_spectrum_json_table3_row(capsys):
    d = run_json(capsys, "spectrum", "--units", "us", "--hs", "10")
    assert d["peak_period"] == pytest.approx(8.73, rel=0.01)
    assert d["average_period"] == pytest.approx(6.20, rel=0.01)
    assert d["significant_period_range"] == pytest.approx([3.45, 10.86], abs=0.006)
    assert d["average_wavelength"] / FT == pytest.approx(131.36, rel=0.003)


def test_coefficients_json(capsys):
    d = run_json(capsys, "coefficients", "--units", "us", "--wavelength", "600", "--heading", "135")
    assert len(d["added_mass"]) == 5 and len(d["added_mass"][0]) == 5
    assert len(d["excitation"]["re"]) == 5 and len(d["units"]["added_mass"]) == 5
    assert d["dof"] == ["surge", "sway", "heave", "pitch", "yaw"]
    a = d["added_mass"]
    assert all(a[i][j] == pytest.approx(a[j][i]) for i in range(5) for j in range(5))


def test_human_output_in_us_units(capsys):
    assert main(["rao", "--units", "us", "--points", "3"]) == 0
    out = capsys.readouterr().out
    assert "deg/ft" in out and "lbf/ft" in out


@pytest.mark.parametrize("argv, needle", [
    (["rao", "--cable-length", "-3"], "--cable-length"),
    (["rao", "--units", "us", "--cable-length", "200"], "--cable-length"),
    (["rao", "--depth", "inf"], "--cable-length"),
    (["seaway", "--hs", "-1"], "--hs"),
    (["rao", "--cda", "-1"], "--cda"),
    (["rao", "--points", "1"], "--points"),
    (["spectrum", "--hs", "nan"], "--hs"),
    (["rao", "--tension", "abc"], "--tension"),
])
def test_bad_values_exit_2_with_one_line(capsys, argv, needle):
    with pytest.raises(SystemExit) if "abc" in argv else contextlib.nullcontext():
        rc = main(argv)
        assert rc == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err and "Traceback" not in err


def test_real_entry_point_exit_status_and_no_traceback():
    p = subprocess.run([sys.executable, "-m", "moored_body", "rao", "--cable-length", "0"],
                       capture_output=True, text=True)
    assert p.returncode == 2
    assert "Traceback" not in p.stderr and p.stderr.count("\n") == 1
    assert "allowed" in p.stderr and "Got:" in p.stderr
    p = subprocess.run([sys.executable, "-m", "moored_body", "natural-frequencies", "--json"],
                       capture_output=True, text=True)
    assert p.returncode == 0 and math.isfinite(json.loads(p.stdout)["pitch"])
