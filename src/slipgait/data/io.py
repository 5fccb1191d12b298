"""Atomic file writes and provenance attributes.

Every result file is written under a temporary name in its own folder, flushed
to disk (``fsync``) and then renamed onto its final name with :func:`os.replace`.
A rename inside one file system is atomic: a reader (or a restarted workflow)
sees either no file or the complete file, never a truncated one. A writer killed
half-way leaves only a hidden ``.{name}.*.tmp`` file, which the next write of the
same target removes.

:func:`provenance_attrs` is what every dataset and JSON file records about how it
was made: the full parameter set, the integrator tolerances, the package version,
the git commit and the creation time.
"""

from __future__ import annotations

import contextlib
import dataclasses
import datetime as _dt
import json
import math
import os
import subprocess
import tempfile
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from slipgait import Params, Tolerances

__all__ = [
    "atomic_path",
    "git_commit",
    "open_dataset",
    "provenance_attrs",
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
    """Write a dataset to netCDF-4 atomically.

    Parameters
    ----------
    ds : xarray.Dataset
        Dataset to write.
    path : str or Path
        Final file name.
    compress : bool, optional
        zlib-compress the numeric data variables (level 4, with byte shuffle).

    Returns
    -------
    Path
        ``path``.
    """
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


def _nan_to_none(value: Any) -> Any:
    if isinstance(value, float | np.floating) and not math.isfinite(float(value)):
        return None
    if isinstance(value, Mapping):
        return {str(k): _nan_to_none(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_nan_to_none(v) for v in value]
    if isinstance(value, np.ndarray):
        return _nan_to_none(value.tolist())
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
    text = json.dumps(_nan_to_none(obj), indent=2, default=_json_default, allow_nan=False)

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


def git_commit(folder: str | Path | None = None) -> str:
    """Commit hash of the git checkout holding the package source.

    Parameters
    ----------
    folder : str or Path, optional
        Folder inside the checkout; default: the folder of this module.

    Returns
    -------
    str
        Output of ``git rev-parse HEAD``, with ``"-dirty"`` appended if tracked
        files have uncommitted changes, or ``"unknown"`` if git or the checkout is
        not available.
    """
    where = Path(folder) if folder is not None else Path(__file__).resolve().parent
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"],
            cwd=where,
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
        status = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=where,
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    if not head:
        return "unknown"
    return f"{head}-dirty" if status else head


def _as_dict(obj: Any) -> dict[str, Any]:
    if hasattr(obj, "as_dict"):
        return dict(obj.as_dict())
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return dataclasses.asdict(obj)
    raise TypeError(f"cannot read the fields of {type(obj).__name__}")


def provenance_attrs(params: Params, tol: Tolerances) -> dict[str, Any]:
    """Global attributes saying how a result was made.

    Parameters
    ----------
    params : slipgait.Params
        Model parameters; each field ``f`` becomes attribute ``param_f``.
    tol : slipgait.Tolerances
        Integrator tolerances; each field ``f`` becomes attribute ``tolerance_f``.

    Returns
    -------
    dict
        Flat attributes (numbers and strings only, so they fit netCDF and JSON):
        ``param_*``, ``tolerance_*``, ``slipgait_version``, ``git_commit``,
        ``created`` (ISO 8601, UTC) and ``Conventions``.
    """
    from slipgait import __version__

    attrs: dict[str, Any] = {"Conventions": "CF-1.10"}
    for key, value in _as_dict(params).items():
        attrs[f"param_{key}"] = value
    for key, value in _as_dict(tol).items():
        attrs[f"tolerance_{key}"] = value
    attrs["slipgait_version"] = str(__version__)
    attrs["git_commit"] = git_commit()
    attrs["created"] = _dt.datetime.now(_dt.UTC).isoformat(timespec="seconds")
    return attrs
