"""Seaway statistics in other spectra and short-crested seas (issue 11, part 3): the long-crested limit equals
today's results, spreading sums over directions, JONSWAP gamma = 1 equals Eq. (13) at its Tp."""

from __future__ import annotations

import numpy as np
import pytest

from moored_body import scheme_a
from moored_body.frequency.rao import MODES
from moored_body.frequency.seaway import significant
from moored_body.model import spectra as sp
from moored_body.model.units import DEG, FT
from moored_body.model.waves import pm_characteristics

HS = np.array([10.0, 20.0]) * FT


@pytest.mark.parametrize("damping", ["equivalent", "stochastic"])
def test_long_crested_limit_equals_todays_results(damping):
    case = scheme_a(heading=150 * DEG)
    base = significant(case, HS, damping=damping)
    one = significant(case, HS, damping=damping, spreading=sp.Spreading(kind="cos-2s", n_directions=1))
    narrow = significant(case, HS, damping=damping, spreading=sp.Spreading(kind="cos-2s", exponent=100.0,
                                                                            n_directions=41))
    for m in MODES:
        np.testing.assert_array_equal(one.significant[m], base.significant[m], err_msg=f"{m}: one direction")
        np.testing.assert_allclose(narrow.significant[m], base.significant[m], rtol=0.03,
                                   err_msg=f"{m}: cos-2s, s = 100 against long-crested")


@pytest.mark.parametrize("damping", ["equivalent", "stochastic"])
def test_spreading_sums_response_variances_over_directions(damping):
    """Head seas excite no sway or yaw long-crested; spread, they do, and the variance is the weighted sum of
    the long-crested variances at the turned headings (equivalent linearisation at a fixed C_D A)."""
    case = scheme_a()
    spread = sp.Spreading(kind="cos-n", exponent=2.0, n_directions=7)
    sw = significant(case, HS, damping=damping, spreading=spread)
    assert np.all(sw.significant["sway"] > 0) and np.all(sw.significant["yaw"] > 0)
    assert np.all(sw.converged)
    if damping == "equivalent":
        th, w = spread.directions()
        parts = [significant(case.replace(heading=float(np.angle(np.exp(1j * (np.pi + t))))), HS) for t in th]
        for m in MODES:
            var = sum(wk * (p.significant[m] / 2) ** 2 for wk, p in zip(w, parts))
            np.testing.assert_allclose((sw.significant[m] / 2) ** 2, var, rtol=1e-12, err_msg=m)


def test_jonswap_gamma1_seaway_equals_eq13_seaway():
    case = scheme_a()
    hs = np.array([15.0 * FT])
    tp = float(pm_characteristics(hs)["peak_period"][0])
    a = significant(case, hs)
    b = significant(case, hs, spectrum=sp.Jonswap(tp=tp, gamma=1.0))
    for m in MODES:
        np.testing.assert_allclose(b.significant[m], a.significant[m], rtol=1e-3, err_msg=m)


def test_jonswap_peaked_at_the_pitch_resonance_raises_pitch():
    """Tp at the pitch resonance (0.32 rad/s): the same Hs with gamma = 5 puts more energy there."""
    case = scheme_a()
    tp = 2 * np.pi / 0.32
    a = significant(case, HS, spectrum=sp.Jonswap(tp=tp, gamma=1.0))
    b = significant(case, HS, spectrum=sp.Jonswap(tp=tp, gamma=5.0))
    assert np.all(b.significant["pitch"] > 1.2 * a.significant["pitch"])
