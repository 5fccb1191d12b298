"""Verified results: a checksum beside every file written, checked when it is read.

Every file written by :func:`slipgait.data.io.atomic_path` (so every netCDF, JSON and
figure of the package) gets a *checksum file* beside it, written in the same step::

    results/E820/maps.nc
    results/E820/.maps.nc.sha256     {"file": "maps.nc", "size": 97526, "sha256": "..."}

The checksum covers the file's bytes (not its decoded data), so one rule fits every
format and ``sha256sum maps.nc`` checks it by hand. Two levels of checking:

* **cheap** (:func:`check_file` with ``full=False``): the size recorded in the checksum
  file, and for netCDF-4 the HDF5 superblock's end-of-file address (so even a file
  without a checksum file, e.g. from an older version, is found truncated). A stat
  and one read of 64 bytes; the workflow runs it on the whole results folder before
  it plans any job (:func:`check_results`), which costs milliseconds even at the
  paper's resolution (files of GBs).
* **full** (``full=True``): also the SHA-256 of the whole file; every read through
  :func:`slipgait.data.io.open_dataset` / :func:`~slipgait.data.io.read_json` does
  it (about 1 s per GB, small next to decoding the data).

A file proven damaged (size or checksum differs from its record, netCDF truncated) is
removed together with its checksum file, and :class:`DamagedFileError` names it:
a result that cannot be trusted is worth nothing, and the workflow rebuilds a
missing file (and only what depends on it) on the next ``snakemake -j2``. A file
that merely cannot be decoded but matches its record, or has none, is never
removed: it is named, and the user decides.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import hashlib
import json
import os
from collections.abc import Iterable, Iterator, Mapping
from pathlib import Path
from typing import Any

import xarray as xr

from slipgait.data.attrs import DATASET_VARIABLES

__all__ = [
    "CHECKSUM_SUFFIX",
    "DATASET_DIMS",
    "FULL_CHECK_BYTES",
    "DamagedFileError",
    "DatasetContentError",
    "DiskFullError",
    "ResultError",
    "check_file",
    "check_results",
    "checksum_path",
    "file_digest",
    "folder_lock",
    "verify_dataset",
    "verify_file",
]

#: Suffix of the checksum file ``.{name}.sha256`` beside every written file.
CHECKSUM_SUFFIX = ".sha256"

#: Files up to this size [bytes] get their full checksum checked by :func:`check_results`
#: (bigger ones only their size and, for netCDF, the HDF5 end-of-file address).
FULL_CHECK_BYTES = 8 * 2**20

#: Dimensions every dataset of the package has (see :mod:`slipgait.data.attrs`).
DATASET_DIMS: Mapping[str, tuple[str, ...]] = {
    "mesh": ("point", "triangle"),
    "maps": ("alpha", "point"),
    "regions": ("gait", "pair", "point"),
    "fixed_points": ("gait", "alpha"),
    "energy_study": ("energy",),
}

_HDF5_SIGNATURE = b"\x89HDF\r\n\x1a\n"
_NETCDF3_SIGNATURE = b"CDF"
_BLOCK = 8 * 2**20
_REBUILD = "the next `snakemake -j2` rebuilds it"


class ResultError(Exception):
    """A result file or dataset that cannot be used (the message is one line)."""


class DamagedFileError(ResultError):
    """A file whose bytes are not the bytes that were written.

    Attributes
    ----------
    path : Path
        The file.
    reason : str
        What is wrong with it.
    removed : bool
        Whether it (and its checksum file) was removed.
    """

    def __init__(self, path: str | Path, reason: str, removed: bool) -> None:
        self.path, self.reason, self.removed = Path(path), reason, removed
        action = f"removed it: {_REBUILD}" if removed else "delete it and rebuild it"
        super().__init__(f"{self.path} is damaged ({reason}); {action}")


class DatasetContentError(ResultError, ValueError):
    """A readable dataset without the dimensions or variables its kind must have."""


class DiskFullError(ResultError, OSError):
    """A write that failed because the file system is full (``errno.ENOSPC``)."""

    def __init__(self, path: str | Path, free: int | None) -> None:
        room = "" if free is None else f", {free} bytes free"
        message = (
            f"disk full: cannot write {path}{room}; free some space, then run again "
            "(the workflow: `snakemake -j2`)"
        )
        OSError.__init__(self, errno.ENOSPC, message, str(path))
        self.message = message

    def __str__(self) -> str:
        return self.message


def checksum_path(path: str | Path) -> Path:
    """The checksum file of ``path``: ``.{name}.sha256`` beside the real file.

    A symbolic link is followed, so the checksum sits beside the file it points to.
    """
    real = Path(os.path.realpath(path)) if Path(path).is_symlink() else Path(path)
    return real.parent / f".{real.name}{CHECKSUM_SUFFIX}"


def file_digest(path: str | Path) -> tuple[int, str]:
    """Size [bytes] and SHA-256 (hex) of a file's bytes."""
    digest = hashlib.sha256()
    size = 0
    with open(path, "rb") as handle:
        while block := handle.read(_BLOCK):
            digest.update(block)
            size += len(block)
    return size, digest.hexdigest()


