"""Entry point of ``moored-body``; subcommands register themselves from their modules."""

from __future__ import annotations

import sys


def main(argv: list[str] | None = None) -> int:  # placeholder until the CLI lands
    print("moored-body: CLI under construction", file=sys.stderr)
    return 0
