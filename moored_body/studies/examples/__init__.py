"""Example study definitions installed with the package (``moored-body examples`` lists and copies them).

Each example is a TOML study file (the format of ``docs/archive.md``) with a comment header saying what it
computes; :func:`names`, :func:`path` and :func:`text` find them wherever the package is installed.
"""

from __future__ import annotations

import os
import shutil
from importlib import resources

from ...model.errors import MooredBodyError


def names() -> list[str]:
    """The example names (file names without ``.toml``), sorted."""
    return sorted(p.name[:-5] for p in resources.files(__name__).iterdir() if p.name.endswith(".toml"))


def _check(name: str) -> str:
    base = name[:-5] if name.endswith(".toml") else name
    if base not in names():
        raise MooredBodyError(f"example: allowed one of {', '.join(names())}. Got: {name!r}")
    return base


def text(name: str) -> str:
    """The TOML text of an example."""
    return resources.files(__name__).joinpath(_check(name) + ".toml").read_text(encoding="utf-8")


def summary(name: str) -> str:
    """The first line of the example's comment header (what it computes)."""
    for line in text(name).splitlines():
        if line.startswith("#"):
            return line.lstrip("# ").rstrip()
    return ""


def copy(name: str, folder, *, overwrite: bool = False) -> str:
    """Copy an example into ``folder`` (which must exist); returns the new file's path.

    An existing file is kept unless ``overwrite``: a :class:`MooredBodyError` names it.
    """
    base = _check(name)
    folder = os.fspath(folder)
    if not os.path.isdir(folder):
        raise MooredBodyError(f"--copy: allowed an existing folder. Got: {folder!r}")
    dest = os.path.join(folder, base + ".toml")
    if os.path.exists(dest) and not overwrite:
        raise MooredBodyError(f"--copy: {dest} exists; allowed a folder without it, or --force to overwrite. "
                              f"Got: {folder!r}")
    with resources.as_file(resources.files(__name__).joinpath(base + ".toml")) as src:
        shutil.copyfile(src, dest)
    return dest


__all__ = ["names", "text", "summary", "copy"]
