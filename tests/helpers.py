"""Assertion helpers shared by the tests (not a test module): a failure names the element and its value.

``numpy.testing.assert_allclose`` covers closeness; these cover boolean conditions over arrays
(``assert np.all(cond)``) and exact equality of arrays (``assert np.array_equal(a, b)``), whose bare
forms only say ``assert False``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

#: How many failing elements a message lists.
MAX_SHOWN = 5


def _format_index(index: tuple[int, ...], axes: Sequence[str] | None) -> str:
    if axes is None:
        return "[" + ", ".join(str(i) for i in index) + "]"
    return "[" + ", ".join(f"{name}={i}" for name, i in zip(axes, index, strict=True)) + "]"


def assert_all(condition, what: str, *, axes: Sequence[str] | None = None, **values) -> None:
    """Assert that every element of the boolean array ``condition`` is true (``np.all(condition)``).

    Parameters
    ----------
    condition : array_like of bool
        The element-wise condition, computed by the caller exactly as the test states it.
    what : str
        What the condition means (the start of the failure message).
    axes : sequence of str, optional
        Names of the axes of ``condition``, used to label the failing indices.
    **values : array_like
        Arrays broadcastable to ``condition``'s shape whose values at the failing elements the
        message shows (the operands of the comparison, a coordinate such as the speed).

    Raises
    ------
    AssertionError
        Naming how many elements fail and, for the first ``MAX_SHOWN``, their index and values.
    """
    cond = np.asarray(condition)
    if cond.dtype != np.bool_:
        raise TypeError(f"assert_all: condition must be boolean, got dtype {cond.dtype}")
    if axes is not None and len(axes) != cond.ndim:
        raise TypeError(f"assert_all: {len(axes)} axis names for a {cond.ndim}-d condition")
    if cond.all():
        return
    bad = np.argwhere(~cond)  # (n_bad, ndim); a 0-d condition gives one empty index
    shown = {k: np.broadcast_to(np.asarray(v), cond.shape) for k, v in values.items()}
    rows = []
    for index in map(tuple, bad[:MAX_SHOWN]):
        vals = ", ".join(f"{k}={v[index].item()!r}" for k, v in shown.items())
        rows.append(f"{_format_index(index, axes)} {vals}".rstrip())
    more = f" (and {len(bad) - MAX_SHOWN} more)" if len(bad) > MAX_SHOWN else ""
    raise AssertionError(f"{what}: fails at {len(bad)} of {cond.size} elements: " + "; ".join(rows) + more)


def assert_equal_elements(actual, desired, what: str, *, axes: Sequence[str] | None = None) -> None:
    """Assert ``np.array_equal(actual, desired)``: the same shape and every element ``==`` (NaN never
    equals NaN, unlike ``numpy.testing.assert_array_equal``), naming the first elements that differ.

    Parameters
    ----------
    actual, desired : array_like
        The arrays compared.
    what : str
        What is compared (the start of the failure message).
    axes : sequence of str, optional
        Names of the axes, used to label the differing indices.
    """
    a, d = np.asarray(actual), np.asarray(desired)
    if a.shape != d.shape:
        raise AssertionError(f"{what}: shapes differ, actual {a.shape}, desired {d.shape}")
    assert_all(a == d, what, axes=axes, actual=a, desired=d)


def cylinder_toml(*, name: str = "cylinder with hemispherical ends", heading: float | None = None,
                  depth: float = 40.0, cable_length: float = 8.0, current: str | None = None) -> str:
    """The tests' second hull as a case file (SI): a 3.4 m cylinder of radius 0.3 m with hemispherical ends,
    500 N net buoyancy, its CG 2 cm aft of mid-length, k_G = 1.1 m; ``current`` the ``[current]`` source."""
    head = f"heading = {heading!r}\n" if heading is not None else ""
    cur = f'[current]\ncoefficients = "{current}"\n' if current is not None else ""
    return (f'name = "{name}"\nunits = "si"\n{head}[hull]\nlength = 4.0\nradius = 0.3\n'
            'nose = { shape = "ellipsoid", length = 0.3 }\ntail = { shape = "ellipsoid", length = 0.3 }\n'
            "[body]\nstatic_tension = 500.0\nzg = -0.05\ncg_from_nose = 2.02\ngyration_radius = 1.1\n"
            f"[mooring]\ndepth = {depth!r}\ncable_length = {cable_length!r}\n{cur}")
