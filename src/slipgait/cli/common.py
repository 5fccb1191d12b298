"""What every ``slipgait`` command shares: errors, exit codes, number types, model options, JSON.

User mistakes (a point off the energy disk, an angle out of range, a missing output folder, ...)
are a :class:`UsageError` or a :class:`ValueError`; :func:`slipgait.cli.main.main` reports them in
one line on stderr with exit status :data:`EXIT_USAGE`, never a traceback, and nothing on stdout.

Text output writes numbers one way in every command (:func:`fmt`, :func:`fmt_angle`): states,
times and lengths to :data:`SIGNIFICANT_DIGITS` significant digits, angles to
:data:`ANGLE_DECIMALS` decimals of a degree; ``--json`` gives full precision.

This module imports nothing heavier than the parameters (no xarray, no SciPy), so that a
``slipgait step`` pays only for the kernels it runs.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile
from pathlib import Path
from typing import Any

from slipgait.data.json_safe import nan_to_none
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import GAITS, Gait

__all__ = [
    "EXIT_OK",
    "GAIT_CHOICES",
    "GAIT_HELP",
    "EXIT_USAGE",
    "Parser",
    "UsageError",
    "ANGLE_DECIMALS",
    "RADIAN_LIKE",
    "SIGNIFICANT_DIGITS",
    "add_alpha_option",
    "add_alpha_range_options",
    "add_json_option",
    "add_model_options",
    "add_point_options",
    "check_output_path",
    "emit_json",
    "finite_number",
    "fmt",
    "fmt_angle",
    "params_from",
    "positive_int",
    "warn",
    "warn_if_radians",
]

#: Exit status of a command that did what it was asked.
EXIT_OK = 0
#: Exit status of a mistake in the user's input (argparse's own convention).
EXIT_USAGE = 2

#: Significant digits of states, times and lengths in text output (``--json``: all of them).
SIGNIFICANT_DIGITS = 6
#: Decimals of an angle of attack in text output [degree]: 0.01 degree.
ANGLE_DECIMALS = 2
#: An angle whose magnitude is below this (2 pi) looks like radians [degree]: the angles of
#: attack that give steps lie far above it (the paper's 55 to 90 degrees).
RADIAN_LIKE = 2.0 * math.pi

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


def add_point_options(parser: argparse.ArgumentParser) -> None:
    """Add the required section point ``--r`` [m] and ``--vy`` [m/s].

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    """
    parser.add_argument(
        "--r", type=finite_number, required=True, help="leg length on the section [m]"
    )
    parser.add_argument(
        "--vy", type=finite_number, required=True, help="vertical speed on the section [m/s]"
    )


def add_alpha_option(parser: argparse.ArgumentParser) -> None:
    """Add the required angle of attack ``--alpha`` [degree].

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    """
    parser.add_argument(
        "--alpha", type=finite_number, required=True, help="angle of attack [degree]"
    )


def add_alpha_range_options(parser: argparse.ArgumentParser) -> None:
    """Add the angle range ``--alpha-min`` (default 55) and ``--alpha-max`` (default 90) [degree].

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    """
    parser.add_argument(
        "--alpha-min", type=finite_number, default=55.0, help="smallest angle [degree] (default 55)"
    )
    parser.add_argument(
        "--alpha-max", type=finite_number, default=90.0, help="largest angle [degree] (default 90)"
    )


def add_json_option(parser: argparse.ArgumentParser) -> None:
    """Add ``--json``: print one JSON object instead of text.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    """
    parser.add_argument("--json", action="store_true", help="print one JSON object")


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
        If the suffix is wrong, ``path`` is a folder, its folder does not exist or is a
        file, or nothing can be written there (a read-only folder, ``/proc``, ...). Checked
        before any computation, so a bad ``--out`` never costs a sweep.
    """
    if suffix and path.suffix != suffix:
        raise UsageError(f"output file must end in {suffix}, got {str(path)!r}")
    if path.is_dir():
        raise UsageError(f"output file {str(path)!r} is a folder: name a file inside it")
    parent = Path(os.path.realpath(path)).parent
    if parent.exists() and not parent.is_dir():
        raise UsageError(f"output folder {str(path.parent)!r} is a file, not a folder")
    if not parent.is_dir():
        raise UsageError(f"output folder does not exist: {str(path.parent)!r}")
    try:
        # os.access says yes to root everywhere: only a real file shows a read-only folder
        fd, probe = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".probe", dir=parent)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        why = exc.strerror or exc.__class__.__name__
        raise UsageError(
            f"cannot write the output file {str(path)!r} in {str(parent)!r}: {why}"
        ) from None
    return path


def fmt(value: float, digits: int = SIGNIFICANT_DIGITS) -> str:
    """A state, time or length as text output writes it: ``digits`` significant digits.

    Parameters
    ----------
    value : float
        The number (NaN is written ``nan``).
    digits : int, optional
        Significant digits (default :data:`SIGNIFICANT_DIGITS`).

    Returns
    -------
    str
        ``0.983836``, ``-0.120718``, ``1.92e-09``.
    """
    return f"{float(value):.{digits}g}"


def fmt_angle(alpha_deg: float) -> str:
    """An angle of attack as text output writes it: to 0.01 degree, without the unit.

    Parameters
    ----------
    alpha_deg : float
        The angle [degree].

    Returns
    -------
    str
        ``68.00``.
    """
    return f"{float(alpha_deg):.{ANGLE_DECIMALS}f}"


def warn(message: str) -> None:
    """Print one warning line on stderr: ``slipgait: warning: message``.

    Parameters
    ----------
    message : str
        The warning, one line.
    """
    print(f"slipgait: warning: {message}", file=sys.stderr)


def warn_if_radians(alpha_deg: float, option: str = "--alpha") -> bool:
    """Warn in one line when an angle looks like radians (its magnitude below 2 pi).

    Parameters
    ----------
    alpha_deg : float
        The angle as given [degree].
    option : str, optional
        The option's name, for the message.

    Returns
    -------
    bool
        Whether it warned. The angle is used as given either way: 1.2 degrees is a valid,
        if useless, angle of attack.
    """
    if not 0.0 < abs(alpha_deg) < RADIAN_LIKE:
        return False
    warn(
        f"{option} {alpha_deg:g} is read in degrees, not radians "
        f"({alpha_deg:g} rad would be {fmt_angle(math.degrees(alpha_deg))} degrees)"
    )
    return True
