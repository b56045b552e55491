"""Generate the JONSWAP reference values of ``jonswap_wavespectra.json`` once, with the wavespectra package.

Not a test and not a dependency: run by hand in an environment that has wavespectra 4.9.0, e.g.
``pip install --no-deps --target /tmp/ws wavespectra==4.9.0; PYTHONPATH=/tmp/ws python generate_wavespectra.py``.
``wavespectra.construct.frequency.jonswap`` gives ``E(f)`` (m^2/Hz) of Hasselmann et al. (1973): unscaled with
Phillips' ``alpha = 0.0081``, and scaled to ``hs`` by its own integration on the grid it is given (a fine grid
here, so the scaling is accurate to about 1e-6).
"""

import json
from pathlib import Path

import numpy as np
import wavespectra
from wavespectra.construct.frequency import jonswap

CASES = [(10.0, 1.0, 2.0), (10.0, 3.3, 2.0), (8.0, 7.0, 4.0), (14.0, 2.0, 6.0)]  # (Tp s, gamma, Hs m)
freq = np.linspace(0.01, 1.0, 4951)  # the fine grid the scaling integrates on
keep = slice(None, None, 30)  # stored: every 30th point
out = {"source": f"wavespectra {wavespectra.__version__}, construct.frequency.jonswap", "freq_hz": freq[keep].tolist(),
       "cases": []}
for tp, gamma, hs in CASES:
    raw = jonswap(freq, fp=1.0 / tp, gamma=gamma).values
    sc = jonswap(freq, fp=1.0 / tp, gamma=gamma, hs=hs).values
    out["cases"].append({"tp": tp, "gamma": gamma, "hs": hs, "efth_alpha_0p0081": raw[keep].tolist(),
                         "efth_scaled_to_hs": sc[keep].tolist()})
Path(__file__).with_name("jonswap_wavespectra.json").write_text(json.dumps(out) + "\n")
