"""Verified reads and the edges of the atomic writes (issue 13: faults 3, 5, 10, 11).

* every write leaves a checksum file; a truncated or altered file is found (cheaply by
  its size, in full by its SHA-256), named, and removed so that it is rebuilt;
* a reader checks the dims and variables of a dataset kind;
* two writers of one output never delete each other's temporary file; a dead
  writer's temporary file is removed;
* overwriting keeps a symbolic link and the file's mode;
* a full disk is reported as a full disk, naming the file.
"""

from __future__ import annotations

import errno
import hashlib
import json
import os
import signal
import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from slipgait.data import io as sio
from slipgait.data.integrity import (
    DamagedFileError,
    DatasetContentError,
    DiskFullError,
    check_file,
    check_results,
    checksum_path,
    verify_dataset,
)


def _dataset(n_alpha: int = 4, n_point: int = 50) -> xr.Dataset:
    rng = np.random.default_rng(0)
    return xr.Dataset(
        {"R_step_time": (("alpha", "point"), rng.random((n_alpha, n_point)))},
        coords={"alpha": ("alpha", np.linspace(60.0, 70.0, n_alpha))},
    )


def _temporaries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


def _truncate(path: Path, keep_mtime: bool = False) -> None:
    stamp = path.stat()
    with open(path, "rb+") as handle:
        handle.truncate(stamp.st_size // 2)
    if keep_mtime:
        os.utime(path, ns=(stamp.st_atime_ns, stamp.st_mtime_ns))


# --- checksums -----------------------------------------------------------------------


def test_every_write_records_size_and_sha256(tmp_path):
    nc = sio.write_netcdf(_dataset(), tmp_path / "maps.nc")
    js = sio.write_json({"a": 1}, tmp_path / "claims.json")
    for path in (nc, js):
        record = json.loads(checksum_path(path).read_text())
        data = path.read_bytes()
        assert record == {
            "file": path.name,
            "size": len(data),
            "sha256": hashlib.sha256(data).hexdigest(),
        }
        assert checksum_path(path).name == f".{path.name}.sha256"
        assert check_file(path) is None
    assert _temporaries(tmp_path) == []


@pytest.mark.parametrize("keep_mtime", [False, True], ids=["mtime-changed", "mtime-kept"])
def test_truncated_netcdf_is_named_and_removed(tmp_path, keep_mtime):
    path = sio.write_netcdf(_dataset(), tmp_path / "maps_001.nc")
    _truncate(path, keep_mtime)
    assert "bytes, but" in check_file(path, full=False)
    with pytest.raises(DamagedFileError) as info:
        sio.open_dataset(path)
    message = str(info.value)
    assert str(path) in message and "snakemake -j2" in message and "\n" not in message
    assert info.value.removed
    assert not path.exists() and not checksum_path(path).exists()


def test_truncated_netcdf_without_checksum_file_is_found(tmp_path):
    """Files of older versions have no checksum file: the HDF5 superblock tells."""
    path = sio.write_netcdf(_dataset(), tmp_path / "old.nc")
    checksum_path(path).unlink()
    assert check_file(path) is None
    _truncate(path)
    assert "truncated" in check_file(path, full=False)
    with pytest.raises(DamagedFileError, match="truncated"):
        sio.open_dataset(path)
    assert not path.exists()


def test_altered_bytes_are_found_by_the_full_check_only(tmp_path):
    path = sio.write_netcdf(_dataset(n_point=2000), tmp_path / "maps.nc")
    data = bytearray(path.read_bytes())
    data[len(data) // 2] ^= 0xFF
    path.write_bytes(bytes(data))
    assert check_file(path, full=False) is None  # same size: the cheap check passes
    assert "SHA-256" in check_file(path, full=True)
    with pytest.raises(DamagedFileError, match="SHA-256"):
        sio.open_dataset(path)
    assert not path.exists()


def test_damaged_json_is_removed(tmp_path):
    path = sio.write_json({"claims": [1, 2, 3]}, tmp_path / "claims.json")
    path.write_text('{"claims": [1, 2, 4]}\n')
    with pytest.raises(DamagedFileError):
        sio.read_json(path)
    assert not path.exists()


def test_foreign_file_is_reported_not_removed(tmp_path):
    """A .nc that is no netCDF and has no checksum file was not written here: keep it."""
    path = tmp_path / "notes.nc"
    path.write_text("not a dataset\n")
    with pytest.raises(DamagedFileError, match="not a netCDF file") as info:
        sio.open_dataset(path)
    assert not info.value.removed and path.exists()


def test_reader_checks_dims_and_variables(tmp_path):
    path = sio.write_netcdf(_dataset(), tmp_path / "maps.nc")
    with pytest.raises(DatasetContentError, match="R_outcome") as info:
        sio.open_dataset(path, "maps")
    assert str(path) in str(info.value)
    with pytest.raises(DatasetContentError, match="triangle"):
        sio.open_dataset(path, dims=["triangle"])
    assert path.exists()  # a readable file of the wrong kind is not removed
    ds = sio.open_dataset(path, dims=["alpha", "point"], variables=["R_step_time"])
    assert verify_dataset(ds, variables=["alpha"]) is ds


def test_check_results_removes_only_damaged_files(tmp_path):
    good = sio.write_netcdf(_dataset(), tmp_path / "E820" / "maps.nc")
    bad = sio.write_netcdf(_dataset(), tmp_path / "E820" / "chunks" / "maps_001.nc")
    _truncate(bad, keep_mtime=True)
    orphan = checksum_path(tmp_path / "E820" / "gone.nc")
    orphan.write_text("{}")
    log = tmp_path / "E820" / "logs" / "x.log"
    log.parent.mkdir()
    log.write_text("no checksum file: not judged\n")
    stamp = good.stat().st_mtime_ns
    found = check_results(tmp_path)
    assert [(p, removed) for p, _, removed in found] == [(bad, True)]
    assert not bad.exists() and not checksum_path(bad).exists() and not orphan.exists()
    assert good.exists() and good.stat().st_mtime_ns == stamp and log.exists()
    assert check_results(tmp_path) == []
    assert check_results(tmp_path / "missing") == []


# --- writers -------------------------------------------------------------------------


def test_two_writers_keep_each_others_temporary_file(tmp_path):
    """A second writer of one output must not delete the first one's temporary file."""
    path = tmp_path / "maps.bin"
    first_open, second_done = threading.Event(), threading.Event()
    errors: list[BaseException] = []

    def first() -> None:
        try:
            with sio.atomic_path(path) as tmp:
                tmp.write_bytes(b"first, part 1;")
                first_open.set()
                assert second_done.wait(30)
                # the second writer has run its stale-file cleanup and renamed its file
                assert tmp.exists(), "the second writer deleted the first one's file"
                with open(tmp, "ab") as handle:
                    handle.write(b" part 2")
        except BaseException as err:  # noqa: BLE001 - reported by the main thread
            errors.append(err)

    thread = threading.Thread(target=first)
    thread.start()
    assert first_open.wait(30)
    with sio.atomic_path(path) as tmp:
        tmp.write_bytes(b"second")
    assert path.read_bytes() == b"second"
    second_done.set()
    thread.join(30)
    assert errors == []
    # the last rename wins, complete, with its matching checksum
    assert path.read_bytes() == b"first, part 1; part 2"
    assert check_file(path) is None
    assert _temporaries(tmp_path) == []


_HOLD_WRITER = """
import sys, time
from slipgait.data.io import atomic_path
with atomic_path(sys.argv[1]) as tmp:
    tmp.write_bytes(b"partial")
    print(tmp, flush=True)
    time.sleep(120)
"""


def test_writer_process_temp_kept_while_alive_removed_when_dead(tmp_path):
    path = tmp_path / "maps.nc"
    proc = subprocess.Popen(
        [sys.executable, "-c", _HOLD_WRITER, str(path)], stdout=subprocess.PIPE, text=True
    )
    try:
        tmp = Path(proc.stdout.readline().strip())
        assert tmp.exists() and str(proc.pid) in tmp.name
        sio.write_json({"x": 1}, path)  # another process writes the same output
        assert tmp.exists(), "a live writer's temporary file was deleted"
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(30)
    assert tmp.exists()  # a killed writer leaves its temporary file ...
    sio.write_json({"x": 2}, path)
    assert not tmp.exists()  # ... which the next write removes: its writer is dead
    assert sio.read_json(path) == {"x": 2}


def test_overwrite_keeps_symlink_and_mode(tmp_path):
    real = tmp_path / "store" / "claims.json"
    real.parent.mkdir()
    sio.write_json({"v": 1}, real)
    os.chmod(real, 0o600)
    link = tmp_path / "results" / "claims.json"
    link.parent.mkdir()
    link.symlink_to(real)
    sio.write_json({"v": 2}, link)
    assert link.is_symlink() and link.resolve() == real.resolve()
    assert json.loads(real.read_text()) == {"v": 2}
    assert oct(real.stat().st_mode & 0o777) == oct(0o600)
    assert checksum_path(link) == checksum_path(real)
    assert sio.read_json(link) == {"v": 2}
    assert _temporaries(real.parent) == [] and _temporaries(link.parent) == []


def test_new_file_mode(tmp_path):
    path = sio.write_json({}, tmp_path / "new.json")
    assert oct(path.stat().st_mode & 0o777) == oct(0o644)


# --- a full disk ---------------------------------------------------------------------


def test_enospc_is_a_disk_full_error(tmp_path):
    path = tmp_path / "maps.nc"

    def fail(tmp: Path) -> None:
        raise OSError(errno.ENOSPC, "No space left on device", str(tmp))

    with pytest.raises(DiskFullError) as info:
        sio._write_with(path, fail)
    assert info.value.errno == errno.ENOSPC and str(path) in str(info.value)
    assert "disk full" in str(info.value)
    assert list(tmp_path.iterdir()) == []


@pytest.fixture
def small_tmpfs(mount_tmpfs):
    """A 1 MiB tmpfs mounted for the test (needs root, as in CI)."""
    return mount_tmpfs("1m")


@pytest.mark.parametrize("writer", ["netcdf", "json"])
def test_full_tmpfs_is_reported_as_full(small_tmpfs, writer):
    path = small_tmpfs / "out" / ("maps.nc" if writer == "netcdf" else "claims.json")
    with pytest.raises(DiskFullError) as info:
        if writer == "netcdf":
            sio.write_netcdf(_dataset(200, 1000), path, compress=False)
        else:
            sio.write_json({"x": list(range(400_000))}, path)
    message = str(info.value)
    assert message.startswith("disk full") and str(path) in message, message
    assert not path.exists() and _temporaries(path.parent) == []


def test_output_path_checked_before_any_work(tmp_path):
    (tmp_path / "folder").mkdir()
    with pytest.raises(IsADirectoryError, match="folder"):
        sio.check_output_path(tmp_path / "folder")
    (tmp_path / "file").write_text("x")
    with pytest.raises(NotADirectoryError, match="file"):
        sio.check_output_path(tmp_path / "file" / "sub" / "maps.nc")
    with pytest.raises(IsADirectoryError):
        sio.write_json({}, tmp_path / "folder")
    assert sio.check_output_path(tmp_path / "new" / "maps.nc") == tmp_path / "new" / "maps.nc"