def _record(path: Path) -> dict[str, Any] | None:
    """The checksum record of ``path``, or None (missing or unreadable record)."""
    try:
        record = json.loads(checksum_path(path).read_text(encoding="utf-8"))
        return {"size": int(record["size"]), "sha256": str(record["sha256"])}
    except (OSError, ValueError, KeyError, TypeError):
        return None


def _hdf5_problem(path: Path, size: int) -> tuple[str, bool] | None:
    """Why a netCDF file is truncated (proven) or not netCDF at all (not proven damage)."""
    with open(path, "rb") as handle:
        head = handle.read(64)
    if head.startswith(_NETCDF3_SIGNATURE):
        return None
    if not head.startswith(_HDF5_SIGNATURE):
        return "not a netCDF file: it does not start with the HDF5 signature", False
    version = head[8]
    if version in (0, 1):
        n_offsets, base_at = head[13], 24 if version == 0 else 28
    elif version in (2, 3):
        n_offsets, base_at = head[9], 12
    else:
        return None
    eof_at = base_at + 2 * n_offsets
    if n_offsets not in (4, 8) or len(head) < eof_at + n_offsets:
        return "its HDF5 superblock is cut off", True
    base = int.from_bytes(head[base_at : base_at + n_offsets], "little")
    eof = int.from_bytes(head[eof_at : eof_at + n_offsets], "little")
    if base + eof > size:
        return f"truncated: {size} bytes, its HDF5 superblock says {base + eof}", True
    return None


def _diagnose(path: Path, full: bool) -> tuple[str, bool] | None:
    """(reason, proven) for a damaged file, or None; ``proven``: it can be removed."""
    size = path.stat().st_size
    record = _record(path)
    if record is not None:
        if record["size"] != size:
            return f"{size} bytes, but {record['size']} were written", True
        if full:
            # the bytes decide: exactly what was written, or damaged
            if file_digest(path)[1] != record["sha256"]:
                return "its SHA-256 differs from the one recorded when it was written", True
            return None
    if path.suffix == ".nc":
        return _hdf5_problem(path, size)
    return None


def check_file(path: str | Path, full: bool = True) -> str | None:
    """Why a file is damaged, or None if nothing is wrong with it.

    Parameters
    ----------
    path : str or Path
        An existing file.
    full : bool, optional
        Also compare the SHA-256 of its bytes with its checksum file (reads the file).

    Returns
    -------
    str or None
        The reason (one phrase), or None. A file without a checksum file is judged
        by what it says of itself (the HDF5 end-of-file address of a netCDF-4 file).

    Raises
    ------
    FileNotFoundError
        If there is no file.
    """
    found = _diagnose(Path(path), full)
    return None if found is None else found[0]


@contextlib.contextmanager
def folder_lock(folder: str | Path) -> Iterator[None]:
    """Exclusive lock of a folder while a file and its checksum file change together.

    Writers rename the checksum file and the file under it, and :func:`check_results`
    judges a file under it, so no check sees one without the other. Best effort: a
    file system without ``flock`` gets no lock.
    """
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        yield
        return
    try:
        with contextlib.suppress(OSError):
            fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


def _remove(path: Path) -> None:
    record = checksum_path(path)
    with contextlib.suppress(FileNotFoundError):
        path.unlink()
    with contextlib.suppress(FileNotFoundError):
        record.unlink()


