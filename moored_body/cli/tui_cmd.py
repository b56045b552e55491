"""``moored-body tui``: start the terminal UI (the ``moored-body-tui`` app) from the main command."""

from __future__ import annotations

import argparse
import os

from .common import CliError, add_case_options, case_from_args


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "tui", help="terminal UI: explore cases, run studies, browse archives",
        description="Start the Textual terminal UI on a case (default: the report's nominal Scheme A case). "
                    "Needs the 'tui' extra (textual, textual-plotext).")
    add_case_options(p, json=False)  # interactive: no --json
    p.add_argument("--archive", help="open this archive file on start")
    p.add_argument("--theme", help="Textual theme, e.g. textual-dark or textual-light")
    p.set_defaults(func=handler)


def handler(args: argparse.Namespace) -> int:
    case = case_from_args(args)
    if args.archive is not None and not os.path.isfile(args.archive):
        raise CliError(f"--archive: allowed an existing archive file. Got: {args.archive!r} (no such file)")
    try:
        from moored_body.tui.app import MooredBodyApp
    except ImportError as exc:
        raise CliError(f"tui: needs the 'tui' extra (pip install 'moored-body[tui]'); {exc}") from None
    app = MooredBodyApp(system=args.units, archive=args.archive, case=case)
    if args.theme:
        if args.theme not in app.available_themes:
            raise CliError(f"--theme: allowed one of {', '.join(sorted(app.available_themes))}. Got: {args.theme!r}")
        app.theme = args.theme
    app.run()
    return 0

