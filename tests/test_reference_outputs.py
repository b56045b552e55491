"""Behaviour kept: every recorded CLI answer and ``reproduce --json`` equal the reference files.

The files in ``tests/data/reference/`` were recorded by ``record.py`` there, before the package was split
into layers (issue 10).  A change that alters numbers on purpose re-records them in the same commit and says
why in its message and in ``CHANGELOG.md``.
"""

from __future__ import annotations

import contextlib
import io
import json
import sys
from pathlib import Path

import pytest

REFERENCE = Path(__file__).resolve().parent / "data" / "reference"
sys.path.insert(0, str(REFERENCE))
from record import INVOCATIONS  # noqa: E402  (the one list of recorded invocations)

from moored_body.cli import main  # noqa: E402


def _run(args: list[str]) -> dict:
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        rc = main(args)
    assert rc in (0, None), f"moored-body {' '.join(args)} exited {rc}"
    return json.loads(out.getvalue())


def _diff(ref, new, path="") -> list[str]:
    """Paths at which two JSON values differ (exactly: same algorithm, same numbers)."""
    if isinstance(ref, dict) and isinstance(new, dict):
        out = [f"{path}/{k}: missing in new" for k in ref if k not in new]
        out += [f"{path}/{k}: not in reference" for k in new if k not in ref]
        for k in ref.keys() & new.keys():
            out += _diff(ref[k], new[k], f"{path}/{k}")
        return out
    if isinstance(ref, list) and isinstance(new, list):
        if len(ref) != len(new):
            return [f"{path}: length {len(ref)} -> {len(new)}"]
        return [d for i, (a, b) in enumerate(zip(ref, new)) for d in _diff(a, b, f"{path}[{i}]")]
    return [] if ref == new else [f"{path}: {ref!r} -> {new!r}"]


@pytest.mark.parametrize("name", sorted(INVOCATIONS))
def test_cli_json_unchanged(name):
    ref = json.loads((REFERENCE / f"{name}.json").read_text())
    diffs = _diff(ref, _run(INVOCATIONS[name]))
    assert not diffs, f"moored-body {' '.join(INVOCATIONS[name])}:\n" + "\n".join(diffs[:20])


def test_reproduce_json_unchanged(tmp_path):
    ref = json.loads((REFERENCE / "reproduce.json").read_text())
    new = _run(["reproduce", "--json", "-q", "-o", str(tmp_path / "r.h5")])
    new["archive"] = "<archive>"
    diffs = _diff(ref, new)
    assert not diffs, "moored-body reproduce --json:\n" + "\n".join(diffs[:20])
