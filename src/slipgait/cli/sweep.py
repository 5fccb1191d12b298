"""``slipgait sweep``: the one-step maps R and D on a mesh of the disk, written to netCDF."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from slipgait.cli.common import (
    EXIT_OK,
    UsageError,
    add_model_options,
    check_output_path,
    finite_number,
    params_from,
    positive_int,
)
from slipgait.data.datasets import maps_dataset
from slipgait.data.io import write_netcdf
from slipgait.maps import sweep
from slipgait.mesh import disk_mesh
from slipgait.params import check_alpha_deg

__all__ = ["HELP", "add_arguments", "run"]

#: One-line help of the command in ``slipgait --help``.
HELP = "one-step maps R and D on a mesh of the disk -> netCDF"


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
    parser.add_argument(
        "--alpha-min", type=finite_number, default=55.0, help="[degree] (default 55)"
    )
    parser.add_argument(
        "--alpha-max", type=finite_number, default=90.0, help="[degree] (default 90)"
    )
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
        If the output folder is missing, the file is not ``.nc`` or the angles are reversed.
    """
    out = check_output_path(Path(args.out), ".nc")
    lo = check_alpha_deg(args.alpha_min, "--alpha-min")
    hi = check_alpha_deg(args.alpha_max, "--alpha-max")
    if hi < lo:
        raise UsageError(f"--alpha-max {hi:g} is below --alpha-min {lo:g}")
    params, tol = params_from(args)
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
    return EXIT_OK
