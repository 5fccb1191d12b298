"""The one-step maps as xarray datasets: build, chunk, merge, read back.

A maps dataset holds, for every mesh vertex (dim ``point``) and every angle of
attack (dim ``alpha`` [degree]), the result of one running step R_alpha and one
double-support step D_alpha (whose label says W or GR), as returned by
:func:`slipgait.sweep`: image ``*_r``, ``*_vy``, ``*_vx`` on S, ``*_outcome`` code,
``*_step_time``, ``*_step_length``, ``*_energy_error``, and ``D_gait``. The point
coordinates ``r``, ``vy``, ``r_hat``, ``vy_hat`` come from the mesh. CF
attributes come from :mod:`slipgait.data.attrs` and the global attributes from
:func:`slipgait.data.provenance.with_provenance`.

Per gait, as ``regions.nc`` is (dim ``gait`` with the values R, W, GR), a maps dataset
reads with :func:`open_maps` (a file) or :func:`maps_by_gait` (a dataset)::

    from slipgait.data import open_maps
    walk = open_maps("results/E820/maps.nc", gait="W")  # r_after, vy_after, outcome, ...
    walk["outcome"].sel(alpha=70.0, method="nearest")

The workflow sweeps the angle grid in interleaved chunks (:func:`chunk_alphas`: chunk i of
n holds every n-th angle from the i-th, so that every chunk costs about the same: steep
angles are cheap), one dataset per chunk, and joins them with :func:`merge_maps`, which
checks that the chunks cover the grid exactly once, on the same mesh, with the same
parameters and tolerances. The workflow's analyses read the chunks directly, as one dataset
(:func:`read_chunks`, with only the variables they use), so that they do not wait for the
merged ``maps.nc``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from slipgait.data.attrs import DATASET_VARIABLES, apply_cf_attrs
from slipgait.data.integrity import ResultError
from slipgait.data.io import open_dataset
from slipgait.data.provenance import (
    TOLERANCE_PREFIX,
    params_from_attrs,
    settings_differences,
    source_commits,
    tolerances_from_attrs,
    with_provenance,
)
from slipgait.maps import gait_view, numba_threads, sweep
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import GAITS, Family, Gait, Outcome

__all__ = [
    "FLOAT32_SUFFIXES",
    "NUMERICAL_FAILURES",
    "POINT_COORDS",
    "UnusableMapsError",
    "alpha_grid",
    "chunk_alphas",
    "chunk_bounds",
    "maps_by_gait",
    "maps_dataset",
    "merge_maps",
    "read_chunks",
    "open_maps",
    "require_usable",
    "sweep_maps",
]


#: Coordinates on the ``point`` dimension, copied from the mesh.
POINT_COORDS = ("r", "vy", "r_hat", "vy_hat")

# every map family, in the order of the datasets' variables
_ALL_FAMILIES = tuple(family.prefix for family in Family)

#: Map variables stored in single precision (the images r, vy, vx stay double).
FLOAT32_SUFFIXES = ("_step_time", "_step_length", "_energy_error")


def alpha_grid(alpha_min: float, alpha_max: float, count: int) -> np.ndarray:
    """Uniform grid of angles of attack, both ends included.

    Parameters
    ----------
    alpha_min, alpha_max : float
        First and last angle [degree], in (0, 90], ``alpha_min <= alpha_max``
        (equal only for a single angle).
    count : int
        Number of angles, at least 1.

    Returns
    -------
    numpy.ndarray
        ``numpy.linspace(alpha_min, alpha_max, count)`` [degree].

    Raises
    ------
    ValueError
        If an angle is outside (0, 90], the ends are in the wrong order, or the count
        is not a positive integer.
    """
    lo, hi = float(alpha_min), float(alpha_max)
    for name, value in (("alpha_min", lo), ("alpha_max", hi)):
        if not (np.isfinite(value) and 0.0 < value <= 90.0):
            raise ValueError(f"{name} must lie in (0, 90] degrees, got {value!r}")
    n = int(count)
    if n != count or n < 1:
        raise ValueError(f"alpha count must be a positive integer, got {count!r}")
    if hi < lo or (n > 1 and hi == lo):
        raise ValueError(
            f"alpha_max ({hi!r}) must exceed alpha_min ({lo!r}) for {n} angles"
            if n > 1
            else f"alpha_max ({hi!r}) must not be below alpha_min ({lo!r})"
        )
    if n == 1:
        return np.array([lo])
    return np.linspace(lo, hi, n)


def chunk_bounds(count: int, n_chunks: int) -> list[tuple[int, int]]:
    """Split ``range(count)`` into contiguous chunks of nearly equal size.

    The sizes are those of the interleaved chunks of :func:`chunk_alphas` too (the
    workflow's memory estimates use them).

    Parameters
    ----------
    count : int
        Number of items (angles), at least 1.
    n_chunks : int
        Number of chunks, in ``1..count``.

    Returns
    -------
    list of (int, int)
        ``(start, stop)`` of each chunk; sizes differ by at most one and the chunks
        cover ``0..count`` in order without overlap.

    Raises
    ------
    ValueError
        If ``n_chunks`` is not in ``1..count``.
    """
    n, k = int(count), int(n_chunks)
    if n < 1:
        raise ValueError(f"count must be at least 1, got {count!r}")
    if not 1 <= k <= n:
        raise ValueError(f"number of chunks must be in 1..{n} (the angle count), got {n_chunks!r}")
    edges = [(i * n) // k for i in range(k + 1)]
    return list(zip(edges[:-1], edges[1:], strict=True))


def chunk_alphas(
    alpha_min: float, alpha_max: float, count: int, chunk: int, n_chunks: int
) -> np.ndarray:
    """Angles of attack of one chunk of the grid.

    Parameters
    ----------
    alpha_min, alpha_max : float
        Ends of the grid [degree] (see :func:`alpha_grid`).
    count : int
        Number of angles of the whole grid.
    chunk : int
        Chunk index, in ``0..n_chunks-1``.
    n_chunks : int
        Number of chunks (see :func:`chunk_bounds`).

    Returns
    -------
    numpy.ndarray
        Every ``n_chunks``-th angle of :func:`alpha_grid` from the ``chunk``-th [degree]
        (exactly equal values, so merged chunks reproduce the grid bit for bit).
        Interleaved rather than contiguous: the cost of a step depends strongly on the
        angle (the steep angles of one end of the grid are about a third of the cost of
        the middle ones), and chunks of equal cost keep both cores busy to the end of the
        sweep.

    Raises
    ------
    ValueError
        If the chunk index is out of range or the grid is invalid.
    """
    bounds = chunk_bounds(count, n_chunks)
    if not 0 <= int(chunk) < len(bounds):
        raise ValueError(f"chunk index must be in 0..{len(bounds) - 1}, got {chunk!r}")
    return alpha_grid(alpha_min, alpha_max, count)[int(chunk) :: len(bounds)]


def read_chunks(paths: Sequence[str | Path], only: Sequence[str] | None = None) -> xr.Dataset:
    """The maps of one parameter set read from its sweep chunks, joined as :func:`merge_maps`.

    The workflow's analyses read the chunks rather than the merged ``maps.nc``, so they do
    not wait for the merge (which only the book and the users read).

    Parameters
    ----------
    paths : sequence of str or Path
        The chunk files, in any order; each is verified against its checksum
        (:func:`slipgait.data.io.open_dataset`).
    only : sequence of str, optional
        Read only these variables of each chunk (e.g.
        :func:`slipgait.analyses.table.table_variables`; an empty list: the angle grid and
        the points only).

    Returns
    -------
    xarray.Dataset
        The joined maps, sorted by ``alpha``.

    Raises
    ------
    ValueError
        As :func:`merge_maps` (no chunks, chunks that do not belong together), or if a
        chunk lacks a variable of ``only``.
    """
    return merge_maps([open_dataset(path, only=only) for path in paths])


def maps_dataset(
    out: Mapping[str, np.ndarray],
    mesh: xr.Dataset,
    alphas_deg: np.ndarray,
    params: Params,
    tol: Tolerances,
    triangles: bool = False,
) -> xr.Dataset:
    """Maps dataset from the arrays returned by :func:`slipgait.sweep`.

    Parameters
    ----------
    out : mapping of str to numpy.ndarray
        Output of :func:`slipgait.sweep` for the mesh vertices: arrays of shape
        (n_alpha, n_point) named ``R_*`` / ``D_*``.
    mesh : xarray.Dataset
        The mesh the sweep ran on (:func:`slipgait.mesh.disk_mesh`).
    alphas_deg : numpy.ndarray
        Angles of attack of the sweep [degree], shape (n_alpha,).
    params : slipgait.Params
        Parameters of the sweep.
    tol : slipgait.Tolerances
        Integrator tolerances of the sweep.
    triangles : bool, optional
        Also store the mesh's ``triangles`` (dims ``triangle``, ``corner``), so that the
        dataset alone can be drawn (:func:`slipgait.plots.section.plot_region`).

    Returns
    -------
    xarray.Dataset
        Dims ``alpha``, ``point`` (and ``triangle``, ``corner``); CF attributes and
        provenance set.

    Raises
    ------
    ValueError
        If an array does not have shape (n_alpha, n_point), or a variable has no
        CF attributes in :mod:`slipgait.data.attrs`.
    """
    alphas = np.asarray(alphas_deg, dtype=np.float64).reshape(-1)
    n_point = int(mesh.sizes["point"])
    shape = (alphas.size, n_point)
    known = DATASET_VARIABLES["maps"]
    order = sorted(out, key=lambda name: (known.index(name) if name in known else len(known), name))
    data_vars = {}
    for name in order:
        values = np.asarray(out[name])
        if values.shape != shape:
            raise ValueError(f"sweep output {name!r} has shape {values.shape}, expected {shape}")
        if name.endswith(FLOAT32_SUFFIXES):
            values = values.astype(np.float32)
        data_vars[name] = (("alpha", "point"), values)
    if triangles:
        data_vars["triangles"] = mesh["triangles"].variable
    coords = {"alpha": ("alpha", alphas)}
    for name in POINT_COORDS:
        coords[name] = ("point", np.asarray(mesh[name].values, dtype=np.float64))
    ds = xr.Dataset(
        data_vars=data_vars,
        coords=coords,
        attrs={"title": "one-step maps R_alpha and D_alpha on the section S"},
    )
    return with_provenance(apply_cf_attrs(ds), params, tol)


def sweep_maps(
    mesh: xr.Dataset,
    alphas_deg: np.ndarray,
    params: Params,
    tol: Tolerances,
    threads: int | None = None,
    families: Sequence[str] = _ALL_FAMILIES,
) -> xr.Dataset:
    """Run the one-step sweep on the mesh vertices and return it as a dataset.

    Parameters
    ----------
    mesh : xarray.Dataset
        Mesh of the energy disk (:func:`slipgait.mesh.disk_mesh`) at ``params.energy``.
    alphas_deg : numpy.ndarray
        Angles of attack [degree].
    params : slipgait.Params
        Model parameters.
    tol : slipgait.Tolerances
        Integrator tolerances.
    threads : int, optional
        Numba threads to use (default: numba's setting).
    families : sequence of {"R", "D"}, optional
        Map families to compute.

    Returns
    -------
    xarray.Dataset
        See :func:`maps_dataset`.

    Raises
    ------
    ValueError
        If the mesh was built at another energy than ``params.energy``.
    """
    mesh_energy = mesh.attrs.get("energy", mesh.attrs.get("param_energy"))
    if mesh_energy is not None and not np.isclose(float(mesh_energy), params.energy, rtol=1e-12):
        raise ValueError(
            f"mesh was built at E = {float(mesh_energy)!r} J but the sweep is at "
            f"E = {params.energy!r} J"
        )
    r = np.asarray(mesh["r"].values, dtype=np.float64)
    vy = np.asarray(mesh["vy"].values, dtype=np.float64)
    alphas = np.asarray(alphas_deg, dtype=np.float64).reshape(-1)
    with numba_threads(threads):
        out = sweep(r, vy, alphas, params=params, tol=tol, families=tuple(families))
    return maps_dataset(out, mesh, alphas, params, tol)


def _join_along_alpha(chunks: Sequence[xr.Dataset], all_alphas: np.ndarray) -> xr.Dataset:
    """The chunks' variables side by side along ``alpha``, in increasing angle.

    Each variable is allocated once and every chunk's rows are written where their angles
    go (interleaved chunks included); ``xr.concat`` and ``sortby`` would copy each variable
    of a maps file (2 GB at the paper's resolution) two or three times. Variables without
    an ``alpha`` dimension, and the other coordinates, are the first chunk's.
    """
    order = np.argsort(all_alphas, kind="stable")
    position = np.empty_like(order)
    position[order] = np.arange(order.size)
    # the rows of all_alphas that each chunk holds, in its own order
    starts = np.cumsum([0] + [ds.sizes["alpha"] for ds in chunks])
    first = chunks[0]
    data_vars = {}
    for name, var in first.data_vars.items():
        if "alpha" not in var.dims:
            data_vars[name] = var
            continue
        axis = var.dims.index("alpha")
        shape = list(var.shape)
        shape[axis] = all_alphas.size
        values = np.empty(shape, dtype=var.dtype)
        for k, ds in enumerate(chunks):
            where = [slice(None)] * var.ndim
            where[axis] = position[starts[k] : starts[k + 1]]
            values[tuple(where)] = ds[name].transpose(*var.dims).values
        data_vars[name] = xr.Variable(var.dims, values, attrs=var.attrs, encoding=var.encoding)
    coords = {name: c.variable for name, c in first.coords.items() if "alpha" not in c.dims}
    coords["alpha"] = xr.Variable("alpha", all_alphas[order], attrs=first["alpha"].attrs)
    return xr.Dataset(data_vars, coords=coords, attrs=dict(first.attrs))


def merge_maps(
    chunks: Sequence[xr.Dataset], expected_alphas: np.ndarray | None = None
) -> xr.Dataset:
    """Join chunk datasets along ``alpha`` into one maps dataset.

    Parameters
    ----------
    chunks : sequence of xarray.Dataset
        Chunk datasets (:func:`sweep_maps`), in any order.
    expected_alphas : numpy.ndarray, optional
        The full angle grid [degree]; if given, the merged ``alpha`` must equal it
        exactly (every angle present once).

    Returns
    -------
    xarray.Dataset
        The merged dataset, sorted by ``alpha``, with fresh provenance (and
        ``chunk_git_commits`` if the chunks were made from different commits).

    Raises
    ------
    ValueError
        If there are no chunks, they differ in points, variables, parameters or
        tolerances, an angle repeats, or the angles differ from ``expected_alphas``.
    """
    if len(chunks) == 0:
        raise ValueError("no chunks to merge")
    first = chunks[0]
    for i, ds in enumerate(chunks[1:], start=1):
        if set(ds.data_vars) != set(first.data_vars):
            raise ValueError(
                f"chunk {i} has variables {sorted(ds.data_vars)}, expected "
                f"{sorted(first.data_vars)}"
            )
        for name in POINT_COORDS:
            if not np.array_equal(ds[name].values, first[name].values):
                raise ValueError(f"chunk {i} has other mesh points ({name!r} differs)")
        diff = settings_differences(ds, first)
        if diff:
            raise ValueError(f"chunk {i} was computed with other settings: {', '.join(diff)}")
    all_alphas = np.concatenate([np.asarray(ds["alpha"].values) for ds in chunks])
    if np.unique(all_alphas).size != all_alphas.size:
        raise ValueError("chunks overlap: some angle of attack appears more than once")
    merged = _join_along_alpha(chunks, all_alphas)
    alphas = merged["alpha"].values
    if expected_alphas is not None:
        expected = np.asarray(expected_alphas, dtype=np.float64).reshape(-1)
        if alphas.shape != expected.shape or not np.array_equal(alphas, expected):
            raise ValueError(
                f"merged chunks have {alphas.size} angles but the grid has {expected.size}, "
                "or the angles differ"
            )
    commits = source_commits(chunks)
    extra: dict[str, Any] = {"n_chunks": np.int32(len(chunks))}
    if len(commits) > 1:
        extra["chunk_git_commits"] = " ".join(commits)
    merged.attrs = {k: v for k, v in first.attrs.items()}
    merged = apply_cf_attrs(merged)
    return with_provenance(merged, params_from_attrs(first), tolerances_from_attrs(first), **extra)


#: Names of the per-gait view of a map: the suffixes of :func:`slipgait.gait_view`'s keys,
#: with the images on S as ``r_after``, ``vy_after``, ``vx_after`` (``r`` and ``vy`` are the
#: start points).
_VIEW_NAMES = {"r": "r_after", "vy": "vy_after", "vx": "vx_after"}


def maps_by_gait(maps: xr.Dataset, gait: str | None = None) -> xr.Dataset:
    """The one-step map of each gait from a maps dataset, with a ``gait`` dimension.

    The running family R_alpha is the R map; the double-support family D_alpha gives W
    and GR, each with the steps of the other label as outcome ``wrong_gait`` and NaN
    images (:func:`slipgait.gait_view`, the same split as every analysis).

    Parameters
    ----------
    maps : xarray.Dataset
        A maps dataset (:func:`maps_dataset`, ``maps.nc``, ``slipgait sweep --out``).
    gait : {"R", "W", "GR"}, optional
        One gait: its variables without the ``gait`` dimension (a scalar ``gait``
        coordinate says which). Default: all three along ``gait`` (R, W, GR, as in
        ``regions.nc``), which needs three times the memory of one.

    Returns
    -------
    xarray.Dataset
        ``r_after`` [m], ``vy_after``, ``vx_after`` [m/s], ``outcome`` (code),
        ``step_time`` [s], ``step_length`` [m], ``energy_error`` [J] over ``alpha``,
        ``point`` (and ``gait``); the coordinates of the points, the ``triangles`` if the
        dataset has them, its global attributes (provenance) and CF attributes.

    Raises
    ------
    ValueError
        If ``gait`` is not a gait, or the dataset lacks the family the gait needs.
    """
    gaits = GAITS if gait is None else (Gait.parse(gait).name,)
    views = []
    for name in gaits:
        prefix = Gait.parse(name).family.prefix
        needed = [v for v in DATASET_VARIABLES["maps"] if v.startswith(f"{prefix}_")]
        missing = [v for v in needed if v not in maps]
        if missing:
            raise ValueError(f"the maps dataset lacks {', '.join(missing)}: no {name} map in it")
        view = gait_view({v: maps[v].values for v in needed}, name)
        data = {}
        for key, values in view.items():
            if f"_{key}" in FLOAT32_SUFFIXES:  # single precision, as in the file
                values = values.astype(np.float32)
            data[_VIEW_NAMES.get(key, key)] = (("alpha", "point"), values)
        views.append(xr.Dataset(data))
    coords = {name: maps[name] for name in ("alpha", *POINT_COORDS) if name in maps.coords}
    if gait is None:
        out = xr.concat(views, dim="gait").assign_coords(gait=("gait", list(GAITS)))
    else:
        out = views[0].assign_coords(gait=gaits[0])
    out = out.assign_coords(coords)
    if "triangles" in maps:
        out["triangles"] = maps["triangles"]
    which = "R, W and GR" if gait is None else gaits[0]
    out.attrs = dict(maps.attrs, title=f"one-step map of {which} on the section S, per gait")
    return apply_cf_attrs(out)


def open_maps(path: str | Path, gait: str | None = None, verify: bool = True) -> xr.Dataset:
    """Read a maps file (``maps.nc``, ``slipgait sweep --out``) per gait.

    Parameters
    ----------
    path : str or Path
        The file.
    gait : {"R", "W", "GR"}, optional
        One gait, or all three along ``gait`` (see :func:`maps_by_gait`).
    verify : bool, optional
        Check the file against its checksum file first; a damaged file is reported, never
        removed.

    Returns
    -------
    xarray.Dataset
        See :func:`maps_by_gait`.

    Raises
    ------
    FileNotFoundError
        If there is no such file.
    ValueError
        If the file is not a maps dataset or ``gait`` is not a gait.
    """
    maps = open_dataset(path, "maps", verify=verify, remove_damaged=False)
    return maps_by_gait(maps, gait)


#: Outcomes that say nothing about the model: the integrator gave up or the chart timed
#: out. A map family with only these (and points outside the stance domain, which are
#: not integrated) was computed with unusable integrator settings.
NUMERICAL_FAILURES = (Outcome.INTEGRATOR_FAILURE, Outcome.TIME_LIMIT, Outcome.INVALID_STATE)
_NOT_INTEGRATED = (Outcome.OUTSIDE_STANCE_DOMAIN,)


class UnusableMapsError(ResultError, ValueError):
    """A maps dataset in which a whole map family produced nothing usable."""


def _outcome_counts(outcome: np.ndarray) -> str:
    codes, counts = np.unique(outcome, return_counts=True)
    pairs = zip(codes, counts, strict=True)
    return ", ".join(f"{Outcome(int(c)).label} {int(n)}" for c, n in pairs)


def require_usable(maps: xr.Dataset, where: str, whole_grid: bool = False) -> xr.Dataset:
    """Stop if a map family of a maps dataset produced nothing usable.

    A family (R or D) is unusable if every integrated step ended in a numerical
    failure (:data:`NUMERICAL_FAILURES`): no physical outcome, success or fall, at all.
    A chunk of the angle grid may have no successful step of a family (no running
    step succeeds at 55 degrees), so only with ``whole_grid`` (a merged maps dataset)
    is a family without any successful step an error too.

    Parameters
    ----------
    maps : xarray.Dataset
        A maps dataset (chunk or merged).
    where : str
        What it is, for the message (``"sweep chunk 1 of E = 820 J"``).
    whole_grid : bool, optional
        The dataset covers the whole angle grid.

    Returns
    -------
    xarray.Dataset
        ``maps`` itself.

    Raises
    ------
    UnusableMapsError
        Naming the family, its outcomes and the integrator settings.
    """
    numerical = [int(o) for o in NUMERICAL_FAILURES]
    skipped = [int(o) for o in _NOT_INTEGRATED]
    for family in Family:
        name = f"{family.prefix}_outcome"
        if name not in maps:
            continue
        outcome = np.asarray(maps[name].values)
        integrated = outcome[~np.isin(outcome, skipped)]
        none_physical = integrated.size > 0 and bool(np.isin(integrated, numerical).all())
        none_succeeded = (
            whole_grid and outcome.size > 0 and not bool((outcome == Outcome.SUCCESS).any())
        )
        if not (none_physical or none_succeeded):
            continue
        n = len(TOLERANCE_PREFIX)
        settings = ", ".join(
            f"{k[n:]}={v}" for k, v in maps.attrs.items() if k.startswith(TOLERANCE_PREFIX)
        )
        why = (
            "every step ended in a numerical failure: the integrator settings are unusable"
            if none_physical
            else "no step succeeded at any angle of attack"
        )
        raise UnusableMapsError(
            f"{where}: no {family.prefix} map gave a usable result ({why}; outcomes: "
            f"{_outcome_counts(outcome)}; tolerances: {settings or 'unknown'}); "
            "fix the config's tolerances, then run `snakemake -j2` again"
        )
    return maps
