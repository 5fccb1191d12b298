"""Atomic file writes of every result: netCDF, JSON and figures.

Every result file is written under a temporary name in its own folder, flushed
to disk (``fsync``) and then renamed onto its final name with :func:`os.replace`.
A rename inside one file system is atomic: a reader (or a restarted workflow)
sees either no file or the complete file, never a truncated one. A writer killed
half-way leaves only a hidden ``.{name}.*.tmp`` file, which the next write of the
same target removes.

:func:`write_netcdf` sets the CF attributes of :mod:`slipgait.data.attrs` on every
variable it writes (so the analyses return bare datasets), and :func:`write_json`
is the one place where NaN becomes ``null``. Provenance lives in
:mod:`slipgait.data.provenance`.
"""

from __future__ import annotations

import contextlib
import json
import math
import os
import tempfile
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from slipgait.data.attrs import apply_cf_attrs

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "atomic_path",
    "nan_to_none",
    "open_dataset",
    "read_json",
    "save_figure",
    "write_json",
    "write_netcdf",
]

_TMP_SUFFIX = ".tmp"


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _remove_stale(target: Path) -> None:
    for stale in target.parent.glob(f".{target.name}.*{_TMP_SUFFIX}"):
        with contextlib.suppress(FileNotFoundError):
            stale.unlink()


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Context manager giving a temporary path that becomes ``path`` on success.

    The temporary file is in the folder of ``path`` (created if needed), so the
    final :func:`os.replace` is an atomic rename. On normal exit the file is
    fsynced and renamed; on an exception it is removed and ``path`` is untouched.

    Parameters
    ----------
    path : str or Path
        Final file name.

    Yields
    ------
    Path
        Temporary file name to write to (the file exists and is empty).
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    _remove_stale(target)
    fd, tmp_name = tempfile.mkstemp(
        prefix=f".{target.name}.", suffix=_TMP_SUFFIX, dir=target.parent
    )
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        with open(tmp, "rb+") as handle:
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise
    _fsync_dir(target.parent)


def _write_with(path: str | Path, write: Callable[[Path], None]) -> Path:
    target = Path(path)
    with atomic_path(target) as tmp:
        write(tmp)
    return target


def write_netcdf(ds: xr.Dataset, path: str | Path, compress: bool = True) -> Path:
    """Write a dataset to netCDF-4 atomically, with its CF attributes.

    Every variable and coordinate gets its attributes from
    :func:`slipgait.data.attrs.apply_cf_attrs` (applying them again to a dataset
    that has them changes nothing).

    Parameters
    ----------
    ds : xarray.Dataset
        Dataset to write; every variable must be registered in
        :data:`slipgait.data.attrs.VARIABLE_ATTRS`.
    path : str or Path
        Final file name.
    compress : bool, optional
        zlib-compress the numeric data variables (level 4, with byte shuffle).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ValueError
        If a variable has no CF attributes in :mod:`slipgait.data.attrs`.
    """
    ds = apply_cf_attrs(ds)
    encoding: dict[str, dict[str, Any]] = {}
    if compress:
        for name, var in ds.data_vars.items():
            if var.dtype.kind in "biuf" and var.ndim > 0:
                encoding[str(name)] = {"zlib": True, "complevel": 4, "shuffle": True}

    def write(tmp: Path) -> None:
        ds.to_netcdf(tmp, format="NETCDF4", engine="netcdf4", encoding=encoding)

    return _write_with(path, write)


def open_dataset(path: str | Path) -> xr.Dataset:
    """Read a netCDF file written by :func:`write_netcdf` fully into memory.

    The file is closed on return (no handle stays open, so the file can be
    replaced), and no variable is decoded as a time or time span.

    Parameters
    ----------
    path : str or Path
        File name.

    Returns
    -------
    xarray.Dataset
        The dataset, loaded.
    """
    return xr.load_dataset(path, engine="netcdf4", decode_times=False, decode_timedelta=False)


def _json_default(value: Any) -> Any:
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"value of type {type(value).__name__} is not JSON serialisable")


def nan_to_none(value: Any) -> Any:
    """Replace NaN and infinite floats by ``None``, recursively (strict JSON has no NaN).

    Parameters
    ----------
    value : object
        A number, mapping, list, tuple or numpy array (nested freely).

    Returns
    -------
    object
        The same structure with non-finite floats as ``None``, mappings as dicts with
        string keys, tuples and arrays as lists.
    """
    if isinstance(value, float | np.floating) and not math.isfinite(float(value)):
        return None
    if isinstance(value, Mapping):
        return {str(k): nan_to_none(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [nan_to_none(v) for v in value]
    if isinstance(value, np.ndarray):
        return nan_to_none(value.tolist())
    return value


def write_json(obj: Any, path: str | Path) -> Path:
    """Write a JSON document atomically.

    NaN and infinite floats become ``null`` (strict JSON has no NaN); numpy
    scalars and arrays become plain numbers and lists.

    Parameters
    ----------
    obj : object
        JSON-serialisable data (dicts, lists, numbers, strings, numpy values).
    path : str or Path
        Final file name.

    Returns
    -------
    Path
        ``path``.
    """
    text = json.dumps(nan_to_none(obj), indent=2, default=_json_default, allow_nan=False)

    def write(tmp: Path) -> None:
        tmp.write_text(text + "\n", encoding="utf-8")

    return _write_with(path, write)


def read_json(path: str | Path) -> Any:
    """Read a JSON document.

    Parameters
    ----------
    path : str or Path
        File name.

    Returns
    -------
    object
        The parsed document.
    """
    return json.loads(Path(path).read_text(encoding="utf-8"))


def save_figure(fig: Figure, path: str | Path, dpi: float = 150.0, **kwargs: Any) -> Path:
    """Save a matplotlib figure atomically (PNG unless ``path`` says otherwise).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Figure to save.
    path : str or Path
        Final file name; its suffix selects the format.
    dpi : float, optional
        Resolution [dots per inch].
    **kwargs
        Passed on to :meth:`matplotlib.figure.Figure.savefig`.

    Returns
    -------
    Path
        ``path``.
    """
    target = Path(path)
    fmt = target.suffix.lstrip(".") or "png"

    def write(tmp: Path) -> None:
        fig.savefig(tmp, format=fmt, dpi=dpi, **kwargs)

    return _write_with(target, write)
