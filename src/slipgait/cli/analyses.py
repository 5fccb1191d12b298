"""Command line of the fixed-point and planner analyses: ``slipgait fixed-points`` and ``plan``.

Importing this module registers both subcommands in :data:`slipgait.cli.EXTRA_COMMANDS`.
Bad input (unknown gait, angle out of range, energy too low, point off the disk) is a
:class:`ValueError` or :class:`~slipgait.cli.UsageError`, which ``slipgait`` reports in one line
with exit status 2. A plan that does not exist is not an input error: ``plan`` then prints one
line (or the JSON object with ``ok`` false) and exits with status 1.
"""

from __future__ import annotations

import argparse

from slipgait.cli.main import (
    EXTRA_COMMANDS,
    UsageError,
    add_model_options,
    emit_json,
    finite_number,
    params_from,
    positive_int,
)

__all__ = ["add_fixed_points_arguments", "add_plan_arguments", "run_fixed_points", "run_plan"]

EXIT_NO_PLAN = 1


def _complex(z: complex) -> str:
    sign = "+" if z.imag >= 0 else "-"
    return f"{z.real:.6f}{sign}{abs(z.imag):.6f}i"


# ---------------------------------------------------------------------------- fixed-points


def add_fixed_points_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``slipgait fixed-points``."""
    parser.add_argument("gait", help="R (running), W (walking) or GR (grounded running)")
    parser.add_argument(
        "--alpha", type=finite_number, required=True, help="angle of attack [degree]"
    )
    parser.add_argument(
        "--grid",
        type=positive_int,
        default=None,
        help="points of the diameter vy = 0 scanned for roots (default 2001)",
    )
    add_model_options(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def run_fixed_points(args: argparse.Namespace) -> int:
    """symmetric fixed points of a gait map at one angle, with eigenvalues and stability"""
    from slipgait.analyses.fixed_points import DEFAULT_GRID, find_fixed_points
    from slipgait.params import check_alpha_deg, check_gait

    gait = check_gait(args.gait)
    alpha = check_alpha_deg(args.alpha)
    n_grid = args.grid if args.grid is not None else DEFAULT_GRID
    if n_grid < 3:
        raise UsageError(f"--grid must be at least 3, got {n_grid}")
    params, tol = params_from(args)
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
        return 0
    plural = "point" if len(found) == 1 else "points"
    print(
        f"{gait} at alpha = {alpha:g} deg, E = {params.energy:g} J: "
        f"{len(found)} symmetric fixed {plural}"
    )
    for fp in found:
        eig = ", ".join(_complex(complex(z)) for z in fp.eigenvalues)
        verdict = "stable" if fp.stable else "unstable"
        print(
            f"  r* = {fp.r:.9f} m, vy* = 0 m/s, vx = {fp.vx:.6f} m/s, "
            f"period {fp.step_time:.6f} s: eigenvalues {eig} "
            f"(|lambda|max = {fp.spectral_radius:.6f}): {verdict}"
        )
    return 0


# ---------------------------------------------------------------------------- plan


def add_plan_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``slipgait plan``."""
    parser.add_argument(
        "--r", type=finite_number, required=True, help="leg length on the section [m]"
    )
    parser.add_argument(
        "--vy", type=finite_number, required=True, help="vertical speed on the section [m/s]"
    )
    parser.add_argument("--to", required=True, help="target gait: R, W or GR")
    parser.add_argument(
        "--from",
        dest="from_gait",
        default=None,
        help="current gait: the plan then uses only this gait, then the target gait",
    )
    parser.add_argument(
        "--max-steps", type=positive_int, default=6, help="most steps before the goal (default 6)"
    )
    parser.add_argument(
        "--alpha-min", type=finite_number, default=55.0, help="smallest angle [degree] (default 55)"
    )
    parser.add_argument(
        "--alpha-max", type=finite_number, default=90.0, help="largest angle [degree] (default 90)"
    )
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
        help="Monte Carlo: number of trials (default 50)",
    )
    parser.add_argument("--seed", type=int, default=0, help="Monte Carlo: seed (default 0)")
    add_model_options(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object")


def _print_plan(plan, params) -> None:
    steps = plan.steps
    print(
        f"plan to {plan.target} at E = {params.energy:g} J from (r = {plan.start[0]:g} m, "
        f"vy = {plan.start[1]:g} m/s): {len(steps)} step{'s' if len(steps) != 1 else ''}, "
        f"smallest margin {plan.min_margin:.3f} deg, verified by direct simulation"
    )
    print(
        f"  {'step':>4}  {'gait':<4}  {'alpha [deg]':>16}  {'window [deg]':>20}  "
        f"{'margin':>7}  {'r [m]':>9}  {'vy [m/s]':>10}"
    )
    for k, s in enumerate(steps, start=1):
        window = f"[{s.window[0]:.3f}, {s.window[1]:.3f}]"
        print(
            f"  {k:>4}  {s.gait:<4}  {s.alpha:>16.10f}  {window:>20}  {s.margin:>7.3f}  "
            f"{s.r:>9.6f}  {s.vy:>10.6f}"
        )
    g = plan.goal
    kind = "stable" if g["stable"] else "unstable"
    print(
        f"goal: fixed point of {g['gait']} r* = {g['r']:.6f} m at alpha* = {g['alpha']:.10f} deg "
        f"({kind}, |lambda|max = {g['spectral_radius']:.4f}); {g['hold_steps']} constant-alpha "
        f"steps verified; hold window [{g['window'][0]:.3f}, {g['window'][1]:.3f}] deg"
    )
    tol = steps[-1].goal_tolerance if steps else None
    if tol is not None:
        print(f"landing angle error allowed for |vy| < 1e-3 m/s: {tol:.2e} deg")


def run_plan(args: argparse.Namespace) -> int:
    """plan an angle sequence from a section point to a fixed point of a target gait"""
    from slipgait.analyses.planner import Planner
    from slipgait.params import check_alpha_deg, check_gait

    to = check_gait(args.to)
    from_gait = check_gait(args.from_gait) if args.from_gait is not None else None
    if args.noise is None and args.trials is not None:
        raise UsageError("--trials needs --noise SIGMA")
    if args.noise is not None and args.noise < 0:
        raise UsageError(f"--noise must be a non-negative number of degrees, got {args.noise:g}")
    for name, value in (("--alpha-min", args.alpha_min), ("--alpha-max", args.alpha_max)):
        check_alpha_deg(value, name)
    params, tol = params_from(args)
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
        trials = args.trials if args.trials is not None else 50
        mc = planner.monte_carlo(
            args.r, args.vy, to, args.noise, trials, from_gait, args.max_steps, args.seed, plan
        )
        out["monte_carlo"] = mc.as_dict()
    if args.json:
        emit_json(out)
        return 0 if plan.ok else EXIT_NO_PLAN
    if not plan.ok:
        print(f"no plan: {plan.reason}")
        return EXIT_NO_PLAN
    _print_plan(plan, params)
    if mc is not None:
        ends = ", ".join(f"{k} {v}" for k, v in sorted(mc.outcomes.items()))
        print(
            f"monte carlo: sigma {mc.sigma:g} deg, {mc.trials} trials with feedback re-planning: "
            f"success rate {mc.success_rate:.3f} ({ends})"
        )
    return 0


EXTRA_COMMANDS["fixed-points"] = (add_fixed_points_arguments, run_fixed_points)
EXTRA_COMMANDS["plan"] = (add_plan_arguments, run_plan)
