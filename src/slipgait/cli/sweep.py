"""``slipgait sweep``: the one-step maps R and D on a mesh of the disk, written to netCDF."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from slipgait.cli.common import (
    EXIT_OK,
    UsageError,
    add_alpha_range_options,
    add_model_options,
    check_output_path,
    params_from,
    positive_int,
)
from slipgait.data.datasets import maps_dataset
from slipgait.data.io import write_netcdf
from slipgait.maps import sweep
from slipgait.memory import check_memory, estimate_sweep_bytes
from slipgait.mesh import MIN_VERTICES as MIN_POINTS
from slipgait.mesh import disk_mesh
from slipgait.params import check_alpha_deg

__all__ = ["add_arguments", "run"]

#: Peak memory of building the mesh, per vertex [bytes] (Qhull's Delaunay: ~860 measured).
MESH_BYTES_PER_VERTEX = 1024


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments of ``slipgait sweep``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The command's parser.
    """
    add_model_options(parser, energy_required=True)
    parser.add_argument(
        "--points",
        type=positive_int,
        required=True,
        help="about this many mesh vertices in the disk",
    )
    parser.add_argument("--alphas", type=positive_int, required=True, help="number of angles")
    add_alpha_range_options(parser)
    parser.add_argument("--out", required=True, help="output netCDF file (.nc)")


def run(args: argparse.Namespace) -> int:
    """Sweep the maps over a disk mesh and evenly spaced angles; write one maps dataset.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments of :func:`add_arguments`.

    Returns
    -------
    int
        Exit status :data:`~slipgait.cli.common.EXIT_OK`.

    Raises
    ------
    UsageError
        If the output path cannot be written (checked before computing), the angles are
        reversed or not distinct, ``--points`` is below 12, or the arrays would not fit in
        the available memory (the estimate is in the message).
    """
    out = check_output_path(Path(args.out), ".nc")
    lo = check_alpha_deg(args.alpha_min, "--alpha-min")
    hi = check_alpha_deg(args.alpha_max, "--alpha-max")
    if hi < lo:
        raise UsageError(f"--alpha-max {hi:g} is below --alpha-min {lo:g}")
    if hi == lo and args.alphas > 1:
        raise UsageError(
            f"--alphas {args.alphas} angles from --alpha-min {lo:g} to --alpha-max {hi:g} "
            "repeat one angle: give a wider range or --alphas 1"
        )
    if args.points < MIN_POINTS:
        raise UsageError(f"--points must be at least {MIN_POINTS}, got {args.points}")
    params, tol = params_from(args)
    # refused before the mesh and the maps exist, with the estimate
    check_memory(
        estimate_sweep_bytes(args.points, args.alphas) + MESH_BYTES_PER_VERTEX * args.points,
        f"sweep of {args.points} points x {args.alphas} angles",
        "use fewer points or angles, or run the workflow (it sweeps in chunks)",
    )
    alphas = np.linspace(lo, hi, args.alphas)
    if alphas.size > 1 and not np.all(np.diff(alphas) > 0.0):
        raise UsageError(
            f"--alphas {args.alphas} between {lo:g} and {hi:g} degrees are not distinct angles"
        )
    mesh = disk_mesh(params, args.points)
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
    return EXIT_OK
