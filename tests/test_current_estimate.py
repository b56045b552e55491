"""The slender-body + viscous-crossflow ESTIMATE of Tables 4 and 5 (issue 11, part 2): against closed forms
on a cylinder with hemispherical ends, against Tables 4 and 5 for Scheme A with the differences stated, and
carried through the current and stability analyses (CLI), flagged as an estimate; user-given coefficients."""

from __future__ import annotations

import contextlib
import io
import json
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st_

from moored_body import scheme_a
from moored_body.cli import main
from moored_body.current import stability as st
from moored_body.current.estimate import (
    HOPKINS_A,
    HOPKINS_B,
    comparison_rows,
    crossflow_efficiency,
    current_coefficients,
    estimate_derivatives,
    estimate_static_coefficients,
    separation_station,
)
from moored_body.current.statics import TABLE_4, TABLE_5
from moored_body.model.casefile import CaseFileError, case_from_dict
from moored_body.model.errors import REFUSAL_RE

#: estimate / report for Scheme A, measured (pinned at 2 %: what the estimate gives, not targets)
MEASURED_RATIOS = {
    ("Table 4", "z_w"): 1.761, ("Table 4", "z_ww"): 1.173, ("Table 4", "m_w"): 0.943, ("Table 4", "m_ww"): 0.104,
    ("Table 5", "z_w"): 1.092, ("Table 5", "z_wdot"): 1.188, ("Table 5", "z_q"): 1.432, ("Table 5", "z_qdot"): 1.529,
    ("Table 5", "m_w"): 0.965, ("Table 5", "m_wdot"): 1.284, ("Table 5", "m_q"): 1.086, ("Table 5", "m_qdot"): 1.015,
}

R, LC = 0.3, 3.4  # m: a cylinder with hemispherical ends whose Hopkins station x_0 lies on the parallel body
L = LC + 2 * R
CYL = {"units": "si", "hull": {"length": L, "radius": R},
       "body": {"static_tension": 500.0, "zg": -0.05, "attachment_offset": 0.2, "gyration_radius": 1.0},
       "mooring": {"depth": 50.0, "cable_length": 10.0}}


def test_scheme_a_estimate_against_tables_4_and_5_differences_stated():
    """Measured (estimate / report), docs/theory.md#case-files: Table 5's Z'_w 1.09, M'_w 0.97, M'_q 1.09,
    M'_qdot 1.02 (Hopkins' potential flow to 0.82 L gives the linear force, moment and pitch damping of the
    model tests within 10 %); Z'_wdot 1.19, M'_wdot 1.28, Z'_qdot 1.53 (the 2-D strip added mass, no 3-D end
    relief; the report's Z'_qdot and M'_wdot differ, potential theory makes them equal); Z'_q 1.43.  Table 4:
    M'_w 0.94, Z'_w|w| 1.17; Z'_w 1.76 (the report's Table 4 and Table 5 Z'_w differ by 1.6 themselves: its
    +-15 deg fit moves lift into the quadratic term), M'_w|w| 0.10 (the crossflow centroid near the CG)."""
    rows = comparison_rows(scheme_a())
    assert len(rows) == 12
    for table, key, ref, est, ratio in rows:
        want = MEASURED_RATIOS[(table, key)]
        assert ratio == pytest.approx(want, rel=0.02), f"{table} {key}: estimate {est:.5f} / report {ref:.5f}"
        assert ratio > 0, f"{table} {key}: the estimate has the report's sign"
    e = estimate_static_coefficients(scheme_a())
    assert e.estimate is True
    assert e.eta == pytest.approx(crossflow_efficiency(20.104 / 1.75))


