"""Command line interface: ``slipgait step``, ``slipgait sweep`` and the analyses.

User mistakes (a point off the energy disk, an angle out of range, a missing
output folder, ...) end with one line on stderr and exit status 2, never a
traceback, and nothing on stdout.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

EXIT_USAGE = 2


class UsageError(Exception):
    """A mistake in the user's input: reported in one line, exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line instead of usage + message
        raise UsageError(message)


def finite_number(text: str) -> float:
    """argparse type: a finite float."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"not a finite number: {text!r}")
    return value


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {text!r}")
    return value


def add_model_options(parser: argparse.ArgumentParser, energy_required: bool = False) -> None:
    """Options shared by every command that builds a :class:`~slipgait.Params`."""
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


def params_from(args: argparse.Namespace):
    """:class:`~slipgait.Params` and :class:`~slipgait.Tolerances` from parsed options."""
    from slipgait.params import Params, Tolerances

    params = Params(m=args.m, k=args.k, r0=args.r0, g=args.g, energy=args.energy)
    defaults = Tolerances()
    tol = Tolerances(
        rtol=args.rtol if args.rtol is not None else defaults.rtol,
        atol=args.atol if args.atol is not None else defaults.atol,
    )
    return params, tol


def emit_json(obj) -> None:
    """Print one JSON object on stdout (NaN written as null)."""
    from slipgait.data.io import _nan_to_none

    print(json.dumps(_nan_to_none(obj), allow_nan=False))


# ------------------------------------------------------------------------- step


def cmd_step(args: argparse.Namespace) -> int:
    from slipgait.maps import step
    from slipgait.params import check_alpha_deg, check_gait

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
    return 0


# ------------------------------------------------------------------------ sweep


def _check_output_path(path: Path, suffix: str | None = None) -> Path:
    if not path.parent.is_dir():
        raise UsageError(f"output folder does not exist: {str(path.parent)!r}")
    if suffix and path.suffix != suffix:
        raise UsageError(f"output file must end in {suffix}, got {str(path)!r}")
    return path


def cmd_sweep(args: argparse.Namespace) -> int:
    out = _check_output_path(Path(args.out), ".nc")
    from slipgait.params import check_alpha_deg

    lo = check_alpha_deg(args.alpha_min, "--alpha-min")
    hi = check_alpha_deg(args.alpha_max, "--alpha-max")
    if hi < lo:
        raise UsageError(f"--alpha-max {hi:g} is below --alpha-min {lo:g}")
    params, tol = params_from(args)
    import numpy as np

    from slipgait.data.datasets import maps_dataset
    from slipgait.data.io import write_netcdf
    from slipgait.maps import sweep
    from slipgait.mesh import disk_mesh

    mesh = disk_mesh(params, args.points)
    alphas = np.linspace(lo, hi, args.alphas)
    maps = sweep(
        mesh["r"].values,
        mesh["vy"].values,
        alphas,
        params,
        tol,
        progress=sys.stderr.isatty(),
    )
    ds = maps_dataset(maps, mesh, alphas, params, tol)
    write_netcdf(ds, out)
    print(f"wrote {out}: {mesh.sizes['point']} points x {alphas.size} angles, R and D maps")
    return 0


# ------------------------------------------------------------------------ parser

#: Extra subcommands: name -> (add_arguments, run). Analyses register here.
EXTRA_COMMANDS: dict[str, tuple[Callable, Callable]] = {}


def build_parser() -> argparse.ArgumentParser:
    from slipgait import __version__

    parser = _Parser(
        prog="slipgait",
        description="Gait transitions of the bipedal SLIP: one-step maps, sweeps and analyses.",
    )
    parser.add_argument("--version", action="version", version=f"slipgait {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("step", help="one step of a gait from a point of the section")
    p.add_argument("gait", help="R (running), W (walking) or GR (grounded running)")
    p.add_argument("--r", type=finite_number, required=True, help="leg length on the section [m]")
    p.add_argument(
        "--vy", type=finite_number, required=True, help="vertical speed on the section [m/s]"
    )
    p.add_argument("--alpha", type=finite_number, required=True, help="angle of attack [degree]")
    add_model_options(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(run=cmd_step)

    p = sub.add_parser("sweep", help="one-step maps R and D on a mesh of the disk -> netCDF")
    add_model_options(p, energy_required=True)
    p.add_argument(
        "--points",
        type=positive_int,
        required=True,
        help="about this many mesh vertices in the disk",
    )
    p.add_argument("--alphas", type=positive_int, required=True, help="number of angles")
    p.add_argument("--alpha-min", type=finite_number, default=55.0, help="[degree] (default 55)")
    p.add_argument("--alpha-max", type=finite_number, default=90.0, help="[degree] (default 90)")
    p.add_argument("--out", required=True, help="output netCDF file (.nc)")
    p.set_defaults(run=cmd_sweep)

    for name, (add_arguments, run) in EXTRA_COMMANDS.items():
        p = sub.add_parser(name, help=(run.__doc__ or "").strip().splitlines()[0])
        add_arguments(p)
        p.set_defaults(run=run)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``slipgait`` console script."""
    try:
        from slipgait.cli import analyses  # noqa: F401  (registers fixed-points and plan)
    except ImportError:
        pass
    try:
        args = build_parser().parse_args(argv)
        return int(args.run(args) or 0)
    except (UsageError, ValueError) as exc:
        message = str(exc).splitlines()[0] if str(exc) else exc.__class__.__name__
        print(f"slipgait: error: {message}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print("slipgait: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
