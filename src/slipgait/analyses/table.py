"""The one table of one-step results: points x angles of one gait -> success, image, outcome.

Every analysis that reads one-step maps (regions, the paper's interpolation, the planner, the
transition example) reads them through :class:`OneStepTable`, whichever way they were made:

* from a maps dataset (dims ``alpha`` x ``point``, variables ``R_*``, ``D_*`` and ``D_gait``;
  :meth:`OneStepTable.from_maps`), the workflow's tabulation on the mesh;
* from a :func:`slipgait.sweep` result (:meth:`OneStepTable.from_sweep`), e.g. a mesh swept at
  a few angles (:func:`mesh_tables` does the sweep);
* from any set of states, e.g. the cell centres of a grid of the disk, by
  :func:`slipgait.step_arrays` (:meth:`OneStepTable.from_states`).

Conventions
-----------
* Arrays are ``(n_alpha, n_point)``: angle first, as in the maps datasets.
* ``success`` is the outcome ``Outcome.SUCCESS`` of that gait's step (for W and GR: a successful
  double-support step with that gait's label; the other label is the outcome ``wrong_gait``, as
  in :func:`slipgait.maps.gait_view`) *and* a finite image.
* Images (``r``, ``vy``, ``vx``) are NaN wherever ``success`` is False.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import xarray as xr
from numpy.typing import ArrayLike, NDArray

from slipgait.maps import gait_view, step_arrays, sweep
from slipgait.params import Params, Tolerances
from slipgait.vocabulary import GAITS, Gait, is_success

__all__ = ["OneStepTable", "gait_tables", "mesh_tables", "same_points", "table_variables"]

_IMAGE_KEYS = ("r", "vy", "vx")


def _needed(prefix: str) -> list[str]:
    """Variables of a maps dataset or sweep that one family's table needs."""
    need = [f"{prefix}_{k}" for k in ("r", "vy", "outcome")]
    return need + (["D_gait"] if prefix == "D" else [])


def table_variables(gaits: Sequence[str] = GAITS) -> list[str]:
    """The variables of a maps dataset that the tables of ``gaits`` read (without ``vx``).

    An analysis that reads the maps only through :meth:`OneStepTable.from_maps` can open a
    maps file with just these (``slipgait.data.io.open_dataset(..., only=...)``).
    """
    prefixes = dict.fromkeys(Gait.parse(g).family.prefix for g in gaits)
    return [v for p in prefixes for v in _needed(p)]


