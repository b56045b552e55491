"""Build the FMI 2.0 Co-Simulation FMUs with pythonfmu and complete their model descriptions.

``build_fmu`` writes ``MooredBody.fmu``: the slave :mod:`moored_body.fmu.moored_body_slave`, a
copy of the ``moored_body`` core sources and pythonfmu's runtime (its Python files and its
``binaries/<platform>`` wrapper library, which pythonfmu ships for linux64 and win64).

Bundling.  pythonfmu imports a slave by module name into the host's single Python interpreter,
after putting the FMU's ``resources`` folder first on ``sys.path``.  Two FMUs whose slaves share a
module name therefore share the first one imported (pythonfmu issue 228), and a ``moored_body``
the host has already imported would shadow the bundled one.  So the build gives everything a
name that carries a hash of what is bundled: the slave module ``moored_body_slave_<hash>`` and
the package copy ``moored_body_<hash>`` (the core uses relative imports only, so a copy under
another name works unchanged; absolute self-imports are rejected at build time).  The copy's
``__init__`` is replaced by a minimal one, so the FMU imports only what ``time_domain`` needs
(numpy, scipy), not the optional dependencies the full package may pull in.  Identical sources
give identical names, so two instances of the same FMU share one import, as they should.

Model description.  pythonfmu writes no units; ``complete_model_description`` adds the
``UnitDefinitions`` (SI units with their ``BaseUnit`` exponents and the report's display units:
ft, lbf, deg, knot, ...), a ``unit`` (and ``displayUnit`` where one fits) on every Real
variable, the ``InitialUnknowns`` of the model structure, and writes non-finite start values as
XML Schema doubles (``INF``).  The FMU is written to a temporary file and renamed into place.
"""

from __future__ import annotations

import hashlib
import importlib
import logging
import os
import re
import sys
import tempfile
import zipfile
from collections.abc import Mapping
from pathlib import Path
from xml.dom.minidom import parseString
from xml.etree import ElementTree as ET

from ..model.errors import MooredBodyError
from ..model.units import DEG, FT, KNOT, LBF, SLUG
from ..studies.archive import atomic_write

logger = logging.getLogger(__name__)

HERE = Path(__file__).resolve().parent
BODY_SLAVE = HERE / "moored_body_slave.py"
TIDAL_SLAVE = HERE / "examples" / "tidal_current.py"
SYSTEM_STRUCTURE = HERE / "examples" / "OspSystemStructure.xml"

#: SI unit -> (BaseUnit exponents, {display unit: factor}); display value = factor * SI value
UNIT_DEFINITIONS: dict[str, tuple[dict[str, int], dict[str, float]]] = {
    "1": ({}, {}),
    "m": ({"m": 1}, {"ft": 1.0 / FT}),
    "rad": ({"rad": 1}, {"deg": 1.0 / DEG}),
    "s": ({"s": 1}, {"h": 1.0 / 3600.0}),
    "N": ({"kg": 1, "m": 1, "s": -2}, {"lbf": 1.0 / LBF}),
    "N.m": ({"kg": 1, "m": 2, "s": -2}, {"lbf.ft": 1.0 / (LBF * FT)}),
    "m/s": ({"m": 1, "s": -1}, {"knot": 1.0 / KNOT, "ft/s": 1.0 / FT}),
    "rad/s": ({"rad": 1, "s": -1}, {"deg/s": 1.0 / DEG}),
    "kg/m": ({"kg": 1, "m": -1}, {"slug/ft": FT / SLUG}),
    "kg.m2": ({"kg": 1, "m": 2}, {"slug.ft2": 1.0 / (SLUG * FT**2)}),
}

#: FMI 2.0 order of the children of fmiModelDescription
_MD_ORDER = ("ModelExchange", "CoSimulation", "UnitDefinitions", "TypeDefinitions", "LogCategories",
             "DefaultExperiment", "VendorAnnotations", "ModelVariables", "ModelStructure")


class FmuBuildError(MooredBodyError):
    """The FMU could not be built (missing pythonfmu, bad sources, unwritable destination)."""


def _hash(files: Mapping[str, bytes]) -> str:
    h = hashlib.sha256()
    for name in sorted(files):
        h.update(name.encode() + b"\0" + files[name] + b"\0")
    return h.hexdigest()[:12]


def core_sources(package_dir: Path | None = None) -> dict[str, bytes]:
    """The ``moored_body`` physics to bundle: the package's own modules and the physics layers the time-domain
    model imports (model, frequency, current, time_domain), keyed by their path in the package."""
    if package_dir is None:
        package_dir = Path(importlib.import_module("moored_body").__file__).resolve().parent
    root = Path(package_dir)
    paths = sorted(root.glob("*.py")) + sorted(p for layer in ("model", "frequency", "current", "time_domain")
                                              for p in (root / layer).glob("*.py"))
    files = {p.relative_to(root).as_posix(): p.read_bytes() for p in paths}
    if "time_domain/simulator.py" not in files:
        raise FmuBuildError(f"{package_dir}: moored_body.time_domain is missing; the FMU needs the time-domain model")
    absolute = re.compile(rb"^\s*(from|import)\s+moored_body\b", re.MULTILINE)
    for name, text in files.items():
        if absolute.search(text):
            raise FmuBuildError(f"{name}: absolute import of moored_body; the bundled copy needs relative imports")
    return files