def test_cylinder_with_hemispherical_ends_against_closed_forms():
    """x_1 = L (a hemispherical tail tapers fastest at its tip), x_0 = (0.378 + 0.527) L on the parallel body;
    every derivative against its closed form (hemisphere centroid 5R/8 from the nose, the volume's second
    moment of docs/theory.md#case-files)."""
    case = case_from_dict(CYL).case
    b = case.body
    x1, s0 = separation_station(case)
    assert x1 == pytest.approx(L, rel=1e-4) and s0 == pytest.approx((HOPKINS_A + HOPKINS_B) * L, rel=1e-4)
    assert R < s0 < L - R
    xn = b.x_nose
    x0 = xn - s0
    s_area = math.pi * R**2
    vol = s_area * LC + 4 / 3 * math.pi * R**3
    vol0 = 2 / 3 * math.pi * R**3 + s_area * (s0 - R)
    xs0 = 2 / 3 * math.pi * R**3 * (xn - 5 * R / 8) + s_area * (xn * (s0 - R) - (s0**2 - R**2) / 2)
    a = LC / 2
    i_c = math.pi * (R**2 * LC**3 / 12 + 2 * (2 / 3 * a**2 * R**3 + a * R**4 / 2 + 2 / 15 * R**5))
    d = xn - L / 2  # the centroid relative to O
    want = {"z_w": -2 * s_area / L**2, "m_w": 2 * (vol0 + x0 * s_area) / L**3, "z_q": 2 * x0 * s_area / L**3,
            "m_q": -2 * (x0**2 * s_area + xs0) / L**4, "z_wdot": -2 * vol / L**3, "z_qdot": 2 * vol * d / L**4,
            "m_wdot": 2 * vol * d / L**4, "m_qdot": -2 * (i_c + vol * d * d) / L**5}
    got = estimate_derivatives(case)
    for k, v in want.items():
        assert getattr(got, k) == pytest.approx(v, rel=2e-4), k
    st_ = estimate_static_coefficients(case).coefficients
    x0_g = x0 - b.x_g
    assert st_.z_w == pytest.approx(want["z_w"], rel=2e-4)
    assert st_.m_w == pytest.approx(2 * (vol0 + x0_g * s_area) / L**3, rel=2e-4)
    e = estimate_static_coefficients(case)
    assert st_.z_ww == pytest.approx(-e.eta * 1.2 * (2 * R * LC + math.pi * R**2) / L**2, rel=1e-12)
    # the mass properties of the estimate are the case's own
    q = 0.5 * 1025.9
    assert got.m_prime == pytest.approx(b.mass / (q * L**3), rel=1e-3)


def _write(tmp_path, current: str, name="c.toml"):
    text = ('units = "si"\n[hull]\nlength = 4.0\nradius = 0.3\n[body]\nstatic_tension = 300.0\nzg = -0.03\n'
            'attachment_offset = 0.3\ngyration_radius = 1.0\n[mooring]\ndepth = 40.0\ncable_length = 6.0\n' + current)
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def _json(*argv):
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main([*argv, "--json"]) == 0
    return json.loads(out.getvalue())


def test_new_hull_current_and_stability_with_the_estimate_flagged(tmp_path, capsys):
    """A new hull with coefficients = 'estimate': both commands run on the estimate, say so in text and JSON,
    use the case's mass properties, and give what the library gives with the estimated coefficients."""
    p = _write(tmp_path, '[current]\ncoefficients = "estimate"\n')
    for cmd in (["stability"], ["current", "--speed", "0.3", "0.8"]):
        assert main([*cmd, "--case", p]) == 0
        out = capsys.readouterr().out
        assert "Current-load coefficients: ESTIMATE" in out, out
    d = _json("stability", "--case", p)
    cc = d["current_coefficients"]
    assert cc["estimate"] is True and cc["source"] == "estimate" and d["mass_properties"] == "case"
    case = case_from_dict({**CYL, "body": {"static_tension": 300.0, "zg": -0.03, "attachment_offset": 0.3,
                                           "gyration_radius": 1.0},
                           "mooring": {"depth": 40.0, "cable_length": 6.0}}).case
    est = estimate_derivatives(case)
    assert cc["derivatives"]["m_q"] == pytest.approx(est.m_q, rel=1e-12)
    crit = st.vertical_critical_speeds(case, derivatives=est, source="case")[0]
    assert d["vertical"]["critical_speed"] == pytest.approx(crit, rel=1e-12)
    c = _json("current", "--speed", "0.3", "--case", p)
    assert c["current_coefficients"]["estimate"] is True
    # Table 5's mass properties are Scheme A's: refused with other derivatives
    assert main(["stability", "--case", p, "--mass-properties", "table"]) == 2
    err = capsys.readouterr().err.strip().split("error: ", 1)[1]
    assert err.startswith("--mass-properties: allowed 'case'") and REFUSAL_RE.match(err), err


