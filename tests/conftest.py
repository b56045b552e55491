"""Shared fixtures and paths for the test suite."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

DATA = Path(__file__).parent / "data"


@pytest.fixture(scope="session")
def table2() -> np.ndarray:
    """Table 2 of the report: tension lbf, cable ft, zg ft, pitch, surge, sway-yaw rad/s."""
    return np.loadtxt(DATA / "table2.txt")


@pytest.fixture(scope="session")
def table3() -> np.ndarray:
    """Table 3 of the report (Pierson-Moskowitz characteristics)."""
    return np.loadtxt(DATA / "table3.txt")
