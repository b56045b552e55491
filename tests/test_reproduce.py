"""``moored-body reproduce``: the report's case set in one archive and its numbers beside ours."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from moored_body import archive as arc
from moored_body import natural_frequencies, rao, scheme_a
from moored_body import study as S
from moored_body.cli.main import main
from moored_body.reproduce import TABLE_2, report_studies, reproduce
from moored_body.units import DEG, FT, KNOT, LBF

pytest.importorskip("moored_body.stability")


@pytest.fixture(scope="module")
def done(tmp_path_factory):
    path = tmp_path_factory.mktemp("rep") / "reproduce.h5"
    summary = reproduce(path)
    return path, summary


def _row(summary, start: str, source: str | None = None):
    rows = [r for r in summary.rows if r.quantity.startswith(start) and (source is None or r.source == source)]
    assert rows, start
    return rows[0]


def test_archive_holds_the_whole_case_set(done):
    path, summary = done
    names = arc.studies_in(path)
    assert names == [s.name for s in report_studies()]
    assert {"table2", "fig03_damping", "fig06_depth", "fig11_cable", "fig16_tension", "fig21_damping",
            "fig32_heading", "table3", "fig34_current"} <= set(names)
    arc.validate(path)
    # the root definition is the case set itself, loadable as studies
    assert S.loads_many(arc.info(path)["definition"]) == report_studies()
    assert not summary.notes


def test_table2_rows_come_from_the_archive_and_match_the_report(done):
    """Ours equals a direct natural_frequencies() call; the report within 3 % (it prints 3 digits;
    the lead's frequency-domain tests explain the 1.5 % pitch offset)."""
    _, summary = done
    t2 = [r for r in summary.rows if r.source == "Table 2"]
    assert len(t2) == 48
    for i, row in enumerate(TABLE_2):
        ts, hb, zg = row[:3]
        c = scheme_a(static_tension=ts * LBF, cable_length=hb * FT, depth=math.inf if math.isinf(hb) else 120 * FT,
                     zg=zg * FT)
        nf = natural_frequencies(c)
        assert t2[3 * i].ours == nf.pitch[0] and t2[3 * i + 1].ours == nf.surge[0]
    for r in t2:
        if r.report == 0:
            assert r.ours == 0
        else:
            assert r.ratio == pytest.approx(1.0, abs=0.03), r.quantity


def test_regular_wave_numbers(done):
    _, s = done
    # Figure 3 text: "about 1100 feet ... 0.325 radians/sec": 5 % on the wavelength ("about"), 2 % on omega
    assert _row(s, "pitch resonance wavelength").ratio == pytest.approx(1.0, abs=0.05)
    assert _row(s, "pitch resonance frequency").ratio == pytest.approx(1.0, abs=0.02)
    # Figure 4: "roughly proportional to the inverse square root": slope within 0.1 of -1/2
    assert _row(s, "slope of log peak").ours == pytest.approx(-0.5, abs=0.1)
    # Figure 10 text, "about 17 pounds/foot" read off a plot: 5 %
    t = _row(s, "tension RAO")
    assert t.ratio == pytest.approx(1.0, abs=0.05)
    direct = rao(scheme_a(depth=400 * FT, cable_length=300 * FT), wavelength=np.array([600.0]) * FT)
    assert t.ours == pytest.approx(abs(direct.tension[0, 0]), rel=1e-12)


def test_seaway_numbers(done):
    _, s = done
    # Conclusion 6, "about 170 pounds at h_1/3 = 25 feet": 10 % (a number read off Figure 26)
    assert _row(s, "significant T_3 at h_1/3 = 25 ft").ratio == pytest.approx(1.0, abs=0.10)
    # Figure 26 text, "h_1/3 > 10 feet for the 400 foot" case: 10 %
    assert _row(s, "h_1/3 where significant T_3").ratio == pytest.approx(1.0, abs=0.10)
    # Conclusion 6 bounds: pitch < 10 deg and yaw < 1 deg hold; surge and sway exceed 2 ft by
    # 10-15 % in our model and pitch at 20 ft is 29 deg, not "in excess of 30": reported, not hidden
    for q in ("max significant pitch", "max significant yaw"):
        assert _row(s, q).holds is True
    for r in s.rows:
        if r.relation in "<>":
            assert r.holds == (r.ours < r.report if r.relation == "<" else r.ours > r.report)
    assert 0.85 < _row(s, "significant pitch at h_1/3 = 20 ft").ratio < 1.2
    for q in ("max significant surge", "max significant sway"):
        assert _row(s, q).ratio < 1.25


def test_table3_numbers(done):
    _, s = done
    t3 = [r for r in s.rows if r.source == "Table 3"]
    assert len(t3) == 20
    for r in t3:  # printed to 2 decimals (0.5 % at the smallest entries)
        assert r.ratio == pytest.approx(1.0, abs=0.005), r.quantity


def test_current_numbers(done):
    _, s = done
    # "U_0 < 2.4 knots", "U_o < 1.75 knots", "U_o < 1.10 knots": printed to 2-3 digits, 3 %
    for q in ("critical speed, zero pitch (Eq. 16)", "critical speed, zero pitch (quartic",
              "critical speed, zero heading, h_B 20 ft", "critical speed, zero heading, h_B 50 ft"):
        assert _row(s, q).ratio == pytest.approx(1.0, abs=0.03), q
    assert _row(s, "critical speed, zero heading, h_B inf").ours == 0.0  # "unstable at all current speeds"
    # +-23 deg: current.py takes the computed root (21.9 deg with the corrected Eq. 15a), 10 %
    assert _row(s, "pitch equilibrium at infinite speed").ours == pytest.approx(23 * DEG, rel=0.1)
    assert _row(s, "stable heading").ours == pytest.approx(23 * DEG, rel=0.1)
    # "approximately two knots": 15 %
    assert _row(s, "non-zero pitch equilibria").ours == pytest.approx(2 * KNOT, rel=0.15)
    assert _row(s, "static cable tension at 1 kn").ratio == pytest.approx(1.0, abs=0.05)


def test_summary_table_and_cli(done, tmp_path, capsys):
    path, s = done
    text = s.table("us")
    assert "Table 2" in text and "Conclusion 6" in text and "knot" in text and "ratio" in text
    assert main(["reproduce", "-o", str(tmp_path / "r.h5"), "-q", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert len(payload["rows"]) == len(s.rows)
    # a second run gives the same numbers bit for bit (compare looks at data, not run times)
    assert arc.compare(tmp_path / "r.h5", path) == []


def test_figures_redrawn_from_the_archive(done, tmp_path):
    pytest.importorskip("matplotlib")
    from moored_body.figures import draw_all

    path, _ = done
    files = draw_all(path, tmp_path / "figs")
    names = sorted(p.rsplit("/", 1)[-1] for p in files)
    expected = [f"fig{n:02d}.png" for n in [*range(3, 20), *range(21, 33), 34, 35, 36]]
    assert names == expected
    for p in files:
        with open(p, "rb") as fh:
            assert fh.read(8) == b"\x89PNG\r\n\x1a\n"
    assert not [n for n in (tmp_path / "figs").iterdir() if n.name.endswith(".tmp")]


def test_plots_without_matplotlib_is_a_clear_error(tmp_path, monkeypatch, capsys):
    import sys

    monkeypatch.setitem(sys.modules, "matplotlib", None)
    assert main(["reproduce", "-o", str(tmp_path / "r.h5"), "-q", "--plots", str(tmp_path / "f")]) == 2
    err = capsys.readouterr().err
    assert "--plots" in err and "plot extra" in err and err.count("\n") == 1
    assert not (tmp_path / "r.h5").exists()  # checked before any work
