"""Command-line interface: ``slipgait COMMAND``.

:mod:`slipgait.cli.main` holds the table of commands and the entry point,
:mod:`slipgait.cli.common` what the commands share, and one module per command
(:mod:`~slipgait.cli.step`, :mod:`~slipgait.cli.sweep`, :mod:`~slipgait.cli.fixed_points`,
:mod:`~slipgait.cli.plan`) its arguments and its ``run``.
"""

from slipgait.cli.main import main

__all__ = ["main"]
