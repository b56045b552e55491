"""``python -m moored_body`` runs the ``moored-body`` command line."""

import sys

from .cli import main

sys.exit(main())
