"""``slipgait sweep``: the one-step maps R and D on a mesh of the disk, written to netCDF.

The sweep runs in blocks of :data:`BLOCK_POINTS` mesh vertices (each block one call of
:func:`slipgait.sweep`, all angles), so that a progress bar (tqdm, on stderr) counts points
with the elapsed time and an estimate of the time left, and Ctrl-C stops it between two
blocks. The blocks give the same numbers as one call: every point is integrated on its own.
The file holds the mesh's triangles beside the maps, so that
:func:`slipgait.plots.section.plot_region` draws it without the mesh file.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from pathlib import Path

import numba
import numpy as np
from numpy.typing import NDArray
from tqdm import tqdm

from slipgait.cli.common import (
    EXIT_OK,
    UsageError,
    add_alpha_range_options,
    add_model_options,
    check_output_path,
    params_from,
    positive_int,
    warn_if_radians,
)
from slipgait.data.datasets import maps_dataset
from slipgait.data.io import write_netcdf
from slipgait.maps import numba_threads, sweep
from slipgait.memory import check_memory, estimate_sweep_bytes
from slipgait.mesh import MIN_VERTICES as MIN_POINTS
from slipgait.mesh import disk_mesh
from slipgait.params import Params, Tolerances, check_alpha_deg

__all__ = ["BLOCK_POINTS", "add_arguments", "check_threads", "run", "sweep_blocks"]

#: Peak memory of building the mesh, per vertex [bytes] (Qhull's Delaunay: ~860 measured).
MESH_BYTES_PER_VERTEX = 1024

#: Mesh vertices per call of :func:`slipgait.sweep`: the step of the progress bar. Large
#: enough to keep both cores busy, small enough that a block of 200 angles takes well under
#: a second.
BLOCK_POINTS = 512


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
    parser.add_argument(
        "--threads",
        type=positive_int,
        default=None,
        metavar="N",
        help="threads of the kernels, at most NUMBA_NUM_THREADS (default: all of them, "
        "one per core)",
    )
    shown = parser.add_mutually_exclusive_group()
    shown.add_argument(
        "--progress",
        dest="progress",
        action="store_true",
        default=None,
        help="show the progress bar on stderr even when stderr is not a terminal",
    )
    shown.add_argument(
        "--no-progress",
        dest="progress",
        action="store_false",
        help="no progress bar (default when stderr is not a terminal)",
    )


def check_threads(threads: int | None) -> int | None:
    """The ``--threads`` value if numba can run that many threads here.

    Parameters
    ----------
    threads : int or None
        Threads asked for (None: numba's default).

    Returns
    -------
    int or None
        ``threads``.

    Raises
    ------
    UsageError
        If it is above ``NUMBA_NUM_THREADS`` (numba's pool, by default the cores).
    """
    most = int(numba.config.NUMBA_NUM_THREADS)
    if threads is not None and threads > most:
        raise UsageError(
            f"--threads {threads} is more than the {most} threads numba has here "
            "(NUMBA_NUM_THREADS)"
        )
    return threads


def sweep_blocks(
    r: NDArray[np.float64],
    vy: NDArray[np.float64],
    alphas_deg: NDArray[np.float64],
    params: Params,
    tol: Tolerances,
    block_points: int = BLOCK_POINTS,
    on_block: Callable[[int], object] | None = None,
) -> dict[str, NDArray]:
    """:func:`slipgait.sweep` of all the points, computed in blocks of points.

    Parameters
    ----------
    r, vy : numpy.ndarray (n_point,)
        Section points [m, m/s], at least one.
    alphas_deg : numpy.ndarray (n_alpha,)
        Angles of attack [degree].
    params : slipgait.Params
        Model parameters.
    tol : slipgait.Tolerances
        Integrator tolerances.
    block_points : int, optional
        Points per call of :func:`slipgait.sweep`.
    on_block : callable, optional
        Called with the number of points of each finished block (a progress bar's
        ``update``).

    Returns
    -------
    dict
        The arrays of one :func:`slipgait.sweep` call on all points, equal to it bit for bit.
    """
    n_point = int(r.size)
    result: dict[str, NDArray] = {}
    for start in range(0, n_point, block_points):
        stop = min(start + block_points, n_point)
        part = sweep(r[start:stop], vy[start:stop], alphas_deg, params, tol)
        for key, values in part.items():
            if key not in result:
                result[key] = np.empty((values.shape[0], n_point), dtype=values.dtype)
            result[key][:, start:stop] = values
        if on_block is not None:
            on_block(stop - start)
    return result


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
        If the output path cannot be written (checked before computing), ``--threads`` is
        more than numba has, the angles are reversed or not distinct, ``--points`` is below
        12, or the arrays would not fit in the available memory (the estimate is in the
        message).
    """
    out = check_output_path(Path(args.out), ".nc")
    threads = check_threads(args.threads)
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
    if not warn_if_radians(lo, "--alpha-min"):
        warn_if_radians(hi, "--alpha-max")
    mesh = disk_mesh(params, args.points)
    r, vy = mesh["r"].values, mesh["vy"].values
    show = sys.stderr.isatty() if args.progress is None else args.progress
    with (
        numba_threads(threads),
        tqdm(total=r.size, unit="point", desc="sweep", file=sys.stderr, disable=not show) as bar,
    ):
        maps = sweep_blocks(r, vy, alphas, params, tol, on_block=bar.update)
    ds = maps_dataset(maps, mesh, alphas, params, tol, triangles=True)
    write_netcdf(ds, out)
    print(
        f"wrote {out}: {mesh.sizes['point']} points x {alphas.size} angles, R and D maps "
        f"and the mesh's {mesh.sizes['triangle']} triangles"
    )
    return EXIT_OK
