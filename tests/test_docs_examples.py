"""Every Python example of README.md and docs/*.md runs as a script (extracted from the Markdown).

The examples of one file run in order, each as its own script (``python example.py``, so ``__name__ ==
"__main__"`` and worker processes re-import it as they would a user's file), in one fresh folder: a later
example may use the files an earlier one wrote (docs/archive.md's xarray example reads the archive its
first example writes).
"""

from __future__ import annotations

import importlib.util
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
FENCE = re.compile(r"^```python[ \t]*\n(.*?)^```[ \t]*$", re.S | re.M)
#: modules an example may need that are optional extras: the example is skipped, with the reason, without them
OPTIONAL = ("xarray", "h5netcdf", "matplotlib", "dask", "distributed", "textual", "fmpy")


def python_examples(path: Path) -> list[str]:
    return FENCE.findall(path.read_text(encoding="utf-8"))


def test_the_docs_have_python_examples():
    found = {p.name: len(python_examples(p)) for p in DOCS}
    assert found.get("archive.md", 0) >= 2, f"docs/archive.md python examples: {found}"
    assert found.get("README.md", 0) >= 1, f"README.md python examples: {found}"


def test_extraction_reads_the_fences_exactly():
    text = "intro\n```python\nprint(1)\n```\n```sh\nls\n```\n```python\nx = 2\nprint(x)\n```\n"
    p = Path(os.environ.get("TMPDIR", "/tmp")) / "moored_body_fence_check.md"
    p.write_text(text)
    try:
        assert python_examples(p) == ["print(1)\n", "x = 2\nprint(x)\n"]
    finally:
        p.unlink()


@pytest.mark.parametrize("doc", [p for p in DOCS if python_examples(p)], ids=lambda p: p.name)
def test_python_examples_run_as_scripts(doc, tmp_path):
    for i, code in enumerate(python_examples(doc)):
        missing = [m for m in OPTIONAL if re.search(rf"^\s*(import|from) {m}\b", code, re.M)
                   and importlib.util.find_spec(m) is None]
        if missing:
            pytest.skip(f"{doc.name} example {i + 1} needs {', '.join(missing)}")
        script = tmp_path / f"{doc.stem}_example_{i + 1}.py"
        script.write_text(code, encoding="utf-8")
        proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True,
                              timeout=600, env={**os.environ, "MPLBACKEND": "Agg"})
        assert proc.returncode == 0, (f"{doc.name} python example {i + 1} (saved as {script.name}) exited "
                                      f"{proc.returncode}:\n--- code ---\n{code}\n"
                                      f"--- stderr ---\n{proc.stderr[-3000:]}")
