"""Atomic, verified file writes and reads of every result: netCDF, JSON and figures.

Every result file is written under a temporary name in its own folder, flushed
to disk (``fsync``) and then renamed onto its final name with :func:`os.replace`.
A rename inside one file system is atomic: a reader (or a restarted workflow)
sees either no file or the complete file, never a truncated one. Beside it a
checksum file ``.{name}.sha256`` records its size and SHA-256
(:mod:`slipgait.data.integrity`), and every read checks it: a damaged file is named,
removed, and rebuilt by the next workflow run.

Edges of the writes:

* the temporary name ``.{name}.{host}.{pid}.{random}.tmp`` is unique per writer; the
  stale-file cleanup of a write removes only the temporary files of writers proven
  dead (a process of this host that no longer exists, or a name of an older version
  without a writer id), never the one of another live writer of the same output;
  of two writers of one output the last rename wins, and each output is complete;
* overwriting a symbolic link writes the file it points to (the link stays), and an
  overwritten file keeps its permission bits (a new file gets ``0o644``); the owner
  of an overwritten file becomes the writer;
* a write that fails on a full file system raises :class:`~slipgait.data.integrity.DiskFullError`
  naming the file (the libraries report a full disk as anything from ``PermissionError``
  to ``RuntimeError: NetCDF: HDF error``).

:func:`write_netcdf` sets the CF attributes of :mod:`slipgait.data.attrs` on every
variable it writes (so the analyses return bare datasets), and :func:`write_json`
is the one place where NaN becomes ``null``. Provenance lives in
:mod:`slipgait.data.provenance`.
"""

from __future__ import annotations

import contextlib
import errno
import glob
import hashlib
import json
import os
import re
import socket
import tempfile
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import xarray as xr

from slipgait.data.attrs import apply_cf_attrs
from slipgait.data.integrity import (
    DamagedFileError,
    DatasetContentError,
    DiskFullError,
    checksum_path,
    folder_lock,
    verify_dataset,
    verify_file,
)
from slipgait.data.json_safe import nan_to_none

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "atomic_path",
    "check_output_path",
    "nan_to_none",
    "open_dataset",
    "read_json",
    "save_figure",
    "write_json",
    "write_netcdf",
]

_TMP_SUFFIX = ".tmp"
#: Mode of a new output file (an overwritten one keeps its own).
_NEW_MODE = 0o644
#: Below this many free bytes a failed write is taken as a full disk.
_LOW_SPACE = 2**20
_BLOCK = 8 * 2**20
_HOST = re.sub(r"[^A-Za-z0-9-]", "-", socket.gethostname()) or "host"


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


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # e.g. another user's process: alive
        return True
    return True


def _writer_is_dead(target: Path, stale: Path) -> bool:
    """Whether the temporary file ``stale`` of ``target`` belongs to no live writer."""
    own = re.fullmatch(
        rf"\.{re.escape(target.name)}\.([A-Za-z0-9-]+)\.([0-9]+)\.[^.]+{re.escape(_TMP_SUFFIX)}",
        stale.name,
    )
    if own is None:
        # a name without a writer id: an older version's, whose writer cannot still run
        return True
    host, pid = own.group(1), int(own.group(2))
    # another host's writer cannot be checked from here: keep its file
    return host == _HOST and pid != os.getpid() and not _pid_alive(pid)


def _remove_stale(target: Path) -> None:
    for stale in target.parent.glob(f".{glob.escape(target.name)}.*{_TMP_SUFFIX}"):
        if _writer_is_dead(target, stale):
            with contextlib.suppress(FileNotFoundError):
                stale.unlink()


def _real_target(target: Path) -> Path:
    """The file a write of ``target`` replaces: a symbolic link's destination."""
    return Path(os.path.realpath(target)) if target.is_symlink() else target


def _free_bytes(folder: Path) -> int | None:
    try:
        st = os.statvfs(folder)
    except OSError:
        return None
    return st.f_bavail * st.f_frsize


