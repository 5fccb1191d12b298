"""``slipgait fixed-points``: symmetric fixed points of a gait map at one angle of attack.

Bad input (unknown gait, angle out of range, energy too low) is a :class:`ValueError` or a
:class:`~slipgait.cli.common.UsageError`, reported in one line with exit status 2.
"""

from __future__ import annotations

import argparse

from slipgait.analyses.fixed_points import DEFAULT_GRID, find_fixed_points
from slipgait.cli.common import (
    EXIT_OK,
    GAIT_HELP,
    UsageError,
    add_alpha_option,
    add_json_option,
    add_model_options,
    emit_json,
    fmt,
    fmt_angle,
    params_from,
    positive_int,
    warn_if_radians,
)
from slipgait.params import check_alpha_deg, check_gait

__all__ = ["add_arguments", "run"]


def _complex(z: complex) -> str:
    sign = "+" if z.imag >= 0 else "-"
    return f"{fmt(z.real)}{sign}{fmt(abs(z.imag))}i"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``slipgait fixed-points``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    """
    parser.add_argument("gait", help=GAIT_HELP)
    add_alpha_option(parser)
    parser.add_argument(
        "--grid",
        type=positive_int,
        default=None,
        help="points of the diameter vy = 0 scanned for roots (default 2001)",
    )
    add_model_options(parser)
    add_json_option(parser)


def run(args: argparse.Namespace) -> int:
    """Find the fixed points and print them (one line each, or one JSON object with ``--json``).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`add_arguments`.

    Returns
    -------
    int
        Exit status :data:`~slipgait.cli.common.EXIT_OK` (also when there is none).

    Raises
    ------
    UsageError
        If ``--grid`` is below 3.
    """
    gait = check_gait(args.gait)
    alpha = check_alpha_deg(args.alpha)
    n_grid = args.grid if args.grid is not None else DEFAULT_GRID
    if n_grid < 3:
        raise UsageError(f"--grid must be at least 3, got {n_grid}")
    params, tol = params_from(args)
    warn_if_radians(alpha)
    found = find_fixed_points(gait, alpha, params, tol, n_grid=n_grid)
    if args.json:
        emit_json(
            {
                "gait": gait,
                "alpha": alpha,
                "energy": params.energy,
                "n_fixed_points": len(found),
                "fixed_points": [fp.as_dict() for fp in found],
            }
        )
        return EXIT_OK
    plural = "point" if len(found) == 1 else "points"
    print(
        f"{gait} at alpha = {fmt_angle(alpha)} deg, E = {fmt(params.energy)} J: "
        f"{len(found)} symmetric fixed {plural}"
    )
    for fp in found:
        eig = ", ".join(_complex(complex(z)) for z in fp.eigenvalues)
        verdict = "stable" if fp.stable else "unstable"
        print(
            f"  r* = {fmt(fp.r)} m, vy* = 0 m/s, vx = {fmt(fp.vx)} m/s, "
            f"period {fmt(fp.step_time)} s: eigenvalues {eig} "
            f"(|lambda|max = {fmt(fp.spectral_radius)}): {verdict}"
        )
    return EXIT_OK