@dataclass(frozen=True)
class OneStepTable:
    """One-step results of one gait on a set of start points and an angle grid.

    Attributes
    ----------
    gait : str
        "R", "W" or "GR".
    alphas : numpy.ndarray
        Angles of attack [degree], shape (n_alpha,).
    r0, vy0 : numpy.ndarray or None
        Start points on S [m, m/s], shape (n_point,) (None when the source had none).
    success : numpy.ndarray
        bool (n_alpha, n_point): the step succeeded with a finite image.
    r, vy, vx : numpy.ndarray
        Image of the step on S [m, m/s, m/s], (n_alpha, n_point), NaN where not successful.
    outcome : numpy.ndarray
        int8 outcome codes (n_alpha, n_point) (:class:`slipgait.vocabulary.Outcome`).
    """

    gait: str
    alphas: NDArray
    r0: NDArray | None
    vy0: NDArray | None
    success: NDArray
    r: NDArray
    vy: NDArray
    vx: NDArray
    outcome: NDArray
    _hat_cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    @property
    def n_alpha(self) -> int:
        """Number of angles."""
        return int(self.success.shape[0])

    @property
    def n_point(self) -> int:
        """Number of start points."""
        return int(self.success.shape[1])

    def hat_images(self, params: Params) -> tuple[NDArray, NDArray]:
        """Images in the hat coordinates of the energy disk [m, m], NaN where not successful.

        Computed once per ``params`` and returned read-only: the region analyses ask for them
        several times, and each is an array of the maps' size.
        """
        cached = self._hat_cache.get(params)
        if cached is None:
            rh, vyh = (np.asarray(v, dtype=np.float64) for v in params.to_hat(self.r, self.vy))
            rh.setflags(write=False)
            vyh.setflags(write=False)
            cached = self._hat_cache[params] = (rh, vyh)
        return cached

    @classmethod
    def from_view(
        cls,
        gait: str,
        view: Mapping[str, ArrayLike],
        alphas: ArrayLike,
        r0: ArrayLike | None = None,
        vy0: ArrayLike | None = None,
    ) -> OneStepTable:
        """A table from one gait's arrays (``r``, ``vy``, ``outcome``, optional ``vx``).

        The arrays are ``(n_alpha, n_point)``; success and the NaN masking follow the module
        conventions.
        """
        gait = Gait.parse(gait).name
        outcome = np.asarray(view["outcome"]).astype(np.int8, copy=False)
        raw = {k: np.asarray(view[k], dtype=np.float64) for k in _IMAGE_KEYS if k in view}
        success = is_success(outcome) & np.isfinite(raw["r"]) & np.isfinite(raw["vy"])
        images = {k: np.where(success, v, np.nan) for k, v in raw.items()}
        if "vx" not in images:
            # a read-only view, not an array of the maps' size: most analyses never read vx
            images["vx"] = np.broadcast_to(np.float64(np.nan), outcome.shape)
        return cls(
            gait=gait,
            alphas=np.asarray(alphas, dtype=np.float64),
            r0=None if r0 is None else np.asarray(r0, dtype=np.float64),
            vy0=None if vy0 is None else np.asarray(vy0, dtype=np.float64),
            success=success,
            outcome=outcome,
            **images,
        )

    @classmethod
    def from_sweep(
        cls,
        sweep: Mapping[str, ArrayLike],
        gait: str,
        alphas: ArrayLike,
        r0: ArrayLike | None = None,
        vy0: ArrayLike | None = None,
    ) -> OneStepTable:
        """One gait's table from a :func:`slipgait.sweep` result (``F_*`` arrays, ``D_gait``).

        Parameters
        ----------
        sweep : mapping
            ``R_r``, ``R_vy``, ``R_outcome`` ... (n_alpha, n_point), as :func:`slipgait.sweep`
            returns or a maps dataset holds.
        gait : str
            "R", "W" or "GR".
        alphas : array_like
            The sweep's angles [degree].
        r0, vy0 : array_like, optional
            The sweep's start points [m, m/s].
        """
        gait = Gait.parse(gait).name
        prefix = Gait.parse(gait).family.prefix
        need = _needed(prefix)
        missing = [v for v in need if v not in sweep]
        if missing:
            raise ValueError(f"maps lack variables {missing} needed for gait {gait}")
        arrays = {k: np.asarray(sweep[k]) for k in need}
        keys = ["r", "vy", "outcome"]
        if f"{prefix}_vx" in sweep:
            arrays[f"{prefix}_vx"] = np.asarray(sweep[f"{prefix}_vx"])
            keys.append("vx")
        # only the quantities the table holds: each is an array of the maps' size
        view = gait_view(arrays, gait, keys=keys)
        return cls.from_view(gait, view, alphas, r0, vy0)

    @classmethod
    def from_maps(cls, maps: xr.Dataset, gait: str) -> OneStepTable:
        """One gait's table from a maps dataset (dims ``alpha``, ``point``).

        Raises
        ------
        ValueError
            If the gait is unknown or the dataset lacks the gait's variables.
        """
        gait = Gait.parse(gait).name
        prefix = Gait.parse(gait).family.prefix
        names = [v for v in (*_needed(prefix), f"{prefix}_vx") if v in maps]
        sub = maps[names].transpose("alpha", "point")
        arrays = {k: sub[k].values for k in names}
        r0 = maps["r"].values if "r" in maps.variables else None
        vy0 = maps["vy"].values if "vy" in maps.variables else None
        return cls.from_sweep(arrays, gait, maps["alpha"].values, r0, vy0)

    @classmethod
    def from_states(
        cls,
        gait: str,
        r0: ArrayLike,
        vy0: ArrayLike,
        alphas: ArrayLike,
        params: Params,
        tol: Tolerances,
    ) -> OneStepTable:
        """One step of ``gait`` from every state at every angle, by :func:`slipgait.step_arrays`.

        The states are any points on S (mesh vertices, grid-cell centres, beam nodes); the
        table is ``(n_alpha, n_state)``.

        Parameters
        ----------
        gait : str
            "R", "W" or "GR".
        r0, vy0 : array_like
            States [m, m/s], shape (n_state,).
        alphas : array_like
            Angles [degree], shape (n_alpha,).
        params, tol : Params, Tolerances
            Model and integrator.
        """
        r0 = np.asarray(r0, dtype=np.float64).ravel()
        vy0 = np.asarray(vy0, dtype=np.float64).ravel()
        alphas = np.asarray(alphas, dtype=np.float64)
        n, m = r0.size, alphas.size
        # one flat call, state-major (the order every caller used before)
        res = step_arrays(
            gait, np.repeat(r0, m), np.repeat(vy0, m), np.tile(alphas, n), params, tol
        )
        view = {k: np.asarray(res[k]).reshape(n, m).T for k in ("r", "vy", "vx", "outcome")}
        return cls.from_view(gait, view, alphas, r0, vy0)


