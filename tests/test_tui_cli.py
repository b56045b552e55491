"""``moored-body tui`` and ``moored-body-tui``: option handling (the app's run is stubbed)."""

from __future__ import annotations

import pytest

pytest.importorskip("textual")

from moored_body.tui import app as tui_app  # noqa: E402

from moored_body.cli.main import main  # noqa: E402
from moored_body.model.units import FT, LBF  # noqa: E402


@pytest.fixture
def ran(monkeypatch):
    seen = []
    monkeypatch.setattr(tui_app.MooredBodyApp, "run", lambda self, *a, **k: seen.append(self))
    return seen


def test_tui_subcommand_passes_case_units_and_theme(ran):
    assert main(["tui", "--units", "us", "--cable-length", "50", "--tension", "120", "--theme", "textual-light"]) == 0
    app = ran[0]
    assert app.system == "us" and app.theme == "textual-light"
    assert app.initial_case.mooring.cable_length == pytest.approx(50 * FT)
    assert app.initial_case.body.static_tension == pytest.approx(120 * LBF)


@pytest.mark.parametrize("argv,words", [
    (["tui", "--archive", "/no/such/file.h5"], ["--archive", "allowed an existing archive file"]),
    (["tui", "--units", "us", "--tension", "-5"], ["--tension", "allowed", "lbf"]),
    (["tui", "--theme", "nope"], ["--theme", "allowed one of", "textual-dark"]),
])
def test_tui_subcommand_errors(ran, capsys, argv, words):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    for w in words:
        assert w in err
    assert not ran


def test_entry_point(ran, tmp_path):
    assert tui_app.main(["--units", "si"]) == 0
    assert ran[0].system == "si"
    with pytest.raises(SystemExit) as ei:
        tui_app.main(["--theme", "nope"])
    assert ei.value.code == 2


def test_tui_help_lists_only_options_that_work(ran, capsys):
    """``tui --help`` does not offer --json (the TUI draws on the terminal); given anyway, it is a usage error."""
    with pytest.raises(SystemExit) as ei:
        main(["tui", "--help"])
    assert ei.value.code == 0
    out = capsys.readouterr().out
    assert "--json" not in out, f"tui --help lists --json:\n{out}"
    assert "--units" in out and "--archive" in out, out
    with pytest.raises(SystemExit) as ei:
        main(["tui", "--json"])
    assert ei.value.code == 2
    err = capsys.readouterr().err
    # the one refusal format (issue 12) names the option that does not exist here
    assert "Got: --json" in err and "allowed the options of this command" in err and err.count("\n") == 1, err
    assert not ran
