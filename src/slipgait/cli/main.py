"""The ``slipgait`` command: the table of sub-commands, the parser and the entry point.

Each sub-command is one module of :mod:`slipgait.cli` with ``add_arguments(parser)`` and
``run(args) -> exit status``; its line in ``slipgait --help`` is in :data:`COMMANDS`. Adding a
command is writing such a module and one line in :data:`COMMANDS`. The table names modules
rather than importing them, and only the module of the command being run is imported: a
``slipgait step`` does not pay for the imports of the analyses behind ``plan``.

User mistakes (a point off the energy disk, an angle out of range, a missing output folder, ...)
end with one line on stderr and exit status 2, never a traceback, and nothing on stdout.
"""

from __future__ import annotations

import argparse
import difflib
import importlib
import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from types import ModuleType

from numba.misc.appdirs import user_cache_dir

from slipgait import __version__, core
from slipgait.cli.common import EXIT_USAGE, Parser, UsageError

__all__ = [
    "COMMANDS",
    "Command",
    "COMPILING_NOTICE",
    "EXIT_INTERRUPTED",
    "build_parser",
    "kernels_cached",
    "main",
]


@dataclass(frozen=True)
class Command:
    """One sub-command: the module that implements it and its line in ``slipgait --help``."""

    module: str  # dotted name of a module with ``add_arguments`` and ``run``
    help: str

    def load(self) -> ModuleType:
        """The command's module (imported on first use; an import error is not swallowed)."""
        return importlib.import_module(self.module)


#: The sub-commands, in the order of ``slipgait --help``.
COMMANDS: dict[str, Command] = {
    "step": Command("slipgait.cli.step", "one step of a gait from a point of the section"),
    "sweep": Command("slipgait.cli.sweep", "one-step maps R and D on a mesh of the disk -> netCDF"),
    "fixed-points": Command(
        "slipgait.cli.fixed_points",
        "symmetric fixed points of a gait map at one angle, with eigenvalues and stability",
    ),
    "plan": Command(
        "slipgait.cli.plan",
        "plan an angle sequence from a section point to a fixed point of a target gait",
    ),
}

#: Exit status after Ctrl-C (128 + SIGINT, the shell's convention).
EXIT_INTERRUPTED = 130


def build_parser(commands: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The parser of ``slipgait`` with one sub-parser per entry of :data:`COMMANDS`.

    Parameters
    ----------
    commands : sequence of str, optional
        The sub-commands whose arguments are added (their modules are imported); all of them
        by default. Every sub-command is listed in ``slipgait --help`` either way.

    Returns
    -------
    argparse.ArgumentParser
        Its errors raise :class:`~slipgait.cli.common.UsageError`; the parsed namespace's
        ``run`` is the command's ``run`` function.
    """
    parser = Parser(
        prog="slipgait",
        description="Gait transitions of the bipedal SLIP: one-step maps, sweeps and analyses.",
    )
    parser.add_argument("--version", action="version", version=f"slipgait {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=Parser)
    for name, command in COMMANDS.items():
        p = sub.add_parser(name, help=command.help)
        if commands is None or name in commands:
            module = command.load()
            module.add_arguments(p)
            p.set_defaults(run=module.run)
    return parser


def _option_names(parser: argparse.ArgumentParser) -> list[str]:
    return [s for action in parser._actions for s in action.option_strings]


def _check_options(parser: argparse.ArgumentParser, argv: list[str]) -> None:
    """Name a mistyped ``--option`` first (argparse reports a missing required one instead).

    Raises
    ------
    UsageError
        ``unrecognized argument --alpah (did you mean --alpha?)`` for the first ``--word``
        that is neither an option of the command nor the start of one (argparse accepts
        unique abbreviations).
    """
    known = _option_names(parser)
    command = next((a for a in argv if not a.startswith("-")), None)
    subparsers = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    if command is not None and subparsers and command in subparsers[0].choices:
        known += _option_names(subparsers[0].choices[command])
    for arg in argv:
        if arg == "--":
            return
        if not arg.startswith("--"):
            continue
        name = arg.split("=", 1)[0]
        if any(option.startswith(name) for option in known):
            continue
        close = difflib.get_close_matches(name, [o for o in known if o.startswith("--")], n=1)
        hint = f" (did you mean {close[0]}?)" if close else ""
        raise UsageError(f"unrecognized argument {name}{hint}")


#: What the first call after an installation says while numba compiles the kernels.
COMPILING_NOTICE = (
    "slipgait: compiling the numba kernels; this happens once after installation "
    "and takes about a minute (later calls load them from the cache)"
)


def kernels_cached() -> bool:
    """Whether numba's on-disk cache of the kernels exists where numba will look for it, so
    that a call loads them instead of compiling them: in ``NUMBA_CACHE_DIR`` when it is set
    (numba then uses no other folder), else next to the sources, or in the user's cache
    folder when the sources' folder is read-only (a system-wide installation)."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        folders = [Path(os.environ["NUMBA_CACHE_DIR"])]
    else:
        folders = [Path(core.__file__).parent / "__pycache__"]
        if not os.access(folders[0].parent, os.W_OK):
            folders.append(Path(user_cache_dir(appname="numba", appauthor=False)))
    return any(f.is_dir() and any(f.rglob("one_step.*.nbi")) for f in folders)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``slipgait`` console script.

    Parameters
    ----------
    argv : sequence of str, optional
        Arguments without the program name; ``sys.argv[1:]`` by default.

    Returns
    -------
    int
        The command's exit status; :data:`~slipgait.cli.common.EXIT_USAGE` after a user
        mistake (one line on stderr), :data:`EXIT_INTERRUPTED` after Ctrl-C.
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        named = [a for a in argv if a in COMMANDS][:1]
        parser = build_parser(named)
        _check_options(parser, argv)
        args = parser.parse_args(argv)
        if not kernels_cached():
            print(COMPILING_NOTICE, file=sys.stderr)
        return int(args.run(args) or 0)
    except (UsageError, ValueError, OSError) as exc:
        # OSError: a full disk (DiskFullError names the file) or a folder that went away
        message = str(exc).splitlines()[0] if str(exc) else exc.__class__.__name__
        print(f"slipgait: error: {message}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("slipgait: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
