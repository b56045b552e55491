"""The sea options of the CLI (issue 11, part 3): spectrum ordinates and moments, seaway in other spectra and
short-crested seas, study files, and the refusals that name the option, value, allowed range and unit."""

from __future__ import annotations

import json

import numpy as np
import pytest

from moored_body.cli import main
from moored_body.studies.definition import StudyError, loads


def run_json(capsys, *argv):
    rc = main([*argv, "--json"])
    out = capsys.readouterr().out
    assert rc == 0, out
    return json.loads(out)


def test_spectrum_prints_ordinates_moments_and_table3(capsys):
    d = run_json(capsys, "spectrum", "--hs", "3", "--spectrum", "jonswap", "--tp", "10", "--gamma", "3.3")
    assert d["spectrum"] == "jonswap" and d["units"]["density"] == "m2 s/rad"
    assert d["moments"]["m0"] == pytest.approx(3.0**2 / 16, rel=1e-3)
    assert d["hs_from_m0"] == pytest.approx(3.0, rel=1e-3)
    assert d["peak_period"] == pytest.approx(10.0, rel=1e-3)
    assert len(d["omega"]) == len(d["density"]) == 37
    assert np.all(np.asarray(d["density"]) >= 0)


def test_spectrum_two_parameter_tz(capsys):
    d = run_json(capsys, "spectrum", "--hs", "2", "--spectrum", "two-parameter", "--tz", "7")
    assert d["average_period"] == pytest.approx(7.0, rel=2e-3)  # 2 pi sqrt(m0/m2) is Tz


def test_spectrum_tabulated_uses_the_files_hs(capsys, tmp_path):
    f = np.linspace(0.03, 0.5, 100)
    s = np.exp(-((f - 0.1) / 0.03) ** 2)
    p = tmp_path / "buoy.csv"
    p.write_text("f,S\n" + "".join(f"{a},{b}\n" for a, b in zip(f, s)))
    d = run_json(capsys, "spectrum", "--spectrum", "tabulated", "--spectrum-file", str(p))
    assert d["hs"] == pytest.approx(4 * np.sqrt(np.trapezoid(s, f)), rel=1e-9)


def test_seaway_short_crested_jonswap(capsys):
    d = run_json(capsys, "seaway", "--units", "us", "--hs", "10", "--spectrum", "jonswap", "--tp", "12",
                 "--spreading", "cos-2s", "--spreading-exponent", "4", "--directions", "9")
    assert d["sea"] == {"spectrum": "jonswap", "spreading": "cos-2s", "directions": 9}
    assert d["sway"][0] > 0 and d["yaw"][0] > 0  # head seas, spread: the horizontal modes are excited


@pytest.mark.parametrize("argv, start, allowed", [
    (["spectrum", "--hs", "3", "--spectrum", "jonswap"], "tp", "(0, inf)"),
    (["spectrum", "--hs", "3", "--spectrum", "jonswap", "--tp", "10", "--gamma", "20"], "gamma", "[1, 10]"),
    (["spectrum", "--hs", "3", "--tp", "10"], "--tp", "only with --spectrum two-parameter or jonswap"),
    (["spectrum", "--spectrum", "pm"], "--hs", "(0, inf)"),
    (["seaway", "--hs", "3", "--directions", "9"], "--directions", "only with --spreading"),
    (["seaway", "--hs", "3", "--spreading", "cos-n", "--spreading-exponent", "-1"], "--spreading-exponent",
     "(0, 100]"),
    (["spectrum", "--spectrum", "tabulated", "--spectrum-file", "/nonexistent.csv"], "spectrum file",
     "a readable CSV file"),
])
def test_bad_sea_options_are_refused_clearly(capsys, argv, start, allowed):
    rc = main(argv)
    err = capsys.readouterr().err
    assert rc == 2, err
    assert start in err and allowed in err and "Got:" in err and "Traceback" not in err, err


STUDY = """
name = "sea"
units = "us"
[base]
heading = 150
[analyses.seaway]
hs = [10, 20]
spectrum = "{spectrum}"
tp = {tp}
spreading = "cos-2s"
n_directions = 5
"""


def test_study_file_takes_the_sea_and_names_bad_keys():
    st = loads(STUDY.format(spectrum="jonswap", tp=12))
    spec = st.analyses[0]
    spectrum, spreading = spec.sea()
    assert spectrum.kind == "jonswap" and spectrum.tp == 12.0 and spreading.directions()[0].size == 5
    with pytest.raises(StudyError) as e:
        loads(STUDY.format(spectrum="jonswap", tp=-1))
    msg = str(e.value)
    assert msg.startswith("analyses.seaway.tp") and "allowed (0, inf) s" in msg and "Got:" in msg, msg


def test_simulate_takes_the_sea_options_and_runs_the_same_wave_field(capsys):
    """`simulate --spectrum jonswap --spreading cos-2s` drives the time domain with the WaveField of those
    options (the JSON echoes them), and a sea option without --waves irregular is refused."""
    argv = ["simulate", "--waves", "irregular", "--hs", "2", "--spectrum", "jonswap", "--tp", "9", "--gamma", "2",
            "--spreading", "cos-2s", "--spreading-exponent", "4", "--directions", "5", "--components", "30",
            "--duration", "200", "-q", "--json"]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    w = out["waves"]
    assert (w["spectrum"], w["tp"], w["gamma"], w["spreading"], w["spreading_exponent"], w["n_directions"]) == \
        ("jonswap", 9.0, 2.0, "cos-2s", 4.0, 5), w
    assert out["statistics"]["sway"]["std"] > 0, "a short-crested head sea must excite sway"
    for bad, opt in ((["simulate", "--tp", "9"], "--tp"), (["simulate", "--spreading", "cos-n"], "--spreading")):
        assert main(bad) == 2
        err = capsys.readouterr().err
        assert f"{opt}: allowed only with --waves irregular" in err and "Got:" in err, err