def _minimal_init(init_source: bytes) -> bytes:
    m = re.search(rb"^__version__\s*=\s*['\"]([^'\"]+)['\"]", init_source, re.MULTILINE)
    version = m.group(1).decode() if m else "0"
    return (f'"""moored_body core sources bundled in an FMU (only the modules the FMU imports are loaded)."""\n\n'
            f'__version__ = "{version}"\n').encode()


def complete_model_description(xml: bytes, units: Mapping[str, tuple[str, str | None]]) -> bytes:
    """Add UnitDefinitions, unit/displayUnit attributes and InitialUnknowns to a model description.

    Parameters
    ----------
    xml : bytes
        modelDescription.xml as written by pythonfmu.
    units : mapping
        FMI variable name -> (SI unit, display unit or None) for every Real variable.
    """
    root = ET.fromstring(xml)
    for e in root.iter():  # drop pythonfmu's pretty-printing, re-indented below
        if e.text is not None and not e.text.strip():
            e.text = None
        if e.tail is not None and not e.tail.strip():
            e.tail = None
    used: dict[str, set[str]] = {}
    variables = root.find("ModelVariables")
    for sv in variables.findall("ScalarVariable"):
        name = sv.get("name")
        real = sv.find("Real")
        for typed in sv:
            start = typed.get("start")
            if start is not None and start.lower() in ("inf", "-inf", "nan"):
                typed.set("start", {"inf": "INF", "-inf": "-INF", "nan": "NaN"}[start.lower()])
        if real is None:
            continue
        if name not in units:
            raise FmuBuildError(f"{name}: Real variable without a unit")
        unit, display = units[name]
        if unit not in UNIT_DEFINITIONS:
            raise FmuBuildError(f"{name}: unit {unit!r} is not in UNIT_DEFINITIONS")
        attrs = {"unit": unit}
        if display is not None:
            if display not in UNIT_DEFINITIONS[unit][1]:
                raise FmuBuildError(f"{name}: display unit {display!r} is not defined for {unit!r}")
            attrs["displayUnit"] = display
        # FMI attribute order: declaredType, quantity, unit, displayUnit, ..., start
        old = dict(real.attrib)
        real.attrib.clear()
        real.attrib.update(attrs)
        real.attrib.update(old)
        used.setdefault(unit, set())

    unit_defs = ET.Element("UnitDefinitions")
    for unit in sorted(used):
        base, displays = UNIT_DEFINITIONS[unit]
        u = ET.SubElement(unit_defs, "Unit", name=unit)
        ET.SubElement(u, "BaseUnit", {k: str(v) for k, v in base.items()})
        for dname, factor in displays.items():
            ET.SubElement(u, "DisplayUnit", name=dname, factor=repr(factor))
    for old in root.findall("UnitDefinitions"):
        root.remove(old)
    root.append(unit_defs)

    # InitialUnknowns: every output whose initial is calculated (FMI 2.0, 2.2.8)
    structure = root.find("ModelStructure")
    for old in structure.findall("InitialUnknowns"):
        structure.remove(old)
    outputs = structure.find("Outputs")
    if outputs is not None and len(outputs):
        init = ET.SubElement(structure, "InitialUnknowns")
        svs = variables.findall("ScalarVariable")
        for unknown in outputs.findall("Unknown"):
            sv = svs[int(unknown.get("index")) - 1]
            if sv.get("initial", "calculated") in ("calculated", "approx"):
                ET.SubElement(init, "Unknown", index=unknown.get("index"))
        if not len(init):
            structure.remove(init)

    children = sorted(root, key=lambda e: _MD_ORDER.index(e.tag) if e.tag in _MD_ORDER else len(_MD_ORDER))
    for c in list(root):
        root.remove(c)
    root.extend(children)
    return parseString(ET.tostring(root, encoding="UTF-8")).toprettyxml(indent="  ", encoding="UTF-8")


def _rewrite_zip(src: Path, dest: Path, model_description: bytes) -> None:
    """Copy the FMU zip ``src`` to ``dest`` atomically (:func:`archive.atomic_write`) with a new
    modelDescription.xml."""
    dest.parent.mkdir(parents=True, exist_ok=True)

    def write(tmp: str) -> None:
        with zipfile.ZipFile(src) as zin, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
            for item in zin.infolist():
                if item.filename == "modelDescription.xml":
                    continue
                zout.writestr(item.filename, zin.read(item.filename), compress_type=zipfile.ZIP_DEFLATED)
            zout.writestr("modelDescription.xml", model_description)

    atomic_write(dest, write)


