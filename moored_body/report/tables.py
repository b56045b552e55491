"""The report's tables as package data (``data/table2.txt``, ``data/table3.txt``); the tests read the same files."""

from __future__ import annotations

from functools import cache
from importlib import resources

import numpy as np


@cache
def _load(name: str) -> np.ndarray:
    with resources.files(__package__).joinpath("data", name).open("r") as fh:
        arr = np.loadtxt(fh)
    arr.setflags(write=False)
    return arr


def table2() -> np.ndarray:
    """Table 2, "Resonant Frequencies of the Moored Body Scheme A", 16 rows: static tension T_s (lbf), cable
    length h_B (ft, inf = infinite), z_G (ft), pitch, surge, sway-yaw natural frequencies (rad/s)."""
    return _load("table2.txt")


def table3() -> np.ndarray:
    """Table 3, "The Pierson-Moskowitz Sea Spectrum": sea state, h_1/3 (ft), significant range of periods low and
    high (s), period of maximum energy (s), average period (s), average wavelength (ft)."""
    return _load("table3.txt")


__all__ = ["table2", "table3"]