def _disk_full(err: BaseException, target: Path) -> DiskFullError | None:
    """The full-disk error a failed write of ``target`` really was, if it was one."""
    if isinstance(err, DiskFullError):
        return err
    if not isinstance(err, Exception):
        return None
    free = _free_bytes(target.parent)
    by_errno = isinstance(err, OSError) and err.errno in (errno.ENOSPC, errno.EDQUOT)
    if by_errno or (free is not None and free < _LOW_SPACE):
        return DiskFullError(target, free)
    return None


def _sync_and_digest(path: Path) -> tuple[int, str]:
    """fsync a written file and return its size [bytes] and SHA-256 (one read)."""
    digest = hashlib.sha256()
    size = 0
    with open(path, "rb+") as handle:
        os.fsync(handle.fileno())
        while block := handle.read(_BLOCK):
            digest.update(block)
            size += len(block)
    return size, digest.hexdigest()


def _new_temporary(target: Path) -> Path:
    fd, name = tempfile.mkstemp(
        prefix=f".{target.name}.{_HOST}.{os.getpid()}.", suffix=_TMP_SUFFIX, dir=target.parent
    )
    os.close(fd)
    return Path(name)


def _write_checksum(target: Path, size: int, digest: str, mode: int) -> None:
    """Write the checksum file of ``target`` atomically (called under the folder lock)."""
    record = checksum_path(target)
    _remove_stale(record)
    tmp = _new_temporary(record)
    try:
        text = json.dumps({"file": target.name, "size": size, "sha256": digest})
        tmp.write_text(text + "\n", encoding="utf-8")
        os.chmod(tmp, mode)
        os.replace(tmp, record)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