def _build(slave: Path, module_base: str, dest: Path, bundle: Mapping[str, bytes] | None,
           options: Mapping[str, str]) -> Path:
    try:
        from pythonfmu.builder import FmuBuilder
    except ImportError as exc:  # pragma: no cover - pythonfmu is an install extra
        raise FmuBuildError("pythonfmu is needed to build the FMU: pip install 'moored-body[fmu]'") from exc
    if not FmuBuilder.has_binary():
        raise FmuBuildError("pythonfmu has no wrapper binary for this platform")
    import pythonfmu

    slave_src = slave.read_text()
    files = {f"pkg/{k}": v for k, v in (bundle or {}).items()}
    files["slave"] = slave_src.encode()
    files["pythonfmu"] = pythonfmu.__version__.encode()
    digest = _hash(files)
    module = f"{module_base}_{digest}"
    package = f"moored_body_{digest}"
    if bundle is not None:
        pattern = re.compile(r'^_PACKAGE = "moored_body"$', re.MULTILINE)
        if len(pattern.findall(slave_src)) != 1:
            raise FmuBuildError(f"{slave}: expected one line '_PACKAGE = \"moored_body\"' to rewrite")
        slave_src = pattern.sub(f'_PACKAGE = "{package}"', slave_src)

    dest = Path(dest)
    if dest.exists() and not dest.is_dir():
        raise FmuBuildError(f"-o: allowed a directory. Got: {dest} (a file)")
    saved_path = list(sys.path)
    saved_modules = set(sys.modules)
    with tempfile.TemporaryDirectory(prefix="moored_body_fmu_") as tmp:
        stage = Path(tmp) / "stage"
        stage.mkdir()
        script = stage / f"{module}.py"
        script.write_text(slave_src)
        project_files = []
        if bundle is not None:
            pkg = stage / package
            pkg.mkdir()
            for name, text in bundle.items():
                (pkg / name).parent.mkdir(parents=True, exist_ok=True)
                (pkg / name).write_bytes(_minimal_init(bundle["version.py"]) if name == "__init__.py" else text)
            project_files.append(pkg)
        out = Path(tmp) / "out"
        try:
            raw = FmuBuilder.build_FMU(script, dest=out, project_files=project_files, **options)
            units = sys.modules[module].UNITS
        except MooredBodyError:
            raise
        except Exception as exc:
            raise FmuBuildError(f"pythonfmu could not build {slave.name}: {type(exc).__name__}: {exc}") from exc
        finally:
            sys.path[:] = saved_path  # pythonfmu leaves the staging folder on sys.path
            for name in set(sys.modules) - saved_modules:  # and its imports point into it
                if name == module or name.split(".")[0] == package:
                    del sys.modules[name]
        with zipfile.ZipFile(raw) as z:
            md = complete_model_description(z.read("modelDescription.xml"), units)
        target = dest / raw.name
        _rewrite_zip(raw, target, md)
    logger.info("wrote %s (module %s)", target, module)
    return target


def build_fmu(dest: str | os.PathLike = ".", *, package_dir: str | os.PathLike | None = None) -> Path:
    """Build ``MooredBody.fmu`` into the directory ``dest``; return its path.

    Parameters
    ----------
    dest : path
        Output directory (created if missing).
    package_dir : path, optional
        Folder of the ``moored_body`` sources to bundle (default: the imported package).
    """
    bundle = core_sources(None if package_dir is None else Path(package_dir))
    return _build(BODY_SLAVE, "moored_body_slave", Path(dest), bundle,
                  {"needsExecutionTool": "true", "canHandleVariableCommunicationStepSize": "true",
                   "canGetAndSetFMUstate": "true", "canSerializeFMUstate": "true",
                   "canBeInstantiatedOnlyOncePerProcess": "false"})


def build_tidal_current_fmu(dest: str | os.PathLike = ".") -> Path:
    """Build ``TidalCurrent.fmu`` (the example's current source) into ``dest``; return its path."""
    return _build(TIDAL_SLAVE, "moored_body_tidal_current", Path(dest), None,
                  {"needsExecutionTool": "true", "canHandleVariableCommunicationStepSize": "true",
                   "canBeInstantiatedOnlyOncePerProcess": "false"})


def build_example(dest: str | os.PathLike) -> Path:
    """Build both FMUs and copy the example's OspSystemStructure.xml into ``dest``; return its path."""
    dest = Path(dest)
    build_fmu(dest)
    build_tidal_current_fmu(dest)
    target = dest / SYSTEM_STRUCTURE.name
    atomic_write(target, lambda tmp: Path(tmp).write_bytes(SYSTEM_STRUCTURE.read_bytes()))
    return target


__all__ = ["build_fmu", "build_tidal_current_fmu", "build_example", "complete_model_description",
           "core_sources", "FmuBuildError", "UNIT_DEFINITIONS"]
