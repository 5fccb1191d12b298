"""``slipgait plan``: a sequence of angles of attack from a section point to a target gait.

Bad input (unknown gait, angle out of range, energy too low, point off the disk) is a
:class:`ValueError` or a :class:`~slipgait.cli.common.UsageError`, reported in one line with
exit status 2. A plan that does not exist is not an input error: ``plan`` then prints one line
(or the JSON object with ``ok`` false) and exits with status :data:`EXIT_NO_PLAN`.
"""

from __future__ import annotations

import argparse

from slipgait.analyses.planner import Plan, Planner
from slipgait.cli.common import (
    EXIT_OK,
    GAIT_CHOICES,
    UsageError,
    add_alpha_range_options,
    add_json_option,
    add_model_options,
    add_point_options,
    emit_json,
    finite_number,
    fmt,
    fmt_angle,
    params_from,
    positive_int,
    warn_if_radians,
)
from slipgait.params import Params, check_alpha_deg, check_gait

__all__ = ["EXIT_NO_PLAN", "add_arguments", "run"]

#: Exit status when no plan reaches the target (an answer, not an input error).
EXIT_NO_PLAN = 1
#: Monte Carlo trials when ``--noise`` is given without ``--trials``.
DEFAULT_TRIALS = 50


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``slipgait plan``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    """
    add_point_options(parser)
    parser.add_argument("--to", required=True, help=f"target gait: {GAIT_CHOICES}")
    parser.add_argument(
        "--from",
        dest="from_gait",
        default=None,
        help="current gait: the plan then uses only this gait, then the target gait",
    )
    parser.add_argument(
        "--max-steps", type=positive_int, default=6, help="most steps before the goal (default 6)"
    )
    add_alpha_range_options(parser)
    parser.add_argument(
        "--alpha-step",
        type=finite_number,
        default=0.25,
        help="spacing of the candidate angles [degree] (default 0.25)",
    )
    parser.add_argument(
        "--hold-steps",
        type=positive_int,
        default=25,
        help="constant-alpha steps of the target gait that verify the goal (default 25)",
    )
    parser.add_argument(
        "--require-stable",
        action="store_true",
        help="accept only a linearly stable fixed point of the target gait",
    )
    parser.add_argument(
        "--noise",
        type=finite_number,
        default=None,
        help="Monte Carlo: standard deviation of the angle noise [degree]",
    )
    parser.add_argument(
        "--trials",
        type=positive_int,
        default=None,
        help=f"Monte Carlo: number of trials (default {DEFAULT_TRIALS})",
    )
    parser.add_argument("--seed", type=int, default=0, help="Monte Carlo: seed (default 0)")
    add_model_options(parser)
    add_json_option(parser)


def _print_plan(plan: Plan, params: Params) -> None:
    steps = plan.steps
    print(
        f"plan to {plan.target} at E = {fmt(params.energy)} J from (r = {fmt(plan.start[0])} m, "
        f"vy = {fmt(plan.start[1])} m/s): {len(steps)} step{'s' if len(steps) != 1 else ''}, "
        f"smallest margin {fmt_angle(plan.min_margin)} deg, verified by direct simulation"
    )
    print(
        f"  {'step':>4}  {'gait':<4}  {'alpha [deg]':>11}  {'window [deg]':>16}  "
        f"{'margin':>6}  {'r [m]':>9}  {'vy [m/s]':>12}"
    )
    for k, s in enumerate(steps, start=1):
        window = f"[{fmt_angle(s.window[0])}, {fmt_angle(s.window[1])}]"
        print(
            f"  {k:>4}  {s.gait:<4}  {fmt_angle(s.alpha):>11}  {window:>16}  "
            f"{fmt_angle(s.margin):>6}  {fmt(s.r):>9}  {fmt(s.vy):>12}"
        )
    g = plan.goal
    kind = "stable" if g["stable"] else "unstable"
    print(
        f"goal: fixed point of {g['gait']} r* = {fmt(g['r'])} m at alpha* = "
        f"{fmt_angle(g['alpha'])} deg ({kind}, |lambda|max = {fmt(g['spectral_radius'])}); "
        f"{g['hold_steps']} constant-alpha steps verified; hold window "
        f"[{fmt_angle(g['window'][0])}, {fmt_angle(g['window'][1])}] deg"
    )
    tol = steps[-1].goal_tolerance if steps else None
    if tol is not None:
        print(f"landing angle error allowed for |vy| < 1e-3 m/s: {fmt(tol, 2)} deg")
    # the text rounds the angles to 0.01 degree; replaying a plan needs them in full
    print("angles to 0.01 deg here; --json gives them in full")


def _check(args: argparse.Namespace) -> None:
    """The input errors argparse cannot see (each a one-line :class:`UsageError`)."""
    if args.noise is None and args.trials is not None:
        raise UsageError("--trials needs --noise SIGMA")
    if args.noise is not None and args.noise < 0:
        raise UsageError(f"--noise must be a non-negative number of degrees, got {args.noise:g}")
    for name, value in (("--alpha-min", args.alpha_min), ("--alpha-max", args.alpha_max)):
        check_alpha_deg(value, name)
    # every option is checked here, before the planner spends seconds on its target set
    if args.alpha_max <= args.alpha_min:
        raise UsageError(
            f"--alpha-max {args.alpha_max:g} must exceed --alpha-min {args.alpha_min:g}"
        )
    span = args.alpha_max - args.alpha_min
    if not 0.0 < args.alpha_step <= span:
        raise UsageError(f"--alpha-step must lie in (0, {span:g}] degrees, got {args.alpha_step:g}")
    if args.seed < 0:
        raise UsageError(f"--seed must be a non-negative integer, got {args.seed}")


def run(args: argparse.Namespace) -> int:
    """Plan, optionally test the plan under angle noise, and print it (or one JSON object).

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`add_arguments`.

    Returns
    -------
    int
        Exit status: :data:`~slipgait.cli.common.EXIT_OK` with a plan, :data:`EXIT_NO_PLAN`
        without one.

    Raises
    ------
    UsageError
        If ``--trials`` comes without ``--noise`` or the noise is negative.
    """
    to = check_gait(args.to)
    from_gait = check_gait(args.from_gait) if args.from_gait is not None else None
    _check(args)
    params, tol = params_from(args)
    if not warn_if_radians(args.alpha_min, "--alpha-min"):
        warn_if_radians(args.alpha_max, "--alpha-max")
    planner = Planner(
        params,
        tol,
        alpha_min=args.alpha_min,
        alpha_max=args.alpha_max,
        alpha_step=args.alpha_step,
        hold_steps=args.hold_steps,
        require_stable=args.require_stable,
    )
    plan = planner.plan(args.r, args.vy, to, from_gait, args.max_steps)
    out = plan.as_dict()
    out["energy"] = params.energy
    out["from"] = from_gait
    mc = None
    if plan.ok and args.noise is not None:
        trials = args.trials if args.trials is not None else DEFAULT_TRIALS
        mc = planner.monte_carlo(
            args.r, args.vy, to, args.noise, trials, from_gait, args.max_steps, args.seed, plan
        )
        out["monte_carlo"] = mc.as_dict()
    if args.json:
        emit_json(out)
        return EXIT_OK if plan.ok else EXIT_NO_PLAN
    if not plan.ok:
        print(f"no plan: {plan.reason}")
        return EXIT_NO_PLAN
    _print_plan(plan, params)
    if mc is not None:
        ends = ", ".join(f"{k} {v}" for k, v in sorted(mc.outcomes.items()))
        print(
            f"monte carlo: sigma {fmt(mc.sigma)} deg, {mc.trials} trials with feedback "
            f"re-planning: success rate {mc.success_rate:.3f} ({ends})"
        )
    return EXIT_OK
