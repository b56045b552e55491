"""The native FMUs in real hosts: fmpy in a virtual environment that holds only fmpy, OSP libcosim with the tidal
current FMU, and a plain C host compiled here with zig cc (no Python in its process), also under valgrind's
memcheck and built with UBSan."""

# ruff: noqa: F811  (the session fixtures are imported from fmu_fixtures and requested as arguments)

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmu_fixtures import STUB, Instance, body3_fmu, body_fmu, fmu_dir, needs_model, tide_fmu, unzipped  # noqa: F401
from moored_body.fmu import build, cosim
from moored_body.fmu import compile as cc

REPO = Path(__file__).resolve().parents[1]
C_HOST = REPO / "fmu" / "examples" / "c_host.c"
linux_x86_64 = pytest.mark.skipif(cc.HOST is None, reason="the C host tests run on linux x86_64")


def _vr(md, name: str) -> int:
    return next(v.valueReference for v in md.modelVariables if v.name == name)


# -- fmpy alone ---------------------------------------------------------------------------------------------------
@pytest.fixture(scope="session")
def fmpy_only_python(tmp_path_factory) -> Path:
    """A fresh virtual environment with only fmpy (and its dependencies) installed, from pip's cache or PyPI."""
    d = tmp_path_factory.mktemp("fmpy_only_venv")
    subprocess.run([sys.executable, "-m", "venv", str(d)], check=True, timeout=300)
    py = d / "bin" / "python"
    r = subprocess.run([str(py), "-m", "pip", "install", "-q", "fmpy"], capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        pytest.skip(f"pip could not install fmpy into a fresh venv: {r.stderr.strip()[-500:]}")
    return py


@pytest.mark.slow
@pytest.mark.parametrize("name", ["MooredBody.fmu", "MooredBody3.fmu"])
def test_fmu_simulates_in_a_venv_with_only_fmpy(fmpy_only_python, fmu_dir, unzipped, name, tmp_path):
    script = textwrap.dedent(f"""
        import importlib.util, json, sys
        assert importlib.util.find_spec("moored_body") is None and importlib.util.find_spec("pythonfmu") is None
        from fmpy import simulate_fmu
        r = simulate_fmu({str(fmu_dir / name)!r}, stop_time=30.0, output_interval=0.05,
                         output=["motion.pitch", "cable.tension"])
        print(json.dumps({{"pitch": r["motion.pitch"].tolist(), "tension": r["cable.tension"].tolist()}}))
    """)
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON")}
    out = subprocess.run([str(fmpy_only_python), "-c", script], capture_output=True, text=True, timeout=600,
                         cwd=tmp_path, env=env)
    assert out.returncode == 0, out.stderr[-2000:]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    md, d = unzipped(name)
    inst = Instance(md, d)
    ref = inst.run([0.05] * 600, ["motion.pitch", "cable.tension"])
    inst.close()
    # fmpy versions step by n * interval or by differences of communication points (last-bit different step
    # sizes): equal to 1e-9 of the range, not bit for bit
    for k, col in (("pitch", 0), ("tension", 1)):
        np.testing.assert_allclose(np.array(got[k][1:]), ref[:, col], rtol=0, atol=1e-9 * np.ptp(ref[:, col]),
                                   err_msg=f"{name}: {k} in the fmpy-only venv differs from in-process")


# -- libcosim ------------------------------------------------------------------------------------------------------
@pytest.mark.slow
def test_libcosim_example_couples_the_tidal_current(fmu_dir):
    pytest.importorskip("libcosimpy")
    structure = fmu_dir / "OspSystemStructure.xml"
    res = cosim.run_system(structure, 20.0, {"body": ["current.speed", "current.direction", "motion.sway",
                                                      "cable.angle"],
                                             "tide": ["current.speed", "current.direction"]})
    assert res.completed, res.error
    assert res.t.size == 400
    b, t = res.values["body"], res.values["tide"]
    # the body's inputs are the tide's outputs (one base step later: libcosim transfers after each step)
    np.testing.assert_array_equal(b["current.speed"][1:], t["current.speed"][:-1])
    np.testing.assert_array_equal(b["current.direction"][1:], t["current.direction"][:-1])
    assert t["current.speed"][0] == pytest.approx(0.4, rel=1e-6)
    assert np.ptp(b["motion.sway"]) > 1e-4 and np.all(np.isfinite(b["cable.angle"]))


@pytest.mark.slow
def test_libcosim_bad_parameter_fails_the_run_without_crashing(fmu_dir, tmp_path):
    pytest.importorskip("libcosimpy")
    code = textwrap.dedent(f"""
        from moored_body.fmu import cosim
        try:
            r = cosim.run_fmu({str(fmu_dir / 'MooredBody.fmu')!r}, 1.0, 0.05, ["motion.pitch"],
                              initial_values={{"case.static_tension": -5.0}})
            print("COMPLETED" if r.completed else "FAILED", r.error)
        except cosim.CosimRunError as exc:
            print("REFUSED", exc)
    """)
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, cwd=tmp_path)
    # the FMU returns fmi2Error with the named message; libcosim (0.10) turns a model error while it applies the
    # initial values into an uncaught cosim::error in its worker and aborts the process: no hang, no silent result,
    # and the FMU's message is what libcosim prints
    if out.returncode == 0:
        assert out.stdout.startswith(("FAILED", "REFUSED")), out.stdout
    else:
        assert "case.static_tension: allowed (0, 12364.9) N. Got: -5.0 N" in out.stderr, out.stderr[-2000:]


# -- the C host ----------------------------------------------------------------------------------------------------
@pytest.fixture(scope="session")
def c_host(tmp_path_factory) -> Path:
    if cc.HOST is None:
        pytest.skip("the C host is built for linux x86_64")
    return build.build_c_program(C_HOST, tmp_path_factory.mktemp("c_host"), name="c_host")