def test_given_coefficients_equal_to_tables_4_5_reproduce_the_report_path():
    """Scheme A with [current] coefficients 'given' equal to Tables 4 and 5: identical stability to the
    report's coefficients with the case's mass properties (the given path carries the numbers unchanged)."""
    static = {k: getattr(TABLE_4, k) for k in ("z_w", "z_ww", "m_w", "m_ww")}
    derivs = {k: getattr(TABLE_5, k) for k in ("z_w", "z_wdot", "z_q", "z_qdot", "m_w", "m_wdot", "m_q", "m_qdot")}
    c = current_coefficients(scheme_a(), "given", static=static, derivatives=derivs)
    assert c.static == TABLE_4 and not c.estimate and c.source == "given"
    case = scheme_a()
    a = st.vertical_stability(case, 2.0, statics=c.static, derivatives=c.derivatives, source="case")
    b = st.vertical_stability(case, 2.0, source="case")
    assert a.critical_speed == b.critical_speed and [e.angle for e in a.equilibria] == [e.angle for e in b.equilibria]
    h = st.horizontal_critical_speed(case, derivatives=c.derivatives, source="case")
    assert h == st.horizontal_critical_speed(case, source="case")


def test_given_tables_in_a_case_file_and_mixed_sources(tmp_path):
    static = "[current.static]\nz_w = -0.01\nz_ww = -0.06\nm_w = 0.006\nm_ww = -0.005\n"
    derivs = ("[current.derivatives]\nz_w = -0.011\nz_wdot = -0.009\nz_q = -0.004\nz_qdot = -0.0007\nm_w = 0.004\n"
              "m_wdot = -0.0008\nm_q = -0.0018\nm_qdot = -0.0008\n")
    d = _json("stability", "--case", _write(tmp_path, "[current]\n" + static + derivs))
    cc = d["current_coefficients"]
    assert cc["source"] == "given" and cc["estimate"] is False and cc["derivatives"]["m_q"] == -0.0018
    d = _json("stability", "--case", _write(tmp_path, '[current]\ncoefficients = "estimate"\n' + static, "m.toml"))
    cc = d["current_coefficients"]
    assert cc["static_source"] == "given" and cc["derivatives_source"] == "estimate" and cc["estimate"] is True
    assert cc["static"]["z_w"] == -0.01


@pytest.mark.parametrize("current, start, allowed", [
    ({"coefficients": "given"}, "current.static", "coefficients = 'given'"),
    ({"static": {"z_w": -0.01, "z_ww": -0.06, "m_w": 0.006, "m_ww": -0.005}}, "current.derivatives",
     "z_wdot"),
    ({"static": {"z_w": -0.01, "z_ww": -0.06, "m_w": 0.006}}, "current.static.m_ww", "a number (required"),
    ({"static": {"z_w": "x", "z_ww": -0.06, "m_w": 0.006, "m_ww": -0.005}}, "current.static.z_w", "finite"),
    ({"static": {"z_w": -0.01, "z_ww": -0.06, "m_w": 0.006, "m_ww": -0.005, "k": 1}}, "current.static.k",
     "one of the keys"),
    ({"coefficients": "guess"}, "current.coefficients", "'estimate' or 'given'"),
])
def test_bad_current_tables_are_refused_in_the_one_format(current, start, allowed):
    with pytest.raises(CaseFileError) as e:
        case_from_dict({**CYL, "current": current})
    msg = str(e.value)
    assert msg.startswith(start) and allowed in msg and REFUSAL_RE.match(msg), msg


def test_without_coefficients_both_commands_refuse_naming_what_is_missing(tmp_path, capsys):
    p = _write(tmp_path, "")
    for cmd in (["stability"], ["current", "--speed", "0.5"]):
        assert main([*cmd, "--case", p]) == 2
        err = capsys.readouterr().err.strip().split("error: ", 1)[1]
        msg = err.split(": ", 1)[1]  # after "--case FILE: "
        assert REFUSAL_RE.match(msg) and msg.startswith("current.coefficients: allowed"), err
        for what in ("'estimate'", "'given'", "[current.static]", "[current.derivatives]", "Got: None"):
            assert what in msg, (what, msg)