def gait_tables(maps: xr.Dataset, gait: str) -> tuple[NDArray, NDArray, NDArray]:
    """One-step success and image of one gait from a maps dataset.

    Kept for callers of the former ``regions.gait_tables``; new code reads
    :meth:`OneStepTable.from_maps`.

    Returns
    -------
    success : numpy.ndarray
        bool (n_alpha, n_point).
    r_image, vy_image : numpy.ndarray
        Image on S [m, m/s], NaN where not successful.
    """
    table = OneStepTable.from_maps(maps, gait)
    return table.success, table.r, table.vy


def mesh_tables(
    mesh: xr.Dataset,
    alphas: ArrayLike,
    params: Params,
    tol: Tolerances,
    gaits: tuple[str, ...] = GAITS,
) -> dict[str, OneStepTable]:
    """Tables of every gait on the vertices of a mesh, from one :func:`slipgait.sweep`.

    Parameters
    ----------
    mesh : xarray.Dataset
        A mesh (:func:`slipgait.mesh.disk_mesh`) with vertex coordinates ``r``, ``vy``.
    alphas : array_like
        Angles [degree].
    params, tol : Params, Tolerances
        Model and integrator.
    gaits : tuple of str, optional
        Gaits to tabulate.

    Returns
    -------
    dict
        Gait name -> :class:`OneStepTable` (n_alpha, n_vertex).
    """
    r0 = np.asarray(mesh["r"].values, dtype=np.float64)
    vy0 = np.asarray(mesh["vy"].values, dtype=np.float64)
    alphas = np.asarray(alphas, dtype=np.float64)
    out = sweep(r0, vy0, alphas, params, tol)
    return {g: OneStepTable.from_sweep(out, g, alphas, r0, vy0) for g in gaits}


def same_points(
    ds: xr.Dataset, ref: xr.Dataset, name: str, ref_name: str
) -> tuple[NDArray, NDArray]:
    """The points of ``ref``, after checking that ``ds`` is tabulated on the same points.

    Parameters
    ----------
    ds : xarray.Dataset
        A dataset on the dimension ``point`` (e.g. maps or regions).
    ref : xarray.Dataset
        The dataset whose points count (e.g. the mesh or the maps), with ``r`` and ``vy``.
    name, ref_name : str
        How the messages call ``ds`` and ``ref`` (``"maps"``, ``"mesh"``).

    Returns
    -------
    r, vy : numpy.ndarray
        The points of ``ref`` [m, m/s], shape (n_point,).

    Raises
    ------
    ValueError
        If the numbers of points differ, or a point coordinate ``r`` or ``vy`` that ``ds``
        holds differs from ``ref``'s by more than 1e-12.
    """
    n_point = ref.sizes.get("point", -1)
    if ds.sizes.get("point") != n_point:
        raise ValueError(
            f"{name} has {ds.sizes.get('point')} points but the {ref_name} has {n_point}"
        )
    r = np.asarray(ref["r"].values, dtype=np.float64)
    vy = np.asarray(ref["vy"].values, dtype=np.float64)
    for coord, values in (("r", r), ("vy", vy)):
        if coord in ds.variables and not np.allclose(ds[coord].values, values, rtol=0, atol=1e-12):
            raise ValueError(f"{name} point coordinate {coord!r} does not match the {ref_name}")
    return r, vy
