"""``slipgait step``: one step of a gait from one point of the section."""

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
    params_from,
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
    res = step(gait, args.r, args.vy, args.alpha, params, tol)
    if args.json:
        emit_json(res.as_dict())
    elif res.ok:
        print(
            f"{gait} step ok ({res.gait}): r={res.r:.9f} m, vy={res.vy:.9f} m/s, "
            f"vx={res.vx:.9f} m/s, step time {res.step_time:.6f} s, "
            f"step length {res.step_length:.6f} m, |dE|={res.energy_error:.2e} J"
        )
    else:
        happened = f" (a {res.gait} step happened)" if res.gait else ""
        print(f"{gait} step failed: {res.outcome_name}{happened}")
    return EXIT_OK
