"""Statically unstable cases (issue 12): a CG above the axis gives a negative pitch stiffness; the library
reports the unstable mode and its growth rate instead of clipping omega^2 to zero, the CLI says so in text and
JSON (natural-frequencies) or refuses (rao, seaway), and the RAO flags carry it for the TUI."""

from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest

from moored_body.cli.main import main
from moored_body.frequency.rao import coupled_eigenvalues, natural_frequencies, rao
from moored_body.model.body import scheme_a
from moored_body.model.errors import REFUSAL_RE
from moored_body.model.hydrodynamics import coefficients
from moored_body.model.units import FT

UNSTABLE = scheme_a(zg=0.26 * FT)  # CG 0.26 ft above the axis


def _run(argv):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        rc = main(argv)
    return rc, out.getvalue(), err.getvalue()


def test_negative_pitch_stiffness_is_an_unstable_mode_with_its_growth_rate():
    c = coefficients(UNSTABLE)
    assert c.c55[0] < 0, "the case must have a negative pitch stiffness"
    nf = natural_frequencies(UNSTABLE)
    assert nf.unstable[0]
    g = nf.growth_rate[0]
    k = int(np.argmax(g))
    assert k in (0, 1) and g[k] > 0, g  # a surge-pitch mode
    assert np.isnan(nf.coupled[0, k]), nf.coupled
    assert np.isnan(nf.pitch[0])  # Table 2's formula has no real root
    # independent check: det(K - lambda M) = 0 at lambda = -g^2 on the surge-pitch block
    m = (c.mass_matrix() + c.added_mass_matrix())[0][np.ix_((0, 3), (0, 3))]
    kk = c.restoring_matrix()[0][np.ix_((0, 3), (0, 3))]
    lam = -g[k] ** 2
    det = np.linalg.det(kk - lam * m)
    scale = np.linalg.norm(kk) * np.linalg.norm(lam * m)
    assert abs(det) <= 1e-10 * scale, (det, scale)
    # and the undamped pitch formula's growth rate is of the same order (coupling with surge is weak)
    g_formula = np.sqrt(-c.c55[0] / (c.i_y[0] + c.a55[0]))
    np.testing.assert_allclose(g[k], g_formula, rtol=0.5, err_msg="growth rate far from the pitch formula's")


def test_stable_cases_are_unchanged_and_not_flagged():
    nf = natural_frequencies(scheme_a())
    assert not nf.unstable[0] and np.all(nf.growth_rate == 0)
    assert np.all(np.isfinite(nf.coupled))
    lam = coupled_eigenvalues(coefficients(scheme_a()))
    np.testing.assert_array_equal(nf.coupled[0], np.sqrt(np.clip(lam[0], 0, None)))
    r = rao(scheme_a(), omega=np.array([0.3, 0.6]))
    assert not r.flags["unstable"].any()


def test_rao_flags_an_unstable_case_at_every_frequency():
    r = rao([scheme_a(), UNSTABLE], omega=np.array([0.3, 0.6, 0.9]))
    assert r.flags["unstable"].tolist() == [[False] * 3, [True] * 3]
    assert not r.valid[1].any()


def test_cli_natural_frequencies_reports_unstable_in_text_and_json():
    rc, out, _ = _run(["natural-frequencies", "--units", "us", "--zg", "0.26"])
    assert rc == 0
    assert "UNSTABLE" in out and "growth rate" in out and "1/s" in out
    assert "nan" not in out.lower()
    rc, out, _ = _run(["natural-frequencies", "--units", "us", "--zg", "0.26", "--json"])
    d = json.loads(out)
    assert rc == 0 and d["unstable"]["modes"] and max(d["unstable"]["growth_rate"]) > 0
    assert d["units"]["unstable"]["growth_rate"] == "1/s"
    g = natural_frequencies(UNSTABLE).growth_rate[0]
    np.testing.assert_allclose(d["unstable"]["growth_rate"], g, rtol=1e-12)


