"""Small numerical helpers shared by the physics layers.

:func:`single_threaded_blas`: the frequency-domain solver's matrix products are tiny (a few hundred
strips x 4 columns, batches of 5x5 systems); OpenBLAS still wakes its worker threads for them, and those
spin on idle cores after every call (the CLI, the TUI and serial studies used 2.1x the CPU for the same
work, issue 12).  The products run with one BLAS thread instead, limited around the call with
threadpoolctl (not by environment variables at import, which would change the user's whole process).
Single-threaded OpenBLAS gives the same bits here (each output element is one kernel's sum either way;
the reference outputs of ``tests/test_reference_outputs.py`` are unchanged).
"""

from __future__ import annotations

import contextlib

_CONTROLLER = None


def single_threaded_blas():
    """A context manager limiting the BLAS libraries loaded in this process to one thread.

    The controller (the list of loaded BLAS libraries) is built on first use, then reused: entering and
    leaving costs a few microseconds.  Without threadpoolctl it does nothing.
    """
    global _CONTROLLER
    if _CONTROLLER is None:
        try:
            from threadpoolctl import ThreadpoolController
        except ImportError:  # pragma: no cover - threadpoolctl is a dependency
            return contextlib.nullcontext()
        _CONTROLLER = ThreadpoolController()
    return _CONTROLLER.limit(limits=1, user_api="blas")


__all__ = ["single_threaded_blas"]