def check_output_path(path: str | Path) -> Path:
    """Check, before any work, that a result can be written at ``path``.

    Parameters
    ----------
    path : str or Path
        Final file name (its folder may not exist yet).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    IsADirectoryError
        If ``path`` is a folder.
    NotADirectoryError
        If a folder on the way to it is a file.
    PermissionError
        If the first existing folder on the way to it is not writable.
    """
    target = _real_target(Path(path))
    if target.is_dir():
        raise IsADirectoryError(errno.EISDIR, "an output file is a folder", str(path))
    for folder in target.parents:
        if folder.exists():
            if not folder.is_dir():
                raise NotADirectoryError(errno.ENOTDIR, "not a folder", str(folder))
            if not os.access(folder, os.W_OK | os.X_OK):
                raise PermissionError(errno.EACCES, "folder not writable", str(folder))
            break
    return Path(path)


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Context manager giving a temporary path that becomes ``path`` on success.

    The temporary file is in the folder of ``path`` (created if needed), so the
    final :func:`os.replace` is an atomic rename. On normal exit the file is
    fsynced, its checksum file written and the file renamed; on an exception it is
    removed and ``path`` is untouched. ``path`` may be a symbolic link: the file it
    points to is replaced and the link stays; an existing file keeps its mode.

    Parameters
    ----------
    path : str or Path
        Final file name.

    Yields
    ------
    Path
        Temporary file name to write to (the file exists and is empty; its name is
        unique to this writer).

    Raises
    ------
    slipgait.data.integrity.DiskFullError
        If the write failed because the file system is full (naming ``path``).
    """
    check_output_path(path)
    target = _real_target(Path(path))
    target.parent.mkdir(parents=True, exist_ok=True)
    _remove_stale(target)
    try:
        mode = target.stat().st_mode & 0o7777
    except FileNotFoundError:
        mode = _NEW_MODE
    try:
        tmp = _new_temporary(target)
    except OSError as err:
        raise (_disk_full(err, target) or err) from None
    try:
        yield tmp
        size, digest = _sync_and_digest(tmp)
        os.chmod(tmp, mode)
        with folder_lock(target.parent):
            # checksum first: a crash between the renames leaves a file that fails its
            # check (and is rebuilt), never an unverifiable one
            _write_checksum(target, size, digest, mode)
            os.replace(tmp, target)
    except BaseException as err:
        full = _disk_full(err, target)  # before removing the temporary file frees space
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        if full is not None and full is not err:
            raise full from err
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


def open_dataset(
    path: str | Path,
    kind: str | None = None,
    *,
    dims: Iterable[str] = (),
    variables: Iterable[str] = (),
    only: Iterable[str] | None = None,
    verify: bool = True,
    remove_damaged: bool = True,
) -> xr.Dataset:
    """Read a netCDF file written by :func:`write_netcdf` into memory, verified.

    The file is closed on return (no handle stays open, so the file can be
    replaced), and no variable is decoded as a time or time span.

    Parameters
    ----------
    path : str or Path
        File name.
    kind : {"mesh", "maps", "regions", "fixed_points", "energy_study"}, optional
        Require the dimensions and variables of this dataset of the package
        (:func:`slipgait.data.integrity.verify_dataset`).
    dims, variables : iterable of str, optional
        Further required dimensions and variables.
    only : iterable of str, optional
        Read only these data variables (and every coordinate); the others are not
        decompressed. A large maps file is read in a fraction of the time when an analysis
        needs a few of its variables. Each must be in the file.
    verify : bool, optional
        Check the file against its checksum file first
        (:func:`slipgait.data.integrity.verify_file`).
    remove_damaged : bool, optional
        Remove a file proven damaged (and its checksum file), so that the workflow
        rebuilds it.

    Returns
    -------
    xarray.Dataset
        The dataset, loaded.

    Raises
    ------
    FileNotFoundError
        If there is no file.
    slipgait.data.integrity.DamagedFileError
        If the file is damaged (truncated, or its checksum differs), or cannot be read
        as netCDF.
    slipgait.data.integrity.DatasetContentError
        If a required dimension or variable is missing.
    """
    file = Path(path)
    if verify:
        verify_file(file, remove=remove_damaged)
    try:
        ds = _load(file, None if only is None else list(only))
    except (FileNotFoundError, DatasetContentError):
        raise
    except (OSError, RuntimeError, ValueError) as err:
        first = str(err).splitlines()[0] if str(err) else type(err).__name__
        raise DamagedFileError(file, f"not readable as netCDF: {first}", removed=False) from None
    if kind is not None or dims or variables:
        verify_dataset(ds, kind, dims=dims, variables=variables, path=file)
    return ds


def _load(file: Path, only: list[str] | None) -> xr.Dataset:
    """The dataset of ``file`` in memory, the file closed; ``only``: its data variables read."""
    with xr.open_dataset(
        file, engine="netcdf4", decode_times=False, decode_timedelta=False
    ) as lazy:
        if only is not None:
            missing = [v for v in only if v not in lazy.data_vars]
            if missing:
                raise DatasetContentError(
                    f"{file} lacks the variables {missing} (written by another version? delete "
                    "it and rebuild it)"
                )
            # drop the others, so that every coordinate stays (even with no variable read)
            lazy = lazy.drop_vars([v for v in lazy.data_vars if v not in only])
        return lazy.load()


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


def read_json(path: str | Path, verify: bool = True, remove_damaged: bool = True) -> Any:
    """Read a JSON document, verified against its checksum file.

    Parameters
    ----------
    path : str or Path
        File name.
    verify, remove_damaged : bool, optional
        As for :func:`open_dataset`.

    Returns
    -------
    object
        The parsed document.

    Raises
    ------
    slipgait.data.integrity.DamagedFileError
        If the file is damaged or is not JSON.
    """
    file = Path(path)
    if verify:
        verify_file(file, remove=remove_damaged)
    try:
        return json.loads(file.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as err:
        raise DamagedFileError(file, f"not readable as JSON: {err}", removed=False) from None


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