@pytest.mark.parametrize("argv", [["rao", "--points", "5"], ["seaway", "--hs", "3"]])
def test_cli_response_commands_refuse_unstable_cases_with_the_growth_rate(argv):
    rc, out, err = _run(argv + ["--units", "us", "--zg", "0.26"])
    assert rc == 2 and out == ""
    msg = err.strip().split("error: ", 1)[1]
    assert REFUSAL_RE.match(msg) and "unstable" in msg and "growth rate" in msg and "1/s" in msg, msg


# -- studies: an unstable case is archived as unstable; a NaN nobody documented is never archived ----------
def _study(tmp_path, extra=""):
    from moored_body.studies.definition import loads
    return loads(f"""
name = "zg_sweep"
[base]
depth = 36.576
[[axes]]
name = "zg"
values = [-0.05, {0.26 * FT!r}]
[analyses.natural_frequencies]
[analyses.rao]
omega = [0.3, 0.5]
[analyses.seaway]
hs = [1.0]
{extra}
""")


def test_study_archives_the_unstable_case_with_its_flag_and_growth_rate(tmp_path):
    from moored_body.studies import archive
    from moored_body.studies.runner import run_to_archive
    path = tmp_path / "a.h5"
    run_to_archive(_study(tmp_path), path)
    res = archive.load(path, "zg_sweep")
    nf, r = res.analyses["natural_frequencies"], res.analyses["rao"]
    np.testing.assert_array_equal(nf["unstable"].data, [False, True], err_msg="natural_frequencies.unstable per zg")
    g = nf["growth_rate"].data
    np.testing.assert_allclose(g[1], natural_frequencies(UNSTABLE).growth_rate[0], rtol=1e-12,
                               err_msg="stored growth rate of the unstable case")
    assert g[1].max() > 0 and not g[0].any(), g
    assert r["unstable"].data[1].all() and not r["unstable"].data[0].any(), r["unstable"].data
    np.testing.assert_array_equal(res.analyses["seaway"]["unstable"].data, [False, True], err_msg="seaway.unstable")
    # the NaN Table 2's pitch formula gives is documented in the archive itself
    assert np.isnan(nf["pitch"].data[1]) and "statically unstable" in nf["pitch"].long_name, nf["pitch"].long_name


def test_an_undocumented_nan_is_refused_before_archiving(tmp_path):
    from moored_body.studies.archive import Dataset, Variable
    from moored_body.studies.runner import check_finite, run
    study = _study(tmp_path)
    res = run(study)
    ds = res.analyses["rao"]
    surge = ds["surge"].data.copy()
    surge[1, 0, 1] = np.nan
    bad = Dataset(coords=ds.coords, data_vars={**ds.data_vars, "surge": Variable(surge, ds["surge"].dims, "m/m")},
                  attrs=ds.attrs, aux_coords=ds.aux_coords)
    from moored_body.model.errors import NonFiniteResultError
    with pytest.raises(NonFiniteResultError) as ei:
        check_finite(study, "rao", bad)
    msg = str(ei.value)
    assert REFUSAL_RE.match(msg), msg
    assert "rao.surge" in msg and "zg=0.0792" in msg and "omega=0.5" in msg and "nothing was archived" in msg, msg
    # the documented NaN of natural_frequencies passes, the infinity of no analysis does
    check_finite(study, "natural_frequencies", res.analyses["natural_frequencies"])


def test_cli_study_run_refuses_a_cda_beyond_the_table_before_computing(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('name = "big"\n[analyses.rao]\nomega = [0.3]\ncda = [1e308]\n')
    rc, out, err = _run(["study", "run", "-q", str(f), "-o", str(tmp_path / "a.h5")])
    assert rc == 2, (rc, err)
    line = err.strip().splitlines()[-1].split("error: ", 1)[1]
    assert REFUSAL_RE.match(line) and "analyses.rao.cda" in line and "30.48" in line, line
    assert not (tmp_path / "a.h5").exists()


def test_rao_in_current_flags_the_unstable_case():
    from moored_body.frequency.current_rao import rao_in_current
    w = np.array([0.3, 0.5])
    for u in (0.0, 0.3):
        assert rao_in_current(UNSTABLE, w, amplitude=0.3, current_speed=u).unstable, f"U = {u} m/s"
        assert not rao_in_current(scheme_a(), w, amplitude=0.3, current_speed=u).unstable, f"stable, U = {u} m/s"
