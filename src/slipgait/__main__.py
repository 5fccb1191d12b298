"""``python -m slipgait``: the command line interface (:func:`slipgait.cli.main`)."""

import sys

from slipgait.cli import main

sys.exit(main())