def _run_host(host: Path, binary: Path, guid: str, args: list[str], *, prefix: list[str] = (), timeout=600):
    env = {"PATH": "/usr/bin:/bin"}  # no PYTHONHOME/PYTHONPATH: nothing Python about this process
    return subprocess.run([*prefix, str(host), str(binary), guid, *args], capture_output=True, text=True,
                          timeout=timeout, env=env)


@linux_x86_64
def test_c_host_runs_the_fmu_without_python(c_host, unzipped):
    md, d = unzipped("MooredBody.fmu")
    lib = Path(d) / "binaries" / "linux64" / "MooredBody.so"
    ldd = subprocess.run(["ldd", str(lib)], capture_output=True, text=True).stdout + \
        subprocess.run(["ldd", str(c_host)], capture_output=True, text=True).stdout
    assert "python" not in ldd.lower(), ldd
    pitch, tension, slack = _vr(md, "motion.pitch"), _vr(md, "cable.tension"), _vr(md, "cable.slack_count")
    r = _run_host(c_host, lib, md.guid, ["400", "0.05", "-r", f"{_vr(md, 'waves.amplitude')}=0.5",
                                         "-o", str(pitch), "-o", str(tension), "-O", str(slack)])
    assert r.returncode == 0, r.stderr
    lines = dict(line.split(" ", 1) for line in r.stdout.splitlines())
    assert float(lines["time"]) == pytest.approx(20.0)
    inst = Instance(md, d, params={"waves.amplitude": 0.5})
    ref = inst.run([0.05] * 400, ["motion.pitch", "cable.tension"])[-1]
    inst.close()
    assert float(lines[str(pitch)]) == ref[0] and float(lines[str(tension)]) == ref[1]  # the same binary, bit for bit


@linux_x86_64
def test_c_host_two_instances_side_by_side_are_independent(c_host, unzipped):
    md, d = unzipped("MooredBody.fmu")
    lib = Path(d) / "binaries" / "linux64" / "MooredBody.so"
    pitch = _vr(md, "motion.pitch")
    r1 = _run_host(c_host, lib, md.guid, ["200", "0.05", "-o", str(pitch)])
    r2 = _run_host(c_host, lib, md.guid, ["200", "0.05", "-n", "3", "-o", str(pitch)])
    assert r1.returncode == 0 and r2.returncode == 0, r1.stderr + r2.stderr
    one = [line for line in r1.stdout.splitlines() if line.startswith(f"{pitch} ")]
    three = [line for line in r2.stdout.splitlines() if line.startswith(f"{pitch} ")]
    assert three == one * 3


@linux_x86_64
@pytest.mark.slow
def test_valgrind_memcheck_finds_no_leak_and_no_error(c_host, unzipped):
    if shutil.which("valgrind") is None:
        pytest.skip("valgrind is not installed (apt-get install valgrind)")
    for name, folder in (("MooredBody.fmu", "linux64"), ("MooredBody3.fmu", None)):
        if folder is None:
            continue  # the C host speaks FMI 2; the FMI 3 glue shares mb_instance.c
        md, d = unzipped(name)
        lib = Path(d) / "binaries" / folder / "MooredBody.so"
        r = _run_host(c_host, lib, md.guid,
                      ["100", "0.05", "-c", "4", "-n", "2", "-i", f"{_vr(md, 'waves.kind')}=2",
                       "-i", f"{_vr(md, 'waves.n_components')}=20", "-o", str(_vr(md, "motion.pitch"))],
                      prefix=["valgrind", "--leak-check=full", "--errors-for-leak-kinds=definite",
                              "--error-exitcode=99", "--track-origins=yes"], timeout=1200)
        assert r.returncode == 0, r.stderr[-4000:]
        assert "ERROR SUMMARY: 0 errors" in r.stderr, r.stderr[-4000:]
        assert "definitely lost: 0 bytes" in r.stderr or "no leaks are possible" in r.stderr, r.stderr[-3000:]


@linux_x86_64
@pytest.mark.slow
def test_ubsan_build_runs_clean(tmp_path, unzipped):
    """The body FMU's binary and the host built with -fsanitize=undefined (any undefined behaviour aborts
    the process), run through cycles with irregular seas, errors and state restores."""
    flags = ("-fsanitize=undefined",)  # zig links its UBSan runtime: the first finding panics with a trace
    md, _ = unzipped("MooredBody.fmu")
    with build._Sources("body", allow_stub=STUB) as src:
        job = src.job(2, cc.HOST.zig, "MooredBody.so", extra=flags)
        lib = cc.compile_one(job, tmp_path)
        guid = src.token
    host = build.build_c_program(C_HOST, tmp_path, name="c_host_ubsan", extra=flags)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    for case in (["-i", f"{vr['waves.kind']}=2", "-i", f"{vr['waves.n_components']}=50"],
                 ["-i", f"{vr['settings.cable']}=1", "-i", f"{vr['settings.damping']}=0"],
                 ["-r", f"{vr['case.depth']}=inf", "-r", f"{vr['case.cable_length']}=inf"]):
        r = _run_host(host, lib, guid, ["200", "0.05", "-c", "2", *case, "-o", str(vr["motion.pitch"])])
        assert r.returncode == 0, (case, r.returncode, r.stderr[-2000:])


def test_fmu_zip_holds_no_debug_files(fmu_dir):
    for name in ("MooredBody.fmu", "MooredBody3.fmu", "TidalCurrent.fmu"):
        names = zipfile.ZipFile(fmu_dir / name).namelist()
        assert not [n for n in names if n.endswith((".pdb", ".lib", ".a", ".exp", ".py", ".pyc"))], names
