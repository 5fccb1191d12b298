"""Command-line interface: ``slipgait COMMAND``."""

from slipgait.cli.main import main

__all__ = ["main"]
