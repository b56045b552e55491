"""Entry point of ``moored-body``.

Subcommand modules are listed in ``_MODULES``; each exposes ``register(subparsers)``.
A module that is not importable (an optional extra is missing) is skipped with a note in
``--help`` rather than breaking the whole command.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import sys

from ..model.errors import MooredBodyError
from .common import check_options

_MODULES = (
    "moored_body.cli.waves_cmd",  # natural-frequencies, rao, seaway, spectrum, coefficients
    "moored_body.cli.current_cmd",  # stability, current
    "moored_body.cli.study_cmd",  # study, archive, reproduce
    "moored_body.cli.fmu_cmd",  # fmu build
    "moored_body.cli.tui_cmd",  # tui
)


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # usage errors: one line, exit 2
        self.exit(2, f"moored-body: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="moored-body", description="Moored Body Scheme A: motions, tension, stability, "
                                                "time domain, studies (SI inside; --units us for the report's units)")
    p.add_argument("-v", "--verbose", action="store_true", help="log progress to stderr")
    sub = p.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in _MODULES:
        try:
            mod = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name and exc.name.startswith("moored_body.cli."):
                continue  # not written yet
            raise
        mod.register(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(name)s: %(message)s")
    try:
        check_options(args)
        return int(args.func(args) or 0)
    except MooredBodyError as exc:
        print(f"moored-body {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"moored-body {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. piped into head
        return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
