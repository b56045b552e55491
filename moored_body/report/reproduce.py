"""The report reproduced as one job: its whole case set (:mod:`.cases`) run into one archive, and the summary of
its stated numbers beside ours (:mod:`.summary`), optionally with its figures redrawn (:mod:`.figures`)."""

from __future__ import annotations

from collections.abc import Callable

from ..studies.definition import dumps
from ..studies.runner import run_to_archive
from .cases import report_studies
from .summary import Summary, summarize


def reproduce(path, *, workers: int = 1, progress: Callable | None = None, plots: str | None = None,
              resume: bool = True) -> Summary:
    """Run the report's case set into the archive ``path`` and summarise it.

    Parameters
    ----------
    path : str
        Archive to write (replaced atomically; other studies in it are kept).
    workers : int
        Local worker processes.
    progress : callable ``(done, total, message)``, optional
    plots : str or None
        Folder for PNG figures redrawn from the archive (needs matplotlib, the ``plot`` extra).
    """
    if plots is not None:
        from .figures import check_available

        check_available()
    studies = report_studies()
    run_to_archive(studies, path, title="DTNSRDC Moored Body Scheme A: the report's case set",
                   definition=dumps(studies), workers=workers, progress=progress, resume=resume)
    summary = summarize(path)
    if plots is not None:
        from .figures import draw_all

        draw_all(path, plots)
    return summary


__all__ = ["reproduce"]
