"""Record the reference outputs that the layering must leave unchanged (issue 10).

Run from the repository root, ``python tests/data/reference/record.py``: writes one JSON file per CLI
invocation of ``INVOCATIONS`` and ``reproduce.json`` into this folder.  ``tests/test_reference_outputs.py``
runs the same invocations and compares.  A later change that alters numbers on purpose re-records these files
in the same commit and says why.
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent

#: name -> moored-body arguments (every command's JSON on a set of cases)
INVOCATIONS: dict[str, list[str]] = {
    "natural_nominal": ["natural-frequencies", "--json"],
    "natural_us_50ft": ["natural-frequencies", "--units", "us", "--cable-length", "50", "--json"],
    "natural_deep": ["natural-frequencies", "--cable-length", "inf", "--depth", "inf", "--json"],
    "rao_omega_beam": ["rao", "--omega", "0.3", "0.325", "0.35", "--heading", "1.5708", "--json"],
    "rao_us_wavelength": ["rao", "--units", "us", "--wavelength-min", "200", "--wavelength-max", "2000",
                          "--points", "11", "--cda", "1.0", "--json"],
    "rao_us_400ft": ["rao", "--units", "us", "--depth", "400", "--cable-length", "300", "--tension", "120",
                     "--points", "7", "--json"],
    "seaway_us": ["seaway", "--units", "us", "--depth", "400", "--cable-length", "300", "--hs", "10", "20", "25",
                  "--envelope", "--json"],
    "seaway_stochastic": ["seaway", "--units", "us", "--hs", "25", "--damping", "stochastic", "--json"],
    "spectrum_us": ["spectrum", "--units", "us", "--hs", "10", "--json"],
    "coefficients_us": ["coefficients", "--units", "us", "--wavelength", "600", "--heading", "135", "--json"],
    "stability_deep": ["stability", "--units", "us", "--zg", "-0.19", "--cable-length", "inf", "--json"],
    "stability_50ft": ["stability", "--units", "us", "--cable-length", "50", "--speed", "1", "--json"],
    "current_regular": ["current", "--units", "us", "--speed", "0.5", "1", "2", "3", "--wave-amplitude", "3",
                        "--omega", "0.4", "--json"],
    "current_pm": ["current", "--units", "us", "--speed", "0.25", "0.5", "0.9", "--hs", "10", "--json"],
    "current_tensions": ["current", "--units", "us", "--speed", "0.5", "1", "1.5", "2", "--tensions", "20", "60",
                         "100", "--json"],
}


def run(args: list[str]) -> dict:
    """The parsed JSON of ``moored-body ARGS`` (run as ``python -m moored_body``)."""
    out = subprocess.run([sys.executable, "-m", "moored_body", *args], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def run_reproduce() -> dict:
    """``moored-body reproduce --json`` into a temporary archive; the archive path is blanked."""
    with tempfile.TemporaryDirectory() as tmp:
        data = run(["reproduce", "--json", "-o", str(Path(tmp) / "reproduce.h5")])
    data["archive"] = "<archive>"
    return data


def main() -> None:
    for name, args in INVOCATIONS.items():
        (HERE / f"{name}.json").write_text(json.dumps(run(args), indent=1, sort_keys=True) + "\n")
    (HERE / "reproduce.json").write_text(json.dumps(run_reproduce(), indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    main()
