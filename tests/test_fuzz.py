"""Hypothesis fuzz tests (issue 12): every CLI command's numeric options and study files.

Properties: no traceback (only a refusal or an answer), no exit 0 with NaN in the output, and every
refusal in the one format of :func:`moored_body.model.errors.refusal` (``name: allowed ... Got: ...``).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import re

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from moored_body.cli.main import main
from moored_body.model.errors import REFUSAL_RE
from moored_body.studies import definition as S

#: numbers a user may type: typical, edge, absurd, non-finite; and a few non-numbers
NUMBERS = st.one_of(
    st.sampled_from(["nan", "inf", "-inf", "0", "-0", "1e308", "-1e308", "1e-300", "1e-80", "1e155", "abc", "",
                     "0x10", "1_0"]),
    st.floats(min_value=-1e4, max_value=1e4, allow_nan=False).map(repr),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(min_value=-5, max_value=200_000).map(str),
    st.floats(min_value=0.01, max_value=10.0).map(repr),  # mostly in range: answers, not only refusals
)
CASE_OPTIONS = ["--depth", "--cable-length", "--submergence", "--tension", "--snap-tension", "--heading", "--zg",
                "--attachment-offset", "--cd"]
COMMANDS = {
    "natural-frequencies": [],
    "rao": ["--cda", "--wavelength-min", "--wavelength-max", "--points", "--omega"],
    "seaway": ["--hs", "--cda", "--duration", "--omega-min", "--omega-max", "--points"],
    "spectrum": ["--hs"],
    "coefficients": ["--wavelength"],
    "stability": ["--speed"],
    "current": ["--speed", "--wave-amplitude", "--omega", "--oscillation-velocity", "--hs", "--cda", "--tensions"],
}
REQUIRED = {"seaway": ["--hs=3"], "spectrum": ["--hs=3"], "coefficients": ["--wavelength=100"],
            "current": ["--speed=1"]}
COUNTS: dict[str, int] = {}


def _run(argv: list[str]) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            rc = main(argv)
        except SystemExit as exc:  # argparse usage errors
            rc = exc.code
    return rc, out.getvalue(), err.getvalue()


def _check(argv: list[str], rc: int, out: str, err: str, json_mode: bool) -> None:
    assert "Traceback" not in err, (argv, err)
    if rc == 0:
        if json_mode:
            json.loads(out)  # strict JSON (no NaN literal); documented nulls are "not applicable" fields
        else:
            assert not re.search(r"\bnan\b", out, re.I), (argv, out[:2000])
        COUNTS["answered"] = COUNTS.get("answered", 0) + 1
        return
    assert rc == 2, (argv, rc, err)
    line = err.strip().splitlines()[-1]
    msg = line.split("error: ", 1)[1]
    assert REFUSAL_RE.match(msg), (argv, line)
    COUNTS["refused"] = COUNTS.get("refused", 0) + 1


@st.composite
def invocation(draw, command: str):
    opts = ([] if command == "spectrum" else CASE_OPTIONS) + COMMANDS[command]
    chosen = draw(st.lists(st.sampled_from(opts), min_size=1, max_size=3, unique=True))
    argv = [command] + REQUIRED.get(command, [])
    argv = [a for a in argv if a.split("=")[0] not in chosen]
    for o in chosen:
        argv.append(f"{o}={draw(NUMBERS)}")
    if draw(st.booleans()):
        argv.append("--units=us")
    json_mode = draw(st.booleans())
    if json_mode:
        argv.append("--json")
    return argv, json_mode


@pytest.mark.parametrize("command", sorted(COMMANDS))
@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_cli_options_are_answered_finite_or_refused_in_one_format(command, data):
    argv, json_mode = data.draw(invocation(command))
    rc, out, err = _run(argv)
    _check(argv, rc, out, err, json_mode)


@pytest.mark.parametrize("argv", [
    ["rao", "--cda=1e308"], ["rao", "--omega", "1e308", "0.3"], ["spectrum", "--hs=1e308"],
    ["seaway", "--hs=3", "--cda=1e308"], ["stability", "--speed=1e155"], ["stability", "--speed=1e-80"],
    ["stability", "--speed=1e-300"], ["seaway", "--hs=3", "--points=-1"],
    ["natural-frequencies", "--depth=-inf", "--cable-length=inf"],
    ["seaway", "--hs=3", "--damping", "stochastic", "--cda=1"], ["current", "--speed=1", "--omega=0.4"],
    ["rao", "--omega=0.5", "--points=5"], ["rao", "--cda=nan"], ["natural-frequencies", "--zg=nan"],
])
def test_issue_inputs_are_refused_in_one_format(argv):
    rc, out, err = _run(argv)
    assert rc == 2 and out == "", (argv, rc, out[:300])
    msg = err.strip().split("error: ", 1)[1]
    assert REFUSAL_RE.match(msg), err
    opt = argv[1].split("=")[0]
    assert opt in msg or "--" in msg, err


# -- study files --------------------------------------------------------------------------------------
SCALARS = st.one_of(st.booleans(), st.integers(-10, 10**7), st.floats(allow_nan=True), st.text(max_size=6))
LEAF = st.one_of(SCALARS, st.lists(SCALARS, max_size=3),
                 st.fixed_dictionaries({}, optional={"start": SCALARS, "stop": SCALARS, "num": SCALARS,
                                                     "unit": st.sampled_from(["m", "ft", "knot", "furlong", 3])}))
CASE_KEYS = st.sampled_from(list(S.CASE_PARAMETERS) + ["colour"])


@st.composite
def study_doc(draw):
    doc = {}
    if draw(st.booleans()):
        doc["name"] = draw(st.one_of(st.just("s"), SCALARS))
    if draw(st.booleans()):
        doc["units"] = draw(st.sampled_from(["si", "us", "furlongs", 1]))
    if draw(st.booleans()):
        doc["base"] = draw(st.one_of(st.dictionaries(CASE_KEYS, LEAF, max_size=2), SCALARS))
    if draw(st.booleans()):
        doc["axes"] = draw(st.one_of(st.lists(st.fixed_dictionaries(
            {"name": st.one_of(CASE_KEYS, SCALARS)},
            optional={"values": LEAF, "start": SCALARS, "stop": SCALARS, "num": SCALARS,
                      "unit": st.sampled_from(["m", "ft", "lbf", "deg"])}), max_size=2), SCALARS))
    if draw(st.booleans()):
        kinds = st.sampled_from(["natural_frequencies", "rao", "seaway", "spectrum", "current", "time_domain", "x"])
        settings_ = st.dictionaries(st.sampled_from(["cda", "hs", "omega", "wavelength", "speeds", "duration", "dt",
                                                     "record_every", "waves", "damping", "colour"]),
                                    st.one_of(LEAF, st.dictionaries(st.sampled_from(["kind", "hs", "amplitude"]),
                                                                    SCALARS, max_size=2)), max_size=2)
        doc["analyses"] = draw(st.one_of(st.dictionaries(kinds, settings_, max_size=2), SCALARS,
                                         st.lists(st.just("rao"), max_size=1)))
    if draw(st.booleans()):
        doc["mode"] = draw(st.one_of(st.sampled_from(["grid", "zip"]), SCALARS))
    if draw(st.integers(0, 9)) == 0:
        doc = {"study": draw(st.one_of(SCALARS, st.lists(st.just({"name": "a"}), max_size=2)))}
    return doc


def _toml(doc) -> str | None:
    import tomli_w

    def clean(x):  # TOML has no null; NaN floats are written as nan
        if isinstance(x, dict):
            return {k: clean(v) for k, v in x.items()}
        if isinstance(x, list):
            return [clean(v) for v in x]
        return x

    try:
        return tomli_w.dumps(clean(doc))
    except (TypeError, ValueError):
        return None


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(doc=study_doc())
def test_study_files_are_accepted_or_refused_in_one_format(doc):
    text = _toml(doc)
    if text is None:
        return
    try:
        studies = S.loads_many(text)
    except S.StudyError as exc:
        assert REFUSAL_RE.match(str(exc)), (text, str(exc))
        assert "\n" not in str(exc).strip() or "TOML" in str(exc)
        COUNTS["study refused"] = COUNTS.get("study refused", 0) + 1
        return
    for s in studies:  # accepted: every number finite where it must be, every setting typed
        for v in s.base.values():
            assert isinstance(v, float) and not math.isnan(v), (text, s.base)
    COUNTS["study accepted"] = COUNTS.get("study accepted", 0) + 1


@pytest.mark.parametrize("argv", [["rao", "--bogus"], ["seaway"], ["seaway", "--hs"], ["seaway", "--hs=1",
                                                                                   "--damping", "wild"],
                                  ["rao", "--json=1"], ["study", "run", "x.toml"]])
def test_usage_errors_are_in_the_one_format(argv):
    rc, out, err = _run(argv)
    assert rc == 2
    assert REFUSAL_RE.match(err.strip().split("error: ", 1)[1]), err


def test_zz_report_counts(capsys):
    with capsys.disabled():
        print(f"\nfuzz counts: {COUNTS}")
