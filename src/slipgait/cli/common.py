"""What every ``slipgait`` command shares: errors, exit codes, number types, model options, JSON.

User mistakes (a point off the energy disk, an angle out of range, a missing output folder, ...)
are a :class:`UsageError` or a :class:`ValueError`; :func:`slipgait.cli.main.main` reports them in
one line on stderr with exit status :data:`EXIT_USAGE`, never a traceback, and nothing on stdout.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

from slipgait.data.io import nan_to_none
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import GAITS, Gait

__all__ = [
    "EXIT_OK",
    "GAIT_CHOICES",
    "GAIT_HELP",
    "EXIT_USAGE",
    "Parser",
    "UsageError",
    "add_model_options",
    "check_output_path",
    "emit_json",
    "finite_number",
    "params_from",
    "positive_int",
]

#: Exit status of a command that did what it was asked.
EXIT_OK = 0
#: Exit status of a mistake in the user's input (argparse's own convention).
EXIT_USAGE = 2

#: The gait names in words for help texts: ``"R, W or GR"``.
GAIT_CHOICES = f"{', '.join(GAITS[:-1])} or {GAITS[-1]}"
#: Help of a gait argument: ``"R (running), W (walking) or GR (grounded running)"``.
GAIT_HELP = " or ".join(
    [
        ", ".join(f"{g.name} ({g.title})" for g in list(Gait)[:-1]),
        f"{Gait.GR.name} ({Gait.GR.title})",
    ]
)


class UsageError(Exception):
    """A mistake in the user's input: reported in one line, exit status :data:`EXIT_USAGE`."""


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are a :class:`UsageError` (one line, not usage + text)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        """Raise :class:`UsageError` instead of printing the usage and exiting."""
        raise UsageError(message)


def finite_number(text: str) -> float:
    """argparse type: a finite float.

    Parameters
    ----------
    text : str
        The option's value as typed.

    Returns
    -------
    float
        The number.

    Raises
    ------
    argparse.ArgumentTypeError
        If ``text`` is not a number or is NaN or infinite.
    """
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1.

    Parameters
    ----------
    text : str
        The option's value as typed.

    Returns
    -------
    int
        The integer.

    Raises
    ------
    argparse.ArgumentTypeError
        If ``text`` is not an integer or is below 1.
    """
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {text!r}")
    return value


def add_model_options(parser: argparse.ArgumentParser, energy_required: bool = False) -> None:
    """Add the options of every command that builds a :class:`~slipgait.Params`.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    energy_required : bool, optional
        Make ``--energy`` required instead of defaulting to 820 J.
    """
    group = parser.add_argument_group("model (paper Table I defaults)")
    group.add_argument(
        "--energy",
        type=finite_number,
        default=None if energy_required else 820.0,
        required=energy_required,
        help="total energy [J] (default 820)",
    )
    group.add_argument("--m", type=finite_number, default=80.0, help="mass [kg] (default 80)")
    group.add_argument(
        "--k", type=finite_number, default=15000.0, help="leg stiffness [N/m] (default 15000)"
    )
    group.add_argument(
        "--r0", type=finite_number, default=1.0, help="leg rest length [m] (default 1)"
    )
    group.add_argument(
        "--g", type=finite_number, default=9.81, help="gravity [m/s^2] (default 9.81)"
    )
    group.add_argument("--rtol", type=finite_number, default=None, help="integrator rtol")
    group.add_argument("--atol", type=finite_number, default=None, help="integrator atol")


def params_from(args: argparse.Namespace) -> tuple[Params, Tolerances]:
    """The model parameters and integrator tolerances of the parsed model options.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of a parser that :func:`add_model_options` prepared.

    Returns
    -------
    tuple of (slipgait.Params, slipgait.Tolerances)
        Tolerances not given on the command line keep their defaults.
    """
    params = Params(m=args.m, k=args.k, r0=args.r0, g=args.g, energy=args.energy)
    defaults = Tolerances()
    tol = Tolerances(
        rtol=args.rtol if args.rtol is not None else defaults.rtol,
        atol=args.atol if args.atol is not None else defaults.atol,
    )
    return params, tol


def emit_json(obj: Any) -> None:
    """Print one JSON object on stdout (NaN and infinities written as null).

    Parameters
    ----------
    obj : object
        JSON-serialisable data (dicts, lists, numbers, strings).
    """
    print(json.dumps(nan_to_none(obj), allow_nan=False))


def check_output_path(path: Path, suffix: str | None = None) -> Path:
    """Check that an output file can be written where the user asked.

    Parameters
    ----------
    path : Path
        The output file.
    suffix : str, optional
        Required file suffix (``".nc"``).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    UsageError
        If the folder of ``path`` does not exist or the suffix is wrong.
    """
    if not path.parent.is_dir():
        raise UsageError(f"output folder does not exist: {str(path.parent)!r}")
    if suffix and path.suffix != suffix:
        raise UsageError(f"output file must end in {suffix}, got {str(path)!r}")
    return path
