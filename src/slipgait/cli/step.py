"""``slipgait step``: one step of a gait from one point of the section.

Its imports are the parameters and the one-step map only: no xarray, SciPy or matplotlib
(``tests/cli`` checks it), so a warm call costs the interpreter, numba and the kernel cache.
"""

from __future__ import annotations

import argparse

from slipgait.cli.common import (
    EXIT_OK,
    GAIT_HELP,
    add_alpha_option,
    add_json_option,
    add_model_options,
    add_point_options,
    emit_json,
    fmt,
    params_from,
    warn_if_radians,
)
from slipgait.maps import step
from slipgait.params import check_alpha_deg, check_gait

__all__ = ["add_arguments", "run"]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``slipgait step``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    """
    parser.add_argument("gait", help=GAIT_HELP)
    add_point_options(parser)
    add_alpha_option(parser)
    add_model_options(parser)
    add_json_option(parser)


def run(args: argparse.Namespace) -> int:
    """Apply one map and print the image (one line, or one JSON object with ``--json``).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`add_arguments`.

    Returns
    -------
    int
        Exit status: :data:`~slipgait.cli.common.EXIT_OK`, also when the step fails (a failed
        step is an answer, not an error).
    """
    gait = check_gait(args.gait)
    check_alpha_deg(args.alpha)
    params, tol = params_from(args)
    warn_if_radians(args.alpha)
    res = step(gait, args.r, args.vy, args.alpha, params, tol)
    if args.json:
        emit_json(res.as_dict())
    elif res.ok:
        print(
            f"{gait} step ok ({res.gait}): r = {fmt(res.r)} m, vy = {fmt(res.vy)} m/s, "
            f"vx = {fmt(res.vx)} m/s, step time {fmt(res.step_time)} s, "
            f"step length {fmt(res.step_length)} m, |dE| = {fmt(res.energy_error, 2)} J"
        )
    else:
        happened = f"; a {res.gait} step happened" if res.gait else ""
        print(f"{gait} step failed ({res.outcome_name}): {res.description}{happened}")
    return EXIT_OK