def test_estimate_stability_of_scheme_a_against_the_report():
    """Scheme A on the estimate (every coefficient estimated, the case's mass properties) against Tables 4 and
    5 (the case's mass properties too).  Measured: zero pitch stable below 2.44 kn (report's coefficients
    2.39 kn, ratio 1.02); zero heading below 2.46 kn (1.76 kn, ratio 1.39: mostly the estimated Y'_r = -Z'_q, 1.43
    times Table 5's, which alone moves it by 1.22); the non-zero headings at +-29.4 deg (+-21.9 deg)."""
    from moored_body.current.statics import heading_equilibria

    case = scheme_a()
    c = current_coefficients(case, "estimate")
    v_est = st.vertical_critical_speeds(case, derivatives=c.derivatives, source="case")[0]
    v_rep = st.vertical_critical_speeds(case, source="case")[0]
    h_est = st.horizontal_critical_speed(case, derivatives=c.derivatives, source="case")
    h_rep = st.horizontal_critical_speed(case, source="case")
    assert v_est / v_rep == pytest.approx(1.018, abs=0.01), (v_est, v_rep)
    assert h_est / h_rep == pytest.approx(1.39, abs=0.02), (h_est, h_rep)
    np.testing.assert_allclose(np.degrees(heading_equilibria(case, c.static)), [-29.43, 0.0, 29.43], atol=0.05)
    np.testing.assert_allclose(np.degrees(heading_equilibria(case)), [-21.88, 0.0, 21.88], atol=0.05)


@settings(max_examples=25, deadline=None)
@given(k=st_.floats(min_value=0.2, max_value=5.0), tail=st_.floats(min_value=0.3, max_value=1.5))
def test_nondimensional_estimate_is_scale_free(k, tail):
    """Geometrically similar hulls (every length times ``k``, the same fineness ratio and CG station) have the
    same nondimensional coefficients: the estimate depends on the shape only."""
    def case(scale):
        r, lc = 0.3 * scale, 3.4 * scale
        d = {"units": "si", "hull": {"length": lc + r + tail * r, "radius": r,
                                     "tail": {"shape": "ellipsoid", "length": tail * r}},
             "body": {"static_tension": 500.0 * scale**3, "zg": -0.05 * scale, "attachment_offset": 0.2 * scale,
                      "gyration_radius": 1.0 * scale},
             "mooring": {"depth": 50.0 * scale, "cable_length": 10.0 * scale}}
        return case_from_dict(d).case
    a, b = case(1.0), case(k)
    da, db = estimate_derivatives(a), estimate_derivatives(b)
    for key in ("z_w", "z_wdot", "z_q", "z_qdot", "m_w", "m_wdot", "m_q", "m_qdot"):
        assert getattr(db, key) == pytest.approx(getattr(da, key), rel=1e-6, abs=1e-12), key
    sa, sb = estimate_static_coefficients(a).coefficients, estimate_static_coefficients(b).coefficients
    for key in ("z_w", "z_ww", "m_w", "m_ww"):
        assert getattr(sb, key) == pytest.approx(getattr(sa, key), rel=1e-6, abs=1e-12), key


def test_summary_takes_another_hulls_coefficients():
    """``stability.summary`` (the TUI's figures) with the estimate: the same numbers as the plane functions."""
    case = case_from_dict(CYL).case
    c = current_coefficients(case, "estimate")
    s = st.summary(case, statics=c.static, derivatives=c.derivatives, source="case")
    assert s.vertical_critical_speed == st.vertical_critical_speeds(case, derivatives=c.derivatives, source="case")[0]
    assert s.horizontal_critical_speed == st.horizontal_critical_speed(case, derivatives=c.derivatives, source="case")
    eq = st.vertical_equilibria(case, math.inf, statics=c.static, derivatives=c.derivatives, source="case")
    assert s.stable_pitch_infinite_speed == tuple(e.angle for e in eq if e.stable)
