"""``python -m aerobalance``: the command line (:mod:`aerobalance.cli`)."""

import sys

from .cli import main

sys.exit(main())