def verify_file(path: str | Path, remove: bool = True) -> None:
    """Check a file in full before it is read; remove it if it is proven damaged.

    Proven damaged: its size or SHA-256 differs from its checksum file, or it is a
    truncated netCDF-4 file. A ``.nc`` file that is no netCDF and has no checksum
    file (not written by this package) is reported but never removed.

    Parameters
    ----------
    path : str or Path
        The file.
    remove : bool, optional
        Remove a damaged file and its checksum file (so the workflow rebuilds it).

    Raises
    ------
    FileNotFoundError
        If there is no file.
    DamagedFileError
        If it is damaged (see :func:`check_file`).
    """
    p = Path(path)
    found = _diagnose(p, full=True)
    if found is None:
        return
    reason, proven = found
    removed = remove and proven
    if removed:
        with folder_lock(p.parent):
            _remove(p)
    raise DamagedFileError(p, reason, removed=removed)


def verify_dataset(
    ds: xr.Dataset,
    kind: str | None = None,
    dims: Iterable[str] = (),
    variables: Iterable[str] = (),
    path: str | Path | None = None,
) -> xr.Dataset:
    """Check that a dataset has the dimensions and variables it must have.

    Parameters
    ----------
    ds : xarray.Dataset
        The dataset (e.g. just read).
    kind : {"mesh", "maps", "regions", "fixed_points", "energy_study"}, optional
        A dataset of the package: its :data:`DATASET_DIMS` and the variables of
        :data:`slipgait.data.attrs.DATASET_VARIABLES` are required.
    dims, variables : iterable of str, optional
        Further required dimensions and variables.
    path : str or Path, optional
        The file it came from, for the message.

    Returns
    -------
    xarray.Dataset
        ``ds`` itself.

    Raises
    ------
    DatasetContentError
        Naming what is missing.
    """
    need_dims, need_vars = list(dims), list(variables)
    if kind is not None:
        if kind not in DATASET_DIMS:
            raise ValueError(f"unknown dataset kind {kind!r}; one of {sorted(DATASET_DIMS)}")
        need_dims += DATASET_DIMS[kind]
        need_vars += DATASET_VARIABLES[kind]
    missing_dims = [d for d in dict.fromkeys(need_dims) if d not in ds.dims]
    missing_vars = [v for v in dict.fromkeys(need_vars) if v not in ds.variables]
    if missing_dims or missing_vars:
        what = " ".join(
            f"{label} {names}"
            for label, names in (("dims", missing_dims), ("variables", missing_vars))
            if names
        )
        name = f"{path}" if path is not None else "dataset"
        label = f" {kind}" if kind else ""
        raise DatasetContentError(
            f"{name} is not a complete{label} dataset: it lacks {what} (written by another "
            "version? delete it and rebuild it)"
        )
    return ds


def _result_files(root: Path) -> Iterator[Path]:
    for folder, subdirs, files in os.walk(root):
        subdirs[:] = sorted(d for d in subdirs if not d.startswith("."))
        for name in sorted(files):
            yield Path(folder) / name


def check_results(
    root: str | Path,
    remove: bool = True,
    full_below: int = FULL_CHECK_BYTES,
    skip: Iterable[str | Path] = (),
) -> list[tuple[Path, str, bool]]:
    """Find (and remove) the damaged files of a results folder, cheaply.

    Every file is checked as by :func:`check_file`, in full if it is at most
    ``full_below`` bytes; a checksum file whose file is gone is removed too.

    Parameters
    ----------
    root : str or Path
        The results folder (nothing happens if it does not exist).
    remove : bool, optional
        Remove the files proven damaged and their checksum files.
    full_below : int, optional
        Size [bytes] up to which a file's SHA-256 is checked.
    skip : iterable of str or Path, optional
        Files not judged (e.g. those Snakemake already knows to be incomplete).

    Returns
    -------
    list of (Path, str, bool)
        Each damaged file, why, and whether it was removed.
    """
    base = Path(root)
    if not base.is_dir():
        return []
    skipped = {os.path.abspath(p) for p in skip}
    damaged = []
    for path in _result_files(base):
        name = path.name
        if os.path.abspath(path) in skipped:
            continue
        if name.startswith("."):
            if name.endswith(CHECKSUM_SUFFIX) and remove:
                data = path.with_name(name[1 : -len(CHECKSUM_SUFFIX)])
                with folder_lock(path.parent):
                    if not data.exists() and not data.is_symlink():
                        with contextlib.suppress(FileNotFoundError):
                            path.unlink()
            continue
        with folder_lock(path.parent):
            try:
                found = _diagnose(path, full=path.stat().st_size <= full_below)
            except FileNotFoundError:
                continue
            if found is not None:
                removed = remove and found[1]
                damaged.append((path, found[0], removed))
                if removed:
                    _remove(path)
    return damaged
