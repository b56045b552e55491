"""End-to-end smoke test: the real app in a detached tmux session (keys in, pane text out).

Skipped cleanly when tmux is absent; the session is always killed.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import time
import uuid

import pytest

pytest.importorskip("textual")

TMUX = shutil.which("tmux")
pytestmark = pytest.mark.skipif(TMUX is None, reason="tmux not installed")


def _tmux(*args: str) -> str:
    return subprocess.run([TMUX, *args], check=True, capture_output=True, text=True, timeout=20).stdout


def _pane(name: str) -> str:
    return _tmux("capture-pane", "-p", "-t", name)


def _wait_for(name: str, text: str, timeout: float = 40.0) -> str:
    t_end = time.monotonic() + timeout
    pane = ""
    while time.monotonic() < t_end:
        pane = _pane(name)
        if text in pane:
            return pane
        time.sleep(0.2)
    raise AssertionError(f"{text!r} not on screen after {timeout} s; pane:\n{pane}")


def _alive(name: str) -> bool:
    return subprocess.run([TMUX, "has-session", "-t", name], capture_output=True).returncode == 0


def test_real_app_in_tmux(tmp_path):
    name = f"mbtui-{uuid.uuid4().hex[:8]}"
    # COLUMNS/LINES from the test runner's environment would override the pane size
    cmd = (f"cd {tmp_path} && env -u COLUMNS -u LINES TERM=xterm-256color {sys.executable} "
           "-c 'from moored_body.tui.app import main; main()'")
    _tmux("new-session", "-d", "-s", name, "-x", "150", "-y", "45", cmd)
    try:
        pane = _wait_for(name, "pitch per unit wave amplitude")  # opens on the nominal case, results shown
        assert "Water depth h" in pane and "120" in pane and "wavelength [ft]" in pane
        _tmux("send-keys", "-t", name, "F2")  # units -> SI
        pane = _wait_for(name, "36.576")
        assert "wavelength [m]" in _wait_for(name, "wavelength [m]")
        _tmux("send-keys", "-t", name, "F1")  # help
        _wait_for(name, "moored-body terminal UI")
        _tmux("send-keys", "-t", name, "Escape")
        t_end = time.monotonic() + 10
        while "moored-body terminal UI" in _pane(name) and time.monotonic() < t_end:
            time.sleep(0.2)
        _tmux("send-keys", "-t", name, "F6")  # run the default 3 x 3 study
        pane = _wait_for(name, "done: 9 cases")
        assert "cable_length" in pane
        _tmux("send-keys", "-t", name, "C-q")  # quit
        t_end = time.monotonic() + 15
        while _alive(name) and time.monotonic() < t_end:
            time.sleep(0.2)
        assert not _alive(name), "the app did not quit on Ctrl+Q"
    finally:
        if _alive(name):
            subprocess.run([TMUX, "kill-session", "-t", name], capture_output=True)
