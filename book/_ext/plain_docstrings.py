"""Sphinx extension: render ``|x|`` in the package's docstrings as absolute-value bars.

slipgait's numpydoc docstrings are written as plain text, where ``|E_after - E|`` or
``|vy| < 1e-3`` mean absolute values. In reStructuredText, which autodoc parses them as,
``|name|`` is a substitution reference and fails the build. This extension escapes every
``|`` outside inline literals and roles before the docstring is parsed.
"""

from __future__ import annotations

import re
from typing import Any

from sphinx.application import Sphinx

# Backtick-delimited spans (``literal``, :role:`text`, `interpreted`) are left untouched.
_CODE_SPAN = re.compile(r"(``.+?``|(?::[\w.:+-]+:)?`[^`]+`_{0,2})")


def escape_bars(line: str) -> str:
    """Escape ``|`` with a backslash outside backtick-delimited spans.

    Parameters
    ----------
    line : str
        One docstring line.

    Returns
    -------
    str
        The line with every bare ``|`` written as ``\\|``.
    """
    pieces = _CODE_SPAN.split(line)
    # split() with one capturing group alternates plain text (even) and spans (odd).
    return "".join(
        piece if i % 2 else re.sub(r"(?<!\\)\|", r"\\|", piece) for i, piece in enumerate(pieces)
    )


def _process(app: Sphinx, what: str, name: str, obj: Any, options: Any, lines: list[str]) -> None:
    lines[:] = [escape_bars(line) for line in lines]


def setup(app: Sphinx) -> dict[str, Any]:
    """Register the docstring hook (runs before napoleon's, which has priority 500)."""
    app.connect("autodoc-process-docstring", _process, priority=400)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
